"""One controller interface and a registry by name (as robosuite's controller factory).

A controller holds its gains, its target system and its velocity-field assist,
and fills the parameter and state vectors its kernel reads.  It owns everything
the rest of the suite needs to know about it: its compiled loop (its tick in
:func:`teleop_gym.model.loop.make_loop`), its extra log signals, its default target
damping, which forces it observes, and its run metrics.  Nothing outside this
package branches on a controller's name; docs/extending.md shows how to add one.

The paper kernel's signature is the measurement its paper allows: MIF gets
task-space positions, velocities and the forces; UMIF joint positions and
velocities with the model, no forces; SP-SD+ joint positions only (and the
measured F_H + F_E for its admittance target).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from teleop_gym.controllers.layout import (
    P_DAMPING,
    P_FIELD,
    P_GAMMA,
    P_MASS,
    P_STIFFNESS,
    P_SUBSTEP,
    P_TARGET_FORCE,
    PARAMETER_SIZE,
    S_ELBOW_MASTER,
    S_ELBOW_SLAVE,
    S_TARGET,
    STATE_SIZE,
)
from teleop_gym.model.velocity_field import (
    C_O,
    DIRECTION,
    FIELD_SIZE,
    K_O,
    VelocityField,
    field_velocity_rows,
    velocity_field,
)


class ConditionWarning(UserWarning):
    """A paper's sufficient condition does not hold for the chosen gains."""


class SamplingWarning(ConditionWarning):
    """The control period is longer than the one at which the sampled loop was stable."""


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
class TargetSystem:
    """M_T, B_T, K_T of the impedance target system (isotropic) and its RK4 sub-step
    (docs/model.md section 3)."""

    mass: float = 1.0  # [kg]
    damping: float = 0.0  # [N s/m]
    stiffness: float = 0.0  # [N/m]
    max_substep: float = 1e-4  # [s], docs/model.md 3a: at most 0.1 ms

    def __post_init__(self):
        _require(self.mass > 0, "target_system.mass", self.mass, "a positive mass [kg]")
        _require(self.damping >= 0, "target_system.damping", self.damping, ">= 0 [N s/m]")
        _require(self.stiffness >= 0, "target_system.stiffness", self.stiffness, ">= 0 [N/m]")
        _require(self.max_substep > 0, "target_system.max_substep", self.max_substep, "> 0 [s]")


TargetImpedance = TargetSystem  # the name before 0.2


@dataclass(frozen=True)
class FieldAssist:
    """The velocity-field assist: the field phi and its blend gamma in [0, 1]
    (docs/model.md sections 3a, 3b)."""

    gamma: float = 1.0
    field: VelocityField = field(default_factory=VelocityField)

    def __post_init__(self):
        _require(0.0 <= self.gamma <= 1.0, "velocity_field.gamma", self.gamma, "a value in [0, 1]")


Assist = FieldAssist  # the name before 0.2


def _require(ok: bool, name: str, value, allowed: str) -> None:
    if not (ok and np.all(np.isfinite(value))):
        raise ValueError(f"{name} = {value!r} is not allowed: expected {allowed}")


