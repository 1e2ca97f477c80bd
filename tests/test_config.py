"""Bad input in the simulation layer fails with messages that name it."""

import pytest

from teleop_gym.core.config import ConfigError, load_yaml
from teleop_gym.simulation.build import build, resolve_config


@pytest.mark.parametrize(
    "override, match",
    [
        ({"controllr": "mif"}, r"unknown config key 'controllr'.*allowed here"),
        ({"target_system": {"mas": 1.0}}, r"unknown config key 'target_system.mas'"),
        ({"gains": {"mif": {"kp": 1.0}}}, r"unknown config key 'gains.mif.kp'"),
        ({"dt_control": "fast"}, r"'dt_control': expected a number"),
        ({"dt_control": -0.001}, r"'dt_control' = -0.001.*> 0"),
        ({"initial": {"master_q": [1.0]}}, r"'initial.master_q': expected 2 numbers"),
        ({"controller": "pid"}, r"'controller' = 'pid'.*one of"),
        ({"episode_length": float("nan")}, r"'episode_length': expected a finite number"),
        ({"world": {"type": "moon"}}, r"'world.type' = 'moon'"),
    ],
)
def test_bad_configs_name_the_key(override, match):
    with pytest.raises(ConfigError, match=match):
        resolve_config(override)


@pytest.mark.parametrize(
    "override, match",
    [
        ({"gains": {"mif": {"ks": 0.0}}}, r"gains.mif.ks = 0.0"),
        ({"gains": {"mif": {"beta": -1.0}}}, r"gains.mif.beta"),
        ({"target_system": {"mass": 0.0}}, r"target_system.mass = 0.0"),
        ({"velocity_field": {"gamma": 1.5}}, r"velocity_field.gamma'? = 1.5.*\[0, 1\]"),
        ({"velocity_field": {"k_o": -3.0}}, r"velocity_field.k_o' = -3.0 .*\[0, 1000\]"),
        ({"target_system": {"max_substep": 0.01}}, r"target_system.max_substep.*dt_control"),
    ],
)
def test_non_positive_gains_fail_when_building(override, match):
    with pytest.raises(ValueError, match=match):
        build(override, warn=False)


def test_yaml_loading_checks_the_file(tmp_path):
    with pytest.raises(ConfigError, match="does not exist"):
        load_yaml(tmp_path / "missing.yaml")
    bad = tmp_path / "list.yaml"
    bad.write_text("- 1\n- 2\n")
    with pytest.raises(ConfigError, match="must hold a mapping"):
        load_yaml(bad)
