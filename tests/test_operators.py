"""Operators: the scripted human with an intent and presets, pilots, policies, the mouse."""

import contextlib
import os
import select
import shutil
import subprocess
import sys
import time
import warnings
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import teleop_gym  # noqa: F401
from teleop_gym.core.config import ConfigError
from teleop_gym.model.contour_task import ContourTask
from teleop_gym.model.contours import make_contour
from teleop_gym.model.plant import H_AIM, H_LIMIT
from teleop_gym.operators import LaggyPilot, OperatorPolicy, OperatorView, make_operator
from teleop_gym.simulation.build import build

ASSISTED = "TeleopGym/AssistedContour-v1"
OFF = np.array([-1.0, 0.0, 0.0], np.float32)  # the assistant does nothing (gamma 0)


def episode(preset=None, seed=0, steps=1000, action=OFF, **human):
    options = {"preset": preset, **human} if preset else human
    env = gym.make(ASSISTED, config={"operator": {"type": "human", "human": options}})
    env.reset(seed=seed)
    observations = []
    for _ in range(steps):
        obs, reward, terminated, truncated, info = env.step(action)
        observations.append(obs)
        if terminated or truncated:
            break
    return np.array(observations), info, env.unwrapped


def test_the_human_is_deterministic_under_a_seed_and_the_seed_matters():
    a, _, _ = episode("novice", seed=4, steps=200)
    b, _, _ = episode("novice", seed=4, steps=200)
    c, _, _ = episode("novice", seed=5, steps=200)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)


def _view(t, xs, task):
    return OperatorView(
        t=t,
        dt=0.02,
        xm=np.array(xs),
        xm_dot=np.zeros(2),
        felt_force=np.zeros(2),
        task=task,
        xs=np.array(xs),
        xs_dot=np.zeros(2),
    )


def test_the_delay_delays_a_step_in_what_the_human_sees():
    task = ContourTask(make_contour("circle"), 1.0, 0.25)
    runs = []
    for jump in (False, True):
        human = make_operator(
            "human", delay=0.1, tremor=0.0, motor_noise=0.0, drift=0.0, correction=1.0
        )
        human.reset(np.random.default_rng(0), task)
        aims = []
        for k in range(30):
            xs = [0.0, 1.1] if (jump and k >= 10) else [0.0, 1.0]  # 10 cm off at step 10
            aims.append(human.hand_vector(_view(0.02 * k, xs, task))[H_AIM : H_AIM + 2])
        runs.append(np.array(aims))
    differs = np.where(np.any(runs[0] != runs[1], axis=1))[0]
    # 0.1 s at 20 ms: the aim answers at step 10 + 5, never before
    assert differs[0] == 15


def test_the_tremor_reaches_the_plant_in_its_band():
    sim = build(
        {
            "operator": {
                "type": "human",
                "human": {"tremor": 1.0, "motor_noise": 0.0, "drift": 0.0},
            },
            "world": {"type": "free"},
            "velocity_field": {"gamma": 0.0},
            "initial": {"placement": "contour"},
            "target_system": {"start": "aligned", "damping": 10.0},
        },
        warn=False,
    )
    result = sim.run(8.0)
    hand = result.pair("FH")[2000:]  # after the first two seconds
    spectrum = np.abs(np.fft.rfft((hand - hand.mean(0)) * np.hanning(len(hand))[:, None], axis=0))
    freq = np.fft.rfftfreq(len(hand), sim.dt)
    band = freq > 3.0
    peak = freq[band][np.argmax(spectrum[band].sum(axis=1))]
    assert 8.0 <= peak <= 12.0, peak


