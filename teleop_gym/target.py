"""Target systems of [TMDB] (docs/model.md 3b, 3c, 5a), advanced over one control tick.

Both target systems have the form, with xi_d, eta_d, lam_d in R^n (n = 2 or 4):

    xi_d'  = gamma (phi(xi_d[0:2]), 0) + eta_d                  (20), (48)
    eta_d' = a - (B_T eta_d + K_T lam_d) / M_T                  (21)-(23), (49)-(50)
    lam_d' = eta_d

with ``a`` the input acceleration held over the tick:

- MIF (3b), n = 2: ``a = (F_H + F_E) / M_T``                     (21)
- UMIF, paper target (3c), n = 4: ``a = Mbar^-1 Fhat``   (49), as (Mbar M_T^-1)^-1 = M_T Mbar^-1
- UMIF with force reflection (5a), n = 2: ``a = Fhat_top / M_T``

The field is stiff (radial rate 2400 1/s for the paper circle, docs/model.md 3a), so the
tick is cut into RK4 sub-steps of at most ``max_substep`` (default 0.1 ms).
``M_T, B_T, K_T`` are isotropic (scalar times identity) [choice].
The state array is ``[xi_d (n), eta_d (n), lam_d (n)]``.
"""

from __future__ import annotations

import numpy as np

from teleop_gym._jit import kernel
from teleop_gym.velocity_field import velocity_field_jacobian, velocity_field_xy


@kernel(inline=True)
def linear_derivative_into(state, n, accel, mass, damping, stiffness, out):
    """d/dt [xi_d, eta_d, lam_d] without the field (gamma = 0) into ``out``."""
    for i in range(n):
        eta = state[n + i]
        out[i] = eta
        out[n + i] = accel[i] - (damping * eta + stiffness * state[2 * n + i]) / mass
        out[2 * n + i] = eta


@kernel(inline=True)
def target_derivative_into(state, n, accel, gamma, mass, damping, stiffness, field, out):
    """d/dt [xi_d, eta_d, lam_d] into ``out`` (see the module docstring)."""
    linear_derivative_into(state, n, accel, mass, damping, stiffness, out)
    if gamma != 0.0:
        phi0, phi1 = velocity_field_xy(field, state[0], state[1])
        out[0] += gamma * phi0
        out[1] += gamma * phi1


@kernel
def target_derivative(state, n, accel, gamma, mass, damping, stiffness, field):
    """d/dt [xi_d, eta_d, lam_d] (see the module docstring)."""
    out = np.empty(3 * n)
    target_derivative_into(state, n, accel, gamma, mass, damping, stiffness, field, out)
    return out


TARGET_WORK_SIZE = 60  # five stage vectors of 3 n, n <= 4


@kernel
def advance_target(state, n, accel, gamma, mass, damping, stiffness, field, dt, max_substep):
    """Advance the target state in place over ``dt`` by RK4 sub-steps <= max_substep."""
    work = np.empty(TARGET_WORK_SIZE)
    advance_target_into(
        state, n, accel, gamma, mass, damping, stiffness, field, dt, max_substep, work
    )


@kernel(inline=True)
def advance_target_into(
    state, n, accel, gamma, mass, damping, stiffness, field, dt, max_substep, work
):
    """:func:`advance_target` with the stages in ``work`` (TARGET_WORK_SIZE entries).

    The stages are written into five work vectors (the same arithmetic, in the same
    order, as ``state + 0.5 h k1`` ... ``h/6 (k1 + 2 k2 + ...)``)."""
    steps = max(1, int(np.ceil(dt / max_substep - 1e-9)))
    h = dt / steps
    size = 3 * n
    w, k1 = work[0:size], work[size : 2 * size]
    k2, k3, k4 = work[2 * size : 3 * size], work[3 * size : 4 * size], work[4 * size : 5 * size]
    half = 0.5 * h
    sixth = h / 6.0
    if gamma == 0.0:  # the same stages without the field's branch (faster, same bits)
        for _ in range(steps):
            linear_derivative_into(state, n, accel, mass, damping, stiffness, k1)
            for i in range(size):
                w[i] = state[i] + half * k1[i]
            linear_derivative_into(w, n, accel, mass, damping, stiffness, k2)
            for i in range(size):
                w[i] = state[i] + half * k2[i]
            linear_derivative_into(w, n, accel, mass, damping, stiffness, k3)
            for i in range(size):
                w[i] = state[i] + h * k3[i]
            linear_derivative_into(w, n, accel, mass, damping, stiffness, k4)
            for i in range(size):
                state[i] += sixth * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        return
    for _ in range(steps):
        target_derivative_into(state, n, accel, gamma, mass, damping, stiffness, field, k1)
        for i in range(size):
            w[i] = state[i] + half * k1[i]
        target_derivative_into(w, n, accel, gamma, mass, damping, stiffness, field, k2)
        for i in range(size):
            w[i] = state[i] + half * k2[i]
        target_derivative_into(w, n, accel, gamma, mass, damping, stiffness, field, k3)
        for i in range(size):
            w[i] = state[i] + h * k3[i]
        target_derivative_into(w, n, accel, gamma, mass, damping, stiffness, field, k4)
        for i in range(size):
            state[i] += sixth * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])


@kernel
def target_velocity_acceleration(state, n, accel, gamma, mass, damping, stiffness, field):
    """(xi_d', xi_d'') of the target at its current state (xi_d'' exact, docs/model.md 3a)."""
    d = target_derivative(state, n, accel, gamma, mass, damping, stiffness, field)
    velocity = d[0:n].copy()
    acceleration = d[n : 2 * n].copy()  # eta_d'
    if gamma != 0.0:
        jac = velocity_field_jacobian(field, state[0:2])
        for i in range(2):
            acceleration[i] += gamma * (jac[i, 0] * velocity[0] + jac[i, 1] * velocity[1])
    return velocity, acceleration
