"""Property constants of an arm model and [ZAS]'s sufficient conditions (docs/model.md 6).

[ZAS] bounds its model by constants: ``d_m I <= D(q) <= d_M I``,
``||C(q, x) y|| <= k_c ||x|| ||y||``, ``|g_i(q)| <= gamma_i``,
``f_m <= F_ii <= f_M``.  :func:`property_constants` computes them from the model
(sampling q and unit vectors), beside the values a paper prints.
"""

from __future__ import annotations

import numpy as np

from teleop_gym.controllers.base import Condition
from teleop_gym.model.arms import ArmModel


def property_constants(arm: ArmModel, samples: int = 721) -> dict:
    """d_m, d_M, k_c, gamma_i, f_m, f_M of ``arm`` computed from its model."""
    q2 = np.linspace(0.0, 2.0 * np.pi, samples)
    c2 = np.cos(q2)
    d11, d12, d22 = arm.a1 + 2 * arm.a3 * c2, arm.a2 + arm.a3 * c2, np.full_like(c2, arm.a2)
    mean = 0.5 * (d11 + d22)
    radius = np.sqrt(0.25 * (d11 - d22) ** 2 + d12**2)
    # C(q, x) y = a3 sin q2 (-x2 y1 - (x1 + x2) y2, x1 y1): largest over unit x, y at |sin q2| = 1
    angle = np.linspace(0.0, 2.0 * np.pi, 361)
    x1, x2 = np.cos(angle)[:, None], np.sin(angle)[:, None]
    y1, y2 = np.cos(angle)[None, :], np.sin(angle)[None, :]
    norm = np.hypot(-x2 * y1 - (x1 + x2) * y2, x1 * y1)
    return {
        "d_m": float(np.min(mean - radius)),
        "d_M": float(np.max(mean + radius)),
        "k_c": float(abs(arm.a3) * norm.max()),
        "gamma": (abs(arm.gravity[0]) + abs(arm.gravity[1]), abs(arm.gravity[1])),
        "f_m": float(min(arm.friction)),
        "f_M": float(max(arm.friction)),
    }


def needs(left: str, a: float, relation: str, right: str, b: float) -> str:
    """The condition and both sides' values, true or not: 'needs x < y: x = 1, y = 2'."""
    return f"needs {left} {relation} {right}: {left} = {a:.4g}, {right} = {b:.4g}"


def spsd_conditions(
    arm: ArmModel,
    bounds1,
    bounds2,
    torque_bounds,
    max_velocity: float,
    max_acceleration: float,
    side: str = "",
) -> list[Condition]:
    """Assumption 1, Assumption 2 and (9) of [ZAS], with computed and printed constants;
    ``side`` names the arm (master, slave) in each condition."""
    found = []
    arm_name = f"{side} arm, " if side else ""
    sets = [("model", property_constants(arm))]
    if arm.property_constants:
        sets.append(("printed", arm.property_constants))
    for label, k in sets:
        for i in range(2):
            t_i, g_i = torque_bounds[i], k["gamma"][i]
            found.append(
                Condition(
                    f"Assumption 1, {arm_name}joint {i + 1} ({label} constants)",
                    t_i > g_i,
                    needs(f"T_{i + 1}", t_i, ">", f"gamma_{i + 1}", g_i),
                    "[ZAS] Assumption 1",
                )
            )
        limit = k["f_m"] / k["k_c"] if k["k_c"] > 0 else np.inf
        found.append(
            Condition(
                f"Assumption 2, {arm_name}({label} constants)".replace(", (", " ("),
                max_velocity < limit,
                needs("B_dv", max_velocity, "<", "f_m / k_c", limit),
                "[ZAS] Assumption 2",
            )
        )
        for i in range(2):
            room = (
                torque_bounds[i]
                - k["d_M"] * max_acceleration
                - k["k_c"] * max_velocity**2
                - k["f_M"] * max_velocity
                - k["gamma"][i]
            )
            total = bounds1[i] + bounds2[i]
            found.append(
                Condition(
                    f"(9), {arm_name}joint {i + 1} ({label} constants)",
                    total < room,
                    needs(
                        f"M_1{i + 1} + M_2{i + 1}",
                        total,
                        "<",
                        "T - d_M B_da - k_c B_dv^2 - f_M B_dv - gamma",
                        room,
                    ),
                    "[ZAS] (9)",
                )
            )
    return found


# -- sampled-data stability (docs/configuration.md, "Ranges that run") -----------------
RK4_REAL_LIMIT = 2.785293563405282  # RK4 is stable on the real axis for -2.785 <= h lambda <= 0
RK4_IMAGINARY_LIMIT = 2.8284271247461903  # and on the imaginary axis for |h omega| <= 2 sqrt 2


def rk4_growth(z: complex) -> float:
    """|R(z)|, RK4's growth per step on y' = lambda y with z = h lambda."""
    return abs(1 + z + z * z / 2 + z**3 / 6 + z**4 / 24)


def target_substep(dt_control: float, max_substep: float) -> float:
    """The target system's RK4 sub-step h: the tick cut into equal steps <= max_substep."""
    return dt_control / max(1, int(np.ceil(dt_control / max_substep - 1e-9)))


def target_growth(mass: float, damping: float, stiffness: float, h: float) -> float:
    """The largest RK4 growth |R(h lambda)| over the target system's two eigenvalues
    lambda of M_T s^2 + B_T s + K_T = 0 (at most 1: the sampled target is stable)."""
    roots = np.roots([mass, damping, stiffness]) if stiffness or damping else np.zeros(1)
    return max(rk4_growth(complex(h * r)) for r in roots)


def coupled_inertia_min(arms, joints) -> float:
    """The smallest eigenvalue [kg] of the coupled arms' inertia in the coordination
    coordinates x = (xm, xm - xs): [[L_m + L_s, -L_s], [-L_s, L_s]], L an arm's
    task-space inertia J^-T D J^-1 at ``joints`` (qm, qm', qs, qs')."""
    from teleop_gym.model.arms import task_inertia

    joints = np.asarray(joints, dtype=np.float64)
    lm = task_inertia(arms[0].vector, joints[0:2])
    ls = task_inertia(arms[1].vector, joints[4:6])
    coupled = np.block([[lm + ls, -ls], [-ls, ls]])
    return float(np.linalg.eigvalsh(coupled).min())
