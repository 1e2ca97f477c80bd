"""Operators: who supplies the hand force F_H on the master (DESIGN: robosuite's Device).

- :class:`PaperOperator`, the open-loop force ``(-sin t, -cos t)`` of [TMDB] (185);
- :class:`ContourPursuitOperator`, a scripted human that follows the task contour
  with a reaction delay, a neuromuscular lag, tremor and a force limit.
"""

from teleop_gym.operators.base import OPERATORS, Operator, OperatorView, make_operator
from teleop_gym.operators.paper import PaperOperator
from teleop_gym.operators.scripted import ContourPursuitOperator

__all__ = [
    "OPERATORS",
    "ContourPursuitOperator",
    "Operator",
    "OperatorView",
    "PaperOperator",
    "make_operator",
]
