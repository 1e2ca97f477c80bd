"""A step in one compiled call (teleop_gym/envs/operator_step.py, the operator's;
teleop_gym/envs/assist_step.py, the assistant's): the ids whose step has one take it,
and it gives the same episodes as the step in Python, bit for bit: observations,
rewards, ends, infos, the simulator's and the human's state, through clipped actions,
terminations and resets."""

import warnings

import gymnasium as gym
import numpy as np
import pytest

import teleop_gym

COMPILED = {  # the current ids, whether their step is one compiled call
    "TeleopGym/ContourFollowing-v2": True,
    "TeleopGym/ContourFollowingAssisted-v4": True,
    "TeleopGym/ContourFollowingPaper-v3": True,
    "TeleopGym/ContourFollowingGroove-v2": True,  # its pymunk scene by the compiled scene loop
    "TeleopGym/AssistedContour-v4": True,  # the assistant of a scripted human
    "TeleopGym/AssistedIntent-v3": True,
    "TeleopGym/ContourFollowingDelay-v0": True,  # the operator at the master site
    "TeleopGym/AssistedIntentDelay-v2": True,  # the assistant at the master site
    "TeleopGym/AssistedGoal-v3": True,  # its progress, reward and stations in the call too
}


def _make(env_id: str, config: dict):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return gym.make(env_id, config=config)


def test_every_current_id_is_listed_with_its_step():
    assert set(COMPILED) == set(teleop_gym.ENV_IDS)
    for env_id, compiled in COMPILED.items():
        plain = _make(env_id, {"episode_length": 0.1}).unwrapped
        assert plain.compiled_step is compiled, env_id


def _episodes(env_id: str, config: dict, compiled: bool, steps: int, seed: int):
    """``steps`` steps of actions uniform in [-1.3, 1.3] (some clipped), resetting where
    an episode ends; everything the agent is handed, and the simulator's end state."""
    env = _make(env_id, config)
    plain = env.unwrapped
    rng = np.random.default_rng(seed)
    observation, info = env.reset(seed=seed)
    plain.compiled_step = compiled
    out = [observation.tobytes(), repr(info)]
    ends = 0
    for _ in range(steps):
        action = rng.uniform(-1.3, 1.3, env.action_space.shape).astype(np.float32)
        observation, reward, terminated, truncated, info = env.step(action)
        assert observation.dtype == np.float32
        out += [observation.tobytes(), np.float64(reward).tobytes(), terminated, truncated]
        out.append(repr(info))  # arrays print every entry at this size
        if terminated or truncated:
            ends += 1
            observation, info = env.reset()
            plain.compiled_step = compiled
            out.append(observation.tobytes())
    out += [plain.sim.y.tobytes(), plain.sim.cstate.tobytes(), plain.clipped_actions]
    human = plain.sim.operator
    if human is not None and hasattr(human, "state"):  # the scripted human's, if any
        out += [human.state.tobytes(), repr(human.events)]
    return out, ends


CASES = [
    ("TeleopGym/ContourFollowing-v2", {"controller": "mif"}),
    ("TeleopGym/ContourFollowing-v2", {"controller": "umif", "world": {"type": "paper_spring"}}),
    ("TeleopGym/ContourFollowing-v2", {"controller": "spsd"}),
    ("TeleopGym/ContourFollowingAssisted-v4", {"controller": "mif"}),
    ("TeleopGym/ContourFollowingPaper-v3", {}),
    ("TeleopGym/ContourFollowingGroove-v2", {"controller": "mif"}),
    ("TeleopGym/ContourFollowing-v2", {"controller": "spsd", "world": {"type": "wall"}}),
    ("TeleopGym/AssistedIntent-v3", {"controller": "mif"}),
    ("TeleopGym/AssistedIntent-v3", {"controller": "umif"}),  # the hand it observes: estimated
    ("TeleopGym/AssistedContour-v4", {"controller": "spsd", "world": {"type": "paper_spring"}}),
    ("TeleopGym/AssistedIntent-v1", {}),  # an earlier version, the same classes
    # a pilot (its own hand_vector) and a tremor (the hand acts within the step)
    ("TeleopGym/AssistedIntent-v3", {"operator": {"pilot": {"type": "noisy"}}}),
    ("TeleopGym/AssistedContour-v4", {"human_presets": ["tremor"]}),
    ("TeleopGym/AssistedGoal-v3", {}),  # the held-out population, version 2
    ("TeleopGym/AssistedGoal-v2", {"operator": {"population": "train"}, "controller": "umif"}),
    ("TeleopGym/AssistedGoal-v1", {"controller": "spsd"}),  # one scripted human's presets
    # at the master site over a channel: the slave seen late, by the human and the agent
    ("TeleopGym/AssistedIntentDelay-v2", {}),
    ("TeleopGym/AssistedIntentDelay-v2", {"controller": "umif", "delay_range": [0.05, 0.05]}),
    (  # a lossy, jittery channel with the passivity tool, and no delay at all
        "TeleopGym/AssistedIntentDelay-v2",
        {
            "controller": "spsd",
            "delay_range": [0.0, 0.0],
            "channel": {"jitter": 0.01, "loss": 0.2, "passivity": "tdpa"},
        },
    ),
    ("TeleopGym/AssistedIntentDelay-v0", {"delay_range": [0.02, 0.15]}),  # its earlier version
    ("TeleopGym/ContourFollowingDelay-v0", {}),
    (
        "TeleopGym/ContourFollowingDelay-v0",
        {"controller": "mif", "channel": {"jitter": 0.01, "passivity": "wave"}},
    ),
]