def test_an_opposing_device_force_raises_the_hand_force_up_to_its_limit():
    forces = {}
    for push in (0.0, 1.0):  # the assistant pushes the target backwards (5 N) or not
        env = gym.make(
            ASSISTED,
            config={
                "operator": {"type": "human", "human": {"max_force": 6.0}},
                "randomize": {"enabled": False},
                "max_correction_force": 5.0,
            },
        ).unwrapped
        env.reset(seed=0)
        hand = []
        for _ in range(150):
            tangent = env.task.features(env.sim.slave_position())[1]
            env.step(np.array([-1.0, *(-push * tangent)], np.float32))
            hand.append(np.linalg.norm(env.step_rows[:, env.sim.signal_index("FH")], axis=1))
        forces[push] = np.concatenate(hand)
    assert forces[1.0][1000:].mean() > forces[0.0][1000:].mean() + 1.0
    assert forces[1.0].max() <= 6.0 + 1e-9  # the limit holds at every tick
    assert forces[1.0].max() > 5.5  # and is reached


def test_an_intent_against_the_task_shows_in_the_trajectory():
    _, ahead, _ = episode(steps=300, tremor=0.0)
    _, back, _ = episode(steps=300, tremor=0.0, reverse_start=1.0)
    assert ahead["metrics"]["progress_laps"] > 0.15
    assert back["metrics"]["progress_laps"] < -0.15
    _, _, env = episode(steps=500, change_rate=2.0)
    assert {kind for _, kind in env.sim.operator.events} >= {"reversal", "pause", "detour"}


def test_the_presets_order_on_contour_error():
    errors = {
        preset: np.mean(
            [
                episode(preset, seed=s, steps=500)[1]["metrics"]["contour_error_rms_m"]
                for s in range(4)
            ]
        )
        for preset in ("expert", "novice")
    }
    assert errors["expert"] < 0.7 * errors["novice"]


def test_laggy_repeats_at_its_rate():
    task = ContourTask(make_contour("circle"), 1.0, 0.25)
    pilot = LaggyPilot(make_operator("human"), 0.8)
    pilot.reset(np.random.default_rng(1), task)
    repeats, previous = 0, None
    for k in range(1000):
        vector = pilot.hand_vector(_view(0.02 * k, [0.0, 1.0], task))
        repeats += previous is not None and np.array_equal(vector, previous)
        previous = vector
    assert abs(repeats / 999 - 0.8) < 0.04
    assert pilot.corrupted == repeats


def test_pilots_from_the_config():
    env = gym.make(
        ASSISTED,
        config={"operator": {"type": "human", "pilot": {"type": "noisy", "probability": 0.3}}},
    ).unwrapped
    env.reset(seed=0)
    for _ in range(200):
        env.step(OFF)
    assert env.sim.operator.name == "noisy(human)"
    assert 0.2 < env.sim.operator.corrupted / env.sim.operator.steps < 0.4


def test_bad_operator_options_fail_naming_them(tmp_path):
    with pytest.raises(ConfigError, match="preset = 'ninja'.*known"):
        gym.make(ASSISTED, config={"operator": {"type": "human", "human": {"preset": "ninja"}}})
    with pytest.raises(ConfigError, match="operator.human.stiffnes"):
        gym.make(ASSISTED, config={"operator": {"type": "human", "human": {"stiffnes": 1.0}}})
    with pytest.raises(ConfigError, match="operator.human.delay = -0.1"):
        gym.make(ASSISTED, config={"operator": {"type": "human", "human": {"delay": -0.1}}})
    # a target's width shapes the iterative corrections: without them it would do nothing
    with pytest.raises(ConfigError, match="goal_width = 0.05: expected 0 unless goal_approach"):
        gym.make(ASSISTED, config={"operator": {"type": "human", "human": {"goal_width": 0.05}}})
    missing = str(tmp_path / "missing.zip")
    with pytest.raises(ConfigError, match="does not exist.*pickles"):
        gym.make(ASSISTED, config={"operator": {"type": "policy", "policy": {"path": missing}}})


def test_a_preset_is_overridden_by_a_given_option():
    human = make_operator("human", preset="novice", delay=0.3)
    assert human.options["delay"] == 0.3
    assert human.options["stiffness"] == 150.0  # the preset's


