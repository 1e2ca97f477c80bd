"""One place that decides how kernels are compiled.

Every per-tick kernel of the suite is decorated with :func:`kernel`: numba's
``njit(cache=True)`` (compiled once, cached on disk).  With ``NUMBA_DISABLE_JIT=1``
numba itself turns the decorator into a no-op and the same code runs as Python,
which the test suite also passes with.
"""

from __future__ import annotations

from numba import njit


def kernel(function):
    """Compile ``function`` as a cached, no-Python numba kernel."""
    return njit(cache=True, fastmath=False)(function)
