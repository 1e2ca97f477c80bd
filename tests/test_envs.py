"""Every environment id, with every controller (as panda-gym tests its ids in one loop)."""

import pickle
import re
import subprocess
import sys
import warnings

import gymnasium as gym
import numpy as np
import pytest

import teleop_gym
from teleop_gym.core.config import ConfigError

CONTROLLERS = ["mif", "umif", "spsd"]
CASES = [(env_id, c) for env_id in teleop_gym.ENV_IDS for c in CONTROLLERS]
# Gymnasium's checker warnings we accept for the current ids: none (their observations
# are bounded in [-1, 1]; the first release's unbounded Box drew two notes)
WHITELIST = ()


def make(env_id, controller, **kwargs):
    return gym.make(env_id, config={"controller": controller}, **kwargs)


def actions(env, count, seed=0):
    rng = np.random.default_rng(seed)
    return rng.uniform(-1, 1, (count, env.action_space.shape[0])).astype(np.float32)


def rollout(env, seed, steps, resets=2):
    """Observations and rewards over ``resets`` episodes of ``steps`` pre-drawn actions."""
    out = []
    for episode in range(resets):
        obs, _ = env.reset(seed=seed if episode == 0 else None)
        out.append(obs)
        for a in actions(env, steps, seed=episode):
            obs, reward, terminated, truncated, _ = env.step(a)
            out.extend([obs, np.array([reward])])
            if terminated or truncated:
                break
    return np.concatenate([np.ravel(x) for x in out])


def test_env_ids_are_listed_and_registration_is_idempotent():
    assert len(teleop_gym.ENV_IDS) == len(set(teleop_gym.ENV_IDS)) >= 5
    teleop_gym.register_envs()
    teleop_gym.register_envs()
    names = {env_id.rsplit("-", 1)[0] for env_id in teleop_gym.ENV_IDS}
    assert len(names) == len(teleop_gym.ENV_IDS)  # one current version of each
    for env_id in teleop_gym.ENV_IDS:
        assert re.fullmatch(r"TeleopGym/[A-Za-z]+-v\d+", env_id)
        assert gym.spec(env_id).max_episode_steps is None  # the env ends at episode_length
        assert env_id not in teleop_gym.LEGACY_ENV_IDS
    for env_id in teleop_gym.LEGACY_ENV_IDS:
        # the first release's ids had a TimeLimit; the later ids' v0 (AssistedIntent,
        # AssistedGoal: 30 s episodes) never did, legacy or not
        first_release = env_id.split("/")[1] in (
            "ContourFollowing-v0",
            "ContourFollowingAssisted-v0",
            "ContourFollowingGroove-v0",
            "AssistedContour-v0",
        )
        assert gym.spec(env_id).max_episode_steps == (1000 if first_release else None), env_id


def warnings_of(check, env, **kwargs) -> list:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check(env, **kwargs)
    return caught


@pytest.mark.parametrize("env_id, controller", CASES)
def test_gymnasium_check_env(env_id, controller):
    from gymnasium.utils.env_checker import check_env

    caught = warnings_of(check_env, make(env_id, controller).unwrapped, skip_render_check=True)
    messages = [str(w.message) for w in caught]
    assert not [m for m in messages if not any(ok in m for ok in WHITELIST)]


@pytest.mark.parametrize("env_id, controller", CASES)
def test_stable_baselines3_check_env(env_id, controller):
    from stable_baselines3.common.env_checker import check_env

    caught = warnings_of(check_env, make(env_id, controller).unwrapped, warn=True)
    assert not [str(w.message) for w in caught if "stable_baselines3" in w.filename]


@pytest.mark.slow
@pytest.mark.parametrize("env_id, controller", CASES)
def test_thousand_random_steps_stay_finite(env_id, controller):
    env = make(env_id, controller)
    env.reset(seed=3)
    for a in actions(env, 1000, seed=3):
        obs, reward, terminated, truncated, info = env.step(a)
        assert np.all(np.isfinite(obs)) and np.isfinite(reward)
        assert env.observation_space.contains(obs)
        if terminated or truncated:
            assert isinstance(info["termination_reason"], str)
            env.reset()


@pytest.mark.parametrize("env_id, controller", CASES)
def test_same_seed_replays_bit_for_bit(env_id, controller):
    a = rollout(make(env_id, controller), seed=11, steps=60)
    b = rollout(make(env_id, controller), seed=11, steps=60)
    assert np.array_equal(a, b)


@pytest.mark.parametrize("env_id, controller", CASES)
def test_pickle_round_trip_mid_episode(env_id, controller):
    env = make(env_id, controller).unwrapped
    env.reset(seed=5)
    for a in actions(env, 20):
        if any(env.step(a)[2:4]):
            env.reset()  # a step after an end raises: start the next episode
    copy = pickle.loads(pickle.dumps(env))
    for a in actions(env, 20, seed=9):
        first, second = env.step(a), copy.step(a)
        assert np.array_equal(first[0], second[0]) and first[1] == second[1]
        if first[2] or first[3]:
            break


