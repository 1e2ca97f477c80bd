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
    S_FE_REMOTE,
    S_FHAT,
    S_REF_PREV,
    S_STARTED,
    S_TARGET,
    TARGET_COUPLED,
    TARGET_PER_ARM,
)
from teleop_gym.controllers.rise import (
    coordination_errors_into,
    rise_term_into,
    write_coordination_output,
)
from teleop_gym.core.jit import kernel
from teleop_gym.model.arms import fk_xy, jacobian4, task_space_model_xy
from teleop_gym.model.linalg import matvec_into
from teleop_gym.model.loop import (
    CONTROL_WORK_SIZE,
    M_XM,
    M_XM_DOT,
    O_EXTRA,
    control_work,
    joint_torques_from_task_forces,
    make_loop,
    measured,
)
from teleop_gym.model.plant import coupled_inverse_apply_into, coupled_model_into
from teleop_gym.model.target import (
    PROPAGATOR_SIZE,
    TARGET_WORK_SIZE,
    advance_target_into,
    target_derivative_into,
)
from teleop_gym.model.velocity_field import FIELD_SIZE, velocity_field_jacobian

UMIF_WORK_SIZE = 108 + TARGET_WORK_SIZE  # the vectors below and the target's stages
assert UMIF_WORK_SIZE <= CONTROL_WORK_SIZE


@kernel(inline=True)
def advance_umif_target(params, target, n, accel, dt, stages):
    """The target system one tick on, its input ``accel`` held (teleop_gym.model.target)."""
    advance_target_into(
        target,
        n,
        accel,
        params[P_GAMMA],
        params[P_MASS],
        params[P_DAMPING],
        params[P_STIFFNESS],
        params[P_FIELD : P_FIELD + FIELD_SIZE],
        dt,
        params[P_SUBSTEP],
        stages,
        params[P_PROPAGATOR : P_PROPAGATOR + PROPAGATOR_SIZE],
    )