def test_any_operator_drives_contour_following_as_a_policy():
    env = gym.make("TeleopGym/ContourFollowing-v1")
    policy = OperatorPolicy(env, "human", seed=0, preset="expert")
    obs, _ = env.reset(seed=0)
    for _ in range(400):
        action, _ = policy.predict(obs)
        assert env.action_space.contains(action)
        obs, _, terminated, truncated, info = env.step(action)
        assert not terminated
    assert info["metrics"]["progress_laps"] > 0.2
    assert info["metrics"]["contour_error_max_m"] < 0.02


def test_a_trained_sb3_model_is_an_operator(tmp_path):
    from stable_baselines3 import PPO

    env = gym.make("TeleopGym/ContourFollowing-v1")
    model = PPO("MlpPolicy", env, n_steps=64, batch_size=32, seed=0)
    path = tmp_path / "operator.zip"
    model.save(path)
    assisted = gym.make(
        ASSISTED, config={"operator": {"type": "policy", "policy": {"path": str(path)}}}
    )
    assisted.reset(seed=0)
    for _ in range(5):
        *_, info = assisted.step(OFF)
    assert np.all(np.abs(info["F_H"]) <= 10.0)


def _circling(frame):  # the cursor circles the master panel's centre at 0.95 m
    angle = frame / 40.0
    return (int(220 + 100 * np.cos(angle)), int(254 - 100 * np.sin(angle)))


def test_the_mouse_drives_the_master_only_while_the_handle_is_held(tmp_path):
    """0.5 s of motion without a button (and a press over the slave panel) moves
    nothing; a press over the master panel grabs the handle, which then follows the
    cursor; letting go rests the hand."""
    import pygame

    from teleop_gym.app.play import play

    frame = {"n": 0}

    def events():  # one frame per agent step (20 ms)
        frame["n"] += 1
        n, position = frame["n"], _circling(frame["n"])
        motion = pygame.event.Event(pygame.MOUSEMOTION, pos=position, rel=(0, 0), buttons=(0, 0, 0))
        if n == 10:  # a press over the slave panel does not grab
            return [pygame.event.Event(pygame.MOUSEBUTTONDOWN, pos=(660, 254), button=1)]
        if n == 11:
            return [pygame.event.Event(pygame.MOUSEBUTTONUP, pos=(660, 254), button=1)]
        if n == 26:  # grab over the master panel
            return [pygame.event.Event(pygame.MOUSEBUTTONDOWN, pos=position, button=1)]
        if n == 76:  # let go
            return [pygame.event.Event(pygame.MOUSEBUTTONUP, pos=position, button=1)]
        return [motion]

    out = tmp_path / "play.csv"
    metrics = play(seconds=2.0, out=out, render_mode="rgb_array", events=events)
    assert metrics["termination_reason"] == "time_limit"
    scored = metrics["episode_score"]  # the benchmark's metrics, as for any episode
    assert scored["duration_s"] == pytest.approx(2.0) and 0.0 <= scored["score"] <= 100.0
    assert np.isfinite(metrics["return"]) and "score" not in metrics  # the return is not a score
    lines = out.read_text().splitlines()
    assert lines[0].startswith("t,xm_x") and len(lines) == 2001
    header = lines[0].split(",")
    log = np.loadtxt(out, delimiter=",", skiprows=1)
    hand = np.linalg.norm(log[:, [header.index("FH_x"), header.index("FH_y")]], axis=1)
    ticks = 20  # per frame
    assert hand[: 25 * ticks].max() == 0.0  # not held: motion and a press elsewhere
    assert hand[26 * ticks : 76 * ticks].max() > 1.0  # held: the cursor pulls
    assert hand[77 * ticks :].max() == 0.0  # let go


