"""Property-based: drawn configurations and actions never give NaN, every end has a
reason, and a failed reset changes nothing (hypothesis; profiles in conftest.py)."""

import warnings

import gymnasium as gym
import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import teleop_gym
from teleop_gym.core.config import ConfigError
from teleop_gym.envs.goal import PROGRESS_BOUND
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
                if key == "goal_progress":  # AssistedGoal's gain: the arc closed, clipped
                    assert -PROGRESS_BOUND <= value <= PROGRESS_BOUND, (key, value)
                elif key not in ("progress", "alive", "failure"):  # every cost in [-1, 0]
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


# the paper id has no world axis; the groove (1.3 s to build: its starts are checked
# against the scene) has its own vector test, and the wall scene is drawn here
VECTOR_IDS = [i for i in teleop_gym.ENV_IDS if "Paper" not in i and "Groove" not in i]


@st.composite
def vector_runs(draw):
    """A vector env to build (id, N, controller, world, episode length, seed) and what
    to do with it: a list of steps, each an action, a bad action or a pickling."""
    env_id = draw(st.sampled_from(VECTOR_IDS))
    config = {
        "controller": draw(st.sampled_from(["mif", "umif", "spsd"])),
        "world": {"type": draw(st.sampled_from(["free", "paper_spring", "free", "wall"]))},
        "episode_length": draw(st.sampled_from([0.04, 0.1, 0.2])),
    }
    n = draw(st.integers(1, 3))
    size = 4 if "Assisted" in env_id and "Following" not in env_id else 2
    action = st.lists(st.floats(-1.5, 1.5), min_size=n * size, max_size=n * size)
    bad = st.sampled_from(["nan", "shape", "string"])
    steps = draw(st.lists(st.one_of(action, action, action, action, bad), min_size=4, max_size=20))
    for at in sorted(draw(st.sets(st.integers(0, len(steps) - 1), min_size=1, max_size=3)))[::-1]:
        steps.insert(at, "pickle")  # one to three picklings, each followed by steps
    return env_id, config, n, size, draw(st.integers(0, 2**31 - 1)), steps


def _bad_action(kind, n, size):
    if kind == "nan":
        a = np.zeros((n, size))
        a[n - 1, size - 1] = np.nan
        return a
    return np.zeros((n, size + 1)) if kind == "shape" else [["0.5"] * size] * n


@settings(max_examples=100, suppress_health_check=[HealthCheck.too_slow], deadline=None)
@given(run=vector_runs())
def test_the_vector_env_equals_single_envs_under_drawn_faults_and_pickling(run):
    """Drawn ids, N, controllers, worlds, seeds and action sequences with rare NaN,
    wrong-shape or string steps and picklings at drawn steps: the native vector env
    equals N single envs (next-step autoreset) throughout, and a step that raises
    changes nothing."""
    import pickle

    env_id, config, n, size, seed, steps = run
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        vector = gym.make_vec(env_id, n, vectorization_mode="vector_entry_point", config=config)
        singles = [gym.make(env_id, config=config).unwrapped for _ in range(n)]
    observations, _ = vector.reset(seed=seed)
    for i, env in enumerate(singles):
        assert np.array_equal(observations[i], env.reset(seed=seed + i)[0])
    restart = np.zeros(n, dtype=bool)
    for step in steps:
        if step == "pickle":
            vector = pickle.loads(pickle.dumps(vector))
            continue
        if isinstance(step, str):
            bad = _bad_action(step, n, size)
            for i, env in enumerate(singles):  # a single env refuses it too, unchanged
                if not restart[i]:
                    try:
                        env.step(np.asarray(_bad_action(step, 1, size))[0])
                    except ValueError:
                        pass
                    else:
                        raise AssertionError(f"a single env accepted a {step} action")
            try:
                vector.step(bad)
            except ValueError:
                continue
            raise AssertionError(f"a {step} action was accepted")
        actions = np.array(step).reshape(n, size)
        observations, rewards, terminated, truncated, _ = vector.step(actions)
        for i, env in enumerate(singles):
            if restart[i]:
                expected, reward, term, trunc = env.reset()[0], 0.0, False, False
            else:
                expected, reward, term, trunc, _ = env.step(actions[i])
            assert np.array_equal(observations[i], expected)
            assert (rewards[i], terminated[i], truncated[i]) == (reward, term, trunc)
        restart = terminated | truncated