@kernel
def umif_control(params, state, arm_master, arm_slave, qm, qm_dot, qs, qs_dot, dt, out, work):
    """One UMIF tick: writes T1, T2 and Fhat, and advances the target; its vectors live
    in ``work`` (UMIF_WORK_SIZE entries), nothing allocated on the paper's path (the
    same arithmetic, in the same order, as the vector expressions in the comments)."""
    field = params[P_FIELD : P_FIELD + FIELD_SIZE]
    gamma, mass = params[P_GAMMA], params[P_MASS]
    damping, stiffness = params[P_DAMPING], params[P_STIFFNESS]
    coupled_target = params[P_TARGET_INPUT] == TARGET_COUPLED
    n = 4 if coupled_target else 2
    target = state[S_TARGET : S_TARGET + 3 * n]
    mbar, mbar_dot = work[0:16].reshape(4, 4), work[16:32].reshape(4, 4)
    nbar, xm, xm_dot, xs, xs_dot = work[32:36], work[36:38], work[38:40], work[40:42], work[42:44]
    derivative, xi_dot, xi_ddot = work[44:56], work[56:60], work[60:64]
    e1, e1_dot, blend, e2 = work[64:68], work[68:72], work[72:76], work[76:80]
    fhat, accel, tbar = work[80:84], work[84:88], work[88:92]
    mv1, mv2, mv3, mv4 = work[92:96], work[96:100], work[100:104], work[104:108]
    stages = work[108 : 108 + TARGET_WORK_SIZE]

    xm[0], xm[1] = fk_xy(arm_master, qm[0], qm[1])  # forward_kinematics
    xs[0], xs[1] = fk_xy(arm_slave, qs[0], qs[1])
    j00, j01, j10, j11 = jacobian4(arm_master, qm[0], qm[1])  # matvec(jacobian, q')
    xm_dot[0] = 0.0 + j00 * qm_dot[0] + j01 * qm_dot[1]
    xm_dot[1] = 0.0 + j10 * qm_dot[0] + j11 * qm_dot[1]
    j00, j01, j10, j11 = jacobian4(arm_slave, qs[0], qs[1])
    xs_dot[0] = 0.0 + j00 * qs_dot[0] + j01 * qs_dot[1]
    xs_dot[1] = 0.0 + j10 * qs_dot[0] + j11 * qs_dot[1]
    coupled_model_into(arm_master, arm_slave, qm, qm_dot, qs, qs_dot, mbar, mbar_dot, nbar)

    for i in range(n):  # target_velocity_acceleration(target, n, 0, ...)[0]
        accel[i] = 0.0
    target_derivative_into(target, n, accel, gamma, mass, damping, stiffness, field, derivative)
    for i in range(n):
        xi_dot[i] = derivative[i]
    coordination_errors_into(target, xi_dot, xm, xm_dot, xs, xs_dot, e1, e1_dot)
    alpha = params[P_ALPHA1]
    for i in range(4):  # e2 = Mbar (e1' + alpha e1)
        blend[i] = e1_dot[i] + alpha * e1[i]
    matvec_into(mbar, blend, e2)
    rise_term_into(state, e2, params[P_KS] + 1.0, 1.0, params[P_BETA], dt, fhat)
    for i in range(4):  # Fhat = -(the RISE term)
        fhat[i] = -fhat[i]

    if coupled_target:  # (49): M_T eta' + ... = M_T Mbar^-1 Fhat
        coupled_inverse_apply_into(mbar, fhat, accel)
    else:  # docs/model.md 5a: the master's target feels the estimated F_H + F_E
        for i in range(2):
            accel[i] = fhat[i] / mass
    for i in range(2):  # an assist's additive force on the target (zero in the papers)
        accel[i] += params[P_TARGET_FORCE + i] / mass
    # target_velocity_acceleration(target, n, accel, ...)[1], its first two entries
    target_derivative_into(target, n, accel, gamma, mass, damping, stiffness, field, derivative)
    xi_ddot[0], xi_ddot[1] = derivative[n], derivative[n + 1]  # eta_d'
    if gamma != 0.0:
        jac = velocity_field_jacobian(field, target[0:2])
        for i in range(2):
            xi_ddot[i] += gamma * (jac[i, 0] * derivative[0] + jac[i, 1] * derivative[1])
    xi_ddot[2], xi_ddot[3] = 0.0, 0.0  # the reference xi_d'' - (0, xi2'')
    # Tbar = Mbar' e1' + alpha Mbar' e1 + alpha Mbar e1' + Mbar reference + Nbar - Fhat
    matvec_into(mbar_dot, e1_dot, mv1)
    matvec_into(mbar_dot, e1, mv2)
    matvec_into(mbar, e1_dot, mv3)
    matvec_into(mbar, xi_ddot, mv4)
    for i in range(4):
        tbar[i] = mv1[i] + alpha * mv2[i] + alpha * mv3[i] + mv4[i] + nbar[i] - fhat[i]
    write_coordination_output(out, tbar, target, xi_dot, e1)
    for i in range(4):
        out[O_EXTRA + i] = fhat[i]  # log_signals: Fhat_1..Fhat_4
        state[S_FHAT + i] = fhat[i]
    advance_umif_target(params, target, n, accel, dt, stages)


