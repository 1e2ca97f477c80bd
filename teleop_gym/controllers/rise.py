"""The pieces MIF (34) and UMIF (61) of [TMDB] share: errors, integral terms, output.

Both laws integrate ``e2`` and ``sgn(e2)``; docs/model.md 7 fixes the discretisation
[choice]: trapezoidal rule over the tick samples, zero at the first tick, with
``sgn(0) = 0``, and the first sample ``e2(t0)`` kept so that ``e2(t) - e2(t0)``
starts at zero (``ubar(t0) = 0``, ``Fhat(t0) = 0`` exactly).
"""

from __future__ import annotations

import numpy as np

from teleop_gym.controllers.layout import (
    S_E2_0,
    S_E2_PREV,
    S_INT_E2,
    S_INT_SGN,
    S_SGN_PREV,
    S_STARTED,
)
from teleop_gym.core.jit import kernel
from teleop_gym.model.loop import O_E11, O_E12, O_T1, O_T2, O_XI_D, O_XI_D_DOT


@kernel(inline=True)
def update_integrals(state, e2, n, dt):
    """Advance ``Int e2`` and ``Int sgn(e2)`` to this tick (in place in ``state``)."""
    first = state[S_STARTED] == 0.0
    for i in range(n):
        sgn = np.sign(e2[i])
        if first:
            state[S_E2_0 + i] = e2[i]
            state[S_INT_E2 + i] = 0.0
            state[S_INT_SGN + i] = 0.0
        else:
            state[S_INT_E2 + i] += 0.5 * dt * (state[S_E2_PREV + i] + e2[i])
            state[S_INT_SGN + i] += 0.5 * dt * (state[S_SGN_PREV + i] + sgn)
        state[S_E2_PREV + i] = e2[i]
        state[S_SGN_PREV + i] = sgn
    state[S_STARTED] = 1.0


@kernel(inline=True)
def rise_term(state, e2, gain, alpha, beta, dt):
    """``gain [e2 - e2(t0) + alpha Int e2] + beta Int sgn(e2)`` after this tick's
    integral update: MIF's ubar (34) with alpha1, UMIF's -Fhat (61) with alpha = 1."""
    out = np.empty(4)
    rise_term_into(state, e2, gain, alpha, beta, dt, out)
    return out


@kernel(inline=True)
def rise_term_into(state, e2, gain, alpha, beta, dt, out):
    """:func:`rise_term` into ``out`` (4 entries)."""
    update_integrals(state, e2, 4, dt)
    for i in range(4):
        out[i] = gain * (e2[i] - state[S_E2_0 + i] + alpha * state[S_INT_E2 + i])
        out[i] += beta * state[S_INT_SGN + i]


@kernel(inline=True)
def coordination_errors(target, xi_dot, xm, xm_dot, xs, xs_dot):
    """(e1, e1') of (4)-(5), (40)-(41): e11 = xi_d - xm, e12 = xs - xm (for UMIF
    ``xi2 - (xm - xs + xi2)``, the same), and their rates from the measured velocities."""
    e1 = np.empty(4)
    e1_dot = np.empty(4)
    coordination_errors_into(target, xi_dot, xm, xm_dot, xs, xs_dot, e1, e1_dot)
    return e1, e1_dot


@kernel(inline=True)
def coordination_errors_into(target, xi_dot, xm, xm_dot, xs, xs_dot, e1, e1_dot):
    """:func:`coordination_errors` into ``e1``, ``e1_dot`` (4 entries each)."""
    for i in range(2):
        e1[i] = target[i] - xm[i]
        e1[2 + i] = xs[i] - xm[i]
        e1_dot[i] = xi_dot[i] - xm_dot[i]
        e1_dot[2 + i] = xs_dot[i] - xm_dot[i]


@kernel(inline=True)
def write_coordination_output(out, tbar, target, xi_dot, e1):
    """T1 = Tbar_top + Tbar_bottom, T2 = -Tbar_bottom (13), and the logged target and errors."""
    for i in range(2):
        out[O_T1 + i] = tbar[i] + tbar[2 + i]
        out[O_T2 + i] = -tbar[2 + i]
        out[O_XI_D + i] = target[i]
        out[O_XI_D_DOT + i] = xi_dot[i]
        out[O_E11 + i] = e1[i]
        out[O_E12 + i] = e1[2 + i]
