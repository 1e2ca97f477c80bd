"""UMIF: exact model, unmeasured forces [TMDB] section 4 (docs/model.md 5, 5a).

Measurement: joint positions and velocities of both arms (task-space positions
and velocities follow from them and the model); no force reaches the kernel.

    x    = (xm, xm - xs + xi2),   e1 = xi_d - x                        (40), (41)
    e2   = Mbar (e1' + alpha e1)                                       (44)
    Fhat = -(ks + 1)[e2(t) - e2(t0) + Int e2] - (beta1 + beta2) Int sgn(e2)   (61)
    Tbar1 = Mbar' e1' + alpha Mbar' e1 + alpha Mbar e1'                (57)
    Tbar  = Tbar1 + Mbar (xi_d'' - (0, xi2'')) + Nbar - Fhat           (54), docs/model.md 5a

so that ``e2' = Fhat - Fbar``: the observer output Fhat converges to Fbar.
With the paper target (3c), (49)-(50), ``xi_d'' - (0, xi2'') = (xi1'', 0)`` and
the law is (54) term by term; with force reflection (5a) the master's target is
driven by ``Fhat_top`` (the estimated F_H + F_E) and ``xi2 = 0``.
"""

from __future__ import annotations

import warnings

import numpy as np

from teleop_gym._jit import kernel
from teleop_gym.arms import forward_kinematics, jacobian
from teleop_gym.controllers.layout import (
    P_ALPHA1,
    P_BETA,
    P_DAMPING,
    P_FIELD,
    P_GAMMA,
    P_KS,
    P_MASS,
    P_PROPAGATOR,
    P_STIFFNESS,
    P_SUBSTEP,
    P_TARGET_FORCE,
    P_TARGET_INPUT,
    S_FHAT,
    S_TARGET,
    TARGET_COUPLED,
)
from teleop_gym.controllers.rise import (
    coordination_errors,
    rise_term,
    write_coordination_output,
)
from teleop_gym.linalg import matvec
from teleop_gym.loop import O_EXTRA, joint_torques_from_task_forces, make_loop, measured
from teleop_gym.plant import coupled_inverse_apply, coupled_model
from teleop_gym.target import (
    PROPAGATOR_SIZE,
    TARGET_WORK_SIZE,
    advance_target_into,
    target_velocity_acceleration,
)


@kernel
def umif_control(params, state, arm_master, arm_slave, qm, qm_dot, qs, qs_dot, dt, out):
    """One UMIF tick: writes T1, T2 and Fhat, and advances the target."""
    field = params[P_FIELD : P_FIELD + 10]
    gamma, mass = params[P_GAMMA], params[P_MASS]
    damping, stiffness = params[P_DAMPING], params[P_STIFFNESS]
    coupled_target = params[P_TARGET_INPUT] == TARGET_COUPLED
    n = 4 if coupled_target else 2
    target = state[S_TARGET : S_TARGET + 3 * n]

    xm = forward_kinematics(arm_master, qm)
    xs = forward_kinematics(arm_slave, qs)
    xm_dot = matvec(jacobian(arm_master, qm), qm_dot)
    xs_dot = matvec(jacobian(arm_slave, qs), qs_dot)
    mbar, mbar_dot, nbar = coupled_model(arm_master, arm_slave, qm, qm_dot, qs, qs_dot)

    zero_accel = np.zeros(n)
    xi_dot, _ = target_velocity_acceleration(
        target, n, zero_accel, gamma, mass, damping, stiffness, field
    )
    e1, e1_dot = coordination_errors(target, xi_dot, xm, xm_dot, xs, xs_dot)
    alpha = params[P_ALPHA1]
    e2 = matvec(mbar, e1_dot + alpha * e1)
    fhat = -rise_term(state, e2, params[P_KS] + 1.0, 1.0, params[P_BETA], dt)

    if coupled_target:  # (49): M_T eta' + ... = M_T Mbar^-1 Fhat
        accel = coupled_inverse_apply(mbar, fhat)
    else:  # docs/model.md 5a: the master's target feels the estimated F_H + F_E
        accel = fhat[0:2] / mass
    for i in range(2):  # an assist's additive force on the target (zero in the papers)
        accel[i] += params[P_TARGET_FORCE + i] / mass
    _, xi_ddot = target_velocity_acceleration(
        target, n, accel, gamma, mass, damping, stiffness, field
    )
    reference = np.zeros(4)  # xi_d'' - (0, xi2'')
    reference[0:2] = xi_ddot[0:2]
    tbar1 = matvec(mbar_dot, e1_dot) + alpha * matvec(mbar_dot, e1) + alpha * matvec(mbar, e1_dot)
    tbar = tbar1 + matvec(mbar, reference) + nbar - fhat
    write_coordination_output(out, tbar, target, xi_dot, e1)
    for i in range(4):
        out[O_EXTRA + i] = fhat[i]  # log_signals: Fhat_1..Fhat_4
        state[S_FHAT + i] = fhat[i]
    advance_target_into(
        target,
        n,
        accel,
        gamma,
        mass,
        damping,
        stiffness,
        field,
        dt,
        params[P_SUBSTEP],
        np.empty(TARGET_WORK_SIZE),
        params[P_PROPAGATOR : P_PROPAGATOR + PROPAGATOR_SIZE],
    )