@kernel
def umif_per_arm_control(
    params, state, arm_master, arm_slave, qm, qm_dot, qs, qs_dot, meas, dt, out, work
):
    """One tick of UMIF per arm (docs/model.md 5b): each arm's own RISE observer (61) on
    its own task-space model, the master tracking the target and the slave the master's
    motion as the measurement has it (at the slave site: as received). The master's
    target is driven by its own estimate of F_H plus the slave's estimate of F_E held in
    ``state[S_FE_REMOTE]`` (its own last tick's on one computer; the received one at the
    master site over a channel); the slave's new estimate goes there at the end."""
    field = params[P_FIELD : P_FIELD + FIELD_SIZE]
    gamma, mass = params[P_GAMMA], params[P_MASS]
    damping, stiffness = params[P_DAMPING], params[P_STIFFNESS]
    target = state[S_TARGET : S_TARGET + 6]
    derivative, accel, xi_dot = work[0:12], work[12:16], work[16:18]
    e1, e1_dot, e2, fhat = work[20:24], work[24:28], work[28:32], work[32:36]
    tbar, logged = work[36:40], work[40:44]
    stages = work[44 : 44 + TARGET_WORK_SIZE]

    xm0, xm1 = fk_xy(arm_master, qm[0], qm[1])
    xs0, xs1 = fk_xy(arm_slave, qs[0], qs[1])
    j00, j01, j10, j11 = jacobian4(arm_master, qm[0], qm[1])
    vm0 = 0.0 + j00 * qm_dot[0] + j01 * qm_dot[1]
    vm1 = 0.0 + j10 * qm_dot[0] + j11 * qm_dot[1]
    j00, j01, j10, j11 = jacobian4(arm_slave, qs[0], qs[1])
    vs0 = 0.0 + j00 * qs_dot[0] + j01 * qs_dot[1]
    vs1 = 0.0 + j10 * qs_dot[0] + j11 * qs_dot[1]
    m1, n1, m1_dot = task_space_model_xy(arm_master, qm[0], qm[1], qm_dot[0], qm_dot[1])
    m2, n2, m2_dot = task_space_model_xy(arm_slave, qs[0], qs[1], qs_dot[0], qs_dot[1])

    accel[0], accel[1] = 0.0, 0.0
    target_derivative_into(target, 2, accel, gamma, mass, damping, stiffness, field, derivative)
    xi_dot[0], xi_dot[1] = derivative[0], derivative[1]
    # the master follows its target, the slave the master's motion as its site has it
    e1[0], e1[1] = target[0] - xm0, target[1] - xm1
    e1[2], e1[3] = meas[M_XM] - xs0, meas[M_XM + 1] - xs1
    e1_dot[0], e1_dot[1] = xi_dot[0] - vm0, xi_dot[1] - vm1
    e1_dot[2], e1_dot[3] = meas[M_XM_DOT] - vs0, meas[M_XM_DOT + 1] - vs1
    # the slave's reference acceleration, differenced over the tick (0 at the first)
    ar0 = ar1 = 0.0
    if state[S_STARTED] != 0.0:
        ar0 = (meas[M_XM_DOT] - state[S_REF_PREV]) / dt
        ar1 = (meas[M_XM_DOT + 1] - state[S_REF_PREV + 1]) / dt
    state[S_REF_PREV], state[S_REF_PREV + 1] = meas[M_XM_DOT], meas[M_XM_DOT + 1]
    alpha = params[P_ALPHA1]
    b0, b1 = e1_dot[0] + alpha * e1[0], e1_dot[1] + alpha * e1[1]
    b2, b3 = e1_dot[2] + alpha * e1[2], e1_dot[3] + alpha * e1[3]
    e2[0], e2[1] = m1[0] * b0 + m1[1] * b1, m1[2] * b0 + m1[3] * b1  # e2 = M_i (e1' + alpha e1)
    e2[2], e2[3] = m2[0] * b2 + m2[1] * b3, m2[2] * b2 + m2[3] * b3
    rise_term_into(state, e2, params[P_KS] + 1.0, 1.0, params[P_BETA], dt, fhat)
    for i in range(4):  # Fhat = -(the RISE term): F_H at the master, F_E at the slave
        fhat[i] = -fhat[i]

    fe0, fe1 = state[S_FE_REMOTE], state[S_FE_REMOTE + 1]  # the slave's F_E, as held
    accel[0], accel[1] = (fhat[0] + fe0) / mass, (fhat[1] + fe1) / mass
    for i in range(2):  # an assist's additive force on the target (zero in the papers)
        accel[i] += params[P_TARGET_FORCE + i] / mass
    target_derivative_into(target, 2, accel, gamma, mass, damping, stiffness, field, derivative)
    a0, a1 = derivative[2], derivative[3]  # xi1'' = eta' + gamma Dphi xi1'
    if gamma != 0.0:
        jac = velocity_field_jacobian(field, target[0:2])
        a0 += gamma * (jac[0, 0] * derivative[0] + jac[0, 1] * derivative[1])
        a1 += gamma * (jac[1, 0] * derivative[0] + jac[1, 1] * derivative[1])
    # T_i = M_i' e1' + alpha M_i' e1 + alpha M_i e1' + M_i reference'' + N_i - Fhat_i
    for i in range(2):
        r = 2 * i
        t1 = m1_dot[r] * e1_dot[0] + m1_dot[r + 1] * e1_dot[1]
        t1 += alpha * (m1_dot[r] * e1[0] + m1_dot[r + 1] * e1[1])
        t1 += alpha * (m1[r] * e1_dot[0] + m1[r + 1] * e1_dot[1])
        t1 += m1[r] * a0 + m1[r + 1] * a1 + n1[i] - fhat[i]
        t2 = m2_dot[r] * e1_dot[2] + m2_dot[r + 1] * e1_dot[3]
        t2 += alpha * (m2_dot[r] * e1[2] + m2_dot[r + 1] * e1[3])
        t2 += alpha * (m2[r] * e1_dot[2] + m2[r + 1] * e1_dot[3])
        t2 += m2[r] * ar0 + m2[r + 1] * ar1 + n2[i] - fhat[2 + i]
        tbar[i], tbar[2 + i] = t1 + t2, -t2  # Tbar = (T1 + T2, -T2), (13)
    logged[0], logged[1] = e1[0], e1[1]
    logged[2], logged[3] = xs0 - xm0, xs1 - xm1  # e12 of the arms as this site has them
    write_coordination_output(out, tbar, target, xi_dot, logged)
    # the log's Fhat in (61)'s coordinates, (F_H + F_E, -F_E), with the F_E used
    fh = (fhat[0] + fe0, fhat[1] + fe1, -fe0, -fe1)
    for i in range(4):
        out[O_EXTRA + i] = fh[i]
        state[S_FHAT + i] = fh[i]
    state[S_FE_REMOTE], state[S_FE_REMOTE + 1] = fhat[2], fhat[3]
    advance_umif_target(params, target, 2, accel, dt, stages)