def test_play_without_a_display_says_so(monkeypatch):
    from teleop_gym.app.play import NoDisplayError, play

    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    with pytest.raises(NoDisplayError, match="no display.*xvfb-run.*--headless"):
        play(seconds=1.0)


def test_play_cli_without_a_display_exits_nonzero_with_one_line(tmp_path):
    env = {**os.environ, "SDL_VIDEODRIVER": "dummy"}
    out = subprocess.run(
        [sys.executable, "-m", "teleop_gym.app.cli", "play", "--out", str(tmp_path / "p.csv")],
        env=env,
        capture_output=True,
        text=True,
    )
    assert out.returncode == 2
    assert out.stderr.startswith("teleop-gym: error: play needs a window")
    assert len(out.stderr.strip().splitlines()) == 1 and "Traceback" not in out.stderr


def test_play_headless_on_purpose_runs_and_names_return_and_score(tmp_path):
    env = {**os.environ, "SDL_VIDEODRIVER": "dummy"}
    command = [sys.executable, "-m", "teleop_gym.app.cli", "play", "--headless", "--seconds", "0.2"]
    out = subprocess.run(
        [*command, "--out", str(tmp_path / "p.csv")], env=env, capture_output=True, text=True
    )
    assert out.returncode == 0, out.stderr
    assert "return " in out.stdout and "/ 100" in out.stdout
    assert "DeprecationWarning" not in out.stderr


def test_play_where_display_names_no_x_server_refuses_the_offscreen_fallback(tmp_path):
    """SDL falls back to its offscreen driver when DISPLAY names no X server; play (and
    render_mode="human") must say so instead of running with no window."""
    display = next(f":{n}" for n in range(4321, 4400) if not Path(f"/tmp/.X{n}-lock").exists())
    env = {**os.environ, "DISPLAY": display}
    env.pop("SDL_VIDEODRIVER", None)
    command = [sys.executable, "-m", "teleop_gym.app.cli", "play", "--seconds", "1"]
    out = subprocess.run(
        [*command, "--out", str(tmp_path / "p.csv")], env=env, capture_output=True, text=True
    )
    assert out.returncode == 2, out.stderr
    assert out.stderr.startswith("teleop-gym: error: render_mode='human' opened no window")
    assert f"DISPLAY='{display}'" in out.stderr and "Traceback" not in out.stderr
    assert not (tmp_path / "p.csv").exists()


def _virtual_screen(stack, tmp_path):
    """An Xvfb server on a display number it picks itself (``-displayfd``: no clash with
    another server or a stale lock), returned as ``DISPLAY`` once a client has talked
    to it (Xvfb announces the number once its sockets are open; xdotool's answer says
    that it serves). SDL falls back to its offscreen driver when no X server answers,
    so a game started before the server serves opens no window."""
    read, write = os.pipe()
    log = tmp_path / "xvfb.stderr"
    server = subprocess.Popen(
        # -noreset: by default an X server resets when its last client leaves, and
        # refuses connections while it does; each xdotool poll below is such a client,
        # and a game connecting in that moment got "x11 not available" (the flake)
        ["Xvfb", "-displayfd", str(write), "-screen", "0", "1024x768x24", "-nolisten", "tcp"]
        + ["-noreset"],
        pass_fds=(write,),
        stderr=stack.enter_context(log.open("w")),
    )
    stack.callback(server.wait)
    stack.callback(server.terminate)
    os.close(write)
    with os.fdopen(read) as announced:
        ready, _, _ = select.select([announced], [], [], 60.0)
        number = announced.readline().strip() if ready else ""
    assert number.isdigit(), f"Xvfb announced no display in 60 s: {log.read_text()[-2000:]}"
    env = {**os.environ, "DISPLAY": f":{number}"}
    for _ in range(300):
        probe = ["xdotool", "getdisplaygeometry"]
        if subprocess.run(probe, env=env, capture_output=True).returncode == 0:
            return f":{number}", server, log
        time.sleep(0.1)
    raise AssertionError(f"Xvfb :{number} serves no client: {log.read_text()[-2000:]}")


