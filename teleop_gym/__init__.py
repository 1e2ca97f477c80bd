"""teleop_gym: Gymnasium environments for haptic and teleoperation research.

``import teleop_gym`` registers the environments (idempotently) under the
``TeleopGym/`` namespace; :data:`ENV_IDS` lists them.  Heavy libraries (torch,
stable-baselines3, pygame, matplotlib) are imported only where they are used.
"""

from __future__ import annotations

__version__ = "0.1.0"

_CONTOUR = "teleop_gym.envs:ContourFollowingEnv"
_ASSIST = "teleop_gym.envs:AssistedContourEnv"

_FIXED_START = {"randomize": {"enabled": False}}
_PAPER = {
    "controller": "mif",
    "velocity_field": {"gamma": 1.0},
    "world": {"type": "paper_spring"},
    "target_system": {"mass": 1.0, "damping": 0.0, "stiffness": 0.0},
    **_FIXED_START,
}
_GROOVE = {"world": {"type": "groove"}, "randomize": {"offset": 0.005}}  # inside the clearance

# id -> (entry point, preset merged under the user's config). The learning ids draw
# their start from the seed (v1); the paper's setting keeps the paper's start.
ENVIRONMENTS: dict[str, tuple[str, dict]] = {
    # the agent is the operator: no assist, free space
    "TeleopGym/ContourFollowing-v1": (_CONTOUR, {}),
    # the operator with the velocity-field assist on (gamma = 1)
    "TeleopGym/ContourFollowingAssisted-v1": (_CONTOUR, {"velocity_field": {"gamma": 1.0}}),
    # the paper's setting of [TMDB] appendix I: MIF, spring field (185), assist on,
    # target M_T = 1 kg, B_T = K_T = 0, the start fixed
    "TeleopGym/ContourFollowingPaper-v0": (_CONTOUR, _PAPER),
    # physical guidance: a pymunk groove along the contour, no assist
    "TeleopGym/ContourFollowingGroove-v1": (_CONTOUR, _GROOVE),
    # the agent is the assistant; a scripted human operator holds the master
    "TeleopGym/AssistedContour-v1": (_ASSIST, {}),
}
# the first release: the same environments with a fixed start (the seed drew nothing)
LEGACY_ENVIRONMENTS: dict[str, tuple[str, dict]] = {
    "TeleopGym/ContourFollowing-v0": (_CONTOUR, _FIXED_START),
    "TeleopGym/ContourFollowingAssisted-v0": (
        _CONTOUR,
        {"velocity_field": {"gamma": 1.0}, **_FIXED_START},
    ),
    "TeleopGym/ContourFollowingGroove-v0": (
        _CONTOUR,
        {"world": {"type": "groove"}, **_FIXED_START},
    ),
    "TeleopGym/AssistedContour-v0": (_ASSIST, _FIXED_START),
}
ENV_IDS: tuple[str, ...] = tuple(ENVIRONMENTS)  # the current versions
LEGACY_ENV_IDS: tuple[str, ...] = tuple(LEGACY_ENVIRONMENTS)
# The current ids end their episodes themselves at config["episode_length"] (with a
# termination_reason); a registered TimeLimit could only disagree with it, since
# Gymnasium hides the limit from the environment. The first release had one.
LEGACY_MAX_EPISODE_STEPS = 1000  # 20 s at the default 20 ms agent period


def register_envs() -> None:
    """Register every id of :data:`ENV_IDS` and :data:`LEGACY_ENV_IDS` with Gymnasium;
    calling it again is a no-op."""
    import gymnasium as gym

    for env_id, (entry_point, preset) in {**ENVIRONMENTS, **LEGACY_ENVIRONMENTS}.items():
        if env_id in gym.registry:
            continue
        legacy = env_id in LEGACY_ENVIRONMENTS
        gym.register(
            id=env_id,
            entry_point=entry_point,
            max_episode_steps=LEGACY_MAX_EPISODE_STEPS if legacy else None,
            kwargs={"preset": preset},
        )


register_envs()
