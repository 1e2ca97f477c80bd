"""The ``teleop-gym`` command as a newcomer meets it: one-line errors that name the
bad value and what is allowed, no empty folders left by a failed command, a version,
progress lines that stay short (README, docs/training.md)."""

import io
import json
import subprocess
import sys

import pytest

from teleop_gym import __version__
from teleop_gym.app.cli import main
from teleop_gym.core.progress import Progress


def _error(capsys, *args) -> str:
    """Run the CLI in this process; it must fail with one line on stderr (beside the
    compile notices, ``teleop_gym: ...``, of a run that meets a cold cache)."""
    code = main(list(args))
    captured = capsys.readouterr()
    assert code == 2, (code, captured.err)
    lines = [x for x in captured.err.strip().splitlines() if not x.startswith("teleop_gym: ")]
    assert len(lines) == 1 and lines[0].startswith("teleop-gym: error: "), captured.err
    assert "Traceback" not in captured.err
    return lines[0]


def test_version():
    out = subprocess.run(
        [sys.executable, "-m", "teleop_gym.app.cli", "--version"], capture_output=True, text=True
    )
    assert out.returncode == 0 and out.stdout.strip() == f"teleop-gym {__version__}"


def test_an_unknown_env_id_lists_the_known_ones(capsys):
    line = _error(capsys, "evaluate", "zero", "--env", "TeleopGym/Nope-v0", "--episodes", "1")
    assert "'TeleopGym/Nope-v0'" in line and "TeleopGym/ContourFollowing-v2" in line


def test_a_missing_model_says_no_such_file(capsys, tmp_path):
    line = _error(capsys, "evaluate", str(tmp_path / "nosuch" / "model.zip"))
    assert "no such file" in line


def test_a_truncated_model_zip_is_named(capsys, tmp_path):
    model = tmp_path / "model.zip"
    model.write_bytes(b"PK\x03\x04 not a whole zip")
    (tmp_path / "card.json").write_text(json.dumps({"env_id": "TeleopGym/ContourFollowing-v2"}))
    line = _error(capsys, "evaluate", str(model), "--episodes", "1")
    assert str(model) in line and "not a readable stable-baselines3 PPO zip" in line


def test_a_misspelled_hyperparameter_names_the_closest(capsys, tmp_path):
    config = tmp_path / "train.yaml"
    config.write_text(
        "algorithm: PPO\nenv: {id: TeleopGym/ContourFollowing-v2}\ntimesteps: 64\n"
        "hyperparameters: {n_epoch: 3}\n"
    )
    out = tmp_path / "runs"
    line = _error(capsys, "train", str(config), "--out", str(out))
    assert "hyperparameters.n_epoch" in line and "did you mean n_epochs" in line
    assert not out.exists()  # nothing written before the check


def test_a_misspelled_key_in_an_env_file_names_the_file(capsys, tmp_path):
    config = tmp_path / "env.yaml"
    config.write_text("controler: mif\n")
    line = _error(
        capsys,
        "evaluate",
        "zero",
        "--env",
        "TeleopGym/ContourFollowing-v2",
        "--config",
        str(config),
    )
    assert str(config) in line and "controler" in line


def test_make_from_yaml_names_the_file(tmp_path):
    from teleop_gym.core.config import ConfigError
    from teleop_gym.envs import make_from_yaml

    path = tmp_path / "env.yaml"
    path.write_text("id: TeleopGym/ContourFollowing-v2\nconfig: {contuor: {}}\n")
    with pytest.raises(ConfigError, match=f"{path}.*contuor"):
        make_from_yaml(path)


@pytest.mark.parametrize(
    "args",
    [("reproduce", "nosuch"), ("bench", "nosuch")],
    ids=["reproduce", "bench"],
)
def test_a_bad_name_leaves_no_empty_output_folder(capsys, tmp_path, args):
    out = tmp_path / "deep" / "out"
    line = _error(capsys, *args, "--out", str(out))
    assert "nosuch" in line
    assert not (tmp_path / "deep").exists()


