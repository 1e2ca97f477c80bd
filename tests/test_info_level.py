"""``info_level: lean`` (docs/configuration.md): the same episodes as ``full``, bit for
bit, with an info that holds only the termination reason and, at the episode's end,
its metrics; in one environment and in the native vector environment."""

import gymnasium as gym
import numpy as np
import pytest

import teleop_gym
from teleop_gym.core.config import ConfigError

SECONDS = 1.0  # an episode's length here: 50 steps, cut at the time limit


def _episode(env_id: str, level: str, seed: int = 3):
    config = {"episode_length": SECONDS, "info_level": level}
    env = gym.make(env_id, config=config)
    observation, _ = env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    actions = rng.uniform(-1, 1, (100, *env.action_space.shape)).astype(np.float32)
    observations, rewards, ends, infos = [observation], [], [], []
    for action in actions:
        observation, reward, terminated, truncated, info = env.step(action)
        observations.append(observation)
        rewards.append(reward)
        ends.append((terminated, truncated))
        infos.append(info)
        if terminated or truncated:
            break
    env.close()
    return np.array(observations), np.array(rewards), ends, infos


@pytest.mark.parametrize("env_id", teleop_gym.ENV_IDS)
def test_lean_info_gives_the_same_episode_bit_for_bit(env_id):
    full = _episode(env_id, "full")
    lean = _episode(env_id, "lean")
    assert full[0].tobytes() == lean[0].tobytes()  # observations
    assert full[1].tobytes() == lean[1].tobytes()  # rewards
    assert full[2] == lean[2] and full[2][-1] != (False, False)  # ends, and it ended
    assert all(info == {} for info in lean[3][:-1])
    last_full, last_lean = full[3][-1], lean[3][-1]
    assert set(last_lean) == {"termination_reason", "metrics"}
    assert last_lean["termination_reason"] == last_full["termination_reason"]
    metrics = last_full["metrics"]
    assert last_lean["metrics"].keys() == metrics.keys()
    assert all(np.array_equal(last_lean["metrics"][k], metrics[k]) for k in metrics)
    assert len(last_full) > 6  # the full info is the documented one


VECTOR_IDS = ["TeleopGym/ContourFollowing-v2", "TeleopGym/AssistedIntent-v1"]


@pytest.mark.parametrize("env_id", VECTOR_IDS)
def test_the_native_vector_env_with_lean_info_steps_the_same(env_id):
    runs = {}
    for level in ("full", "lean"):
        config = {"episode_length": 0.5, "info_level": level}
        vector = gym.make_vec(env_id, 3, vectorization_mode="vector_entry_point", config=config)
        observations, _ = vector.reset(seed=[1, 2, 3])
        rng = np.random.default_rng(0)
        steps, infos = [observations], []
        for _ in range(40):  # past the time limit (25 steps): the autoreset included
            action = rng.uniform(-1, 1, vector.action_space.shape).astype(np.float32)
            observations, reward, terminated, truncated, info = vector.step(action)
            steps += [observations, reward, terminated, truncated]
            infos.append(info)
        vector.close()
        runs[level] = (steps, infos)
    for a, b in zip(runs["full"][0], runs["lean"][0], strict=True):
        assert np.asarray(a).tobytes() == np.asarray(b).tobytes()
    full_infos, lean_infos = runs["full"][1], runs["lean"][1]
    assert all(set(a) <= set(b) for a, b in zip(lean_infos, full_infos, strict=True))
    # the step that ends (its reason and metrics) and the autoreset's step (the reset's
    # info) carry something; every other step nothing
    assert [k for k, info in enumerate(lean_infos) if info] == [24, 25]
    assert set(lean_infos[24]) == {"termination_reason", "_termination_reason", "metrics",
                                   "_metrics"}  # fmt: skip


def test_a_bad_info_level_is_named():
    with pytest.raises(ConfigError, match=r"'info_level' = 'some' .*\['full', 'lean'\]"):
        gym.make("TeleopGym/ContourFollowing-v2", config={"info_level": "some"})


def test_training_rollouts_use_the_lean_info_unless_the_file_sets_it():
    from teleop_gym.learning.training import rollout_config

    config = {"env": {"id": "TeleopGym/ContourFollowing-v2", "config": {"controller": "umif"}}}
    assert rollout_config(config) == {"info_level": "lean", "controller": "umif"}
    config["env"]["config"]["info_level"] = "full"
    assert rollout_config(config)["info_level"] == "full"
