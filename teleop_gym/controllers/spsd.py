"""SP-SD+: bounded output-feedback tracking [ZAS] section III (docs/model.md 6, 6a).

Per arm, from joint positions alone (``qt = q - q_d``):

    u     = -s2(K2 qt) - s1(K1 th) + D(q) q_d'' + C(q, q_d') q_d' + F q_d' + g(q)   (8a)
    q_c'  = -A K1^-1 s1(K1 (q_c + B qt))                                            (8b)
    th    = q_c + B qt                                                              (8c)
    tau_i = T_i sat(u_i / T_i)

S-K'01 is the same law with the tanh saturation family (``sigma = k tanh(s/k)``,
``K_j = diag(k_j)``), so it is this code with ``family = sk01``.

In the teleoperator (docs/model.md 6a) the MIF target (3b), driven by the measured
F_H + F_E, gives xi_d, xi_d', xi_d''; inverse kinematics on each arm's elbow
branch gives q_d, q_d', q_d'', limited in norm to B_dv and B_da; master and slave
each track q_d with SP-SD+.
"""

from __future__ import annotations

import numpy as np

from teleop_gym.controllers.layout import (
    P_DAMPING,
    P_FIELD,
    P_GAMMA,
    P_MASS,
    P_MAX_JOINT_ACCELERATION,
    P_MAX_JOINT_VELOCITY,
    P_PROPAGATOR,
    P_SPSD,
    P_STIFFNESS,
    P_SUBSTEP,
    P_TARGET_FORCE,
    S_ELBOW_MASTER,
    S_ELBOW_SLAVE,
    S_LIMITED,
    S_QC_MASTER,
    S_QC_SLAVE,
    S_TARGET,
    SP_A,
    SP_B,
    SP_FAMILY,
    SP_K1,
    SP_K2,
    SP_LINEAR,
    SP_M1,
    SP_M2,
    SP_TORQUE,
    SPSD_SIZE,
)
from teleop_gym.controllers.saturation import saturation
from teleop_gym.core.jit import kernel
from teleop_gym.model.arms import (
    A1,
    A2,
    A3,
    L1,
    L2,
    bias_torque,
    bias_xy,
    fk_xy,
    inertia,
    inverse_kinematics,
    jacobian,
    jacobian4,
    jacobian_dot,
)
from teleop_gym.model.linalg import inverse2, matvec
from teleop_gym.model.loop import (
    O_E11,
    O_E12,
    O_EXTRA,
    O_STATUS,
    O_TAU_MASTER,
    O_TAU_SLAVE,
    O_XI_D,
    O_XI_D_DOT,
    STATUS_SINGULAR,
    STATUS_UNREACHABLE,
    control_work,
    make_loop,
    measured,
    task_forces_from_joint_torques,
)
from teleop_gym.model.target import (
    PROPAGATOR_SIZE,
    TARGET_WORK_SIZE,
    advance_target_into,
    target_derivative_into,
)
from teleop_gym.model.velocity_field import FIELD_SIZE, velocity_field_jacobian

UNREACHABLE, SINGULAR = float(STATUS_UNREACHABLE), float(STATUS_SINGULAR)  # as out[O_STATUS]
FILTER_SUBSTEP = 2.5e-4  # [s]: RK4 sub-step of the filter q_c over a tick [choice]


@kernel(inline=True)
def _filter_rate(sp, i, qc_i, qt_i, family):
    """Component i of q_c' of (8b) (the components are independent)."""
    k1 = sp[SP_K1 + i]
    m1 = sp[SP_M1 + i]
    th = qc_i + sp[SP_B + i] * qt_i
    return -sp[SP_A + i] / k1 * saturation(k1 * th, m1, sp[SP_LINEAR] * m1, family)


@kernel
def filter_derivative(sp, qc, qt):
    """q_c' of (8b) with qt held."""
    family = int(sp[SP_FAMILY])
    out = np.empty(2)
    for i in range(2):
        out[i] = _filter_rate(sp, i, qc[i], qt[i], family)
    return out


