"""The coupled master/slave plant of [TMDB] (1)-(2), (9)-(13) (docs/model.md 2).

    M1(xm) xm'' + N1 = T1 + F_H        M2(xs) xs'' + N2 = T2 + F_E        (1), (2)

integrated in joint space: the state is ``y = [qm, qm', qs, qs']`` and each arm
receives ``tau + J^T f_ext`` (docs/model.md 1).  With ``S = [[I, 0], [I, -I]]`` the pair is
``Mbar (xm, xm - xs)'' + Nbar = Tbar + Fbar`` with

    Mbar = [[M1 + M2, -M2], [-M2, M2]]   Nbar = (N1 + N2, -N2)
    Fbar = (F_H + F_E, -F_E)             Tbar = (T1 + T2, -T2)

Forces act continuously inside the RK4 step (docs/model.md 7):

- hand vector ``[h0 (2), hs (2), hc (2), omega, k_h, b_h, aim (2), aim' (2), limit,
  k_a (2)]``:
  ``F_H(t) = h0 + hs sin(omega t) + hc cos(omega t) + K (aim - xm) + b_h (aim' - xm')``
  with the stiffness matrix ``K = k_h I + [[k_a0, k_a1], [k_a1, -k_a0]]`` (an arm's
  elongated ellipse: its traceless part ``k_a`` is 0 for an isotropic hand),
  limited in norm to ``limit`` where it is > 0. The paper's (185) is
  ``hs = (-1, 0), hc = (0, -1), omega = 1``; an agent holds ``h0``; a human arm (or
  a mouse spring) is the impedance ``k_h, b_h`` about an aim point, acting on the
  master's state inside every RK4 stage, as a real hand on a handle does;
- force-law vector ``[k_e, b_e, f0x, f0y]``: ``F_E = -k_e xs - b_e xs' + f0``
  (the paper's spring field (185) is ``k_e = 0.3, b_e = 0.18``; a virtual coupling
  to a proxy at p is ``k_e = k_v, b_e = b_v, f0 = k_v p + b_v p'``, held per tick).

With ``force_scaling = M_T > 0`` the plant receives the paper's scaled forces of
[TMDB] (190), ``Fbar = Mbar M_T^-1 (F_H + F_E, -F_E)``: the master
``M1 (F_H + F_E) / M_T`` and the slave ``M2 (F_H + 2 F_E) / M_T`` (docs/model.md 5).
"""

from __future__ import annotations

import numpy as np

from teleop_gym.core.jit import kernel
from teleop_gym.model.arms import (
    arm_trig,
    fk_trig,
    joint_acceleration_trig,
    task_inertia,
    task_space_model_xy,
    velocity_trig,
)
from teleop_gym.model.linalg import matvec

HAND_SIZE = 16
H_STIFFNESS, H_DAMPING, H_AIM, H_AIM_VELOCITY, H_LIMIT, H_ANISOTROPY = 7, 8, 9, 11, 13, 14
FORCE_LAW_SIZE = 4


@kernel
def hand_force(hand, t):
    """F_H(t) [N] from the hand vector (module docstring)."""
    s, c = np.sin(hand[6] * t), np.cos(hand[6] * t)
    f = np.empty(2)
    f[0] = hand[0] + hand[2] * s + hand[4] * c
    f[1] = hand[1] + hand[3] * s + hand[5] * c
    return f


@kernel
def environment_force(force_law, xs, xs_dot):
    """F_E(xs, xs') [N] from the force-law vector (module docstring)."""
    f = np.empty(2)
    for i in range(2):
        f[i] = -force_law[0] * xs[i] - force_law[1] * xs_dot[i] + force_law[2 + i]
    return f


@kernel(inline=True)
def check_vectors(hand, force_law):
    if hand.shape[0] != HAND_SIZE or force_law.shape[0] != FORCE_LAW_SIZE:
        raise ValueError("the hand vector needs HAND_SIZE entries, the force law FORCE_LAW_SIZE")


