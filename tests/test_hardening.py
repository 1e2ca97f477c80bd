"""Each defect an adversarial user found, with the test that now guards it."""

import pickle
import subprocess
import sys
import tracemalloc
import warnings

import gymnasium as gym
import numpy as np
import pytest

import teleop_gym
from teleop_gym.controllers import SamplingWarning
from teleop_gym.core.config import ConfigError
from teleop_gym.envs import ContourFollowingEnv
from teleop_gym.simulation.build import build

CURRENT = "TeleopGym/ContourFollowing-v1"


# 1. a compiled kernel never writes outside the arrays it was given
def test_a_short_or_wrong_log_is_refused_at_the_boundary():
    sim = build(warn=False)
    with pytest.raises(ValueError, match="at least \\(10, "):
        sim.advance(10, np.empty((0, sim.log_width)))
    big = np.zeros((12, sim.log_width))
    with pytest.raises(ValueError, match="at least"):
        sim.advance(10, big[:2])
    assert not big.any()  # nothing was written
    with pytest.raises(ValueError, match="whole number of ticks"):
        sim.advance(-5)
    with pytest.raises(ValueError, match="float64"):
        sim.advance(3, np.zeros((3, sim.log_width), np.float32))
    assert sim.advance(0) == 0


@pytest.mark.parametrize("ticks, code", [("0", 2), ("-5", 2), ("5", 0)])
def test_perf_loop_ticks_are_checked(ticks, code):
    run = subprocess.run(
        [
            sys.executable,
            "-m",
            "teleop_gym.app.cli",
            "perf",
            "loop",
            "--controllers",
            "mif",
            "--ticks",
            ticks,
        ],
        capture_output=True,
        text=True,
    )
    assert run.returncode == code, run.stderr
    if code:
        assert "expected a whole number >= 1" in run.stderr


# 2. no NaN observation or reward: the exponent is bounded, the ends are NaN-safe
def test_a_huge_superellipse_exponent_is_refused_naming_the_key():
    with pytest.raises(ConfigError, match=r"'config\.contour\.exponent' = 400\.0 .*\[2, 40\]"):
        gym.make(CURRENT, config={"contour": {"shape": "superellipse", "exponent": 400.0}})


def test_a_non_finite_distance_ends_the_episode_with_its_reason():
    env = gym.make(CURRENT).unwrapped
    env.reset(seed=0)
    assert env.episode_task.termination(env._log[:0], float("nan")) == "non_finite"


# 4. a failed reset changes nothing
@pytest.mark.parametrize(
    "bad",
    [{"dt_control": 5e-5, "dt_agent": 0.001}, {"contour": {"radius": 3.0}}],
)
def test_a_failed_reset_leaves_the_environment_as_it_was(bad):
    env = gym.make(CURRENT).unwrapped
    env.reset(seed=1)
    config, sim = env.config, env.sim
    with pytest.raises(ConfigError):
        env.reset(options={"config": bad})
    assert env.config is config and env.sim is sim
    obs, _ = env.reset(seed=1)
    assert np.all(np.isfinite(obs))
    env.step(np.zeros(2, np.float32))


# 5. every key is type-checked, whatever its default
@pytest.mark.parametrize(
    "config, key",
    [
        ({"contour": {"a": "abc"}}, "contour.a"),
        ({"target_system": {"damping": "x"}}, "target_system.damping"),
        ({"world": {"coupling": {"stiffness": [1, 2]}}}, "world.coupling.stiffness"),
    ],
)
def test_keys_with_a_null_default_are_type_checked(config, key):
    with pytest.raises(ConfigError, match=key.replace(".", r"\.")):
        gym.make(CURRENT, config=config)


# 6. messages that say what is wrong
def test_a_tick_finer_than_the_target_substep_names_an_existing_key():
    with pytest.raises(ConfigError, match="target_system.max_substep") as caught:
        gym.make(CURRENT, config={"dt_control": 5e-5, "dt_agent": 0.001})
    assert "target_system" in ContourFollowingEnv.default_config()
    assert "max_substep" in ContourFollowingEnv.default_config()["target_system"]
    assert "dt_control" in str(caught.value)