def _wait_for_window(env, game, log, server, deadline=600.0):
    """The id of the window titled teleop_gym, waiting while the game is alive: on a
    fresh machine it compiles its kernels (about a minute on 2 cores) before the
    window opens. A game that ends first fails the test with its own stderr."""

    def run(*args):
        return subprocess.run(args, env=env, capture_output=True, text=True).stdout.split()

    started = time.monotonic()
    while time.monotonic() - started < deadline:
        # (with no window manager, xdotool's --name search misses SDL's title)
        for candidate in run("xdotool", "search", "--onlyvisible", "--class", ""):
            if " ".join(run("xdotool", "getwindowname", candidate)) == "teleop_gym":
                return candidate
        if game.poll() is not None:
            state = "running" if server.poll() is None else f"ended (rc {server.poll()})"
            raise AssertionError(
                f"play ended (rc {game.returncode}) with no window: {log.read_text()[-2000:]}; "
                f"Xvfb {state}: {(log.parent / 'xvfb.stderr').read_text()[-2000:]}"
            )
        time.sleep(0.2)
    raise AssertionError(f"no window in {deadline:.0f} s: " + log.read_text()[-2000:])


def drag_in_a_real_window(tmp_path, arguments):
    """``teleop-gym play ARGUMENTS --seconds 4 --out tmp_path/play.csv`` in a real window
    on a virtual screen, where xdotool presses over the master panel, drags round the
    circle and lets go, as a person would; (play's stdout, its --out csv). Fails with
    play's stderr if it does not end well."""
    with contextlib.ExitStack() as stack:
        display, server, _ = _virtual_screen(stack, tmp_path)
        env = {**os.environ, "DISPLAY": display}
        env.pop("SDL_VIDEODRIVER", None)
        out, log = tmp_path / "play.csv", tmp_path / "play.stderr"
        command = [sys.executable, "-m", "teleop_gym.app.cli", "play", *arguments]
        game = subprocess.Popen(
            [*command, "--seconds", "4", "--out", str(out)],
            env=env,
            stdout=subprocess.PIPE,
            stderr=stack.enter_context(log.open("w")),
            text=True,
        )
        stack.callback(game.kill)
        window = _wait_for_window(env, game, log, server)
        # one xdotool run chains the whole drag (1.2 s), so that spawning 120 processes
        # on a busy machine cannot stretch it past the episode's 4 s
        drag = ["mousemove", "--window", window, *map(str, _circling(0)), "mousedown", "1"]
        for k in range(1, 60):
            drag += ["mousemove", "--window", window, *map(str, _circling(2 * k)), "sleep", "0.02"]
        subprocess.run(["xdotool", *drag, "mouseup", "1"], env=env, check=True)
        stdout, _ = game.communicate(timeout=120)
        assert game.returncode == 0, log.read_text()[-2000:]
    return stdout, out


@pytest.mark.skipif(
    not (shutil.which("Xvfb") and shutil.which("xdotool")),
    reason="needs Xvfb and xdotool (apt-get install xvfb xdotool)",
)
def test_play_in_a_real_window_under_xvfb(tmp_path):
    """A real pygame window on a virtual screen; xdotool presses over the master panel,
    drags round the circle and lets go, as a person would."""
    stdout, out = drag_in_a_real_window(tmp_path, [])
    assert "time_limit" in stdout and "/ 100" in stdout
    header = out.read_text().splitlines()[0].split(",")
    played = np.loadtxt(out, delimiter=",", skiprows=1)
    hand = np.linalg.norm(played[:, [header.index("FH_x"), header.index("FH_y")]], axis=1)
    assert hand.max() > 1.0 and hand[-200:].max() == 0.0  # pulled, then let go


