"""The native vector environment: N copies stepped together equal N single
environments bit for bit, with Gymnasium's autoreset; the SB3 adapter."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

import teleop_gym
from teleop_gym.envs.vector import TeleopVectorEnv, stack_infos

CASES = [
    ("TeleopGym/ContourFollowing-v2", {"episode_length": 0.3}, True),
    ("TeleopGym/ContourFollowing-v2", {"controller": "umif", "episode_length": 0.3}, True),
    (
        "TeleopGym/ContourFollowing-v2",
        {"controller": "spsd", "world": {"type": "paper_spring"}, "episode_length": 0.3},
        True,
    ),
    ("TeleopGym/AssistedIntent-v1", {"episode_length": 0.3}, True),  # a scripted human
    ("TeleopGym/ContourFollowingGroove-v2", {"episode_length": 0.2}, False),  # pymunk
]


@pytest.mark.parametrize("env_id, config, batched", CASES)
def test_the_vector_env_equals_single_envs_with_next_step_autoreset(env_id, config, batched):
    n, steps = 2, 24
    mode = "vector_entry_point"
    vector = gym.make_vec(env_id, num_envs=n, vectorization_mode=mode, config=config)
    assert isinstance(vector, TeleopVectorEnv) and vector.batched == batched
    singles = [gym.make(env_id, config=config) for _ in range(n)]
    observations, _ = vector.reset(seed=7)
    expected = [env.reset(seed=7 + i)[0] for i, env in enumerate(singles)]
    assert np.array_equal(observations, np.stack(expected))
    rng = np.random.default_rng(0)
    size = vector.single_action_space.shape[0]
    restart, ends = np.zeros(n, dtype=bool), 0
    for _ in range(steps):
        actions = rng.uniform(-1, 1, (n, size)).astype(np.float32)
        observations, rewards, terminated, truncated, info = vector.step(actions)
        for i, env in enumerate(singles):
            if restart[i]:  # next-step autoreset: this step only resets
                expected, reward, term, trunc = env.reset()[0], 0.0, False, False
            else:
                expected, reward, term, trunc, single_info = env.step(actions[i])
                assert info["t"][i] == single_info["t"] and info["_t"][i]
            assert np.array_equal(observations[i], expected)
            assert (rewards[i], terminated[i], truncated[i]) == (reward, term, trunc)
        restart = terminated | truncated
        ends += int(restart.sum())
    assert ends >= n  # every copy ended an episode at least once and went on
    vector.close()


def test_same_step_autoreset_hands_over_the_last_observation():
    config = {"episode_length": 0.1}  # 5 steps
    vector = TeleopVectorEnv(
        "TeleopGym/ContourFollowing-v2", 2, autoreset_mode=AutoresetMode.SAME_STEP, config=config
    )
    single = gym.make("TeleopGym/ContourFollowing-v2", config=config)
    vector.reset(seed=0)
    single.reset(seed=0)
    for _ in range(5):
        observations, _, _, truncated, info = vector.step(np.zeros((2, 2), np.float32))
        last, *_ = single.step(np.zeros(2, np.float32))
    assert truncated.all() and info["_final_obs"].all()
    assert np.array_equal(info["final_obs"][0], last)
    assert info["final_info"]["termination_reason"][0] == "time_limit"
    assert np.array_equal(observations[0], single.reset()[0])  # already the next episode
    with pytest.raises(ValueError, match="autoreset_mode"):
        TeleopVectorEnv("TeleopGym/ContourFollowing-v2", 2, autoreset_mode="Sometimes")
    with pytest.raises(ValueError, match="num_envs = 0"):
        TeleopVectorEnv("TeleopGym/ContourFollowing-v2", 0)


@pytest.mark.parametrize("alike", [False, True])
def test_stacked_infos_are_gymnasiums(alike):
    vector = TeleopVectorEnv("TeleopGym/ContourFollowing-v2", 3)
    vector.reset(seed=0)
    infos = [env.step(np.zeros(2))[4] for env in vector.envs]
    infos[2]["ticks"] = 7.5  # a float where the first environment has an int
    if not alike:  # the general path (else: every key in every info, the fast one)
        del infos[1]["ticks"]  # a key one environment lacks
    reference: dict = {}
    for i, info in enumerate(infos):
        reference = vector._add_info(reference, info, i)
    mine = stack_infos(infos, 3)

    def same(a, b):
        assert set(a) == set(b)
        for key in a:
            if isinstance(a[key], dict):
                same(a[key], b[key])
            else:
                assert a[key].dtype == b[key].dtype and a[key].shape == b[key].shape, key
                assert all(np.array_equal(x, y) for x, y in zip(a[key], b[key], strict=True))

    same(reference, mine)
    assert mine["_ticks"][1] == alike and mine["_ticks"][0]
    assert mine["ticks"][2] == 7  # cast to the first environment's type, as Gymnasium does


def test_every_current_id_has_the_native_vector_entry_point():
    for env_id in teleop_gym.ENV_IDS:
        assert gym.spec(env_id).vector_entry_point is not None
    for env_id in teleop_gym.LEGACY_ENV_IDS:
        assert gym.spec(env_id).vector_entry_point is None


@pytest.mark.slow
def test_sb3_trains_on_the_native_vector_env():
    import torch
    from stable_baselines3 import PPO

    from teleop_gym.sb3vec import make_sb3_vec_env

    torch.set_num_threads(1)
    venv = make_sb3_vec_env("TeleopGym/ContourFollowing-v2", 4, {"episode_length": 0.5}, seed=3)
    observations = venv.reset()
    assert observations.shape == (4, 17)
    ended = 0
    for k in range(60):
        actions = np.random.default_rng(k).uniform(-1, 1, (4, 2)).astype(np.float32)
        observations, _, dones, infos = venv.step(actions)
        for i in np.nonzero(dones)[0]:
            assert infos[i]["terminal_observation"].shape == (17,) and "episode" in infos[i]
            ended += 1
    assert ended >= 4
    model = PPO("MlpPolicy", venv, n_steps=64, batch_size=64, seed=0)
    model.learn(512)
    assert model.num_timesteps >= 512


def test_a_reset_that_changes_the_world_changes_how_it_advances():
    vector = TeleopVectorEnv("TeleopGym/ContourFollowing-v2", 2, config={"episode_length": 0.2})
    vector.reset(seed=0)
    assert vector.batched
    vector.reset(seed=0, options={"config": {"world": {"type": "groove"}}})
    assert not vector.batched  # a pymunk scene reacts every tick: advanced one by one
    observations, *_ = vector.step(np.zeros((2, 2), np.float32))
    assert np.all(np.isfinite(observations))