@pytest.mark.parametrize("offset", [0.6, 1.5, -0.1])
def test_randomize_offset_is_checked_for_every_seed_at_once(offset):
    with pytest.raises(ConfigError, match="randomize.offset"):
        gym.make(CURRENT, config={"randomize": {"offset": offset}})


def test_a_start_in_a_scene_shape_is_refused_and_random_starts_avoid_them():
    fixed = {"randomize": {"enabled": False}, "contour": {"start_phase": 0.7854}}
    with pytest.raises(ConfigError, match="every start puts the proxy inside.*'obstacles'"):
        gym.make(CURRENT, config={"world": {"type": "obstacles"}, **fixed})
    env = gym.make("TeleopGym/ContourFollowingGroove-v1", config={"randomize": {"offset": 0.02}})
    for seed in range(30):  # half the offsets would be in a wall: reset draws the others
        env.reset(seed=seed)
        assert not env.unwrapped.world.overlaps(env.unwrapped.sim.slave_position())


def test_a_small_contour_is_refused_for_the_right_reason():
    with pytest.raises(ConfigError, match="0.05 m from the arms' base.*between 0.1 and 2 m"):
        gym.make(CURRENT, config={"contour": {"radius": 0.05}, "randomize": {"enabled": False}})


def test_the_coupling_warning_states_the_condition_it_needs():
    from teleop_gym.world.pymunk_scene import coupling_conditions

    detail = coupling_conditions(1000.0, 0.1, 0.05, 1.0)["colgate_passivity"]["detail"]
    assert detail.startswith("needs b_v > k_v T / 2: b_v = 0.1")


def test_a_tick_known_to_run_away_warns_and_the_default_does_not():
    config = {"controller": "umif", "dt_control": 0.015, "dt_agent": 0.03}  # in range, untried
    with pytest.warns(SamplingWarning, match="dt_control = 0.015 s"):
        gym.make(CURRENT, config=config)
    with warnings.catch_warnings():
        warnings.simplefilter("error", SamplingWarning)
        gym.make(CURRENT)
    with pytest.raises(ConfigError, match=r"gains.mif.ks = 100 cannot run at dt_control = 0.05"):
        gym.make(CURRENT, config={"dt_control": 0.05, "dt_agent": 0.05})  # out of range


ID = "TeleopGym/ContourFollowing-v2"


@pytest.mark.parametrize(
    "env_id, config, message",
    [  # each of these ran, and every episode ended at its first steps
        (ID, {"gains": {"mif": {"ks": 1e12}}}, r"gains.mif.ks = 1e\+12 .*needs gains.mif.ks < 564"),
        (ID, {"gains": {"mif": {"ks": 1e300}}}, r"gains.mif.ks = 1e\+300"),
        (ID, {"gains": {"mif": {"beta": 1e12}}}, r"'runaway'.*gains.mif.beta = 1e\+12"),
        (ID, {"controller": "umif", "gains": {"umif": {"ks": 1e12}}}, r"gains.umif.ks < 1999"),
        (ID, {"controller": "umif", "gains": {"umif": {"alpha": 1e9}}}, r"gains.umif.alpha < 2000"),
        # (within the limits of docs/configuration.md: 1e12 is refused by them first)
        (ID, {"max_hand_force": 1000.0}, r"'runaway'.*max_hand_force = 1000"),
        (ID, {"target_system": {"mass": 1e-12}}, r"target_system: mass = 1e-12.*2.785e\+04"),
        (ID, {"target_system": {"damping": 5e4}}, r"target_system: .*damping = 50000"),
        (ID, {"controller": "umif", "target_system": {"mass": 0.01}}, r"target_system.mass = 0.01"),
        (ID, {"episode_length": 0.001}, r"'episode_length' = 0.001.*>= dt_agent = 0.02"),
        ("TeleopGym/AssistedContour-v2", {"assist_rates": {"gain": 0}}, r"assist_rates.gain"),
        ("TeleopGym/AssistedContour-v2", {"assist_rates": {"force": -1}}, r"assist_rates.force"),
    ],
)
def test_a_config_that_cannot_run_fails_at_construction_naming_its_key(env_id, config, message):
    with pytest.raises(ConfigError, match=message):
        gym.make(env_id, config=config)