def test_the_hand_limit_holds_in_the_plant():
    human = make_operator("human", max_force=3.0)
    task = ContourTask(make_contour("circle"), 1.0, 0.25)
    human.reset(np.random.default_rng(0), task)
    vector = human.hand_vector(_view(0.0, [0.0, 1.0], task))
    assert vector[H_LIMIT] == 3.0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert make_operator("human", preset="fatigued").options["fatigue_time"] == 10.0


def test_a_reproduction_run_takes_any_operator():
    sim = build(
        {
            "operator": {"type": "human", "human": {"preset": "expert"}},
            "world": {"type": "free"},
            "velocity_field": {"gamma": 0.0},
            "initial": {"placement": "contour"},
            "target_system": {"start": "aligned", "damping": 10.0},
        },
        warn=False,
    )
    result = sim.run(2.0)
    assert result.reason == "ok" and np.all(np.isfinite(result.log))
    moved = np.linalg.norm(result.pair("xs")[-1] - result.pair("xs")[0])
    assert moved > 0.2  # about 0.25 m/s for 2 s along the contour


@pytest.mark.parametrize("pilot", ["laggy", "noisy"])
def test_a_pilots_human_is_scored_along_its_own_intent(pilot):
    """AssistedIntent-v1 draws the human's direction and pace per episode; inside a
    pilot the role, the reward's task and the score must read them from the human,
    not fall back to the task's (+1 at 0.25 m/s)."""
    config = {"operator": {"pilot": {"type": pilot}}}
    env = gym.make("TeleopGym/AssistedIntent-v1", config=config).unwrapped
    seen = set()
    for seed in range(8):
        env.reset(seed=seed)
        human = env.sim.operator.inner
        assert env.sim.operator.name.startswith(pilot)
        for _ in range(30):  # the human may reverse or change its pace on the way
            env.step(np.zeros(4, np.float32))
            intent = (human.direction, human.pace)
            assert env.role.intent(env) == intent
            assert (env.episode_task.direction, env.episode_task.pace) == intent
        seen.add(human.direction * env.task.direction)
    assert seen == {1.0, -1.0}  # both ways were drawn: the task's alone would fail


def test_the_intent_is_found_through_stacked_wrappers():
    from teleop_gym.operators import NoisyPilot
    from teleop_gym.operators.base import intent_holder

    task = ContourTask(make_contour("circle"), 1.0, 0.25)
    human = make_operator("human", reverse_start=1.0, pace_spread=0.3)
    stacked = LaggyPilot(NoisyPilot(human, 0.3), 0.8)
    stacked.reset(np.random.default_rng(2), task)
    assert intent_holder(stacked) is human and human.direction == -1.0
    assert intent_holder(make_operator("paper")) is None


def test_the_goals_human_goes_station_to_station_the_shorter_way_and_holds():
    """operator.human.goals: each trip to a station drawn among the others, the shorter
    way round, a hold of goal_dwell there, then the next; the oracle reads the goal."""
    from teleop_gym.learning.evaluation import OracleAssist

    human = {"goals": 6, "goal_dwell": [0.5, 0.5], "pace_factor": 2.0, "pace_spread": 0.0}
    env = gym.make("TeleopGym/AssistedIntent-v1", config={"operator": {"human": human}}).unwrapped
    observation, _ = env.reset(seed=4)
    oracle = OracleAssist(env)
    trips, arrived = [], []
    for _ in range(800):
        action, _ = oracle.predict(observation)
        intent = env.hidden_intent()
        observation, *_ = env.step(action)
        person = env.sim.operator
        if person.goal_phase is not None and (not trips or trips[-1][0] != person.goal):
            gap = (person.station_phase(person.goal) - person.station_phase(person.station)) % (
                2 * np.pi
            )
            trips.append((person.goal, person.station, person.direction, gap))
        if "goal_arc" in intent and intent["pausing"]:
            arrived.append(abs(intent["goal_arc"]))
    assert len(trips) >= 3
    for goal, station, direction, gap in trips:
        assert goal != station
        if abs(gap - np.pi) > 1e-6:  # not the opposite station: the shorter way
            assert direction == (1.0 if gap < np.pi else -1.0)
    assert arrived and np.median(arrived) < 0.05  # it holds at the station, the slave there
    assert person.pace == pytest.approx(2.0 * env.task.pace)  # pace_factor, no spread


