"""Gymnasium environments: the agent as the operator, or as the assist."""

from teleop_gym.envs.assist import AssistedContourEnv
from teleop_gym.envs.contour import ContourFollowingEnv

__all__ = ["AssistedContourEnv", "ContourFollowingEnv"]