@pytest.mark.parametrize("level", ["lean", "full"])
@pytest.mark.parametrize(("env_id", "config"), CASES)
def test_the_compiled_step_gives_the_python_steps_bits(env_id, config, level):
    # 2 s episodes with a tight contour limit: several end by leaving the contour
    config = {
        **config,
        "info_level": level,
        "episode_length": 2.0,
        "termination": {"max_contour_error": 0.05},
    }
    python, ends = _episodes(env_id, config, False, 300, seed=5)
    compiled, _ = _episodes(env_id, config, True, 300, seed=5)
    assert ends >= 3  # ends of both kinds are in the episodes compared
    assert python == compiled


def test_the_compiled_step_refuses_what_the_python_step_refuses():
    env = _make("TeleopGym/ContourFollowing-v2", {"episode_length": 0.04})
    assert env.unwrapped.compiled_step
    env.reset(seed=0)
    before = env.unwrapped.sim.y.copy()
    with pytest.raises(ValueError, match="not finite"):
        env.step(np.array([np.nan, 0.0], np.float32))
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(3, np.float32))
    assert np.array_equal(env.unwrapped.sim.y, before)  # nothing moved
    env.step(np.zeros(2, np.float32))
    *_, truncated, info = env.step(np.zeros(2, np.float32))
    assert truncated and info["termination_reason"] == "time_limit"
    with pytest.raises(RuntimeError, match="call reset"):
        env.step(np.zeros(2, np.float32))


def test_a_reset_with_a_config_chooses_the_step_again():
    env = _make("TeleopGym/ContourFollowing-v2", {"episode_length": 0.1})
    plain = env.unwrapped
    env.reset(seed=0, options={"config": {"channel": {"two_sites": True}}})
    assert not plain.compiled_step  # two sites over a channel: the step in Python
    env.step(np.zeros(2, np.float32))
    env.reset(seed=0, options={"config": {"channel": {"two_sites": False}}})
    assert plain.compiled_step
    env.step(np.zeros(2, np.float32))


def test_a_step_with_no_compiled_form_cannot_be_asked_for():
    config = {"episode_length": 0.1, "channel": {"two_sites": True}}  # a scene over a channel
    plain = _make("TeleopGym/ContourFollowingGroove-v2", config).unwrapped
    with pytest.raises(ValueError, match="no compiled form"):
        plain.compiled_step = True
    plain.compiled_step = False  # the Python step it has


def test_the_kernel_reads_the_loops_arguments_where_the_simulation_puts_them():
    from teleop_gym.envs.operator_step import LOOP_DT, LOOP_HAND, LOOP_LOG

    sim = _make("TeleopGym/ContourFollowing-v2", {}).unwrapped.sim
    log = sim.new_log(3)
    arguments = sim._loop_arguments(0.0, 3, log)
    assert arguments[LOOP_HAND] is sim.hand and arguments[LOOP_LOG] is log
    assert arguments[LOOP_DT] == sim.dt


@pytest.mark.parametrize("env_id", ["TeleopGym/ContourFollowing-v2", "TeleopGym/AssistedIntent-v3"])
def test_a_pickled_environment_steps_the_same_in_another_process(env_id, tmp_path):
    """The copy takes its kernel again from the cache (a pickled kernel of a bound
    source would compile anew in the other process, for a minute or more)."""
    import pickle
    import subprocess
    import sys

    plain = _make(env_id, {}).unwrapped
    action = np.full(plain.action_space.shape, 0.2, np.float32)
    plain.reset(seed=4)
    plain.step(action)
    path = tmp_path / "env.pkl"
    path.write_bytes(pickle.dumps(plain))
    expected = [plain.step(action)[1] for _ in range(3)]
    code = (
        "import pickle, sys, numpy as np\n"
        f"env = pickle.loads(open({str(path)!r}, 'rb').read())\n"
        "assert env.compiled_step and env._compiled_form.kernel is None\n"
        f"a = np.full(env.action_space.shape, 0.2, np.float32)\n"
        "print(repr([env.step(a)[1] for _ in range(3)]))\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=True
    )
    assert out.stdout.strip() == repr(expected)
