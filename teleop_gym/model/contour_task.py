"""The contour-following task: contour, direction, pace, and progress along it."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from teleop_gym.model.contours import Contour, closest_point, contour_features


@dataclass
class ContourTask:
    """Trace ``contour`` in ``direction`` (+1 counter-clockwise) at ``pace`` [m/s]."""

    contour: Contour
    direction: float = 1.0
    pace: float = 0.25  # [m/s]

    def __post_init__(self):
        self.vector = self.contour.vector  # the kernels' contour vector, built once

    def perimeter(self) -> float:
        points = self.contour.points(2000)
        return float(np.sum(np.linalg.norm(np.diff(points, axis=0), axis=1)))

    def features(self, p: np.ndarray) -> tuple[float, np.ndarray, float]:
        """(signed distance [m], unit tangent, phase [rad]) at p."""
        return contour_features(self.vector, np.asarray(p, float), self.direction)

    def arc_progress(self, p_before: np.ndarray, p_after: np.ndarray) -> float:
        """Arc length [m] gained along the task direction between two positions:
        the tangent-projected displacement of their closest contour points."""
        a = closest_point(self.vector, np.asarray(p_before, float))
        b = closest_point(self.vector, np.asarray(p_after, float))
        _, tangent, _ = contour_features(self.vector, 0.5 * (a + b), self.direction)
        return float(tangent @ (b - a))
