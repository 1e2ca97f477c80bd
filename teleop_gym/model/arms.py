"""Planar revolute 2-link arms: joint-space dynamics and task-space model (docs/model.md 1).

Every arm of the suite has the form (docs/model.md 1, [TMDB] (184), [ZAS] section V)

    D(q) q'' + C(q, q') q' + F q' + g(q) = tau + J(q)^T f_ext

    D(q) = [[a1 + 2 a3 cos q2, a2 + a3 cos q2],
            [a2 + a3 cos q2,   a2          ]]
    C(q, q') = a3 sin q2 [[-q2', -(q1' + q2')],
                          [ q1',   0        ]]
    g(q) = (g1 sin q1 + g2 sin(q1 + q2), g2 sin(q1 + q2))
    F = diag(f1, f2)

so one parameter vector ``[a1, a2, a3, l1, l2, f1, f2, g1, g2]`` describes the
paper arm of [TMDB] and the experimental arm of [ZAS].  Kernels take that vector.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from teleop_gym.core.jit import kernel
from teleop_gym.model.linalg import inverse2, matmul

# indices into an arm parameter vector
A1, A2, A3, L1, L2, F1, F2, G1, G2 = range(9)


# -- scalar kernels: the hot path (plant, loop) allocates nothing -----------------------
# Each returns a tuple of floats and evaluates the same expressions, in the same order,
# as the array kernels below, which wrap them (so both give the same bits).


@kernel(inline=True)
def arm_trig(q0, q1):
    """(sin q1, cos q1, sin(q1 + q2), cos(q1 + q2), sin q2, cos q2) at q = (q0, q1):
    every angle function the kernels below need, evaluated once."""
    q01 = q0 + q1
    return np.sin(q0), np.cos(q0), np.sin(q01), np.cos(q01), np.sin(q1), np.cos(q1)


@kernel(inline=True)
def fk_trig(arm, trig):
    """End-effector position (x, y) [m] from :func:`arm_trig`."""
    s1, c1, s12, c12 = trig[0], trig[1], trig[2], trig[3]
    return arm[L1] * c1 + arm[L2] * c12, arm[L1] * s1 + arm[L2] * s12


@kernel(inline=True)
def jacobian_trig(arm, trig):
    """J(q) row-major as (j00, j01, j10, j11) [m] from :func:`arm_trig`."""
    s1, c1, s12, c12 = trig[0], trig[1], trig[2], trig[3]
    return (
        -arm[L1] * s1 - arm[L2] * s12,
        -arm[L2] * s12,
        arm[L1] * c1 + arm[L2] * c12,
        arm[L2] * c12,
    )


@kernel(inline=True)
def velocity_trig(arm, trig, qd0, qd1):
    """x' = J(q) q' as (x', y') [m/s] from :func:`arm_trig`."""
    j00, j01, j10, j11 = jacobian_trig(arm, trig)
    return 0.0 + j00 * qd0 + j01 * qd1, 0.0 + j10 * qd0 + j11 * qd1


@kernel(inline=True)
def bias_trig(arm, trig, qd0, qd1):
    """C(q, q') q' + F q' + g(q) [N m] as a pair, from :func:`arm_trig`."""
    h = arm[A3] * trig[4]
    c00 = -h * qd1
    c01 = -h * (qd0 + qd1)
    c10 = h * qd0
    c11 = 0.0
    s12 = trig[2]
    g0 = arm[G1] * trig[0] + arm[G2] * s12
    g1 = arm[G2] * s12
    return (
        c00 * qd0 + c01 * qd1 + arm[F1] * qd0 + g0,
        c10 * qd0 + c11 * qd1 + arm[F2] * qd1 + g1,
    )


@kernel(inline=True)
def joint_acceleration_trig(arm, trig, qd0, qd1, tau0, tau1, f0, f1):
    """q'' = D^-1 (tau + J^T f_ext - C q' - F q' - g) as a pair, docs/model.md 1."""
    c2 = trig[5]
    d00 = arm[A1] + 2.0 * arm[A3] * c2
    d01 = arm[A2] + arm[A3] * c2
    d10 = d01
    d11 = arm[A2]
    j00, j01, j10, j11 = jacobian_trig(arm, trig)
    b0, b1 = bias_trig(arm, trig, qd0, qd1)
    r0 = tau0 + j00 * f0 + j10 * f1 - b0
    r1 = tau1 + j01 * f0 + j11 * f1 - b1
    det = d00 * d11 - d01 * d10
    return (d11 * r0 - d01 * r1) / det, (-d10 * r0 + d00 * r1) / det


@kernel(inline=True)
def fk_xy(arm, q0, q1):
    """End-effector position (x, y) [m] at q = (q0, q1)."""
    return fk_trig(arm, arm_trig(q0, q1))


@kernel(inline=True)
def jacobian4(arm, q0, q1):
    """J(q) row-major as (j00, j01, j10, j11) [m]."""
    return jacobian_trig(arm, arm_trig(q0, q1))


@kernel(inline=True)
def task_velocity_xy(arm, q0, q1, qd0, qd1):
    """x' = J(q) q' as (x', y') [m/s]."""
    return velocity_trig(arm, arm_trig(q0, q1), qd0, qd1)


@kernel(inline=True)
def bias_xy(arm, q0, q1, qd0, qd1):
    """C(q, q') q' + F q' + g(q) [N m] as a pair."""
    return bias_trig(arm, arm_trig(q0, q1), qd0, qd1)


@kernel(inline=True)
def joint_acceleration_xy(arm, q0, q1, qd0, qd1, tau0, tau1, f0, f1):
    """q'' as a pair at (q, q'), docs/model.md 1."""
    return joint_acceleration_trig(arm, arm_trig(q0, q1), qd0, qd1, tau0, tau1, f0, f1)


# -- array kernels ----------------------------------------------------------------------


@kernel
def inertia(arm, q):
    """D(q) [kg m^2], docs/model.md 1."""
    c2 = np.cos(q[1])
    d = np.empty((2, 2))
    d[0, 0] = arm[A1] + 2.0 * arm[A3] * c2
    d[0, 1] = arm[A2] + arm[A3] * c2
    d[1, 0] = d[0, 1]
    d[1, 1] = arm[A2]
    return d


@kernel
def inertia_dot(arm, q, qd):
    """d/dt D(q) along q' [kg m^2 / s]."""
    s2 = np.sin(q[1])
    d = np.empty((2, 2))
    d[0, 0] = -2.0 * arm[A3] * s2 * qd[1]
    d[0, 1] = -arm[A3] * s2 * qd[1]
    d[1, 0] = d[0, 1]
    d[1, 1] = 0.0
    return d


@kernel
def coriolis(arm, q, qd):
    """C(q, q') of docs/model.md 1 (Christoffel-consistent: D' - 2C is skew-symmetric)."""
    h = arm[A3] * np.sin(q[1])
    c = np.empty((2, 2))
    c[0, 0] = -h * qd[1]
    c[0, 1] = -h * (qd[0] + qd[1])
    c[1, 0] = h * qd[0]
    c[1, 1] = 0.0
    return c


@kernel
def gravity(arm, q):
    """g(q) [N m]."""
    s12 = np.sin(q[0] + q[1])
    g = np.empty(2)
    g[0] = arm[G1] * np.sin(q[0]) + arm[G2] * s12
    g[1] = arm[G2] * s12
    return g


@kernel
def bias_torque(arm, q, qd):
    """C(q, q') q' + F q' + g(q) [N m]."""
    b = np.empty(2)
    b[0], b[1] = bias_xy(arm, q[0], q[1], qd[0], qd[1])
    return b


@kernel
def forward_kinematics(arm, q):
    """End-effector position x(q) [m]."""
    x = np.empty(2)
    x[0], x[1] = fk_xy(arm, q[0], q[1])
    return x


@kernel
def jacobian(arm, q):
    """J(q) = dx/dq [m]."""
    j = np.empty((2, 2))
    j[0, 0], j[0, 1], j[1, 0], j[1, 1] = jacobian4(arm, q[0], q[1])
    return j


@kernel
def jacobian_dot(arm, q, qd):
    """J'(q, q') = d/dt J along q' [m/s]."""
    s1, c1 = np.sin(q[0]), np.cos(q[0])
    s12, c12 = np.sin(q[0] + q[1]), np.cos(q[0] + q[1])
    w1 = qd[0]
    w12 = qd[0] + qd[1]
    j = np.empty((2, 2))
    j[0, 0] = -arm[L1] * c1 * w1 - arm[L2] * c12 * w12
    j[0, 1] = -arm[L2] * c12 * w12
    j[1, 0] = -arm[L1] * s1 * w1 - arm[L2] * s12 * w12
    j[1, 1] = -arm[L2] * s12 * w12
    return j


@kernel
def joint_acceleration(arm, q, qd, tau, f_ext):
    """q'' = D^-1 (tau + J^T f_ext - C q' - F q' - g), docs/model.md 1."""
    qdd = np.empty(2)
    qdd[0], qdd[1] = joint_acceleration_xy(
        arm, q[0], q[1], qd[0], qd[1], tau[0], tau[1], f_ext[0], f_ext[1]
    )
    return qdd


@kernel(inline=True)
def _mm2(a, b):
    """a b for 2x2 matrices as row-major 4-tuples (linalg.matmul's sums, in its order)."""
    return (
        0.0 + a[0] * b[0] + a[1] * b[2],
        0.0 + a[0] * b[1] + a[1] * b[3],
        0.0 + a[2] * b[0] + a[3] * b[2],
        0.0 + a[2] * b[1] + a[3] * b[3],
    )


@kernel(inline=True)
def _mv2(m, v0, v1):
    """m v for a 2x2 row-major 4-tuple (linalg.matvec's sums, in its order)."""
    return 0.0 + m[0] * v0 + m[1] * v1, 0.0 + m[2] * v0 + m[3] * v1


@kernel(inline=True)
def task_space_model_xy(arm, q0, q1, qd0, qd1):
    """:func:`task_space_model` in floats, (Mx, Nx, Mx') as row-major 4-tuples and a
    pair: the same expressions in the same order as the array kernels it replaces
    (inertia, inertia_dot, jacobian, jacobian_dot, linalg's inverse2, matmul,
    matvec), with nothing allocated."""
    c2 = np.cos(q1)
    d = (arm[A1] + 2.0 * arm[A3] * c2, arm[A2] + arm[A3] * c2, 0.0, arm[A2])
    d = (d[0], d[1], d[1], d[3])
    s2 = np.sin(q1)
    dd01 = -arm[A3] * s2 * qd1
    dd = (-2.0 * arm[A3] * s2 * qd1, dd01, dd01, 0.0)
    j = jacobian4(arm, q0, q1)
    s1, c1 = np.sin(q0), np.cos(q0)
    s12, c12 = np.sin(q0 + q1), np.cos(q0 + q1)
    w1, w12 = qd0, qd0 + qd1
    jd = (
        -arm[L1] * c1 * w1 - arm[L2] * c12 * w12,
        -arm[L2] * c12 * w12,
        -arm[L1] * s1 * w1 - arm[L2] * s12 * w12,
        -arm[L2] * s12 * w12,
    )
    det = j[0] * j[3] - j[1] * j[2]
    ji = (j[3] / det, -j[1] / det, -j[2] / det, j[0] / det)
    jit = (ji[0], ji[2], ji[1], ji[3])
    mx = _mm2(_mm2(jit, d), ji)
    b0, b1 = bias_xy(arm, q0, q1, qd0, qd1)
    v0, v1 = _mv2(jd, qd0, qd1)
    t0, t1 = _mv2(jit, b0, b1)
    u0, u1 = _mv2(mx, v0, v1)
    nx = (t0 - u0, t1 - u1)
    p = _mm2(_mm2(ji, jd), ji)
    jid = (-p[0], -p[1], -p[2], -p[3])  # d/dt J^-1
    jidt = (jid[0], jid[2], jid[1], jid[3])
    x = _mm2(_mm2(jidt, d), ji)
    y = _mm2(_mm2(jit, dd), ji)
    z = _mm2(_mm2(jit, d), jid)
    mxd = (x[0] + y[0] + z[0], x[1] + y[1] + z[1], x[2] + y[2] + z[2], x[3] + y[3] + z[3])
    return mx, nx, mxd


@kernel
def task_space_model(arm, q, qd):
    """Task-space model of docs/model.md 1: (Mx, Nx, Mx') at (q, q').

    Mx  = J^-T D J^-1                            [kg]
    Nx  = J^-T (C q' + F q' + g) - Mx J' q'      [N]
    Mx' = d/dt Mx, exact by the product rule with d/dt J^-1 = -J^-1 J' J^-1.
    Callers make sure J is regular (|sin q2| above the singularity margin).
    """
    m, n, md = task_space_model_xy(arm, q[0], q[1], qd[0], qd[1])
    mx, nx, mxd = np.empty((2, 2)), np.empty(2), np.empty((2, 2))
    mx[0, 0], mx[0, 1], mx[1, 0], mx[1, 1] = m
    nx[0], nx[1] = n
    mxd[0, 0], mxd[0, 1], mxd[1, 0], mxd[1, 1] = md
    return mx, nx, mxd


@kernel
def task_inertia(arm, q):
    """Mx = J^-T D J^-1 alone [kg] (the plant's force scaling needs no more)."""
    ji = inverse2(jacobian(arm, q))
    return matmul(matmul(ji.T.copy(), inertia(arm, q)), ji)


@kernel
def inverse_kinematics(arm, x, elbow):
    """Joint angles reaching x on the elbow branch sign(sin q2) = elbow.

    Returns (q, ok); ok is False outside the reachable annulus.
    """
    l1, l2 = arm[L1], arm[L2]
    r2 = x[0] * x[0] + x[1] * x[1]
    c2 = (r2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)
    q = np.zeros(2)
    if c2 < -1.0 or c2 > 1.0:
        return q, False
    s2 = elbow * np.sqrt(max(0.0, 1.0 - c2 * c2))
    q[1] = np.arctan2(s2, c2)
    q[0] = np.arctan2(x[1], x[0]) - np.arctan2(l2 * s2, l1 + l2 * c2)
    return q, True


@dataclass(frozen=True)
class ArmModel:
    """Parameters of one planar 2-link arm (docs/model.md 1); ``vector`` feeds the kernels."""

    name: str
    a1: float  # [kg m^2]
    a2: float  # [kg m^2]
    a3: float  # [kg m^2]
    l1: float  # [m]
    l2: float  # [m]
    friction: tuple[float, float] = (0.0, 0.0)  # viscous, [N m s]
    gravity: tuple[float, float] = (0.0, 0.0)  # g1, g2 [N m]
    torque_bounds: tuple[float, float] | None = None  # [N m]
    property_constants: dict = field(default_factory=dict)  # as printed by a paper

    @property
    def vector(self) -> np.ndarray:
        return np.array(
            [self.a1, self.a2, self.a3, self.l1, self.l2, *self.friction, *self.gravity],
            dtype=np.float64,
        )

    @property
    def reach(self) -> float:
        return self.l1 + self.l2

    def replace(self, **changes) -> ArmModel:
        from dataclasses import replace

        return replace(self, **changes)


def paper_arm(**changes) -> ArmModel:
    """The master and slave of [TMDB] (184), read as docs/model.md 1a:
    p = (3.12, 0.75, 1.0), l = 1 m."""
    arm = ArmModel("paper_arm", 3.12, 0.75, 1.0, 1.0, 1.0)
    return arm.replace(**changes) if changes else arm


def zas_arm(**changes) -> ArmModel:
    """The direct-drive arm of [ZAS] section V (docs/model.md 1b), with its torque bounds."""
    arm = ArmModel(
        "zas_arm",
        a1=2.351,  # D11 = a1 + 2 a3 cos q2 = 2.351 + 0.168 cos q2
        a2=0.102,
        a3=0.084,
        l1=0.45,
        l2=0.45,
        friction=(2.288, 0.175),
        gravity=(38.465, 1.825),
        torque_bounds=(150.0, 15.0),
        property_constants={
            "d_m": 0.07,
            "d_M": 2.5,
            "k_c": 0.1422,
            "gamma": (40.29, 1.83),
            "f_m": 0.175,
            "f_M": 2.288,
        },
    )
    return arm.replace(**changes) if changes else arm


ARMS = {"paper_arm": paper_arm, "zas_arm": zas_arm}


def make_arm(name: str, **changes) -> ArmModel:
    """Arm by name (``paper_arm``, ``zas_arm``); an unknown name lists the known ones."""
    if name not in ARMS:
        raise ValueError(f"unknown arm {name!r}; known arms: {sorted(ARMS)}")
    return ARMS[name](**changes)
