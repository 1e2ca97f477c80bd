"""The coupled master/slave plant of [TMDB] (1)-(2), (9)-(13) (docs/model.md 2).

    M1(xm) xm'' + N1 = T1 + F_H        M2(xs) xs'' + N2 = T2 + F_E        (1), (2)

integrated in joint space: the state is ``y = [qm, qm', qs, qs']`` and each arm
receives ``tau + J^T f_ext`` (docs/model.md 1).  With ``S = [[I, 0], [I, -I]]`` the pair is
``Mbar (xm, xm - xs)'' + Nbar = Tbar + Fbar`` with

    Mbar = [[M1 + M2, -M2], [-M2, M2]]   Nbar = (N1 + N2, -N2)
    Fbar = (F_H + F_E, -F_E)             Tbar = (T1 + T2, -T2)

Forces act continuously inside the RK4 step (docs/model.md 7):

- hand vector ``[h0 (2), hs (2), hc (2), omega, k_h, b_h, aim (2), aim' (2), limit]``:
  ``F_H(t) = h0 + hs sin(omega t) + hc cos(omega t) + k_h (aim - xm) + b_h (aim' - xm')``,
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

from teleop_gym._jit import kernel
from teleop_gym.arms import (
    forward_kinematics,
    jacobian,
    joint_acceleration,
    task_inertia,
    task_space_model,
)
from teleop_gym.linalg import inverse2, matvec

HAND_SIZE = 14
H_STIFFNESS, H_DAMPING, H_AIM, H_AIM_VELOCITY, H_LIMIT = 7, 8, 9, 11, 13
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


@kernel
def received_forces(y, t, arm_master, arm_slave, hand, force_law, force_scaling):
    """(F_H, F_E, f_master, f_slave): physical forces and what each arm receives."""
    if hand.shape[0] != HAND_SIZE or force_law.shape[0] != FORCE_LAW_SIZE:
        raise ValueError("the hand vector needs HAND_SIZE entries, the force law FORCE_LAW_SIZE")
    qs, qs_dot = y[4:6], y[6:8]
    xs = forward_kinematics(arm_slave, qs)
    xs_dot = matvec(jacobian(arm_slave, qs), qs_dot)
    fh = hand_force(hand, t)
    if hand[H_STIFFNESS] != 0.0 or hand[H_DAMPING] != 0.0:  # the hand's impedance
        xm = forward_kinematics(arm_master, y[0:2])
        xm_dot = matvec(jacobian(arm_master, y[0:2]), y[2:4])
        for i in range(2):
            fh[i] += hand[H_STIFFNESS] * (hand[H_AIM + i] - xm[i])
            fh[i] += hand[H_DAMPING] * (hand[H_AIM_VELOCITY + i] - xm_dot[i])
    if hand[H_LIMIT] > 0.0:
        norm = np.sqrt(fh[0] * fh[0] + fh[1] * fh[1])
        if norm > hand[H_LIMIT]:
            fh *= hand[H_LIMIT] / norm
    fe = environment_force(force_law, xs, xs_dot)
    if force_scaling > 0.0:
        m1 = task_inertia(arm_master, y[0:2])
        m2 = task_inertia(arm_slave, qs)
        return (
            fh,
            fe,
            matvec(m1, fh + fe) / force_scaling,
            matvec(m2, fh + 2.0 * fe) / force_scaling,
        )
    return fh, fe, fh.copy(), fe.copy()


@kernel
def plant_derivative(
    y, t, arm_master, arm_slave, tau_master, tau_slave, hand, force_law, force_scaling
):
    """y' for y = [qm, qm', qs, qs'] (docs/model.md 1, 2)."""
    _, _, f_master, f_slave = received_forces(
        y, t, arm_master, arm_slave, hand, force_law, force_scaling
    )
    out = np.empty(8)
    out[0:2] = y[2:4]
    out[2:4] = joint_acceleration(arm_master, y[0:2], y[2:4], tau_master, f_master)
    out[4:6] = y[6:8]
    out[6:8] = joint_acceleration(arm_slave, y[4:6], y[6:8], tau_slave, f_slave)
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
    h = dt / substeps
    z = y.copy()
    for k in range(substeps):
        s = t + k * h
        args = (arm_master, arm_slave, tau_master, tau_slave, hand, force_law, force_scaling)
        k1 = plant_derivative(z, s, *args)
        k2 = plant_derivative(z + 0.5 * h * k1, s + 0.5 * h, *args)
        k3 = plant_derivative(z + 0.5 * h * k2, s + 0.5 * h, *args)
        k4 = plant_derivative(z + h * k3, s + h, *args)
        z = z + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    return z


@kernel
def coupled_model(arm_master, arm_slave, qm, qm_dot, qs, qs_dot):
    """(Mbar, Mbar', Nbar) of the S-transformed pair at a state, (9)-(13)."""
    m1, n1, m1_dot = task_space_model(arm_master, qm, qm_dot)
    m2, n2, m2_dot = task_space_model(arm_slave, qs, qs_dot)
    mbar = np.empty((4, 4))
    mbar_dot = np.empty((4, 4))
    mbar[0:2, 0:2] = m1 + m2
    mbar[0:2, 2:4] = -m2
    mbar[2:4, 0:2] = -m2
    mbar[2:4, 2:4] = m2
    mbar_dot[0:2, 0:2] = m1_dot + m2_dot
    mbar_dot[0:2, 2:4] = -m2_dot
    mbar_dot[2:4, 0:2] = -m2_dot
    mbar_dot[2:4, 2:4] = m2_dot
    nbar = np.empty(4)
    nbar[0:2] = n1 + n2
    nbar[2:4] = -n2
    return mbar, mbar_dot, nbar


@kernel
def coupled_inverse_apply(mbar, f):
    """Mbar^-1 f from Mbar's blocks: Mbar = S^T diag(M1, M2) S gives
    Mbar^-1 (a, b) = (M1^-1 (a + b), M1^-1 (a + b) + M2^-1 b)."""
    m2 = mbar[2:4, 2:4].copy()
    m1 = mbar[0:2, 0:2] - m2
    top = matvec(inverse2(m1), f[0:2] + f[2:4])
    out = np.empty(4)
    out[0:2] = top
    out[2:4] = top + matvec(inverse2(m2), f[2:4])
    return out


def split_coordinated_forces(tbar: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(T1, T2) from Tbar = (T1 + T2, -T2), (13)."""
    tbar = np.asarray(tbar, dtype=np.float64)
    return tbar[0:2] + tbar[2:4], -tbar[2:4]


def coordinated_forces(top_master: np.ndarray, slave: np.ndarray) -> np.ndarray:
    """Fbar = (F_H + F_E, -F_E) (or Tbar from T1, T2), (13)."""
    return np.concatenate([np.asarray(top_master) + np.asarray(slave), -np.asarray(slave)])