@pytest.mark.parametrize(
    "controller, key, limit",
    [
        ("mif", "ks", 564.0),
        ("mif", "alpha2", 2000.0),
        ("umif", "ks", 1999.0),
        ("umif", "alpha", 2000.0),
    ],
)
def test_the_derived_ranges_are_where_the_loop_runs_away(controller, key, limit, monkeypatch):
    """The ranges of docs/configuration.md are the measured edges: 5 % inside, 100
    steps with a 10 N hand run; just outside, the config is refused (and forced past
    the checks, the loop runs away: what the check spares a user)."""
    import teleop_gym.envs.base as base
    import teleop_gym.simulation.build as building

    def episode(value):
        config = {"controller": controller, "gains": {controller: {key: value}}}
        env = gym.make(ID, config=config).unwrapped
        env.reset(seed=0)
        for _ in range(100):
            *_, terminated, truncated, info = env.step(np.array([1.0, 0.0]))
            if terminated or truncated:
                return info["termination_reason"]
        return "ok"

    warnings.simplefilter("ignore")
    assert episode(0.95 * limit) in ("ok", "left_contour")
    with pytest.raises(ConfigError, match=f"gains.{controller}.{key}"):
        episode(1.05 * limit)
    monkeypatch.setattr(building, "check_sampled_loop", lambda *args: None)
    monkeypatch.setattr(base, "probe_start", lambda *args: None)
    assert episode(1.05 * limit) == "runaway"


# 7. the command line
def _cli(*args):
    return subprocess.run(
        [sys.executable, "-m", "teleop_gym.app.cli", *args], capture_output=True, text=True
    )


def test_the_cli_reports_bad_paths_without_a_traceback(tmp_path):
    afile = tmp_path / "file"
    afile.write_text("x")
    binary = tmp_path / "binary.yaml"
    binary.write_bytes(bytes(range(256)))
    for args, message in (
        (("reproduce", "mif", "--out", str(afile)), "is a file, not a folder"),
        (("conditions", "--config", str(tmp_path)), "is a folder, not a YAML file"),
        (("conditions", "--config", str(binary)), "is not UTF-8 text"),
    ):
        run = _cli(*args)
        assert run.returncode == 2 and message in run.stderr, run.stderr
        assert "Traceback" not in run.stderr


def test_spsd_conditions_name_each_arm_once():
    run = _cli("conditions", "--controller", "spsd")
    lines = run.stdout.splitlines()
    assert len(lines) == len(set(lines))
    assert any("master arm" in line for line in lines)
    assert any("slave arm" in line for line in lines)


# 8. every end behaves the same
def test_step_before_reset_and_after_any_end_raises():
    env = ContourFollowingEnv()
    with pytest.raises(RuntimeError, match="call reset"):
        env.step(np.zeros(2))
    env = gym.make(CURRENT, config={"episode_length": 0.1}).unwrapped  # 5 steps
    env.reset(seed=0)
    for _ in range(5):
        *_, truncated, info = env.step(np.zeros(2, np.float32))
    assert truncated and info["termination_reason"] == "time_limit"
    with pytest.raises(RuntimeError, match="time_limit.*call reset"):
        env.step(np.zeros(2, np.float32))
    env = gym.make(CURRENT).unwrapped
    env.reset(seed=0)
    while True:  # push straight out until the episode ends
        *_, terminated, truncated, info = env.step(np.array([0.0, 1.0], np.float32))
        if terminated or truncated:
            break
    assert terminated and info["termination_reason"] in ("left_contour", "workspace_boundary")
    with pytest.raises(RuntimeError, match=info["termination_reason"]):
        env.step(np.zeros(2, np.float32))


# 9. memory of a pymunk world grows by a fixed, small amount a tick
def test_pymunk_history_is_compact_and_pickling_stays_exact():
    env = gym.make("TeleopGym/ContourFollowingGroove-v1").unwrapped
    env.reset(seed=0)
    tracemalloc.start()
    before = tracemalloc.take_snapshot()
    for _ in range(200):  # 4000 ticks
        env.step(np.array([0.2, 0.0], np.float32))
    after = tracemalloc.take_snapshot()
    tracemalloc.stop()
    grown = sum(s.size_diff for s in after.compare_to(before, "filename"))
    assert grown / 4000 < 64  # [bytes a tick]; the list of tuples grew by about 205
    clone = pickle.loads(pickle.dumps(env))
    a = env.step(np.array([0.1, 0.1], np.float32))[0]
    b = clone.step(np.array([0.1, 0.1], np.float32))[0]
    assert np.array_equal(a, b)