@kernel(inline=True)
def forces_trig(y, t, arm_master, arm_slave, hand, force_law, force_scaling, tm, ts):
    """(F_H, F_E, f_master, f_slave) as eight floats, from both arms' :func:`arm_trig`
    ``tm``, ``ts`` (no allocation on the unscaled path).  The caller has checked the
    vectors' sizes (:func:`check_vectors`)."""
    xs0, xs1 = fk_trig(arm_slave, ts)
    vs0, vs1 = velocity_trig(arm_slave, ts, y[6], y[7])
    s, c = np.sin(hand[6] * t), np.cos(hand[6] * t)
    fh0 = hand[0] + hand[2] * s + hand[4] * c
    fh1 = hand[1] + hand[3] * s + hand[5] * c
    if hand[H_STIFFNESS] != 0.0 or hand[H_DAMPING] != 0.0:  # the hand's impedance
        xm0, xm1 = fk_trig(arm_master, tm)
        vm0, vm1 = velocity_trig(arm_master, tm, y[2], y[3])
        fh0 += hand[H_STIFFNESS] * (hand[H_AIM] - xm0)
        fh0 += hand[H_DAMPING] * (hand[H_AIM_VELOCITY] - vm0)
        fh1 += hand[H_STIFFNESS] * (hand[H_AIM + 1] - xm1)
        fh1 += hand[H_DAMPING] * (hand[H_AIM_VELOCITY + 1] - vm1)
        if hand[H_ANISOTROPY] != 0.0 or hand[H_ANISOTROPY + 1] != 0.0:  # K's ellipse
            e0, e1 = hand[H_AIM] - xm0, hand[H_AIM + 1] - xm1
            fh0 += hand[H_ANISOTROPY] * e0 + hand[H_ANISOTROPY + 1] * e1
            fh1 += hand[H_ANISOTROPY + 1] * e0 - hand[H_ANISOTROPY] * e1
    if hand[H_LIMIT] > 0.0:
        norm = np.sqrt(fh0 * fh0 + fh1 * fh1)
        if norm > hand[H_LIMIT]:
            scale = hand[H_LIMIT] / norm
            fh0 *= scale
            fh1 *= scale
    fe0 = -force_law[0] * xs0 - force_law[1] * vs0 + force_law[2]
    fe1 = -force_law[0] * xs1 - force_law[1] * vs1 + force_law[3]
    if force_scaling > 0.0:
        fh = np.array([fh0, fh1])
        fe = np.array([fe0, fe1])
        m1 = task_inertia(arm_master, y[0:2])
        m2 = task_inertia(arm_slave, y[4:6])
        fm = matvec(m1, fh + fe) / force_scaling
        fs = matvec(m2, fh + 2.0 * fe) / force_scaling
        return fh0, fh1, fe0, fe1, fm[0], fm[1], fs[0], fs[1]
    return fh0, fh1, fe0, fe1, fh0, fh1, fe0, fe1


@kernel(inline=True)
def forces_xy(y, t, arm_master, arm_slave, hand, force_law, force_scaling):
    """(F_H, F_E, f_master, f_slave) as eight floats at state ``y`` (see forces_trig)."""
    tm = arm_trig(y[0], y[1])
    ts = arm_trig(y[4], y[5])
    return forces_trig(y, t, arm_master, arm_slave, hand, force_law, force_scaling, tm, ts)


@kernel
def received_forces(y, t, arm_master, arm_slave, hand, force_law, force_scaling):
    """(F_H, F_E, f_master, f_slave): physical forces and what each arm receives."""
    check_vectors(hand, force_law)
    f = forces_xy(y, t, arm_master, arm_slave, hand, force_law, force_scaling)
    fh, fe, f_master, f_slave = np.empty(2), np.empty(2), np.empty(2), np.empty(2)
    fh[0], fh[1], fe[0], fe[1] = f[0], f[1], f[2], f[3]
    f_master[0], f_master[1], f_slave[0], f_slave[1] = f[4], f[5], f[6], f[7]
    return fh, fe, f_master, f_slave


