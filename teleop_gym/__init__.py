"""teleop_gym: Gymnasium environments for haptic and teleoperation research.

``import teleop_gym`` registers the environments (idempotently) under the
``TeleopGym/`` namespace; :data:`ENV_IDS` lists them.  Heavy libraries (torch,
stable-baselines3, pygame, matplotlib) are imported only where they are used.
"""

from __future__ import annotations

__version__ = "0.1.0"

_CONTOUR = "teleop_gym.envs:ContourFollowingEnv"
_ASSIST = "teleop_gym.envs:AssistedContourEnv"

# id -> (entry point, preset merged under the user's config)
ENVIRONMENTS: dict[str, tuple[str, dict]] = {
    # the agent is the operator: no assist, free space
    "TeleopGym/ContourFollowing-v0": (_CONTOUR, {}),
    # the operator with the velocity-field assist on (gamma = 1)
    "TeleopGym/ContourFollowingAssisted-v0": (_CONTOUR, {"velocity_field": {"gamma": 1.0}}),
    # the paper's setting of [TMDB] appendix I: MIF, spring field (185), assist on,
    # target M_T = 1 kg, B_T = K_T = 0
    "TeleopGym/ContourFollowingPaper-v0": (
        _CONTOUR,
        {
            "controller": "mif",
            "velocity_field": {"gamma": 1.0},
            "world": {"type": "paper_spring"},
            "target_system": {"mass": 1.0, "damping": 0.0, "stiffness": 0.0},
        },
    ),
    # physical guidance: a pymunk groove along the contour, no assist
    "TeleopGym/ContourFollowingGroove-v0": (_CONTOUR, {"world": {"type": "groove"}}),
    # the agent is the assist; a scripted human operator holds the master
    "TeleopGym/AssistedContour-v0": (_ASSIST, {}),
}
ENV_IDS: tuple[str, ...] = tuple(ENVIRONMENTS)
MAX_EPISODE_STEPS = 1000  # 20 s at the default 20 ms agent period


def register_envs() -> None:
    """Register every id of :data:`ENV_IDS` with Gymnasium; calling it again is a no-op."""
    import gymnasium as gym

    for env_id, (entry_point, preset) in ENVIRONMENTS.items():
        if env_id in gym.registry:
            continue
        gym.register(
            id=env_id,
            entry_point=entry_point,
            max_episode_steps=MAX_EPISODE_STEPS,
            kwargs={"preset": preset},
        )


register_envs()