# 10. the seed draws the start in the learning ids, not in the paper's
def test_the_seed_draws_the_start_in_every_learning_id():
    for env_id in teleop_gym.ENV_IDS:
        env = gym.make(env_id)
        first, _ = env.reset(seed=0)
        other, _ = env.reset(seed=1)
        again, _ = env.reset(seed=0)
        assert np.array_equal(first, again)
        assert np.array_equal(first, other) == ("Paper" in env_id)  # the paper's start
    for env_id in teleop_gym.LEGACY_ENV_IDS:  # the first release kept a fixed start
        env = gym.make(env_id)
        # the first release's ids; AssistedIntent-v0 and AssistedGoal-v0 came later
        fixed = env_id.endswith("-v0") and "Intent" not in env_id and "Goal" not in env_id
        fixed = fixed or "Paper" in env_id  # ContourFollowingPaper-v1: the paper's start
        assert np.array_equal(env.reset(seed=0)[0], env.reset(seed=1)[0]) == fixed


# 11. the environment owns its time limit, so no TimeLimit can end it without a reason
def test_the_episode_length_alone_sets_the_truncation_with_its_reason():
    for env_id in teleop_gym.ENV_IDS:
        assert gym.spec(env_id).max_episode_steps is None
    env = gym.make(CURRENT, config={"episode_length": 0.14})
    env.reset(seed=0)
    for step in range(7):
        *_, terminated, truncated, info = env.step(np.zeros(2, np.float32))
        assert not terminated and truncated == (step == 6)
    assert info["termination_reason"] == "time_limit"


@pytest.mark.slow
def test_perf_reports_every_figure_it_promises():
    from teleop_gym.benchmark import perf

    result = perf.measure(
        steps=5,
        repeats=1,
        controllers=("mif", "spsd"),
        worlds=("free", "paper_spring", "groove"),
        vector_sizes=(1, 16, 64),
        loop_ticks=50,
        rounds=3,
        ids=False,  # below: test_perf_reports_every_current_id
    )
    assert result["machine"] == perf.machine()
    assert {"mif/paper_spring", "mif/groove", "spsd/free"} <= set(result["env_steps_per_second"])
    assert result["assist_steps_per_second"] > 0
    assert set(result["vector_assist_steps_per_second"]) == {"1", "16", "64"}
    assert np.isfinite(result["step_overhead_fraction"])  # below 1: ticks took time
    assert result["step_overhead_fraction"] < 1.0  # (its sign: below)
    assert result["ticks_us_per_step"] > 0 and result["assist_ticks_us_per_step"] > 0
    # The split's sign needs more than 5 steps. It compares two runs of the episode, the
    # ticks timed in Python and then the compiled step; over 5 steps (0.2 ms) the two
    # differ by more than the 20-25 % that the Python adds when the other core is busy
    # (CI once read -0.014). Over 400 steps a run, the median of 5 pairs:
    for env_id in (perf.ENV_ID, perf.ASSIST_ID):
        split = perf.step_overhead(steps=400, repeats=5, env_id=env_id)
        assert 0.0 < split["step_overhead_fraction"] < 1.0, (env_id, split)
        assert 0.0 < split["ticks_us_per_step"] < split["step_us"], (env_id, split)
    assert all(v > 0 for v in result["env_steps_per_second"].values())
    assert result["loop_ticks_per_second"]["mif"] > 0
    assert set(result["vector_steps_per_second"]) == {"1", "16", "64"}
    assert result["vector_speedup_64"] > 0 and 0 < result["import_s"] < 60
    keys = ["vector_speedup_64", "vector_assist_speedup_16"]
    if result["reacher_v5_steps_per_second"] is not None:  # with gymnasium[mujoco]
        keys += ["ratio_vs_reacher_mif_spring", "ratio_vs_reacher_groove"]
        keys += ["ratio_vs_reacher_spsd_free", "ratio_vs_reacher_assist_intent"]
    for key in keys:  # each ratio the median of its paired rounds
        rounds = result[f"{key}_rounds"]
        assert len(rounds) == 3 and all(r > 0 for r in rounds)
        assert result[key] == sorted(rounds)[1]
    assert set(result["info_level"]) == {
        f"{e.split('/')[1]}/{kind}" for e in perf.INFO_IDS for kind in ("one", "vector_16")
    }
    for row in result["info_level"].values():  # lean over full, paired like the others
        assert row["lean_steps_per_second"] > 0 and row["full_steps_per_second"] > 0
        assert row["lean_over_full"] == sorted(row["lean_over_full_rounds"])[1]


