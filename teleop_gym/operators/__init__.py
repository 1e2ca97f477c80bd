"""Operators: who supplies the hand force F_H on the master, by name.

- ``paper``: the open-loop force ``(-sin t, -cos t)`` of [TMDB] (185);
- ``harmonic``, ``constant``, ``none``: other open-loop forces;
- ``human``: the scripted human model with an intent (docs/operators.md), and its
  presets in configs/operators/;
- ``pursuit``: the first, simpler scripted human (a PD pursuit of the contour);
- ``policy``: a trained stable-baselines3 operator, from a path;
- ``mouse``: a person at the mouse in the pygame window;
- pilots (``operator.pilot``): ``laggy`` and ``noisy`` wrappers on any of them.

May import: core, model.
"""

from teleop_gym.operators.base import (
    OPERATORS,
    Operator,
    OperatorView,
    make_operator,
    register_operator,
)
from teleop_gym.operators.drive import OperatorPolicy
from teleop_gym.operators.human import HumanOperator
from teleop_gym.operators.mouse import MouseOperator
from teleop_gym.operators.paper import ConstantForce, HarmonicForce, NoOperator, PaperOperator
from teleop_gym.operators.pilots import PILOT_DEFAULTS, LaggyPilot, NoisyPilot, wrap_pilot
from teleop_gym.operators.policy import PolicyOperator
from teleop_gym.operators.scripted import ContourPursuitOperator

__all__ = [
    "OPERATORS",
    "ConstantForce",
    "ContourPursuitOperator",
    "HumanOperator",
    "LaggyPilot",
    "MouseOperator",
    "NoisyPilot",
    "OperatorPolicy",
    "PILOT_DEFAULTS",
    "PolicyOperator",
    "wrap_pilot",
    "HarmonicForce",
    "NoOperator",
    "Operator",
    "OperatorView",
    "PaperOperator",
    "make_operator",
    "register_operator",
]
