"""Inner controllers: MIF, UMIF ([TMDB]) and SP-SD+ / S-K'01 ([ZAS]), by name."""

from teleop_gym.controllers.base import (
    CONTROLLERS,
    Assist,
    Condition,
    ConditionWarning,
    Controller,
    TargetImpedance,
    make_controller,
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
    "MIFController",
    "SPSDController",
    "TargetImpedance",
    "UMIFController",
    "make_controller",
]
