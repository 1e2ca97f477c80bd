"""The earlier versions of the ids, in their own corner: ``teleop_gym.LEGACY_ENV_IDS``.

``v1`` holds the first release's task (ContourFollowing*-v0 / -v1,
AssistedContour-v0 / -v1), kept unchanged so that their episodes replay as before
(docs/envs/legacy.md). AssistedIntent-v0 is the current task on the light device
and needs nothing of its own. May import: the envs room below it, and what envs may.
"""

from teleop_gym.envs.legacy.v1 import LegacyAssistedContourEnv, LegacyContourFollowingEnv

__all__ = ["LegacyAssistedContourEnv", "LegacyContourFollowingEnv"]