@kernel
def umif_tick(params, state, arm_master, arm_slave, y, meas, dt, out):
    """The loop's tick (teleop_gym.model.loop): UMIF measures joint positions and velocities."""
    _, _, _, _, jm, js, _, _ = measured(meas)
    work = control_work(meas)
    if params[P_TARGET_INPUT] == TARGET_PER_ARM:
        umif_per_arm_control(
            params, state, arm_master, arm_slave, y[0:2], y[2:4], y[4:6], y[6:8], meas, dt,
            out, work,
        )  # fmt: skip
    else:
        umif_control(
            params, state, arm_master, arm_slave, y[0:2], y[2:4], y[4:6], y[6:8], dt, out, work
        )
    joint_torques_from_task_forces(out, jm, js)


umif_loop = make_loop(umif_tick, "umif_loop")  # the loop with this tick


# -- the Python side -------------------------------------------------------------------
from teleop_gym.controllers.base import Controller, positive_gains, register  # noqa: E402
from teleop_gym.controllers.layout import TARGET_ESTIMATED_FORCES  # noqa: E402

TARGET_INPUTS = {"coupled": TARGET_COUPLED, "estimated_forces": TARGET_ESTIMATED_FORCES}
OBSERVERS = ("coupled", "per_arm")  # (61) on the coupled model, or one per arm (5b)


