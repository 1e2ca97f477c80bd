"""Operators: who supplies the hand force F_H on the master, by name.

- ``paper``: the open-loop force ``(-sin t, -cos t)`` of [TMDB] (185);
- ``harmonic``, ``constant``, ``none``: other open-loop forces;
- ``pursuit``: a scripted human that follows the task contour with a reaction
  delay, a neuromuscular lag, tremor and a force limit.
"""

from teleop_gym.operators.base import (
    OPERATORS,
    Operator,
    OperatorView,
    make_operator,
    register_operator,
)
from teleop_gym.operators.paper import ConstantForce, HarmonicForce, NoOperator, PaperOperator
from teleop_gym.operators.scripted import ContourPursuitOperator

__all__ = [
    "OPERATORS",
    "ConstantForce",
    "ContourPursuitOperator",
    "HarmonicForce",
    "NoOperator",
    "Operator",
    "OperatorView",
    "PaperOperator",
    "make_operator",
    "register_operator",
]