@kernel
def advance_filter(sp, qc, qt, dt):
    """Advance the filter state q_c in place over one tick (input held, RK4), component
    by component in floats (the same arithmetic as ``qc + 0.5 h k1`` ...
    ``qc += h/6 (k1 + 2 k2 + 2 k3 + k4)`` on the pair: nothing allocated)."""
    steps = max(1, int(np.ceil(dt / FILTER_SUBSTEP - 1e-9)))
    h = dt / steps
    half, sixth = 0.5 * h, h / 6.0
    family = int(sp[SP_FAMILY])
    for _ in range(steps):
        for i in range(2):
            c, t = qc[i], qt[i]
            k1 = _filter_rate(sp, i, c, t, family)
            k2 = _filter_rate(sp, i, c + half * k1, t, family)
            k3 = _filter_rate(sp, i, c + half * k2, t, family)
            k4 = _filter_rate(sp, i, c + h * k3, t, family)
            qc[i] = c + sixth * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


@kernel
def spsd_torque(arm, sp, q, qc, q_des, qd_des, qdd_des):
    """(tau, qt) of (8a)-(8c) with the actuator bound tau_i = T_i sat(u_i / T_i)."""
    family = int(sp[SP_FAMILY])
    qt = q - q_des
    feedforward = matvec(inertia(arm, q), qdd_des) + bias_torque(arm, q, qd_des)
    # bias_torque(q, q_d') = C(q, q_d') q_d' + F q_d' + g(q), the terms of (8a)
    tau = np.empty(2)
    for i in range(2):
        th = qc[i] + sp[SP_B + i] * qt[i]
        m1, m2 = sp[SP_M1 + i], sp[SP_M2 + i]
        u = -saturation(sp[SP_K2 + i] * qt[i], m2, sp[SP_LINEAR] * m2, family)
        u -= saturation(sp[SP_K1 + i] * th, m1, sp[SP_LINEAR] * m1, family)
        u += feedforward[i]
        bound = sp[SP_TORQUE + i]
        tau[i] = min(max(u, -bound), bound)
    return tau, qt


@kernel
def limit_norm(v, bound):
    """v scaled to norm <= bound; returns (v, limited)."""
    norm = np.sqrt(v[0] * v[0] + v[1] * v[1])
    if norm > bound:
        return v * (bound / norm), True
    return v, False


@kernel
def desired_joint_motion(arm, q, xi, xi_dot, xi_ddot, elbow, max_velocity, max_acceleration):
    """q_d, q_d', q_d'' from the task-space target by inverse kinematics (docs/model.md 6a).

    q_d1 is taken on the turn of the arm's own q1 (no 2 pi jump where atan2 wraps).
    Returns (q_d, q_d', q_d'', status, limited).
    """
    q_des, reachable = inverse_kinematics(arm, xi, elbow)
    q_des[0] += 2.0 * np.pi * np.round((q[0] - q_des[0]) / (2.0 * np.pi))
    zero = np.zeros(2)
    if not reachable:
        return q_des, zero, zero, UNREACHABLE, False
    j = jacobian(arm, q_des)
    if abs(np.sin(q_des[1])) < 1e-3:
        return q_des, zero, zero, SINGULAR, False
    ji = inverse2(j)
    qd_des = matvec(ji, xi_dot)
    qdd_des = matvec(ji, xi_ddot - matvec(jacobian_dot(arm, q_des, qd_des), qd_des))
    qd_des, limited_v = limit_norm(qd_des, max_velocity)
    qdd_des, limited_a = limit_norm(qdd_des, max_acceleration)
    return q_des, qd_des, qdd_des, 0.0, limited_v or limited_a