def test_perf_names_the_machine_its_figures_hold_for():
    """perf's ``machine``: the processor, the cores and the versions a ratio to
    Reacher-v5 depends on, as installed here (MuJoCo None where it is not)."""
    import os
    import platform
    from importlib.metadata import PackageNotFoundError, version

    import numba

    from teleop_gym.benchmark import perf

    found = perf.machine()
    assert isinstance(found["cpu"], str) and found["cpu"].strip()
    assert found["cores"] == os.cpu_count() and found["python"] == platform.python_version()
    assert found["numpy"] == np.__version__ and found["numba"] == numba.__version__
    assert found["gymnasium"] == gym.__version__
    try:
        mujoco = version("mujoco")
    except PackageNotFoundError:
        mujoco = None
    assert found["mujoco"] == mujoco


LEAN = {"info_level": "lean", "episode_length": 0.1}


def test_perf_reports_every_current_id(monkeypatch):
    """perf's ``ids``: every current id with every figure (the timings replaced by a
    stand-in that records what was timed; the real timings in the slow test below)."""
    from teleop_gym.benchmark import perf

    timed = []

    def one(env_id, level, steps, repeats, python_step=False):
        timed.append((env_id, level))
        return 50.0 if python_step else 100.0

    monkeypatch.setattr(perf, "_one", one)

    def vector(sizes, s, r, env_id, config, python_step=False):
        return {n: (5.0 if python_step else 10.0) * n for n in sizes}

    monkeypatch.setattr(perf, "vector_speeds", vector)
    monkeypatch.setattr(perf, "reacher_speed", lambda steps, repeats: 400.0)
    rows = perf.id_speeds(steps=5, repeats=1, rounds=3)
    assert set(rows) == {e.split("/")[1] for e in teleop_gym.ENV_IDS}
    assert {e for e, _ in timed} == set(teleop_gym.ENV_IDS)
    for name, row in rows.items():
        assert row["lean_one"] == row["full_one"] == 100.0
        assert row["lean_vector_16"] == 160.0 and row["full_vector_64"] == 640.0
        assert row["lean_vs_reacher"] == 0.25 and len(row["lean_vs_reacher_rounds"]) == 3
        assert ("lean_vs_base" in row) == (f"TeleopGym/{name}" in perf.DELAY_BASES)
        compiled = gym.make(f"TeleopGym/{name}").unwrapped.compiled_step
        assert ("compiled_vs_python" in row) == compiled  # before and after, paired
        if compiled:
            assert row["compiled_vs_python"] == 2.0
        assert row["lean_vector_16_vs_reacher"] == 0.4  # 160 / 400, paired
        vector = gym.make_vec(
            f"TeleopGym/{name}", 2, vectorization_mode="vector_entry_point", config=LEAN
        )
        vector.reset(seed=0)
        batch = vector._compiled_kind() is not None
        assert ("vector_16_compiled_vs_python" in row) == batch
        assert batch == ("Groove" not in name)  # every id but the pymunk scene
        if batch:
            assert row["vector_16_compiled_vs_python"] == 2.0


@pytest.mark.slow
def test_perf_times_a_delay_id_against_its_base_id():
    from teleop_gym.benchmark import perf

    delay = "TeleopGym/AssistedIntentDelay-v2"
    rows = perf.id_speeds([delay], steps=5, repeats=1, sizes=(16,), rounds=3)
    row = rows["AssistedIntentDelay-v2"]
    assert row["lean_one"] > 0 and row["full_vector_16"] > 0
    assert row["base_id"] == perf.DELAY_BASES[delay]
    assert row["lean_vs_base"] == sorted(row["lean_vs_base_rounds"])[1] > 0
