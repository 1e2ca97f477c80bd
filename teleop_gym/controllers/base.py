"""One controller interface and a registry by name (DESIGN: robosuite's factory).

A controller holds its gains, its target system and its assist, and fills the
parameter and state vectors its kernel reads.  The kernel's signature is the
measurement its paper allows: MIF gets task-space positions, velocities and the
forces; UMIF joint positions and velocities with the model, no forces; SP-SD+
joint positions only (and the measured F_H + F_E for its admittance target).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from teleop_gym.assist import VelocityField
from teleop_gym.controllers.layout import (
    P_DAMPING,
    P_FIELD,
    P_GAMMA,
    P_MASS,
    P_STIFFNESS,
    P_SUBSTEP,
    PARAMETER_SIZE,
    S_TARGET,
    STATE_SIZE,
)


class ConditionWarning(UserWarning):
    """A paper's sufficient condition does not hold for the chosen gains."""


@dataclass(frozen=True)
class Condition:
    """One sufficient condition of a paper, evaluated for a configuration."""

    name: str
    holds: bool
    detail: str
    source: str

    def __str__(self) -> str:
        return f"[{'ok' if self.holds else 'VIOLATED'}] {self.name} ({self.source}): {self.detail}"


@dataclass(frozen=True)
class TargetImpedance:
    """M_T, B_T, K_T of the target system (isotropic) and its RK4 sub-step (SPEC 3)."""

    mass: float = 1.0  # [kg]
    damping: float = 0.0  # [N s/m]
    stiffness: float = 0.0  # [N/m]
    max_substep: float = 1e-4  # [s], SPEC 3a: at most 0.1 ms

    def __post_init__(self):
        _require(self.mass > 0, "target.mass", self.mass, "a positive mass [kg]")
        _require(self.damping >= 0, "target.damping", self.damping, ">= 0 [N s/m]")
        _require(self.stiffness >= 0, "target.stiffness", self.stiffness, ">= 0 [N/m]")
        _require(self.max_substep > 0, "target.max_substep", self.max_substep, "> 0 [s]")


@dataclass(frozen=True)
class Assist:
    """The velocity-field assist: blend gamma in [0, 1] and the field phi (SPEC 3a, 3b)."""

    gamma: float = 1.0
    field: VelocityField = field(default_factory=VelocityField)

    def __post_init__(self):
        _require(0.0 <= self.gamma <= 1.0, "assist.gamma", self.gamma, "a value in [0, 1]")


def _require(ok: bool, name: str, value, allowed: str) -> None:
    if not (ok and np.all(np.isfinite(value))):
        raise ValueError(f"{name} = {value!r} is not allowed: expected {allowed}")


class Controller:
    """Base of the inner controllers; subclasses set the class variables and gains."""

    name: ClassVar[str]
    kind: ClassVar[int]
    measures: ClassVar[tuple[str, ...]]
    default_gains: ClassVar[dict]
    target_dimension: ClassVar[int] = 2

    def __init__(
        self, target: TargetImpedance | None = None, assist: Assist | None = None, **gains
    ):
        unknown = sorted(set(gains) - set(self.default_gains))
        if unknown:
            raise ValueError(
                f"unknown gain(s) {unknown} for controller {self.name!r}; "
                f"allowed: {sorted(self.default_gains)}"
            )
        self.gains = {**self.default_gains, **gains}
        self.target = target or TargetImpedance()
        self.assist = assist or Assist()
        self.validate()

    # -- subclasses -----------------------------------------------------------------
    def validate(self) -> None:
        """Raise ValueError naming a bad gain."""

    def fill_parameters(self, params: np.ndarray) -> None:
        """Write the controller-specific entries of the parameter vector."""

    def conditions(self, arms=()) -> list[Condition]:
        """The paper's sufficient conditions for these gains (and the plant's arms)."""
        return []

    # -- shared -----------------------------------------------------------------
    @property
    def force_scaling(self) -> float:
        """M_T when the plant receives the paper's scaled forces (UMIF only), else 0."""
        return 0.0

    def parameter_vector(self) -> np.ndarray:
        params = np.zeros(PARAMETER_SIZE)
        params[P_GAMMA] = self.assist.gamma
        params[P_MASS] = self.target.mass
        params[P_DAMPING] = self.target.damping
        params[P_STIFFNESS] = self.target.stiffness
        params[P_SUBSTEP] = self.target.max_substep
        params[P_FIELD : P_FIELD + 10] = self.assist.field.vector
        self.fill_parameters(params)
        return params

    def initial_state(self, xi0, eta0) -> np.ndarray:
        """Controller state at t0: target (xi_d, eta_d, lam_d = xi_d), integrals zero."""
        n = self.target_dimension
        state = np.zeros(STATE_SIZE)
        xi = np.zeros(n)
        eta = np.zeros(n)
        xi[0:2] = xi0
        eta[0:2] = eta0
        state[S_TARGET : S_TARGET + n] = xi
        state[S_TARGET + n : S_TARGET + 2 * n] = eta
        state[S_TARGET + 2 * n : S_TARGET + 3 * n] = xi  # lam_d(0) = xi_d(0), (23)
        return state

    def warn_conditions(self, arms=()) -> list[Condition]:
        """Evaluate the conditions and warn (ConditionWarning) for each that fails."""
        found = self.conditions(arms)
        for condition in found:
            if not condition.holds:
                warnings.warn(str(condition), ConditionWarning, stacklevel=3)
        return found


CONTROLLERS: dict[str, type[Controller]] = {}


def register(cls: type[Controller]) -> type[Controller]:
    CONTROLLERS[cls.name] = cls
    return cls


def make_controller(name: str, **kwargs) -> Controller:
    """Controller by name: ``make_controller("mif", ks=100)``; unknown names are listed."""
    if name not in CONTROLLERS:
        raise ValueError(f"unknown controller {name!r}; known controllers: {sorted(CONTROLLERS)}")
    return CONTROLLERS[name](**kwargs)


def positive_gains(controller: Controller, names) -> None:
    for key in names:
        value = controller.gains[key]
        _require(
            np.all(np.asarray(value, dtype=float) > 0),
            f"gains.{controller.name}.{key}",
            value,
            "positive values",
        )