@pytest.mark.parametrize("mode", ["sync", "async"])
@pytest.mark.parametrize("env_id, controller", CASES)
def test_make_vec(env_id, controller, mode):
    envs = gym.make_vec(
        env_id, num_envs=2, vectorization_mode=mode, config={"controller": controller}
    )
    obs, _ = envs.reset(seed=[1, 2])
    assert obs.shape == (2, envs.single_observation_space.shape[0])
    rng = np.random.default_rng(0)
    batch = rng.uniform(-1, 1, (5, 2, envs.single_action_space.shape[0])).astype(np.float32)
    for a in batch:
        obs, reward, terminated, truncated, info = envs.step(a)
        assert np.all(np.isfinite(obs)) and reward.shape == (2,)
    envs.close()


def test_make_from_module_prefixed_id_in_a_fresh_process():
    code = (
        "import gymnasium as gym, numpy as np\n"
        "env = gym.make('teleop_gym:TeleopGym/ContourFollowing-v0')\n"
        "obs, _ = env.reset(seed=0)\n"
        "obs, r, *_ = env.step(np.zeros(2, dtype=np.float32))\n"
        "print(obs.shape[0], np.isfinite(r))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["22", "True"]


def test_import_keeps_heavy_libraries_lazy():
    code = (
        "import sys, gymnasium as gym, teleop_gym\n"
        "gym.make('TeleopGym/AssistedContour-v0').reset(seed=0)\n"
        "print(sorted(m for m in ('torch', 'stable_baselines3', 'pygame', 'matplotlib')"
        " if m in sys.modules))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


@pytest.mark.parametrize("env_id", teleop_gym.ENV_IDS)
def test_reward_is_the_weighted_sum_of_its_terms(env_id):
    env = gym.make(env_id)
    env.reset(seed=0)
    for a in actions(env, 50):
        _, reward, terminated, truncated, info = env.step(a)
        terms, weights = info["reward_terms"], info["reward_weights"]
        assert set(terms) == set(weights)
        assert reward == pytest.approx(sum(weights[k] * terms[k] for k in terms), abs=1e-12)
        assert any(abs(v) > 0 for v in terms.values())
        if terminated or truncated:
            break


def test_bad_actions():
    env = gym.make("TeleopGym/ContourFollowing-v0").unwrapped
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"not finite.*\[-1, 1\]"):
        env.step(np.array([np.nan, 0.0], dtype=np.float32))
    with pytest.raises(ValueError, match=r"inf"):
        env.step(np.array([np.inf, 0.0]))
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(3))
    _, _, _, _, info = env.step(np.array([3.0, -0.5]))
    assert info["clipped_actions"] == 1
    assert np.allclose(info["F_H"], [10.0, -5.0])


def test_the_step_keeps_its_own_copy_of_the_action():
    """An action within [-1, 1] (the check's fast path) is kept as a copy, never the
    caller's array; the bounds themselves are not clipping."""
    env = gym.make("TeleopGym/ContourFollowing-v2", config={"info_level": "lean"}).unwrapped
    env.reset(seed=0)
    for values in ([0.25, -0.5], [1.0, -1.0]):
        action = np.array(values)  # float64: the check's array could be this one
        env.step(action)
        kept = env.previous_action
        action[:] = 0.75
        assert kept is not action and kept.dtype == np.float64 and kept.tolist() == values
    assert env.clipped_actions == 0
    env.step(np.array([1.5, 0.0], dtype=np.float32))
    assert env.clipped_actions == 1 and env.previous_action.tolist() == [1.0, 0.0]


def test_config_errors_name_the_key(tmp_path):
    with pytest.raises(ConfigError, match="unknown config key 'config.contorl'"):
        gym.make("TeleopGym/ContourFollowing-v0", config={"contorl": 1})
    with pytest.raises(ConfigError, match="'world.type' = 'moon'"):
        gym.make("TeleopGym/ContourFollowing-v0", config={"world": {"type": "moon"}})
    with pytest.raises(ConfigError, match="dt_agent.*integer multiple"):
        gym.make("TeleopGym/ContourFollowing-v0", config={"dt_agent": 0.0025})
    with pytest.raises(ConfigError, match="reward.contour_error_scale"):
        gym.make("TeleopGym/ContourFollowing-v0", config={"reward": {"contour_error_scale": 0.0}})
    with pytest.raises(ConfigError, match="max_correction_force"):
        gym.make("TeleopGym/AssistedContour-v0", config={"max_correction_force": -1.0})
    with pytest.raises(ConfigError, match="contour.pace"):
        gym.make("TeleopGym/ContourFollowing-v0", config={"contour": {"pace": 0.0}})
    with pytest.raises(ConfigError, match="must lie between"):
        gym.make("TeleopGym/ContourFollowing-v0", config={"contour": {"radius": 2.5}}).reset(seed=0)
    path = tmp_path / "env.yaml"
    path.write_text("controller: umif\nvelocity_field: {gamma: 0.5}\n")
    env = gym.make("TeleopGym/ContourFollowing-v0", config=str(path)).unwrapped
    assert env.config["controller"] == "umif" and env.config["velocity_field"]["gamma"] == 0.5


