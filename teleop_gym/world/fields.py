"""Static force fields: free space and the paper's spring field [TMDB] (185)."""

from __future__ import annotations

import numpy as np

from teleop_gym.world.base import World

PAPER_SPRING_STIFFNESS = 0.3  # [N/m] of (185)
PAPER_SPRING_DAMPING = 0.18  # [N s/m] of (185)


class FreeSpace(World):
    """F_E = 0."""

    name = "free"

    def force_law(self) -> np.ndarray:
        return np.zeros(4)


class SpringField(World):
    """F_E = -stiffness xs - damping xs' about the base; (185) is 0.3 N/m, 0.18 N s/m."""

    name = "paper_spring"

    def __init__(
        self, stiffness: float = PAPER_SPRING_STIFFNESS, damping: float = PAPER_SPRING_DAMPING
    ):
        if not (np.isfinite(stiffness) and stiffness >= 0):
            raise ValueError(f"world.stiffness = {stiffness!r}: expected >= 0 [N/m]")
        if not (np.isfinite(damping) and damping >= 0):
            raise ValueError(f"world.damping = {damping!r}: expected >= 0 [N s/m]")
        self.vector = np.array([stiffness, damping, 0.0, 0.0])

    def force_law(self) -> np.ndarray:
        return self.vector
