"""Gymnasium environments: the agent as the operator, or as the assist.

``TeleopEnv`` (base.py) = a Simulation + an ``EpisodeTask`` (task.py: the contour
task's terms, ends, metrics and observation) + a role (roles.py: operator or
assist); the entry points (contour.py, assist.py), the native vector env
(vector.py), the pygame frames (render.py) and, in ``legacy/``, the earlier ids.

May import: core, model, controllers, world, channel, operators, simulation.
"""

from __future__ import annotations

from pathlib import Path

from teleop_gym.envs.assist import AssistedContourEnv, AssistedIntentEnv
from teleop_gym.envs.contour import ContourFollowingEnv

__all__ = [
    "AssistedContourEnv",
    "AssistedIntentEnv",
    "ContourFollowingEnv",
    "make_from_yaml",
]


def make_from_yaml(path: str | Path, **kwargs):
    """``gym.make`` from an environment file ``{id: ..., config: {...}}`` (configs/envs/)."""
    import gymnasium as gym

    import teleop_gym
    from teleop_gym.core.config import ConfigError, load_yaml

    data = load_yaml(path)
    unknown = sorted(set(data) - {"id", "config"})
    if unknown or "id" not in data:
        raise ConfigError(
            f"{path}: an environment file holds 'id' and 'config'; got {sorted(data)}"
        )
    known = teleop_gym.ENV_IDS + teleop_gym.LEGACY_ENV_IDS
    if data["id"] not in known:
        raise ConfigError(f"{path}: id = {data['id']!r}; known ids: {list(known)}")
    try:
        return gym.make(data["id"], config=data.get("config") or {}, **kwargs)
    except ConfigError as error:  # name the file as well as the key
        raise ConfigError(f"{path}: {error}") from None
