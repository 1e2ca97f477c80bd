"""The open-loop hand force of the paper runs, [TMDB] (185)."""

from __future__ import annotations

import numpy as np

from teleop_gym.operators.base import Operator, OperatorView, register_operator


@register_operator
class PaperOperator(Operator):
    """``F_H(t) = amplitude (-sin(omega t), -cos(omega t))`` [N], sampled per agent step."""

    name = "paper"

    def __init__(self, amplitude: float = 1.0, omega: float = 1.0):
        self.amplitude, self.omega = float(amplitude), float(omega)

    def force(self, view: OperatorView) -> np.ndarray:
        w = self.omega * view.t
        return self.amplitude * np.array([-np.sin(w), -np.cos(w)])