class Controller:
    """Base of the inner controllers; subclasses set the class variables and gains."""

    name: ClassVar[str]
    measures: ClassVar[tuple[str, ...]]
    default_gains: ClassVar[dict]
    # the compiled loop with this controller's tick bound (teleop_gym.model.loop.make_loop)
    loop: ClassVar
    # extra signals the tick writes after the base log columns (at most loop.MAX_EXTRA)
    log_signals: ClassVar[tuple[str, ...]] = ()
    # [N s/m] B_T the environments use unless the config sets target_system.damping
    default_target_damping: ClassVar[float] = 0.0
    # [s] the longest tick at which the default gains' sampled loop was measured stable
    # (ContourFollowing, 150 steps of random hand forces up to 3 N); longer ticks warn
    max_stable_tick: ClassVar[float] = 2.5e-3
    target_dimension: ClassVar[int] = 2
    # what the two sites exchange over a channel (docs/model.md 10): motion-force (the
    # slave follows the master's motion, the master feels the measured F_E: waves and
    # the channel's own two-port apply), position-position or force-force
    channel_exchange: ClassVar[str] = "position-position"
    # the slave site has no F_E sensor: it sends its controller's estimate (UMIF per arm)
    estimates_environment_force: ClassVar[bool] = False

    def __init__(
        self,
        target: TargetSystem | None = None,
        field_assist: FieldAssist | None = None,
        **gains,
    ):
        unknown = sorted(set(gains) - set(self.default_gains))
        if unknown:
            raise ValueError(
                f"unknown gain(s) {unknown} for controller {self.name!r}; "
                f"allowed: {sorted(self.default_gains)}"
            )
        self.gains = {**self.default_gains, **gains}
        self.target = target or TargetSystem()
        self.field_assist = field_assist or FieldAssist()
        self.validate()

    # -- subclasses -----------------------------------------------------------------
    def validate(self) -> None:
        """Raise ValueError naming a bad gain."""

    def fill_parameters(self, params: np.ndarray) -> None:
        """Write the controller-specific entries of the parameter vector."""

    def conditions(self, arms=()) -> list[Condition]:
        """The paper's sufficient conditions for these gains (and the plant's arms)."""
        return []

    def sampled_limits(self, dt_control: float, arms=(), joints=None) -> list[tuple]:
        """The gains' ranges that the sampled loop needs, as ``(key, value, limit,
        why)`` with ``value < limit`` required (docs/configuration.md, "Ranges that
        run"); ``joints`` the start's 8 joint coordinates. Broken, the episode cannot
        get past its first steps."""
        return []

    def warn_sampling(self, dt_control: float) -> bool:
        """Warn (SamplingWarning) where ``dt_control`` exceeds :attr:`max_stable_tick`."""
        if dt_control <= self.max_stable_tick:
            return False
        warnings.warn(
            f"dt_control = {dt_control:g} s is longer than the longest tick at which the "
            f"{self.name} loop was found stable with its default gains "
            f"({self.max_stable_tick:g} s, docs/model.md 7): expect a runaway",
            SamplingWarning,
            stacklevel=4,
        )
        return True

    def arm_friction(self) -> tuple[float, float] | None:
        """Viscous joint friction [N m s] this controller needs the arms to have, or None."""
        return None

    def observed_forces(self, row: np.ndarray, column: dict) -> tuple[np.ndarray, np.ndarray]:
        """(F_H, F_E) as the controller knows them at a log row: measured by default."""
        return row[[column["FH_x"], column["FH_y"]]], row[[column["FE_x"], column["FE_y"]]]

    def observed_hand_rows(self, rows: np.ndarray, column: dict) -> np.ndarray:
        """F_H of :meth:`observed_forces` at N log rows (N, 2), element by element."""
        return rows[:, [column["FH_x"], column["FH_y"]]]

    def observed_force_columns(self, column: dict) -> tuple[list[int], float]:
        """(columns, sign): F_E as :meth:`observed_forces` gives it is ``sign`` times
        the log row's ``columns`` (for the compiled task step)."""
        return [column["FE_x"], column["FE_y"]], 1.0

    @classmethod
    def run_metrics(cls, result) -> dict:
        """Controller-specific metrics of a logged run
        (:class:`teleop_gym.simulation.sim.RunResult`)."""
        return {}

    # -- shared -----------------------------------------------------------------
    @property
    def force_scaling(self) -> float:
        """M_T when the plant receives the paper's scaled forces (UMIF only), else 0."""
        return 0.0

    def parameter_vector(self) -> np.ndarray:
        params = np.zeros(PARAMETER_SIZE)
        params[P_GAMMA] = self.field_assist.gamma
        params[P_MASS] = self.target.mass
        params[P_DAMPING] = self.target.damping
        params[P_STIFFNESS] = self.target.stiffness
        params[P_SUBSTEP] = self.target.max_substep
        params[P_FIELD : P_FIELD + FIELD_SIZE] = self.field_assist.field.vector
        self.fill_parameters(params)
        return params

    @staticmethod
    def set_gamma(params: np.ndarray, gamma: float) -> None:
        """Blend the velocity field with ``gamma`` in [0, 1] from the next tick on."""
        params[P_GAMMA] = gamma

    def set_field_gains(self, params: np.ndarray, normal: float, tangential: float) -> None:
        """Scale the field's parts from the next tick on: ``normal`` in [0, 1] on its
        pull onto the contour (k_o), ``tangential`` in [-1, 1] on its drive along it
        (c_o, the sign reversing the sense); gamma = 1 unless both are zero."""
        field = self.field_assist.field
        params[P_FIELD + K_O] = field.k_o * normal
        params[P_FIELD + C_O] = field.c_o * abs(tangential)
        params[P_FIELD + DIRECTION] = field.direction * (-1.0 if tangential < 0 else 1.0)
        params[P_GAMMA] = 1.0 if (normal != 0.0 or tangential != 0.0) else 0.0

    def set_field_gains_rows(self, params: np.ndarray, normal, tangential) -> None:
        """:meth:`set_field_gains` for N parameter vectors (rows of ``params``) with N
        gains each, element by element (the vector environment's assist step)."""
        field = self.field_assist.field
        params[:, P_FIELD + K_O] = field.k_o * normal
        params[:, P_FIELD + C_O] = field.c_o * np.abs(tangential)
        params[:, P_FIELD + DIRECTION] = field.direction * np.where(tangential < 0, -1.0, 1.0)
        params[:, P_GAMMA] = np.where((normal != 0.0) | (tangential != 0.0), 1.0, 0.0)

    @staticmethod
    def set_target_force_rows(params: np.ndarray, forces: np.ndarray) -> None:
        """:meth:`set_target_force` for N parameter vectors, ``forces`` (N, 2)."""
        params[:, P_TARGET_FORCE : P_TARGET_FORCE + 2] = forces

    @staticmethod
    def field_velocity_rows(params: np.ndarray, points: np.ndarray) -> np.ndarray:
        """:meth:`field_velocity` for N parameter vectors at N points (N, 2)."""
        out = np.empty((len(params), 2))
        field_velocity_rows(
            params[:, P_FIELD : P_FIELD + FIELD_SIZE], params[:, P_GAMMA], points, out
        )
        return out

    @staticmethod
    def field_velocity(params: np.ndarray, p) -> np.ndarray:
        """gamma phi(p) [m/s] with the field vector and gamma of ``params``."""
        if params[P_GAMMA] == 0.0:
            return np.zeros(2)
        field = params[P_FIELD : P_FIELD + FIELD_SIZE]
        return params[P_GAMMA] * velocity_field(field, np.asarray(p, dtype=np.float64))

    @staticmethod
    def gamma(params: np.ndarray) -> float:
        return float(params[P_GAMMA])

    @staticmethod
    def set_target_force(params: np.ndarray, force) -> None:
        """An additive force [N] on the target system's input from the next tick on."""
        params[P_TARGET_FORCE : P_TARGET_FORCE + 2] = force

    @staticmethod
    def target_position(state: np.ndarray) -> np.ndarray:
        """xi_d (the master part) [m] of a controller state."""
        return state[S_TARGET : S_TARGET + 2].copy()

    def initial_state(self, xi0, eta0, joints=None) -> np.ndarray:
        """Controller state at t0: target (xi_d, eta_d, lam_d = xi_d), integrals zero;
        with the plant's ``joints`` y, each arm's elbow branch is kept."""
        n = self.target_dimension
        state = np.zeros(STATE_SIZE)
        xi = np.zeros(n)
        eta = np.zeros(n)
        xi[0:2] = xi0
        eta[0:2] = eta0
        state[S_TARGET : S_TARGET + n] = xi
        state[S_TARGET + n : S_TARGET + 2 * n] = eta
        state[S_TARGET + 2 * n : S_TARGET + 3 * n] = xi  # lam_d(0) = xi_d(0), (23)
        if joints is not None:
            state[S_ELBOW_MASTER] = 1.0 if np.sin(joints[1]) >= 0 else -1.0
            state[S_ELBOW_SLAVE] = 1.0 if np.sin(joints[5]) >= 0 else -1.0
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
