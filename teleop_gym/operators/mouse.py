"""A person at the mouse: the cursor pulls the master's handle through a spring.

While the person holds the handle (``teleop-gym play``: the left button pressed over
the master panel of the pygame window, see :mod:`teleop_gym.envs.render`), the cursor's
position is the aim of an impedance
``F_H = stiffness (cursor - xm) - damping xm'``, limited to ``max_force``, which
acts on the master inside every RK4 stage; ``pointer`` returning None (let go)
rests the hand. ``teleop-gym play`` opens the window;
tests drive it headless with posted pygame events.
"""

from __future__ import annotations

import numpy as np

from teleop_gym.model.plant import H_AIM, H_DAMPING, H_LIMIT, H_STIFFNESS, HAND_SIZE
from teleop_gym.operators.base import Operator, OperatorView, register_operator


@register_operator
class MouseOperator(Operator):
    """The cursor as the aim of a spring on the master (positions from ``pointer``)."""

    name = "mouse"

    def __init__(self, stiffness: float = 150.0, damping: float = 15.0, max_force: float = 10.0):
        for key, value in (("stiffness", stiffness), ("max_force", max_force)):
            if not value > 0:
                raise ValueError(f"operator.mouse.{key} = {value!r}: expected > 0")
        if not damping >= 0:
            raise ValueError(f"operator.mouse.damping = {damping!r}: expected >= 0 [N s/m]")
        self.stiffness, self.damping, self.max_force = stiffness, damping, max_force
        self.pointer = None  # a callable () -> cursor [m] or None (set by teleop-gym play)

    def reset(self, rng, task) -> None:
        super().reset(rng, task)
        self.cursor = None

    def hand_vector(self, view: OperatorView) -> np.ndarray:
        if self.pointer is not None:  # None: the person lets go of the handle
            cursor = self.pointer()
            self.cursor = None if cursor is None else np.asarray(cursor, dtype=np.float64)
        vector = np.zeros(HAND_SIZE)
        if self.cursor is None:  # not held: the hand rests
            return vector
        vector[H_STIFFNESS], vector[H_DAMPING] = self.stiffness, self.damping
        vector[H_AIM : H_AIM + 2] = self.cursor
        vector[H_LIMIT] = self.max_force
        return vector