@kernel(inline=True)
def desired_joint_motion_into(arm, q0, xi0, xi1, xd0, xd1, xdd0, xdd1, elbow, vmax, amax, out):
    """:func:`desired_joint_motion` for one arm in floats: q_d, q_d', q_d'' into
    ``out[0:6]``, the same arithmetic in the same order (nothing allocated); returns
    (status, limited)."""
    l1, l2 = arm[L1], arm[L2]
    r2 = xi0 * xi0 + xi1 * xi1
    c2 = (r2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)
    if c2 < -1.0 or c2 > 1.0:
        return UNREACHABLE, False
    s2 = elbow * np.sqrt(max(0.0, 1.0 - c2 * c2))
    p1 = np.arctan2(s2, c2)
    p0 = np.arctan2(xi1, xi0) - np.arctan2(l2 * s2, l1 + l2 * c2)
    p0 += 2.0 * np.pi * np.round((q0 - p0) / (2.0 * np.pi))
    if abs(np.sin(p1)) < 1e-3:
        return SINGULAR, False
    j00, j01, j10, j11 = jacobian4(arm, p0, p1)
    det = j00 * j11 - j01 * j10
    i00, i01, i10, i11 = j11 / det, -j01 / det, -j10 / det, j00 / det  # linalg.inverse2
    v0 = 0.0 + i00 * xd0 + i01 * xd1  # linalg.matvec's sums
    v1 = 0.0 + i10 * xd0 + i11 * xd1
    s1, c1 = np.sin(p0), np.cos(p0)  # arms.jacobian_dot at (q_d, q_d')
    s12, c12 = np.sin(p0 + p1), np.cos(p0 + p1)
    w1, w12 = v0, v0 + v1
    d00 = -arm[L1] * c1 * w1 - arm[L2] * c12 * w12
    d01 = -arm[L2] * c12 * w12
    d10 = -arm[L1] * s1 * w1 - arm[L2] * s12 * w12
    d11 = -arm[L2] * s12 * w12
    r0 = xdd0 - (0.0 + d00 * v0 + d01 * v1)
    r1 = xdd1 - (0.0 + d10 * v0 + d11 * v1)
    a0 = 0.0 + i00 * r0 + i01 * r1
    a1 = 0.0 + i10 * r0 + i11 * r1
    limited = False
    norm = np.sqrt(v0 * v0 + v1 * v1)  # limit_norm
    if norm > vmax:
        v0, v1 = v0 * (vmax / norm), v1 * (vmax / norm)
        limited = True
    norm = np.sqrt(a0 * a0 + a1 * a1)
    if norm > amax:
        a0, a1 = a0 * (amax / norm), a1 * (amax / norm)
        limited = True
    out[0], out[1], out[2], out[3], out[4], out[5] = p0, p1, v0, v1, a0, a1
    return 0.0, limited


@kernel(inline=True)
def spsd_torque_into(arm, sp, q0, q1, qc, desired, tau, qt):
    """:func:`spsd_torque` in floats (``desired``: q_d, q_d', q_d''), into ``tau`` and
    ``qt``: the same arithmetic in the same order, nothing allocated."""
    family = int(sp[SP_FAMILY])
    qt[0], qt[1] = q0 - desired[0], q1 - desired[1]
    c2 = np.cos(q1)  # arms.inertia
    m00, m01, m11 = arm[A1] + 2.0 * arm[A3] * c2, arm[A2] + arm[A3] * c2, arm[A2]
    b0, b1 = bias_xy(arm, q0, q1, desired[2], desired[3])
    f0 = (0.0 + m00 * desired[4] + m01 * desired[5]) + b0
    f1 = (0.0 + m01 * desired[4] + m11 * desired[5]) + b1
    for i in range(2):
        th = qc[i] + sp[SP_B + i] * qt[i]
        m1, m2 = sp[SP_M1 + i], sp[SP_M2 + i]
        u = -saturation(sp[SP_K2 + i] * qt[i], m2, sp[SP_LINEAR] * m2, family)
        u -= saturation(sp[SP_K1 + i] * th, m1, sp[SP_LINEAR] * m1, family)
        u += f0 if i == 0 else f1
        bound = sp[SP_TORQUE + i]
        tau[i] = min(max(u, -bound), bound)