@register
class UMIFController(Controller):
    """UMIF (54), (57), (61). Gains: ks, beta, alpha; ``target_input`` is ``coupled``
    (the paper's 2n-dimensional target (48)-(50); the old value ``paper`` is a
    deprecated alias) or ``estimated_forces`` (docs/model.md section 5a); ``paper_force_scaling``
    makes the plant receive (190)'s scaled forces; ``observer`` is ``coupled`` ((61) on the
    coupled model) or ``per_arm`` (one observer per arm, each on its own site over a
    channel: docs/model.md 5b; needs ``estimated_forces``)."""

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
        "observer": "coupled",
    }

    @property
    def per_arm(self) -> bool:
        return self.gains["observer"] == "per_arm"

    @property
    def channel_exchange(self) -> str:
        """Per arm, the master site sends its motion and the slave site its estimate of
        F_E (motion-force: waves, TDPA's channel port and its spring apply); the coupled
        observer needs both arms' joint states at both sites."""
        return "motion-force" if self.per_arm else "position-position"

    @property
    def estimates_environment_force(self) -> bool:
        return self.per_arm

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
        if self.gains["observer"] not in OBSERVERS:
            raise ValueError(
                f"gains.umif.observer = {self.gains['observer']!r}; allowed: {list(OBSERVERS)}"
            )
        if self.per_arm and self.gains["target_input"] != "estimated_forces":
            raise ValueError(
                f"gains.umif.observer = 'per_arm' with target_input = "
                f"{self.gains['target_input']!r}: the per-arm observers estimate F_H and F_E "
                "for the master's target, so target_input must be 'estimated_forces'"
            )
        if not isinstance(self.gains["paper_force_scaling"], bool):
            raise ValueError(
                "gains.umif.paper_force_scaling must be true or false, got "
                f"{self.gains['paper_force_scaling']!r}"
            )

    def sampled_limits(self, dt_control, arms=(), joints=None):
        """The observer (61) gives e2' = Fhat - Fbar with Fhat = -(ks + 1) e2 + ...
        and e2 = Mbar (e1' + alpha e1): held over a tick, the loop on e2 is
        e2+ = (1 - (ks + 1) dt) e2, stable for (ks + 1) dt < 2 whatever the inertia,
        and the e1 loop needs alpha dt < 2."""
        return [
            (
                "gains.umif.ks",
                self.gains["ks"],
                2.0 / dt_control - 1.0,
                "(ks + 1) dt_control < 2: the observer's loop held over a tick",
            ),
            (
                "gains.umif.alpha",
                self.gains["alpha"],
                2.0 / dt_control,
                "alpha dt_control < 2: the e1 loop held over a tick",
            ),
        ]

    @property
    def force_scaling(self) -> float:
        return self.target.mass if self.gains["paper_force_scaling"] else 0.0

    def fill_parameters(self, params):
        params[P_KS] = self.gains["ks"]
        params[P_BETA] = self.gains["beta"]
        params[P_ALPHA1] = self.gains["alpha"]
        params[P_TARGET_INPUT] = (
            TARGET_PER_ARM if self.per_arm else TARGET_INPUTS[self.gains["target_input"]]
        )

    def observed_forces(self, row, column):
        """No force sensor: F_E = -Fhat_3:4 and F_H = Fhat_1:2 + Fhat_3:4 estimated by
        the observer, since Fhat -> Fbar = (F_H + F_E, -F_E)."""
        fhat = row[[column[f"Fhat_{i}"] for i in range(1, 5)]]
        return fhat[0:2] + fhat[2:4], -fhat[2:4]

    def observed_hand_rows(self, rows, column):
        fhat = rows[:, [column[f"Fhat_{i}"] for i in range(1, 5)]]
        return fhat[:, 0:2] + fhat[:, 2:4]

    def observed_force_columns(self, column):
        return [column["Fhat_3"], column["Fhat_4"]], -1.0

    @classmethod
    def run_metrics(cls, result) -> dict:
        from teleop_gym.model.analysis import at_times, max_in

        fhat = result.columns(*cls.log_signals)
        fbar = result.columns(*(f"Fbar_{i}" for i in range(1, 5)))
        error = np.linalg.norm(fhat - fbar, axis=1)
        return {
            "observer_error_max_10_20_N": max_in(error, result, 10, 20),
            "observer_error_at_s": at_times(error, result, (2, 5, 10, 20)),
            "peak_Fhat_N": float(np.abs(fhat).max()),
        }