def test_an_existing_output_folder_is_kept_on_failure(capsys, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    _error(capsys, "bench", "nosuch", "--out", str(out))
    assert out.is_dir()


def test_debug_shows_the_traceback(tmp_path):
    with pytest.raises(ValueError, match="nosuch"):
        main(["--debug", "reproduce", "nosuch", "--out", str(tmp_path / "o")])


def test_an_unexpected_error_is_one_line_with_its_type(capsys, monkeypatch):
    import teleop_gym.app.cli as cli

    def broken(args):
        raise KeyError("group")

    monkeypatch.setattr(cli, "_conditions", broken)  # main() binds the name when called
    line = _error(capsys, "conditions")
    assert "KeyError: 'group'" in line and "--debug" in line


# -- the progress line ------------------------------------------------------------------
class _Clock:
    def __init__(self):
        self.now = 0.0

    def __call__(self):
        return self.now


def test_the_progress_line_is_capped_and_sparse_into_a_file(monkeypatch):
    clock = _Clock()
    monkeypatch.setattr("teleop_gym.core.progress.time.perf_counter", clock)
    stream = io.StringIO()
    line = Progress("seed 0", 1, " steps", stream=stream, end=4096)
    for n in range(1, 4097):  # a PPO rollout of 4,096 steps for --timesteps 1
        clock.now = n * 0.01
        line.update(n)
    line.close()
    text = stream.getvalue()
    lines = text.splitlines()
    assert len(lines) <= 2 + 41 / Progress.log_every  # a line per 10 s of 41 s, and the end
    assert all(len(x) < 120 for x in lines)
    assert all("1/1 steps" in x for x in lines)  # capped at the target
    assert "\r" not in text


def test_the_progress_line_redraws_in_place_on_a_terminal(monkeypatch):
    clock = _Clock()
    monkeypatch.setattr("teleop_gym.core.progress.time.perf_counter", clock)

    class Terminal(io.StringIO):
        def isatty(self):
            return True

    stream = Terminal()
    line = Progress("evaluate", 100, " episodes", stream=stream)
    for n in range(1, 101):
        clock.now = n * 0.1
        line.update(n)
    line.close()
    text = stream.getvalue()
    draws = text.count("\r")
    assert 10 <= draws <= 10 / Progress.every + 2  # at most four redraws a second
    assert text.endswith("\n") and "100/100 episodes" in text.splitlines()[-1]
    first = text.split("\r")[1]
    assert "left" in first  # the time left at the measured rate


def test_the_time_left_counts_to_the_real_end():
    line = Progress("seed 0", 1000, " steps", end=4096, start=0)
    line.started = 0.0
    text = line.line(2048, now=10.0)  # half of the rollout in 10 s: 10 s to go
    assert "1,000/1,000 steps" in text and "about 10 s left" in text


# -- the first compile says so ------------------------------------------------------------
def test_the_compile_notice_speaks_once_then_every_few_seconds(monkeypatch):
    from teleop_gym.core import jit as _jit

    stream = io.StringIO()
    notice = _jit._CompileNotice(stream, watch=False)
    clock = _Clock()
    monkeypatch.setattr("teleop_gym.core.jit.time.perf_counter", clock)
    notice.on_start("mif_loop")  # the outermost kernel
    notice.on_start("mif_tick")  # a kernel it calls
    first = stream.getvalue()
    assert first.count("\n") == 1 and "compiling the numba kernels" in first
    assert "cache:" in first
    clock.now = 3.0
    notice.tick(clock.now)
    assert stream.getvalue() == first  # nothing new within 5 s
    clock.now = 5.5
    notice.tick(clock.now)
    assert "still compiling: 0 kernel(s) done in 6 s, now mif_loop" in stream.getvalue()
    notice.on_end()
    notice.on_end()
    clock.now = 20.0
    notice.tick(clock.now)  # no compile going on: quiet
    assert stream.getvalue().count("\n") == 2 and notice.kernels == 1


def test_a_warm_process_prints_no_compile_notice():
    """Loading cached kernels is quiet: the second of two identical processes."""
    code = "from teleop_gym.simulation.build import build\nbuild({}, warn=False).run(0.01)\n"
    env = {k: v for k, v in __import__("os").environ.items() if k != "NUMBA_DISABLE_JIT"}
    for _ in range(2):  # the first compiles if this cache is cold (and says so)
        out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
        assert out.returncode == 0, out.stderr[-2000:]
    assert "compiling the numba kernels" not in out.stderr


def test_compile_names_what_it_allows():
    from teleop_gym.app.warmup import PARTS, compile_all

    with pytest.raises(ValueError, match=r"jobs = 0: expected a whole number >= 1"):
        compile_all(0)
    with pytest.raises(ValueError, match=r"compile part\(s\) \['nope'\]; allowed"):
        compile_all(1, parts=("nope",))
    assert {"mif", "umif", "spsd", "papers"} <= set(PARTS)


def _dies(part):  # a compile process that crashes, as a kernel's segfault would
    import os

    if part == "papers":
        os._exit(139)
    return part, 0.0


def test_compile_reports_a_process_that_dies_instead_of_waiting_for_ever():
    from teleop_gym.app.warmup import compile_all

    with pytest.raises(RuntimeError, match=r"a compile process died.*\['papers'"):
        compile_all(1, parts=("papers",), work=_dies)
    assert compile_all(1, parts=("mif",), work=_dies) >= 0.0  # the others run as before


def test_list_prints_what_the_registries_hold(capsys):
    import teleop_gym
    from teleop_gym.learning.baselines import BASELINES
    from teleop_gym.operators import OPERATORS
    from teleop_gym.world import world_names

    expected = {
        "ids": teleop_gym.ENV_IDS,
        "baselines": list(BASELINES),
        "worlds": world_names(),
        "operators": list(OPERATORS),
        "policies": ["legacy/assist_goal_v1_station_ensemble", "operator_ppo"],
        "suites": ["smoke", "operators"],
    }
    for kind, names in expected.items():
        assert main(["list", kind]) == 0
        out = capsys.readouterr().out
        for name in names:
            assert name in out, (kind, name)
    assert main(["list"]) == 0
    assert "controllers:" in capsys.readouterr().out


def test_every_registered_baseline_is_in_evaluates_help_and_builds(capsys):
    import gymnasium as gym

    from teleop_gym.learning.baselines import BASELINES
    from teleop_gym.learning.evaluation import make_policy

    with pytest.raises(SystemExit):
        main(["evaluate", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    goal = gym.make("TeleopGym/AssistedGoal-v2").unwrapped
    operator = gym.make("TeleopGym/ContourFollowing-v2").unwrapped
    for name, baseline in BASELINES.items():
        assert name in text.replace(" ", ""), name  # (argparse wraps the long usages)
        env = operator if baseline.role == "operator" else goal
        spec = {"constant": "constant:0,0,0,0", "human": "human:expert"}.get(name, name)
        policy = make_policy(spec, env)
        assert callable(policy.predict)


def test_every_option_of_every_command_has_help_and_shows_its_default():
    """Issue 39's small truth: help matches the code. Each subcommand's option that has
    a value default says it in its --help (the formatter adds "(default: X)" where the
    text does not say it), and no option goes without a help text."""
    import argparse

    from teleop_gym.app.cli import build_parser

    parser = build_parser()
    (sub,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    for name, command in sub.choices.items():
        text = " ".join(command.format_help().split())
        for action in command._actions:
            if not action.option_strings or action.help == argparse.SUPPRESS:
                continue
            assert action.help, f"{name} {action.option_strings[0]}: no help"
            if action.default is None or action.default is False:
                continue
            if action.default == argparse.SUPPRESS:  # --help, --version
                continue
            assert "default" in action.help or f"(default: {action.default})" in text, (
                name,
                action.option_strings[0],
            )
