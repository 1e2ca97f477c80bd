"""teleop_gym: Gymnasium environments for haptic and teleoperation research.

``import teleop_gym`` registers the environments (idempotently) under the
``TeleopGym/`` namespace; :data:`ENV_IDS` lists them.  Heavy libraries (torch,
stable-baselines3, pygame, matplotlib) are imported only where they are used.
"""

from __future__ import annotations

import functools

__version__ = "0.1.0"

_CONTOUR = "teleop_gym.envs:ContourFollowingEnv"
_ASSIST = "teleop_gym.envs:AssistedContourEnv"
_INTENT = "teleop_gym.envs:AssistedIntentEnv"
_CONTOUR_V1 = "teleop_gym.envs.legacy:LegacyContourFollowingEnv"
_ASSIST_V1 = "teleop_gym.envs.legacy:LegacyAssistedContourEnv"

_FIXED_START = {"randomize": {"enabled": False}}
_PAPER = {
    "controller": "mif",
    "velocity_field": {"gamma": 1.0},
    "world": {"type": "paper_spring"},
    "target_system": {"mass": 1.0, "damping": 0.0, "stiffness": 0.0},
    **_FIXED_START,
}
_GROOVE = {"world": {"type": "groove"}, "randomize": {"offset": 0.005}}  # inside the clearance
_FIXTURE = {"velocity_field": {"gamma": 1.0, "tangential": 0.0}}  # pulls onto the path only
# a heavy, viscous remote (B_T = 40 N s/m): the pace alone costs the human 10 N
_HEAVY = {"target_system": {"damping": 40.0}}

# id -> (entry point, preset merged under the user's config): the current versions
ENVIRONMENTS: dict[str, tuple[str, dict]] = {
    # the agent is the operator: no assist, free space
    "TeleopGym/ContourFollowing-v2": (_CONTOUR, {}),
    # the operator with a virtual fixture: the velocity field's pull onto the contour
    # (its drive along it off: the agent supplies the progress)
    "TeleopGym/ContourFollowingAssisted-v2": (_CONTOUR, _FIXTURE),
    # the paper's setting of [TMDB] appendix I: MIF, spring field (185), the full
    # assist, target M_T = 1 kg, B_T = K_T = 0, the paper's start
    "TeleopGym/ContourFollowingPaper-v1": (_CONTOUR, _PAPER),
    # physical guidance: a pymunk groove along the contour, no assist
    "TeleopGym/ContourFollowingGroove-v2": (_CONTOUR, _GROOVE),
    # the agent is the assist; a scripted human (a preset per episode) holds the master
    "TeleopGym/AssistedContour-v2": (_ASSIST, {}),
    # the assist must infer the human's hidden direction and pace, on a heavy device:
    # the human cannot keep the pace alone, a drive the wrong way fights it (the
    # shipped assist policy's task)
    "TeleopGym/AssistedIntent-v1": (_INTENT, _HEAVY),
}
# earlier versions, registered unchanged: the first release (v0, a fixed start) and
# v1 (the start drawn from the seed), both with the first release's task, and
# AssistedIntent-v0 (the current task on the light device)
LEGACY_ENVIRONMENTS: dict[str, tuple[str, dict]] = {
    "TeleopGym/ContourFollowing-v0": (_CONTOUR_V1, _FIXED_START),
    "TeleopGym/ContourFollowingAssisted-v0": (
        _CONTOUR_V1,
        {"velocity_field": {"gamma": 1.0}, **_FIXED_START},
    ),
    "TeleopGym/ContourFollowingGroove-v0": (
        _CONTOUR_V1,
        {"world": {"type": "groove"}, **_FIXED_START},
    ),
    "TeleopGym/AssistedContour-v0": (_ASSIST_V1, _FIXED_START),
    "TeleopGym/ContourFollowingPaper-v0": (_CONTOUR_V1, _PAPER),
    "TeleopGym/ContourFollowing-v1": (_CONTOUR_V1, {}),
    "TeleopGym/ContourFollowingAssisted-v1": (_CONTOUR_V1, {"velocity_field": {"gamma": 1.0}}),
    "TeleopGym/ContourFollowingGroove-v1": (_CONTOUR_V1, _GROOVE),
    "TeleopGym/AssistedContour-v1": (_ASSIST_V1, {}),
    # the current task on the light device (the MIF default target damping)
    "TeleopGym/AssistedIntent-v0": (_INTENT, {}),
}
ENV_IDS: tuple[str, ...] = tuple(ENVIRONMENTS)  # the current versions
LEGACY_ENV_IDS: tuple[str, ...] = tuple(LEGACY_ENVIRONMENTS)
# The current ids (and v1) end their episodes themselves at config["episode_length"]
# (with a termination_reason); a registered TimeLimit could only disagree with it,
# since Gymnasium hides the limit from the environment. The first release had one.
LEGACY_MAX_EPISODE_STEPS = 1000  # 20 s at the default 20 ms agent period
_TIME_LIMITED = tuple(
    i for i in LEGACY_ENVIRONMENTS if i.endswith("-v0") and not ("Paper" in i or "Intent" in i)
)


def _make_vector_env(env_id: str, num_envs: int = 1, **kwargs):
    """``gym.make_vec(env_id, n, vectorization_mode="vector_entry_point")``: the native
    vector environment (imported only then)."""
    from teleop_gym.envs.vector import TeleopVectorEnv

    return TeleopVectorEnv(env_id, num_envs, **kwargs)


def register_envs() -> None:
    """Register every id of :data:`ENV_IDS` and :data:`LEGACY_ENV_IDS` with Gymnasium;
    calling it again is a no-op."""
    import gymnasium as gym

    for env_id, (entry_point, preset) in {**ENVIRONMENTS, **LEGACY_ENVIRONMENTS}.items():
        if env_id in gym.registry:
            continue
        gym.register(
            id=env_id,
            entry_point=entry_point,
            max_episode_steps=LEGACY_MAX_EPISODE_STEPS if env_id in _TIME_LIMITED else None,
            kwargs={"preset": preset},
            vector_entry_point=(  # a partial, not a closure: a spec must pickle
                functools.partial(_make_vector_env, env_id) if env_id in ENVIRONMENTS else None
            ),
        )


register_envs()
