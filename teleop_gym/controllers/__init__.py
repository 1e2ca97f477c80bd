"""Inner controllers: MIF, UMIF ([TMDB]) and SP-SD+ / S-K'01 ([ZAS]), by name.

The registry fills as the controller modules are imported: a new controller is
one module and one import line below (docs/extending.md).

May import: core, model.
"""

from teleop_gym.controllers.base import (
    CONTROLLERS,
    Assist,
    Condition,
    ConditionWarning,
    Controller,
    FieldAssist,
    SamplingWarning,
    TargetImpedance,
    TargetSystem,
    make_controller,
    register,
)
from teleop_gym.controllers.mif import MIFController
from teleop_gym.controllers.spsd import SPSDController
from teleop_gym.controllers.umif import UMIFController

__all__ = [
    "CONTROLLERS",
    "Assist",
    "Condition",
    "ConditionWarning",
    "Controller",
    "FieldAssist",
    "MIFController",
    "SPSDController",
    "SamplingWarning",
    "TargetImpedance",
    "TargetSystem",
    "UMIFController",
    "make_controller",
    "register",
]
