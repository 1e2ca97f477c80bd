"""Property-based: drawn configurations and actions never give NaN, every end has a
reason, and a failed reset changes nothing (hypothesis; profiles in conftest.py)."""

import warnings

import gymnasium as gym
import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import teleop_gym
from teleop_gym.core.config import ConfigError
from teleop_gym.simulation.build import default_config

KEYS = set(default_config()) | {"max_hand_force", "termination", "randomize", "reward"}
KEYS |= {"max_correction_force", "contour", "velocity_field"}

finite = st.floats(allow_nan=False, allow_infinity=False)


def mostly(valid, invalid):
    """Three draws in four from the valid range, so most examples reach the steps."""
    return st.one_of(valid, valid, valid, invalid)


@st.composite
def configurations(draw):
    shape = draw(st.sampled_from(["circle", "ellipse", "superellipse"]))
    contour = {
        "shape": shape,
        "radius": draw(mostly(st.floats(0.3, 1.5), st.floats(0.02, 2.5))),
        "center": [draw(st.floats(-0.4, 0.4)), draw(st.floats(-0.4, 0.4))],
        "pace": draw(mostly(st.floats(0.02, 1.0), st.floats(-0.1, 0.0))),
        "direction": draw(st.sampled_from([1.0, -1.0])),
        "start_phase": draw(st.floats(-7.0, 7.0)),
    }
    if shape != "circle":
        contour["a"] = draw(st.one_of(st.none(), st.floats(0.3, 1.4), st.floats(0.05, 2.2)))
        contour["b"] = draw(st.one_of(st.none(), st.floats(0.3, 1.4), st.floats(0.05, 2.2)))
    if shape == "superellipse":
        contour["exponent"] = draw(mostly(st.floats(2.0, 40.0), st.floats(1.0, 500.0)))
    tick = draw(st.sampled_from([5e-5, 1e-4, 5e-4, 1e-3, 2e-3]))
    config = {
        "controller": draw(st.sampled_from(["mif", "umif", "spsd"])),
        "dt_control": tick,
        "dt_agent": tick * draw(st.sampled_from([1, 5, 20])),
        "contour": contour,
        "velocity_field": {"gamma": draw(mostly(st.floats(0.0, 1.0), st.floats(-0.2, 1.2)))},
        "world": {"type": draw(st.sampled_from(["free", "paper_spring", "wall", "obstacles"]))},
        "randomize": {
            "enabled": draw(st.booleans()),
            "offset": draw(mostly(st.floats(0.0, 0.05), st.floats(-0.05, 0.4))),
            "start_phase": draw(st.floats(0.0, 3.5)),
        },
        "target_system": {
            "damping": draw(mostly(st.one_of(st.none(), st.floats(0.0, 30.0)), st.floats(-1, 0))),
            "max_substep": draw(mostly(st.just(min(1e-4, tick)), st.just(1e-4))),
        },
        "max_hand_force": draw(st.floats(0.5, 40.0)),
    }
    if draw(st.booleans()):
        config["gains"] = {"mif": {"ks": draw(st.floats(0.0, 400.0))}}
    return config


actions = st.lists(
    st.lists(st.one_of(st.floats(-1.5, 1.5), st.sampled_from([-1.0, 1.0])), min_size=4, max_size=4),
    min_size=1,
    max_size=12,
)


def _names_a_key(error: Exception) -> bool:
    return any(key in str(error) for key in KEYS)


@settings(suppress_health_check=[HealthCheck.too_slow], deadline=None)
@given(
    env_id=st.sampled_from(teleop_gym.ENV_IDS),
    config=configurations(),
    steps=actions,
    seed=st.integers(0, 2**31 - 1),
)
def test_drawn_configs_and_actions_never_give_nan(env_id, config, steps, seed):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # condition and sampling warnings are allowed
        try:
            env = gym.make(env_id, config=config)
            obs, _ = env.reset(seed=seed)
        except ConfigError as error:
            assert _names_a_key(error), str(error)
            return
        assert np.all(np.isfinite(obs))
        size = env.action_space.shape[0]
        for action in steps:
            obs, reward, terminated, truncated, info = env.step(
                np.asarray(action[:size], np.float32)
            )
            assert np.all(np.isfinite(obs)) and np.isfinite(reward)
            assert env.observation_space.contains(obs), obs  # bounded: [-1, 1]
            for key, value in info["reward_terms"].items():
                if key not in ("progress", "alive", "failure"):  # every cost term in [-1, 0]
                    assert -1.0 <= value <= 0.0, (key, value)
            if terminated or truncated:
                assert info["termination_reason"]
                break


@settings(deadline=None)
@given(
    bad=st.sampled_from(
        [
            {"contour": {"shape": "superellipse", "exponent": 400.0}},
            {"contour": {"radius": 3.0}},
            {"dt_control": 5e-5, "dt_agent": 0.001},
            {"randomize": {"offset": 1.5}},
            {"contour": {"a": "abc"}},
            {"world": {"type": "moon"}},
            {"velocity_field": {"gamma": 1.5}},
        ]
    ),
    env_id=st.sampled_from(teleop_gym.ENV_IDS),
)
def test_a_failed_reset_changes_nothing(bad, env_id):
    env = gym.make(env_id).unwrapped
    first, _ = env.reset(seed=3)
    config, sim, space = env.config, env.sim, env.observation_space
    try:
        env.reset(options={"config": bad})
    except ConfigError as error:
        assert _names_a_key(error), str(error)
    else:
        raise AssertionError(f"{bad} was accepted")
    assert env.config is config and env.sim is sim and env.observation_space is space
    again, _ = env.reset(seed=3)
    assert np.array_equal(first, again)