def test_reset_with_a_new_config_rebuilds_everything():
    env = gym.make("TeleopGym/ContourFollowing-v0").unwrapped
    env.reset(seed=0)
    env.step(np.zeros(2))
    obs, _ = env.reset(options={"config": {"controller": "umif", "dt_agent": 0.05}})
    assert env.sim.controller.name == "umif"
    assert env.metadata["render_fps"] == 20
    assert env.ticks_per_step == 50
    assert env.observation_space.contains(obs)
    _, _, _, _, info = env.step(np.zeros(2))
    assert info["ticks"] == 50 and info["t"] == pytest.approx(0.05)
    with pytest.raises(ValueError, match="unknown reset option"):
        env.reset(options={"seed": 3})


def test_contact_force_over_the_limit_terminates_with_its_reason():
    env = gym.make(
        "TeleopGym/ContourFollowing-v0",
        config={"world": {"type": "wall"}, "termination": {"max_contact_force": 4.0}},
    )
    env.reset(seed=0)
    for _ in range(200):
        _, _, terminated, _, info = env.step(np.array([0.0, 0.8], dtype=np.float32))
        if terminated:
            break
    assert info["termination_reason"] == "contact_force_limit"


def test_leaving_the_contour_terminates_with_its_reason():
    env = gym.make("TeleopGym/ContourFollowing-v0")
    env.reset(seed=0)
    for _ in range(500):
        obs, _, terminated, _, info = env.step(np.array([1.0, 1.0], dtype=np.float32))
        assert np.all(np.isfinite(obs))
        if terminated:
            break
    assert info["termination_reason"] in ("left_contour", "workspace_boundary")


def test_episode_truncates_at_the_time_limit():
    env = gym.make("TeleopGym/ContourFollowingAssisted-v0", config={"episode_length": 0.5})
    env.reset(seed=0)
    for step in range(1, 100):  # noqa: B007 (read after the loop)
        _, _, terminated, truncated, info = env.step(np.zeros(2, dtype=np.float32))
        if truncated:
            break
    assert step == 25 and not terminated and info["termination_reason"] == "time_limit"


def test_the_assist_alone_follows_the_contour_at_the_pace():
    env = gym.make("TeleopGym/ContourFollowingAssisted-v0")
    env.reset(seed=0)
    for _ in range(500):
        _, _, terminated, truncated, info = env.step(np.zeros(2, dtype=np.float32))
        assert not terminated
    m = info["metrics"]
    perimeter = 2 * np.pi
    # 10 s at 0.25 m/s, less the start-up of the damped target
    assert 0.8 * 2.5 / perimeter < m["progress_laps"] < 2.5 / perimeter
    assert m["contour_error_max_m"] < 1e-3


def test_randomised_starts_differ_by_seed_and_repeat_under_one():
    def start(seed):
        env = gym.make("TeleopGym/ContourFollowing-v0", config={"randomize": {"enabled": True}})
        return env.reset(seed=seed)[0]

    assert np.array_equal(start(1), start(1))
    assert not np.array_equal(start(1), start(2))


def test_rgb_array_frames_show_both_sites():
    env = gym.make("TeleopGym/ContourFollowingGroove-v0", render_mode="rgb_array")
    env.reset(seed=0)
    env.step(np.array([-0.5, 0.0], dtype=np.float32))
    frame = env.render()
    assert frame.dtype == np.uint8 and frame.shape == (474, 880, 3)
    left, right = frame[:, :440], frame[:, 440:]
    blue = (left[..., 2] > 150) & (left[..., 0] < 100)
    orange = (right[..., 0] > 200) & (right[..., 2] < 80)
    assert blue.sum() > 500 and orange.sum() > 500  # master drawn left, slave right
    env.close()


def test_human_render_mode_runs_headless(monkeypatch):
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    env = gym.make("TeleopGym/ContourFollowing-v0", render_mode="human")
    env.reset(seed=0)
    env.step(np.zeros(2, dtype=np.float32))
    env.close()


@pytest.mark.parametrize(
    "path",
    sorted((__import__("pathlib").Path(__file__).parents[1] / "configs" / "envs").glob("*.yaml")),
    ids=lambda p: p.stem,
)
def test_every_environment_file_makes_a_working_env(path):
    import warnings

    from teleop_gym.envs import make_from_yaml

    with warnings.catch_warnings():  # the shipped files name current ids
        warnings.simplefilter("error", DeprecationWarning)
        env = make_from_yaml(path)
    obs, _ = env.reset(seed=0)
    for a in actions(env, 25):
        obs, _, terminated, truncated, _ = env.step(a)
        assert np.all(np.isfinite(obs))
        if terminated or truncated:
            break


def test_the_paper_id_keeps_the_papers_start_whatever_the_seed():
    """docs/envs/ContourFollowingPaper.md: every seed replays the same episode."""
    env = gym.make("TeleopGym/ContourFollowingPaper-v1")
    first, _ = env.reset(seed=0)
    again, _ = env.reset(seed=1)
    assert np.array_equal(first, again)
    other = gym.make("TeleopGym/ContourFollowing-v2")  # the other ids draw the start
    assert not np.array_equal(other.reset(seed=0)[0], other.reset(seed=1)[0])