@kernel(inline=True)
def plant_derivative_into(
    y, t, arm_master, arm_slave, tau_master, tau_slave, hand, force_law, force_scaling, out
):
    """y' for y = [qm, qm', qs, qs'] into ``out`` (docs/model.md 1, 2)."""
    tm = arm_trig(y[0], y[1])
    ts = arm_trig(y[4], y[5])
    f = forces_trig(y, t, arm_master, arm_slave, hand, force_law, force_scaling, tm, ts)
    out[0] = y[2]
    out[1] = y[3]
    out[2], out[3] = joint_acceleration_trig(
        arm_master, tm, y[2], y[3], tau_master[0], tau_master[1], f[4], f[5]
    )
    out[4] = y[6]
    out[5] = y[7]
    out[6], out[7] = joint_acceleration_trig(
        arm_slave, ts, y[6], y[7], tau_slave[0], tau_slave[1], f[6], f[7]
    )


@kernel
def plant_derivative(
    y, t, arm_master, arm_slave, tau_master, tau_slave, hand, force_law, force_scaling
):
    """y' for y = [qm, qm', qs, qs'] (docs/model.md 1, 2)."""
    check_vectors(hand, force_law)
    out = np.empty(8)
    plant_derivative_into(
        y, t, arm_master, arm_slave, tau_master, tau_slave, hand, force_law, force_scaling, out
    )
    return out


@kernel
def plant_step(
    y,
    t,
    dt,
    substeps,
    arm_master,
    arm_slave,
    tau_master,
    tau_slave,
    hand,
    force_law,
    force_scaling,
):
    """The state after ``dt`` of fixed-step RK4 with the torques held (zero-order hold)."""
    z = y.copy()
    plant_step_into(
        z,
        t,
        dt,
        substeps,
        arm_master,
        arm_slave,
        tau_master,
        tau_slave,
        hand,
        force_law,
        force_scaling,
        np.empty(PLANT_WORK_SIZE),
    )
    return z


PLANT_WORK_SIZE = 40  # five stage vectors of 8


@kernel(inline=True)
def plant_step_into(
    z,
    t,
    dt,
    substeps,
    arm_master,
    arm_slave,
    tau_master,
    tau_slave,
    hand,
    force_law,
    force_scaling,
    work,
):
    """:func:`plant_step` in place on ``z``, the stages in ``work`` (PLANT_WORK_SIZE):
    the loop's hot path allocates nothing (the same arithmetic, in the same order, as
    ``z + 0.5 h k1`` ... ``z + h/6 (k1 + 2 k2 + 2 k3 + k4)``)."""
    check_vectors(hand, force_law)
    am, sl, tm, ts = arm_master, arm_slave, tau_master, tau_slave
    h = dt / substeps
    w, k1, k2, k3, k4 = work[0:8], work[8:16], work[16:24], work[24:32], work[32:40]
    half = 0.5 * h
    sixth = h / 6.0
    for k in range(substeps):
        s = t + k * h
        plant_derivative_into(z, s, am, sl, tm, ts, hand, force_law, force_scaling, k1)
        for i in range(8):
            w[i] = z[i] + half * k1[i]
        plant_derivative_into(w, s + 0.5 * h, am, sl, tm, ts, hand, force_law, force_scaling, k2)
        for i in range(8):
            w[i] = z[i] + half * k2[i]
        plant_derivative_into(w, s + 0.5 * h, am, sl, tm, ts, hand, force_law, force_scaling, k3)
        for i in range(8):
            w[i] = z[i] + h * k3[i]
        plant_derivative_into(w, s + h, am, sl, tm, ts, hand, force_law, force_scaling, k4)
        for i in range(8):
            z[i] = z[i] + sixth * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])


