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

from teleop_gym.core.jit import kernel
from teleop_gym.model.linalg import matmul, matvec
from teleop_gym.model.velocity_field import velocity_field_jacobian, velocity_field_xy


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
# the linear target's tick as one map (:func:`linear_propagator_into`): R (3x3, row-major),
# g (3), the key it was made for (mass, damping, stiffness, dt, max_substep), a made flag
PROPAGATOR_SIZE = 18
_KEY, _MADE = 12, 17


@kernel
def linear_propagator_into(mass, damping, stiffness, dt, max_substep, cache):
    """The tick's RK4 sub-steps of the target without the field (gamma = 0) as one
    linear map per axis, into ``cache``: ``s <- R s + g a`` for ``s = (xi_d, eta_d,
    lam_d)`` of an axis and its held input acceleration ``a``.

    RK4 on the linear ``s' = A s + e2 a`` (constant ``a``) is exactly
    ``s <- P s + q a`` with ``P = I + hA T``, ``q = h T e2``,
    ``T = I + hA/2 (I + hA/3 (I + hA/4))``; the tick's ``m`` sub-steps compose to
    ``R = P^m``, ``g = (P^(m-1) + ... + I) q``: the same integration as the stages,
    the floating-point rounding only differs (docs/model.md 3a)."""
    steps = max(1, int(np.ceil(dt / max_substep - 1e-9)))
    h = dt / steps
    ha = np.zeros((3, 3))  # h A for (xi_d, eta_d, lam_d)
    ha[0, 1] = h
    ha[1, 1] = -h * damping / mass
    ha[1, 2] = -h * stiffness / mass
    ha[2, 1] = h
    eye = np.eye(3)
    t = eye + ha / 4.0  # Horner's form (no @: numba would call SciPy's BLAS)
    t = eye + matmul(ha / 3.0, t)
    t = eye + matmul(ha / 2.0, t)
    p = eye + matmul(ha, t)
    q = h * t[:, 1]
    r = eye.copy()
    g = np.zeros(3)
    for _ in range(steps):
        g = matvec(p, g) + q
        r = matmul(p, r)
    for i in range(3):
        for j in range(3):
            cache[3 * i + j] = r[i, j]
        cache[9 + i] = g[i]
    cache[_KEY], cache[_KEY + 1], cache[_KEY + 2] = mass, damping, stiffness
    cache[_KEY + 3], cache[_KEY + 4] = dt, max_substep
    cache[_MADE] = 1.0


@kernel
def advance_target(state, n, accel, gamma, mass, damping, stiffness, field, dt, max_substep):
    """Advance the target state in place over ``dt`` by RK4 sub-steps <= max_substep."""
    work = np.empty(TARGET_WORK_SIZE)
    cache = np.zeros(PROPAGATOR_SIZE)
    advance_target_into(
        state, n, accel, gamma, mass, damping, stiffness, field, dt, max_substep, work, cache
    )


@kernel(inline=True)
def advance_target_into(
    state, n, accel, gamma, mass, damping, stiffness, field, dt, max_substep, work, cache
):
    """:func:`advance_target` with the stages in ``work`` (TARGET_WORK_SIZE entries) and
    the linear map of :func:`linear_propagator_into` kept in ``cache`` (PROPAGATOR_SIZE
    entries that persist across ticks, made again when its key changes).

    Without the field (gamma = 0) the tick is that map; with it, the RK4 stages are
    written into five work vectors (the same arithmetic, in the same order, as
    ``state + 0.5 h k1`` ... ``h/6 (k1 + 2 k2 + ...)``)."""
    if gamma == 0.0:
        if not (
            cache[_MADE] == 1.0
            and cache[_KEY] == mass
            and cache[_KEY + 1] == damping
            and cache[_KEY + 2] == stiffness
            and cache[_KEY + 3] == dt
            and cache[_KEY + 4] == max_substep
        ):
            linear_propagator_into(mass, damping, stiffness, dt, max_substep, cache)
        for i in range(n):
            xi, eta, lam = state[i], state[n + i], state[2 * n + i]
            a = accel[i]
            state[i] = cache[0] * xi + cache[1] * eta + cache[2] * lam + cache[9] * a
            state[n + i] = cache[3] * xi + cache[4] * eta + cache[5] * lam + cache[10] * a
            state[2 * n + i] = cache[6] * xi + cache[7] * eta + cache[8] * lam + cache[11] * a
        return
    steps = max(1, int(np.ceil(dt / max_substep - 1e-9)))
    h = dt / steps
    size = 3 * n
    w, k1 = work[0:size], work[size : 2 * size]
    k2, k3, k4 = work[2 * size : 3 * size], work[3 * size : 4 * size], work[4 * size : 5 * size]
    half = 0.5 * h
    sixth = h / 6.0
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