@kernel
def spsd_teleop_control(
    params, state, arm_master, arm_slave, qm, qs, hand_force, environment_force, dt, out, work
):
    """One tick of SP-SD+ inside the teleoperator (docs/model.md 6a): joint torques of
    both arms. Its vectors live in ``work`` (:func:`teleop_gym.model.loop.control_work`):
    nothing is allocated but the field's Jacobian while the field is on."""
    field = params[P_FIELD : P_FIELD + FIELD_SIZE]
    sp = params[P_SPSD : P_SPSD + SPSD_SIZE]
    gamma, mass = params[P_GAMMA], params[P_MASS]
    damping, stiffness = params[P_DAMPING], params[P_STIFFNESS]
    target = state[S_TARGET : S_TARGET + 6]
    accel, derivative, desired = work[0:2], work[2:8], work[8:14]
    tau, qt, stages = work[14:16], work[16:18], work[18 : 18 + TARGET_WORK_SIZE]
    for i in range(2):
        accel[i] = (hand_force[i] + environment_force[i] + params[P_TARGET_FORCE + i]) / mass
    # (xi_d', xi_d''): target.target_velocity_acceleration, element by element
    target_derivative_into(target, 2, accel, gamma, mass, damping, stiffness, field, derivative)
    xd0, xd1, xdd0, xdd1 = derivative[0], derivative[1], derivative[2], derivative[3]
    if gamma != 0.0:
        jac = velocity_field_jacobian(field, target[0:2])
        xdd0 += gamma * (jac[0, 0] * xd0 + jac[0, 1] * xd1)
        xdd1 += gamma * (jac[1, 0] * xd0 + jac[1, 1] * xd1)
    xi0, xi1 = target[0], target[1]
    limited_any = False
    for side in range(2):
        arm = arm_master if side == 0 else arm_slave
        q = qm if side == 0 else qs
        elbow = state[S_ELBOW_MASTER] if side == 0 else state[S_ELBOW_SLAVE]
        qc_index = S_QC_MASTER if side == 0 else S_QC_SLAVE
        status, limited = desired_joint_motion_into(
            arm,
            q[0],
            xi0,
            xi1,
            xd0,
            xd1,
            xdd0,
            xdd1,
            elbow,
            params[P_MAX_JOINT_VELOCITY],
            params[P_MAX_JOINT_ACCELERATION],
            desired,
        )
        if status != 0.0:
            out[O_STATUS] = status
            return
        limited_any = limited_any or limited
        qc = state[qc_index : qc_index + 2]
        spsd_torque_into(arm, sp, q[0], q[1], qc, desired, tau, qt)
        advance_filter(sp, qc, qt, dt)
        tau_index = O_TAU_MASTER if side == 0 else O_TAU_SLAVE
        out[tau_index] = tau[0]
        out[tau_index + 1] = tau[1]
    if limited_any:
        state[S_LIMITED] += 1.0
    out[O_EXTRA] = 1.0 if limited_any else 0.0  # log_signals: limited
    xm0, xm1 = fk_xy(arm_master, qm[0], qm[1])
    xs0, xs1 = fk_xy(arm_slave, qs[0], qs[1])
    out[O_XI_D], out[O_XI_D + 1] = xi0, xi1
    out[O_XI_D_DOT], out[O_XI_D_DOT + 1] = xd0, xd1
    out[O_E11], out[O_E11 + 1] = xi0 - xm0, xi1 - xm1
    out[O_E12], out[O_E12 + 1] = xs0 - xm0, xs1 - xm1
    advance_target_into(
        target,
        2,
        accel,
        gamma,
        mass,
        damping,
        stiffness,
        field,
        dt,
        params[P_SUBSTEP],
        stages,
        params[P_PROPAGATOR : P_PROPAGATOR + PROPAGATOR_SIZE],
    )


@kernel
def spsd_tick(params, state, arm_master, arm_slave, y, meas, dt, out):
    """The loop's tick (teleop_gym.model.loop): SP-SD+ measures joint positions (its admittance
    target the measured F_H + F_E); T = J^-T tau is computed for the log only."""
    _, _, _, _, jm, js, fh, fe = measured(meas)
    work = control_work(meas)
    spsd_teleop_control(params, state, arm_master, arm_slave, y[0:2], y[4:6], fh, fe, dt, out, work)
    if out[O_STATUS] == 0.0:
        task_forces_from_joint_torques(out, jm, js)


spsd_loop = make_loop(spsd_tick, "spsd_loop")  # the loop with this tick


# -- the Python side -------------------------------------------------------------------
from teleop_gym.controllers.base import Controller, positive_gains, register  # noqa: E402
from teleop_gym.controllers.saturation import FAMILIES  # noqa: E402

PAIR_GAINS = ("K1", "K2", "A", "B", "bounds1", "bounds2", "torque_bounds", "arm_friction")