def test_signal_and_release_lets_go_after_the_signal_and_takes_over_past_the_goal():
    """operator.human.goal_release: with the oracle carrying it the human pushes only
    for the signal and then lets go (no force with release_gain 0) for most of the
    episode; with no assist the slave stalls after each signal and the human signals
    again, over and over; driven past its goal (the full field) it takes over."""
    from teleop_gym.learning.evaluation import OracleAssist, make_policy
    from teleop_gym.operators.base import intent_holder

    human = {"goal_release": 0.5, "release_gain": 0.0, "release_tolerance": 0.15}
    config = {"operator": {"human": human}}
    counts = {}
    for policy in ("oracle", "no_assist", "full_assist"):
        env = gym.make("TeleopGym/AssistedGoal-v0", config=config).unwrapped
        observation, _ = env.reset(seed=5)
        actor = OracleAssist(env) if policy == "oracle" else make_policy(policy, env)
        released = forceless = 0
        for _ in range(600):
            action, _ = actor.predict(observation)
            observation, _, terminated, truncated, info = env.step(action)
            person = intent_holder(env.sim.operator)
            if person.released:
                released += 1
                forceless += float(np.hypot(*info["F_H"])) < 1.0
            if terminated or truncated:
                break
        events = [kind for _, kind in person.events]
        counts[policy] = (released, forceless, events.count("takes over"))
    released, forceless, _ = counts["oracle"]
    assert released > 300 and forceless > 0.9 * released  # carried, the hand at rest
    # nobody carries it: the slave stalls after each signal and it signals again
    assert counts["no_assist"][2] >= 10 and counts["no_assist"][0] < 0.5 * released
    assert counts["full_assist"][2] >= 1  # driven past its goal, it takes over
    with pytest.raises(ValueError, match="goal_release = 0.5: expected 0 unless goals"):
        make_operator("human", goal_release=0.5)  # only with goals


def test_signal_and_release_arrives_where_the_assist_stops_at_the_goal():
    """AssistedGoal-v1: carried by the oracle, the human arrives at its goals without
    taking over (it let go after the signal, the oracle stopped the slave at the goal);
    stopped one station short (the oracle driving to the station before the goal), it
    takes over instead of arriving there."""
    from teleop_gym.learning.evaluation import OracleAssist
    from teleop_gym.operators.base import intent_holder

    env = gym.make("TeleopGym/AssistedGoal-v1").unwrapped
    observation, _ = env.reset(seed=3)
    oracle = OracleAssist(env)
    person = intent_holder(env.sim.operator)
    assert person.options["goal_release"] == 0.5 and person.options["release_gain"] == 0.0
    for _ in range(1000):
        action, _ = oracle.predict(observation)
        observation, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            break
    kinds = [kind for _, kind in person.events]
    trips = " ".join(kinds).split("goal ")[1:]  # each trip's events, from its draw
    carried = [t for t in trips if "at " in t and "lets go" in t and "takes over" not in t]
    assert kinds.count("lets go") >= 3 and len(carried) >= 3, kinds
    # the arrival needs the slave stopped near the goal: where it stops elsewhere the
    # human takes over (the slave held still, no assist: it signals, lets go, stalls)
    env.reset(seed=3)
    person = intent_holder(env.sim.operator)
    hold = np.array([1.0, 0.0, 0.0, 0.0], np.float32)  # the pull only: no drive
    for _ in range(300):
        env.step(hold)
    kinds = [kind for _, kind in person.events]
    assert "takes over" in kinds and not any(k.startswith("at ") for k in kinds), kinds
