"""Every bad input is a one-line error that names it, and a failed command writes nothing.

Two walks (docs/configuration.md, "Limits"):

- every config key of every current id (each distinct key and default once, on the
  first id that has it, with what makes the key act: its controller, its operator,
  its world, its channel tool or contour shape) with a value of the wrong type, NaN,
  inf, a negative and a huge value. The wrong type, NaN and inf are refused by a
  ConfigError in one line that names the key's full path; a negative or a huge value
  is refused so, or is a value the id runs with: finite observations inside the
  observation space, finite rewards, and no ``non_finite`` end;
- every command that reads a file (``train``, ``train --resume``, ``evaluate``,
  ``bench``, ``play --assist``) with a missing, empty, damaged and foreign one: exit
  code 2, one line that names the file, and nothing written.
"""

from __future__ import annotations

import math
import warnings
import zipfile

import gymnasium as gym
import numpy as np
import pytest

import teleop_gym
from teleop_gym.app.cli import main
from teleop_gym.core.config import ConfigError

HUGE_INT, HUGE = 10**9, 1e300
STEPS = 10  # agent steps of a config the id accepts


def _leaves(config: dict, path=()):
    for key, value in config.items():
        if isinstance(value, dict) and value:
            yield from _leaves(value, (*path, key))
        else:
            yield (*path, key), value


def _config_keys() -> list[tuple[str, tuple, object]]:
    seen, keys = set(), []
    for env_id in teleop_gym.ENV_IDS:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            config = gym.make(env_id).unwrapped.config
        for path, default in _leaves(config):
            if (path, repr(default)) not in seen:
                seen.add((path, repr(default)))
                keys.append((env_id, path, default))
    return keys


CONFIG_KEYS = _config_keys()


def _is_number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def bad_values(default) -> list[tuple[str, object]]:
    """(kind, value): kinds 'always' must be refused; 'maybe' refused or run."""
    if isinstance(default, bool):
        return [("always", "yes"), ("always", 1.5)]
    if _is_number(default):
        negative, huge = (-1, HUGE_INT) if isinstance(default, int) else (-1.0, HUGE)
        return [
            ("always", "x"),
            ("always", math.nan),
            ("always", math.inf),
            ("maybe", negative),
            ("maybe", huge),
        ]
    if isinstance(default, str):
        return [("always", 1.5), ("always", ["a"])]
    if isinstance(default, list) and default and all(_is_number(v) for v in default):
        n = len(default)
        return [
            ("always", "x"),
            ("always", [math.nan] * n),
            ("always", [math.inf] * n),
            ("always", [0.0] * (n + 1)),
            ("maybe", [-1.0] * n),
            ("maybe", [HUGE] * n),
        ]
    if isinstance(default, list):
        return [("always", 1.5)]
    if default is None:  # a number or null
        return [("always", {"a": 1}), ("always", math.nan), ("maybe", -1.0), ("maybe", HUGE)]
    return [("always", object())]


def acting(path: tuple) -> dict | None:
    """The config under which ``path`` acts (None: a key that needs a file)."""
    head = path[0]
    if head == "gains":
        return {"controller": path[1]}
    if head == "operator" and len(path) > 2:
        if path[1] == "pilot":
            return {"operator": {"pilot": {"type": "laggy"}}}
        return None if path[1] == "policy" else {"operator": {"type": path[1]}}
    if path[:2] == ("world", "coupling"):
        return {"world": {"type": "wall"}}
    if path[:2] in (("channel", "wave_impedance"), ("channel", "wave_filter")):
        return {"channel": {"passivity": "wave", "delay": 0.01}}
    if path[:2] == ("channel", "position_coupling"):
        return {"channel": {"passivity": "tdpa", "delay": 0.01}}
    if path[:2] in (("contour", "a"), ("contour", "b")):
        return {"contour": {"shape": "ellipse"}}
    if path[:2] == ("contour", "exponent"):
        return {"contour": {"shape": "superellipse"}}
    return {}


def _with(base: dict, path: tuple, value) -> dict:
    config = {k: (dict(v) if isinstance(v, dict) else v) for k, v in base.items()}
    node = config
    for key in path[:-1]:
        node[key] = dict(node.get(key) or {})
        node = node[key]
    node[path[-1]] = value
    return config


