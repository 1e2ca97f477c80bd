"""Generalized saturation functions of [ZAS] Definition 1 (docs/model.md 6).

Two families, one code path:

- ``FAMILY_SPSD`` (0), the experiment's: linear up to L, then a tanh knee to M,

      sigma(s) = s                                            |s| <= L
               = sign(s) [L + (M - L) tanh((|s| - L) / (M - L))]   |s| > L

- ``FAMILY_TANH`` (1), S-K'01's: ``sigma(s) = M tanh(s / M)`` (lam = 1 s).

Both are locally Lipschitz, nondecreasing, ``s sigma(s) > 0`` for s != 0 and
bounded by M.
"""

from __future__ import annotations

import numpy as np

from teleop_gym.core.jit import kernel

FAMILY_SPSD, FAMILY_TANH = 0, 1
FAMILIES = {"spsd": FAMILY_SPSD, "sk01": FAMILY_TANH}


@kernel
def saturation(s, bound, linear, family):
    """sigma(s) with bound M = ``bound`` and linear range L = ``linear`` (docs/model.md 6)."""
    if family == FAMILY_TANH:
        return bound * np.tanh(s / bound)
    a = abs(s)
    if a <= linear:
        return s
    knee = bound - linear
    return np.sign(s) * (linear + knee * np.tanh((a - linear) / knee))
