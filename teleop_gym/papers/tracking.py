"""Single-arm joint tracking: the experiment of [ZAS] section V (docs/model.md 6).

One arm tracks ``q_d(t) = offset + amplitude * sin(omega t + phase)`` (per joint)
under SP-SD+ or S-K'01, sampled at ``dt`` (2.5 ms in [ZAS]) with the torque held,
the plant integrated by RK4 sub-steps.  Logged per tick:
``t, q1, q2, qd1, qd2, tau1, tau2`` (qd = the desired joint position).
"""

from __future__ import annotations

import numpy as np

from teleop_gym.controllers.spsd import advance_filter, spsd_torque
from teleop_gym.core.jit import kernel
from teleop_gym.model.arms import joint_acceleration

TRACKING_COLUMNS = ("t", "q1", "q2", "qd1", "qd2", "tau1", "tau2")


@kernel
def desired_trajectory(trajectory, t):
    """(q_d, q_d', q_d'') of the sinusoid ``[offset(2), amplitude(2), omega(2), phase(2)]``."""
    q = np.empty(2)
    qd = np.empty(2)
    qdd = np.empty(2)
    for i in range(2):
        w = trajectory[4 + i]
        s = np.sin(w * t + trajectory[6 + i])
        c = np.cos(w * t + trajectory[6 + i])
        q[i] = trajectory[i] + trajectory[2 + i] * s
        qd[i] = trajectory[2 + i] * w * c
        qdd[i] = -trajectory[2 + i] * w * w * s
    return q, qd, qdd


@kernel
def _arm_derivative(arm, z, tau):
    out = np.empty(4)
    out[0:2] = z[2:4]
    out[2:4] = joint_acceleration(arm, z[0:2], z[2:4], tau, np.zeros(2))
    return out


@kernel
def run_joint_tracking(arm, sp, trajectory, z, dt, substeps, count, log):
    """Run ``count`` ticks from z = [q, q'] (filter q_c(0) = 0); returns ticks done."""
    qc = np.zeros(2)
    h = dt / substeps
    for k in range(count):
        t = k * dt
        q_des, qd_des, qdd_des = desired_trajectory(trajectory, t)
        tau, qt = spsd_torque(arm, sp, z[0:2], qc, q_des, qd_des, qdd_des)
        advance_filter(sp, qc, qt, dt)
        log[k, 0] = t
        log[k, 1:3] = z[0:2]
        log[k, 3:5] = q_des
        log[k, 5:7] = tau
        for _ in range(substeps):
            k1 = _arm_derivative(arm, z, tau)
            k2 = _arm_derivative(arm, z + 0.5 * h * k1, tau)
            k3 = _arm_derivative(arm, z + 0.5 * h * k2, tau)
            k4 = _arm_derivative(arm, z + h * k3, tau)
            z = z + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        for v in z:
            if not np.isfinite(v):
                return k + 1
    return count


def track(
    arm,
    controller,
    trajectory,
    duration: float,
    dt: float = 2.5e-3,
    substeps: int = 5,
    q0=(0.0, 0.0),
    qd0=(0.0, 0.0),
) -> np.ndarray:
    """Run the tracking experiment; returns the (ticks, 7) log of TRACKING_COLUMNS."""
    count = int(round(duration / dt))
    log = np.empty((count, len(TRACKING_COLUMNS)))
    z = np.array([*q0, *qd0], dtype=np.float64)
    done = run_joint_tracking(
        arm.vector,
        controller.spsd_vector(),
        np.asarray(trajectory, dtype=np.float64),
        z,
        dt,
        substeps,
        count,
        log,
    )
    return log[:done]