def _outcome(env_id: str, config: dict) -> str | None:
    """The ConfigError's message, or None where the id runs the config sanely (a
    failure of the run fails the test)."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", DeprecationWarning)
            env = gym.make(env_id, config=config)
            observation, _ = env.reset(seed=0)
    except ConfigError as error:
        return str(error)
    space = env.observation_space
    action = (env.action_space.low + env.action_space.high) / 2
    try:
        assert space.contains(observation), f"{config}: reset's observation leaves the space"
        for _ in range(STEPS):
            observation, reward, terminated, truncated, info = env.step(action)
            assert np.all(np.isfinite(observation)) and np.isfinite(reward), config
            assert space.contains(observation), f"{config}: the observation leaves the space"
            if terminated or truncated:
                assert info.get("termination_reason") != "non_finite", config
                break
    finally:
        env.close()
    return None


@pytest.mark.parametrize(
    "env_id, path, default",
    CONFIG_KEYS,
    ids=[f"{e.split('/')[1]}:{'.'.join(p)}" for e, p, _ in CONFIG_KEYS],
)
def test_every_config_key_refuses_a_bad_value_by_its_name(env_id, path, default):
    base = acting(path)
    if base is None:
        pytest.skip("operator.policy's keys act with a model file: the walk of its path below")
    if env_id.split("/")[1].endswith("Delay-v0") and "channel" in base:  # its delay is drawn
        base = {**base, "channel": {k: v for k, v in base["channel"].items() if k != "delay"}}
    dotted = ".".join(path)
    for kind, value in bad_values(default):
        message = _outcome(env_id, _with(base, path, value))
        if message is None:
            assert kind == "maybe", f"{dotted} = {value!r} was accepted"
            continue
        assert "\n" not in message, message
        assert dotted in message, f"{dotted} = {value!r}: the error does not name it: {message}"


def test_the_walk_covers_every_key_of_every_current_id():
    for env_id in teleop_gym.ENV_IDS:
        config = gym.make(env_id).unwrapped.config
        for path, default in _leaves(config):
            assert any(p == path and repr(d) == repr(default) for _, p, d in CONFIG_KEYS)
    assert len(CONFIG_KEYS) > 150  # the schema's distinct keys (a walk of nothing passes)


# -- the items of the review, each with the input that failed ------------------------------
@pytest.mark.parametrize("rate", [5e-324, 1e-320, 0.0, 0.5])
def test_a_tiny_packet_rate_is_refused_by_name(rate):
    with pytest.raises(ConfigError, match=r"channel\.rate = .* expected packets per second"):
        gym.make("TeleopGym/ContourFollowing-v2", config={"channel": {"rate": rate}})


@pytest.mark.parametrize("square", ["products", "exact", ""])
def test_an_unknown_way_to_square_the_field_is_refused_by_name(square):
    with pytest.raises(ConfigError, match=rf"'velocity_field\.square' = '{square}'.*'pow'"):
        gym.make("TeleopGym/AssistedIntent-v3", config={"velocity_field": {"square": square}})


@pytest.mark.parametrize("delay", [-0.1, 2.5, 1e300, 1.0])
def test_a_delay_id_refuses_an_explicit_channel_delay(delay):
    env_id = "TeleopGym/ContourFollowingDelay-v0"
    with pytest.raises(ConfigError, match=r"'channel\.delay'.*delay_range: \[d, d\]"):
        gym.make(env_id, config={"channel": {"delay": delay}})
    with pytest.raises(ConfigError, match=r"'channel\.delay'"):
        gym.make(env_id, config={"channel": {"delay": delay, "jitter": 0.01}})
    env = gym.make(env_id).unwrapped
    with pytest.raises(ConfigError, match=r"'channel\.delay'"):
        env.reset(seed=0, options={"config": {"channel": {"delay": delay}}})


def test_a_fixed_delay_is_a_range_of_one_value():
    env = gym.make("TeleopGym/ContourFollowingDelay-v0", config={"delay_range": [0.05, 0.05]})
    _, info = env.reset(seed=3)
    assert info["delay"] == 0.05


@pytest.mark.parametrize(
    "config, named",
    [
        ({"delay_range": [0.0, 3.0]}, "delay_range"),
        ({"delay_range": [0.2, 0.1]}, "delay_range"),
        ({"delay_range": [0.0, 1.9], "channel": {"jitter": 0.5}}, "delay_range"),
    ],
)
def test_a_bad_delay_range_names_delay_range(config, named):
    with pytest.raises(ConfigError, match=rf"'{named}'") as error:
        gym.make("TeleopGym/ContourFollowingDelay-v0", config=config)
    assert "channel.delay" not in str(error.value)


def test_position_coupling_has_an_upper_bound_for_umif_per_arm_too():
    config = {
        "controller": "umif",
        "gains": {"umif": {"observer": "per_arm"}},
        "channel": {"passivity": "tdpa", "delay": 0.01, "position_coupling": 1e6},
    }
    with pytest.raises(
        ConfigError, match=r"channel\.position_coupling = 1000000\.0 .*\[0, 100000\]"
    ):
        gym.make("TeleopGym/ContourFollowing-v2", config=config)


@pytest.mark.parametrize(
    "config, named",
    [
        ({"plant_substeps": 10**6}, "plant_substeps"),
        ({"reward": {"progress": 1e308}}, "reward.progress"),
        ({"episode_length": 1e9}, "episode_length"),
    ],
)
def test_values_that_make_the_machine_useless_are_refused(config, named):
    with pytest.raises(ConfigError, match=rf"'(config\.)?{named}'"):
        gym.make("TeleopGym/ContourFollowing-v2", config=config)


@pytest.mark.parametrize("options", [[("config", {})], "config", 3])
def test_reset_options_that_are_not_a_mapping_are_named(options):
    env = gym.make("TeleopGym/ContourFollowing-v2")
    with pytest.raises(ValueError, match=r"reset options .*expected a mapping"):
        env.reset(options=options)


def test_a_ragged_action_is_named():
    env = gym.make("TeleopGym/ContourFollowing-v2")
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"action \[0\.1, \[0\.2, 0\.3\]\] is ragged"):
        env.step([0.1, [0.2, 0.3]])


def test_a_misspelled_key_gets_a_did_you_mean():
    with pytest.raises(ConfigError, match=r"'config\.contuor' \(did you mean 'contour'\?\)"):
        gym.make("TeleopGym/ContourFollowing-v2", config={"contuor": {}})


def test_a_yaml_key_given_twice_is_refused(tmp_path):
    from teleop_gym.core.config import load_yaml

    path = tmp_path / "twice.yaml"
    path.write_text("timesteps: 10\nenv:\n  id: a\n  id: b\n")
    with pytest.raises(ConfigError, match=r"twice\.yaml.*duplicate key 'id'") as error:
        load_yaml(path)
    assert "\n" not in str(error.value)


def test_the_old_cli_path_runs_as_a_module():
    import subprocess
    import sys

    run = subprocess.run(
        [sys.executable, "-m", "teleop_gym.cli", "--version"], capture_output=True, text=True
    )
    assert run.returncode == 0, run.stderr
    assert run.stdout.startswith("teleop-gym ") and "Traceback" not in run.stderr


def test_references_show_the_shared_progress_line(tmp_path, capsys):
    from teleop_gym.core.progress import Progress
    from teleop_gym.learning.reference_runs import generate_references

    lines = []
    original = Progress.update

    def update(self, done, note=""):
        lines.append((self.label, done, self.total))
        return original(self, done, note)

    Progress.update = update
    try:
        generate_references(
            ["TeleopGym/AssistedIntentDelay-v0"],
            episodes=1,
            root=tmp_path,
            log=lambda *_: None,
            cells={"mif": {"episode_length": 0.2}},
            selection=(50_000, 1),
        )
    finally:
        Progress.update = original
    counts = [done for label, done, _ in lines if label == "references"]
    total = {total for label, _, total in lines if label == "references"}
    assert counts == list(range(1, len(counts) + 1)) and total == {len(counts)} and counts


# -- the file walk --------------------------------------------------------------------------
def _damage(path, kind: str):
    """A file of ``kind``: missing, empty, damaged (text that parses as nothing, or
    binary) or foreign (a valid file of the wrong thing)."""
    if kind == "missing":
        return path
    if kind == "empty":
        path.write_bytes(b"")
    elif kind == "damaged":
        path.write_text("{ not: [valid\n")
    elif kind == "binary":
        path.write_bytes(bytes(range(256)) * 4)
    elif kind == "foreign" and path.suffix == ".zip":
        with zipfile.ZipFile(path, "w") as archive:
            archive.writestr("notes.txt", "not a policy")
    elif kind == "foreign" and path.suffix == ".json":
        path.write_text("[1, 2]")
    elif kind == "foreign":
        path.write_text("- a list\n- of things\n")
    return path


def _run(argv, capsys) -> str:
    code = main(argv)
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert code == 2, (argv, captured.err)
    assert len(lines) == 1 and lines[0].startswith("teleop-gym: error: "), captured.err
    assert "--debug ... shows the traceback" not in lines[0], lines[0]  # not an unforeseen one
    return lines[0]


def _written(root) -> list[str]:
    return sorted(str(p.relative_to(root)) for p in root.rglob("*"))


KINDS = ["missing", "empty", "damaged", "binary", "foreign"]


@pytest.mark.parametrize("kind", KINDS)
def test_train_with_a_bad_config_file_names_it_and_writes_nothing(tmp_path, capsys, kind):
    config = _damage(tmp_path / "train.yaml", kind)
    before = _written(tmp_path)
    line = _run(["train", str(config), "--out", str(tmp_path / "out")], capsys)
    assert "train.yaml" in line
    assert _written(tmp_path) == before


TINY = (
    "algorithm: PPO\nenv:\n  id: TeleopGym/ContourFollowing-v2\n"
    "timesteps: 64\nhyperparameters: {n_steps: 32, batch_size: 32}\n"
)


ENV = {"id": "TeleopGym/ContourFollowing-v2"}


@pytest.mark.parametrize(
    "change, named",
    [
        (None, "names env and timesteps"),  # a file of a description alone
        ({"hyperparameters": {"batch_size": "big"}}, "hyperparameters.batch_size = 'big'"),
        ({"hyperparameters": {"n_steps": 0}}, "hyperparameters.n_steps = 0"),
        ({"hyperparameters": {"learning_rate": -1}}, "hyperparameters.learning_rate = -1"),
        ({"hyperparameters": {"gamma": 5.0}}, "hyperparameters.gamma = 5.0"),
        ({"hyperparameters": {"policy_kwargs": {"net_arch": [-8]}}}, "net_arch = [-8]"),
        ({"n_envs": 100000}, "n_envs = 100000"),
        ({"seeds": [0, 0]}, "each seed once"),
        ({"env": {**ENV, "config": {"contuor": {}}}}, "contuor"),
        ({"env": {**ENV, "config": {"episode_length": math.nan}}}, "episode_length"),
    ],
)
def test_train_refuses_a_bad_value_before_it_writes_anything(tmp_path, capsys, change, named):
    import yaml

    path = tmp_path / "train.yaml"
    data = {"description": "nothing else"} if change is None else {**yaml.safe_load(TINY), **change}
    path.write_text(yaml.safe_dump(data))
    out = tmp_path / "out"
    message = _run(["train", str(path), "--out", str(out)], capsys)
    assert named in message, message
    assert not out.exists(), _written(out)


@pytest.mark.parametrize("name", ["checkpoint.json", "checkpoint.zip"])
@pytest.mark.parametrize("kind", ["empty", "damaged", "binary", "foreign"])
def test_train_resume_with_a_damaged_checkpoint_names_it(tmp_path, capsys, kind, name):
    pytest.importorskip("stable_baselines3")
    path = tmp_path / "train.yaml"
    path.write_text(TINY)
    out = tmp_path / "out"
    run = out / "seed_0"
    run.mkdir(parents=True)
    (run / "checkpoint.zip").write_bytes(b"")  # replaced below by a whole one if asked
    if name == "checkpoint.json":
        from stable_baselines3 import PPO

        model = PPO("MlpPolicy", gym.make("TeleopGym/ContourFollowing-v2"), n_steps=32)
        model.save(run / "checkpoint.zip")
    _damage(run / name, kind)
    if name == "checkpoint.zip":
        (run / "checkpoint.json").write_text('{"timesteps": 32}')
    before = _written(tmp_path)
    message = _run(["train", str(path), "--out", str(out), "--resume"], capsys)
    assert name in message, message
    assert _written(tmp_path) == before


def test_train_resume_does_not_skip_a_truncated_final_model(tmp_path):
    pytest.importorskip("stable_baselines3")
    from teleop_gym.learning.training import load_training_config, train

    path = tmp_path / "train.yaml"
    path.write_text(TINY)
    config = load_training_config(path)
    out = tmp_path / "out"
    (final,) = train(config, out, log=lambda *_: None)
    whole = final.read_bytes()
    final.write_bytes(whole[: len(whole) // 2])
    said = []
    (again,) = train(config, out, resume=True, log=said.append)
    assert not any("skipped" in s for s in said) and any("damaged" in s for s in said), said
    with zipfile.ZipFile(again) as archive:
        assert archive.testzip() is None
    assert not (out / ".lock").exists()  # a run that ends leaves no lock behind


@pytest.mark.parametrize("kind", ["missing", "empty", "damaged", "binary", "foreign"])
def test_evaluate_with_a_bad_model_names_it(tmp_path, capsys, kind):
    model = _damage(tmp_path / "model.zip", kind)
    line = _run(["evaluate", str(model), "--env", "TeleopGym/AssistedIntent-v1"], capsys)
    assert "model.zip" in line
    assert _written(tmp_path) == ([] if kind == "missing" else ["model.zip"])


@pytest.mark.parametrize("kind", ["empty", "damaged", "binary", "foreign"])
def test_evaluate_with_a_bad_card_names_it(tmp_path, capsys, kind):
    (tmp_path / "model.zip").write_bytes(b"PK")
    _damage(tmp_path / "card.json", kind)
    line = _run(["evaluate", str(tmp_path / "model.zip")], capsys)
    assert "card.json" in line, line


def test_evaluate_a_missing_folder_says_it_does_not_exist(tmp_path, capsys):
    line = _run(["evaluate", str(tmp_path / "some" / "missing_folder")], capsys)
    assert "missing_folder" in line and "no such file or folder" in line


# (an empty env YAML is the empty config: nothing to refuse)
@pytest.mark.parametrize("kind", ["missing", "damaged", "binary", "foreign"])
def test_evaluate_with_a_bad_config_names_it(tmp_path, capsys, kind):
    config = _damage(tmp_path / "env.yaml", kind)
    argv = ["evaluate", "zero", "--env", "TeleopGym/ContourFollowing-v2", "--config", str(config)]
    assert "env.yaml" in _run([*argv, "--episodes", "1"], capsys)


@pytest.mark.parametrize("kind", KINDS)
def test_bench_with_a_bad_suite_names_it_and_writes_nothing(tmp_path, capsys, kind):
    suite = _damage(tmp_path / "suite.yaml", kind)
    out = tmp_path / "out"
    line = _run(["bench", str(suite), "--out", str(out)], capsys)
    assert "suite.yaml" in line
    assert not out.exists()


@pytest.mark.parametrize(
    "row, said",
    [
        ('{"a": 1}', "a row without"),
        (
            '{"suite": "smoke", "group": "g", "env_id": "e", "controller": "mif", '
            '"assist": "a", "operator": "o", "world": "w", "seed": [1]}',
            "seed [1] is not a whole number",
        ),
        ("[1, 2]", "a list, not a row"),
        ("{not json", "not a JSON row"),
    ],
)
def test_bench_on_a_damaged_results_file_names_the_file_and_line(tmp_path, capsys, row, said):
    out = tmp_path / "out"
    out.mkdir()
    (out / "results.jsonl").write_text(row + "\n")
    line = _run(["bench", "smoke", "--out", str(out)], capsys)
    assert "results.jsonl, line 1" in line and said in line, line
    assert _written(out) == ["results.jsonl"]


@pytest.mark.parametrize("kind", ["missing", "empty", "damaged", "foreign"])
def test_play_with_a_bad_assist_file_names_it(tmp_path, capsys, kind):
    model = _damage(tmp_path / "assist.zip", kind)
    out = tmp_path / "play.csv"
    argv = ["play", "--headless", "--seconds", "0.1", "--assist", str(model), "--out", str(out)]
    assert "assist.zip" in _run(argv, capsys)
    assert not out.exists()


@pytest.mark.parametrize("kind", KINDS)
def test_reproduce_with_a_bad_run_file_names_it_and_writes_nothing(tmp_path, capsys, kind):
    run = _damage(tmp_path / "run.yaml", kind)
    out = tmp_path / "out"
    line = _run(["reproduce", str(run), "--out", str(out)], capsys)
    assert "run.yaml" in line, line
    assert not out.exists()


@pytest.mark.parametrize("kind", ["missing", "damaged", "binary", "foreign"])
def test_conditions_with_a_bad_config_names_it(tmp_path, capsys, kind):
    config = _damage(tmp_path / "sim.yaml", kind)
    assert "sim.yaml" in _run(["conditions", "--config", str(config)], capsys)


@pytest.mark.parametrize("kind", [*KINDS, "blank"])
def test_a_bad_policy_operator_file_names_its_key_and_file(tmp_path, kind):
    path = "" if kind == "blank" else str(_damage(tmp_path / "operator.zip", kind))
    config = {"operator": {"type": "policy", "policy": {"path": path}}}
    with pytest.raises(ConfigError) as error:
        gym.make("TeleopGym/ContourFollowing-v2", config=config)
    message = " ".join(str(error.value).split())
    assert "operator.policy.path" in message and (kind == "blank" or "operator.zip" in message)


def test_a_bad_policy_operator_algorithm_is_named():
    config = {"operator": {"type": "policy", "policy": {"path": "x.zip", "algorithm": "DQN"}}}
    with pytest.raises(ConfigError, match=r"operator\.policy\.algorithm = 'DQN'"):
        gym.make("TeleopGym/ContourFollowing-v2", config=config)
