"""The integral terms shared by MIF (34) and UMIF (61) of [TMDB].

Both laws integrate ``e2`` and ``sgn(e2)``; SPEC 7 fixes the discretisation
[choice]: trapezoidal rule over the tick samples, zero at the first tick, with
``sgn(0) = 0``, and the first sample ``e2(t0)`` kept so that ``e2(t) - e2(t0)``
starts at zero (``ubar(t0) = 0``, ``Fhat(t0) = 0`` exactly).
"""

from __future__ import annotations

import numpy as np

from teleop_gym._jit import kernel
from teleop_gym.controllers.layout import (
    S_E2_0,
    S_E2_PREV,
    S_INT_E2,
    S_INT_SGN,
    S_SGN_PREV,
    S_STARTED,
)


@kernel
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