@register
class SPSDController(Controller):
    """SP-SD+ (8a)-(8c) of [ZAS] (``family: spsd``) or S-K'01 (``family: sk01``).

    Per-joint pairs: ``K1`` [N m s], ``K2`` [N m], ``A``, ``B`` [1/s], saturation
    bounds ``bounds1`` (M_1i), ``bounds2`` (M_2i) [N m], ``torque_bounds`` T_i
    [N m]; ``linear_ratio`` L/M; the joint-space limits ``max_joint_velocity``
    (B_dv) [rad/s] and ``max_joint_acceleration`` (B_da) [rad/s^2] of docs/model.md 6a; the
    arms' viscous friction ``arm_friction`` [N m s] that Assumption 2 needs.
    For S-K'01 the bounds are the k_ji and K_j = diag(k_ji) (docs/model.md 6).
    """

    name = "spsd"
    loop = staticmethod(spsd_loop)
    log_signals = ("limited",)  # 1 where the joint-space limiter acted this tick
    max_stable_tick = 2e-2  # [s] measured: the longest tick tried (stable)
    channel_exchange = "force-force"  # each arm follows the target; the sites share forces
    default_target_damping = 10.0  # [N s/m] against a pymunk coupling (docs/worlds.md)
    measures = ("qm", "qs", "F_H + F_E (target only)")
    default_gains = {
        "family": "spsd",
        "K1": [40.0, 15.0],
        "K2": [400.0, 150.0],
        "A": [150.0, 150.0],
        "B": [10.0, 15.0],
        "bounds1": [12.0, 12.0],
        "bounds2": [12.0, 12.0],
        "linear_ratio": 0.9,
        "torque_bounds": [40.0, 40.0],
        "max_joint_velocity": 1.0,
        "max_joint_acceleration": 2.0,
        "arm_friction": [2.0, 2.0],
    }

    def validate(self) -> None:
        if self.gains["family"] not in FAMILIES:
            raise ValueError(
                f"gains.spsd.family = {self.gains['family']!r}; allowed: {sorted(FAMILIES)}"
            )
        for key in PAIR_GAINS:
            value = np.asarray(self.gains[key], dtype=float)
            if value.shape != (2,):
                raise ValueError(
                    f"gains.spsd.{key} = {self.gains[key]!r}: expected two values, one per joint"
                )
        positive_gains(
            self,
            (
                "K1",
                "K2",
                "A",
                "B",
                "bounds1",
                "bounds2",
                "torque_bounds",
                "max_joint_velocity",
                "max_joint_acceleration",
            ),
        )
        ratio = self.gains["linear_ratio"]
        if not 0.0 < ratio < 1.0:
            raise ValueError(f"gains.spsd.linear_ratio = {ratio!r}: expected 0 < L/M < 1")
        if np.any(np.asarray(self.gains["arm_friction"], dtype=float) < 0):
            raise ValueError(
                f"gains.spsd.arm_friction = {self.gains['arm_friction']!r}: "
                "expected values >= 0 [N m s]"
            )

    def spsd_vector(self) -> np.ndarray:
        g = self.gains
        sp = np.zeros(SPSD_SIZE)
        sp[SP_FAMILY] = FAMILIES[g["family"]]
        for index, key in (
            (SP_K1, "K1"),
            (SP_K2, "K2"),
            (SP_A, "A"),
            (SP_B, "B"),
            (SP_M1, "bounds1"),
            (SP_M2, "bounds2"),
            (SP_TORQUE, "torque_bounds"),
        ):
            sp[index : index + 2] = g[key]
        sp[SP_LINEAR] = g["linear_ratio"]
        if g["family"] == "sk01":  # sigma = k tanh(s / k) with K_j = diag(k_j), docs/model.md 6
            sp[SP_K1 : SP_K1 + 2] = g["bounds1"]
            sp[SP_K2 : SP_K2 + 2] = g["bounds2"]
        return sp

    def fill_parameters(self, params):
        params[P_SPSD : P_SPSD + SPSD_SIZE] = self.spsd_vector()
        params[P_MAX_JOINT_VELOCITY] = self.gains["max_joint_velocity"]
        params[P_MAX_JOINT_ACCELERATION] = self.gains["max_joint_acceleration"]

    def arm_friction(self) -> tuple[float, float]:
        """The viscous friction Assumption 2 needs (docs/model.md section 6a)."""
        return tuple(self.gains["arm_friction"])

    @classmethod
    def run_metrics(cls, result) -> dict:
        return {"limiter_ticks": int(result["limited"].sum())}

    def conditions(self, arms=()):
        from teleop_gym.controllers.conditions import spsd_conditions

        found = []
        sides = ("master", "slave") if len(arms) == 2 else ("",) * len(arms)
        for side, arm in zip(sides, arms, strict=True):
            found += spsd_conditions(
                arm,
                self.gains["bounds1"],
                self.gains["bounds2"],
                self.gains["torque_bounds"],
                self.gains["max_joint_velocity"],
                self.gains["max_joint_acceleration"],
                side,
            )
        return found