@kernel
def coupled_model(arm_master, arm_slave, qm, qm_dot, qs, qs_dot):
    """(Mbar, Mbar', Nbar) of the S-transformed pair at a state, (9)-(13)."""
    mbar = np.empty((4, 4))
    mbar_dot = np.empty((4, 4))
    nbar = np.empty(4)
    coupled_model_into(arm_master, arm_slave, qm, qm_dot, qs, qs_dot, mbar, mbar_dot, nbar)
    return mbar, mbar_dot, nbar


@kernel(inline=True)
def coupled_model_into(arm_master, arm_slave, qm, qm_dot, qs, qs_dot, mbar, mbar_dot, nbar):
    """:func:`coupled_model` into ``mbar``, ``mbar_dot`` (4x4) and ``nbar`` (4)."""
    m1, n1, m1_dot = task_space_model_xy(arm_master, qm[0], qm[1], qm_dot[0], qm_dot[1])
    m2, n2, m2_dot = task_space_model_xy(arm_slave, qs[0], qs[1], qs_dot[0], qs_dot[1])
    for i in range(2):  # element by element from the floats (nothing else allocated)
        for j in range(2):
            k = 2 * i + j
            mbar[i, j] = m1[k] + m2[k]
            mbar[i, 2 + j] = -m2[k]
            mbar[2 + i, j] = -m2[k]
            mbar[2 + i, 2 + j] = m2[k]
            mbar_dot[i, j] = m1_dot[k] + m2_dot[k]
            mbar_dot[i, 2 + j] = -m2_dot[k]
            mbar_dot[2 + i, j] = -m2_dot[k]
            mbar_dot[2 + i, 2 + j] = m2_dot[k]
    for i in range(2):
        nbar[i] = n1[i] + n2[i]
        nbar[2 + i] = -n2[i]


@kernel
def coupled_inverse_apply(mbar, f):
    """Mbar^-1 f from Mbar's blocks: Mbar = S^T diag(M1, M2) S gives
    Mbar^-1 (a, b) = (M1^-1 (a + b), M1^-1 (a + b) + M2^-1 b)."""
    out = np.empty(4)
    coupled_inverse_apply_into(mbar, f, out)
    return out


@kernel(inline=True)
def coupled_inverse_apply_into(mbar, f, out):
    """:func:`coupled_inverse_apply` into ``out``: M1 = Mbar_11 - M2 and M2 inverted as
    :func:`~teleop_gym.model.linalg.inverse2` does, applied as ``matvec`` sums, in their
    order, element by element."""
    a00, a01 = mbar[0, 0] - mbar[2, 2], mbar[0, 1] - mbar[2, 3]  # M1 = Mbar_11 - M2
    a10, a11 = mbar[1, 0] - mbar[3, 2], mbar[1, 1] - mbar[3, 3]
    det = a00 * a11 - a01 * a10
    s0, s1 = f[0] + f[2], f[1] + f[3]
    top0 = 0.0 + (a11 / det) * s0 + (-a01 / det) * s1
    top1 = 0.0 + (-a10 / det) * s0 + (a00 / det) * s1
    b00, b01, b10, b11 = mbar[2, 2], mbar[2, 3], mbar[3, 2], mbar[3, 3]  # M2
    det2 = b00 * b11 - b01 * b10
    out[0], out[1] = top0, top1
    out[2] = top0 + (0.0 + (b11 / det2) * f[2] + (-b01 / det2) * f[3])
    out[3] = top1 + (0.0 + (-b10 / det2) * f[2] + (b00 / det2) * f[3])


def split_coordinated_forces(tbar: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(T1, T2) from Tbar = (T1 + T2, -T2), (13)."""
    tbar = np.asarray(tbar, dtype=np.float64)
    return tbar[0:2] + tbar[2:4], -tbar[2:4]


def coordinated_forces(top_master: np.ndarray, slave: np.ndarray) -> np.ndarray:
    """Fbar = (F_H + F_E, -F_E) (or Tbar from T1, T2), (13)."""
    return np.concatenate([np.asarray(top_master) + np.asarray(slave), -np.asarray(slave)])
