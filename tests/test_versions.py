"""Every registered id keeps its bits: a seeded episode of pre-drawn actions (through
resets) hashes as it did when the id was last changed on purpose. A change of an id's
behaviour is a new version (docs/envs/); a failure here names the id that moved.
Rewrite a hash only with that id's version bump."""

from __future__ import annotations

import hashlib
import warnings

import gymnasium as gym
import numba
import numpy as np
import pytest

import teleop_gym

# sha256 of the observations and rewards of 300 steps (actions uniform in the box from
# default_rng(11), the first reset with seed 5), its first 16 hex digits
EPISODE_HASHES = {
    "TeleopGym/ContourFollowing-v2": "303a4a0a029e3e33",
    "TeleopGym/ContourFollowingAssisted-v2": "a3f0906e53c946a6",
    "TeleopGym/ContourFollowingPaper-v1": "6758dba4a9f925a4",
    "TeleopGym/ContourFollowingGroove-v2": "6a99dd23a8ad139d",
    "TeleopGym/AssistedContour-v2": "b55c33f242d7e173",
    "TeleopGym/AssistedIntent-v1": "baad03c6a98039e9",
    "TeleopGym/ContourFollowingDelay-v0": "3556fec17755f888",
    "TeleopGym/AssistedIntentDelay-v0": "778fa7de9066d400",
    "TeleopGym/AssistedGoal-v1": "a334d69ab62897e1",
    "TeleopGym/AssistedGoal-v2": "72fafbc624ac47d8",
    # the field's ids with the target in two sub-steps a tick and the elongated arm
    "TeleopGym/ContourFollowingAssisted-v3": "5811ada703d21a68",
    "TeleopGym/ContourFollowingPaper-v2": "48a3b99f7cc3d38e",
    "TeleopGym/AssistedContour-v3": "cd130bdf0fb6e614",
    "TeleopGym/AssistedIntent-v2": "6f3ea78786bb2c80",
    "TeleopGym/AssistedIntentDelay-v1": "bdab589171616691",
    # the populations' version 2, the target's two sub-steps and the field's products
    "TeleopGym/AssistedGoal-v3": "b47024a5ae09ec7d",
    # the field's ids with an ellipse squared by products (velocity_field.square)
    "TeleopGym/ContourFollowingAssisted-v4": "ab666fb49be5831c",
    "TeleopGym/ContourFollowingPaper-v3": "eac9ee73cd4dab73",
    "TeleopGym/AssistedContour-v4": "34da6a446c651692",
    "TeleopGym/AssistedIntent-v3": "11cd99869a0fda01",
    "TeleopGym/AssistedIntentDelay-v2": "b469f5083c194605",
    "TeleopGym/ContourFollowing-v0": "3be76e51d1a6a492",
    "TeleopGym/ContourFollowingAssisted-v0": "0c3c0372b4e8d4a9",
    "TeleopGym/ContourFollowingGroove-v0": "27157e3549c558e0",
    "TeleopGym/AssistedContour-v0": "6dc8f17b5eca3c37",
    "TeleopGym/ContourFollowingPaper-v0": "ea4c723c174e1544",
    "TeleopGym/ContourFollowing-v1": "0355899921a730f1",
    "TeleopGym/ContourFollowingAssisted-v1": "4d41ae98c34d998d",
    "TeleopGym/ContourFollowingGroove-v1": "63628f6f758d8781",
    "TeleopGym/AssistedContour-v1": "d05ee6eb20d9b0dc",
    "TeleopGym/AssistedIntent-v0": "b46d5abd037df933",
    "TeleopGym/AssistedGoal-v0": "f549f128cc5b6da1",
}


def episode_hash(env_id: str) -> str:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        env = gym.make(env_id)
    rng = np.random.default_rng(11)
    actions = rng.uniform(-1, 1, (300, env.action_space.shape[0])).astype(np.float32)
    digest = hashlib.sha256()
    observation, _ = env.reset(seed=5)
    digest.update(observation.tobytes())
    for action in actions:
        observation, reward, terminated, truncated, _ = env.step(action)
        digest.update(observation.tobytes())
        digest.update(np.float64(reward).tobytes())
        if terminated or truncated:
            observation, _ = env.reset()
            digest.update(observation.tobytes())
    env.close()
    return digest.hexdigest()[:16]


def test_every_id_has_a_hash():
    assert set(EPISODE_HASHES) == set(teleop_gym.ENV_IDS) | set(teleop_gym.LEGACY_ENV_IDS)


@pytest.mark.skipif(numba.config.DISABLE_JIT, reason="the hashes are of the compiled ticks")
@pytest.mark.parametrize("env_id", sorted(EPISODE_HASHES))
def test_a_seeded_episode_keeps_its_bits(env_id):
    assert episode_hash(env_id) == EPISODE_HASHES[env_id]