@kernel
def umif_tick(params, state, arm_master, arm_slave, y, meas, dt, out):
    """The loop's tick (teleop_gym.loop): UMIF measures joint positions and velocities."""
    _, _, _, _, jm, js, _, _ = measured(meas)
    umif_control(params, state, arm_master, arm_slave, y[0:2], y[2:4], y[4:6], y[6:8], dt, out)
    joint_torques_from_task_forces(out, jm, js)


umif_loop = make_loop(umif_tick, "umif_loop")  # the loop with this tick


# -- the Python side -------------------------------------------------------------------
from teleop_gym.controllers.base import Controller, positive_gains, register  # noqa: E402
from teleop_gym.controllers.layout import TARGET_ESTIMATED_FORCES  # noqa: E402

TARGET_INPUTS = {"coupled": TARGET_COUPLED, "estimated_forces": TARGET_ESTIMATED_FORCES}


@register
class UMIFController(Controller):
    """UMIF (54), (57), (61). Gains: ks, beta, alpha; ``target_input`` is ``coupled``
    (the paper's 2n-dimensional target (48)-(50); the old value ``paper`` is a
    deprecated alias) or ``estimated_forces`` (docs/model.md section 5a); ``paper_force_scaling``
    makes the plant receive (190)'s scaled forces."""

    name = "umif"
    loop = staticmethod(umif_loop)
    log_signals = ("Fhat_1", "Fhat_2", "Fhat_3", "Fhat_4")  # the observer output (61) [N]
    max_stable_tick = 1e-2  # [s] measured: at 20 ms the slave left the contour
    default_target_damping = 2.0  # [N s/m] the aligned start of docs/model.md section 5a
    measures = ("qm", "qm_dot", "qs", "qs_dot", "model")
    default_gains = {
        "ks": 100.0,
        "beta": 100.0,
        "alpha": 1.0,
        "target_input": "coupled",
        "paper_force_scaling": False,
    }

    @property
    def target_dimension(self) -> int:
        return 4 if self.gains["target_input"] == "coupled" else 2

    def validate(self) -> None:
        positive_gains(self, ("ks", "beta", "alpha"))
        if self.gains["target_input"] == "paper":
            warnings.warn(
                "gains.umif.target_input = 'paper' is deprecated: use 'coupled'",
                DeprecationWarning,
                stacklevel=4,
            )
            self.gains["target_input"] = "coupled"
        if self.gains["target_input"] not in TARGET_INPUTS:
            raise ValueError(
                f"gains.umif.target_input = {self.gains['target_input']!r}; "
                f"allowed: {sorted(TARGET_INPUTS)}"
            )
        if not isinstance(self.gains["paper_force_scaling"], bool):
            raise ValueError(
                "gains.umif.paper_force_scaling must be true or false, got "
                f"{self.gains['paper_force_scaling']!r}"
            )

    @property
    def force_scaling(self) -> float:
        return self.target.mass if self.gains["paper_force_scaling"] else 0.0

    def fill_parameters(self, params):
        params[P_KS] = self.gains["ks"]
        params[P_BETA] = self.gains["beta"]
        params[P_ALPHA1] = self.gains["alpha"]
        params[P_TARGET_INPUT] = TARGET_INPUTS[self.gains["target_input"]]

    def observed_forces(self, row, column):
        """No force sensor: F_E = -Fhat_3:4 and F_H = Fhat_1:2 + Fhat_3:4 estimated by
        the observer, since Fhat -> Fbar = (F_H + F_E, -F_E)."""
        fhat = row[[column[f"Fhat_{i}"] for i in range(1, 5)]]
        return fhat[0:2] + fhat[2:4], -fhat[2:4]

    def observed_force_columns(self, column):
        return [column["Fhat_3"], column["Fhat_4"]], -1.0

    @classmethod
    def run_metrics(cls, result) -> dict:
        from teleop_gym.analysis import at_times, max_in

        fhat = result.columns(*cls.log_signals)
        fbar = result.columns(*(f"Fbar_{i}" for i in range(1, 5)))
        error = np.linalg.norm(fhat - fbar, axis=1)
        return {
            "observer_error_max_10_20_N": max_in(error, result, 10, 20),
            "observer_error_at_s": at_times(error, result, (2, 5, 10, 20)),
            "peak_Fhat_N": float(np.abs(fhat).max()),
        }
