"""One place that decides how kernels are compiled.

Every per-tick kernel of the suite is decorated with :func:`kernel`: numba's
``njit(cache=True)``, compiled once and cached on disk.  With
``NUMBA_DISABLE_JIT=1`` numba turns the decorator into a no-op and the same code
runs as Python, which the test suite also passes with.

Numba checks a cached kernel against its own source file only, so a kernel that
calls a changed kernel in another file would load stale machine code.  The cache
therefore lives in a folder named by a hash of the source of every kernel module
(unless ``NUMBA_CACHE_DIR`` is set): any change to any kernel starts a new cache.
"""

from __future__ import annotations

import hashlib
import os
from contextlib import contextmanager
from pathlib import Path

import numba
from numba import njit

_PACKAGE = Path(__file__).resolve().parent


def _source_hash() -> str:
    """A hash of every module that defines kernels (the others cannot stale a cache)."""
    digest = hashlib.sha1()
    for path in sorted(_PACKAGE.rglob("*.py")):
        text = path.read_bytes()
        if b"@kernel" in text or path.name == "_jit.py":
            digest.update(path.relative_to(_PACKAGE).as_posix().encode())
            digest.update(text)
    return digest.hexdigest()[:16]


def _cache_root() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "teleop_gym" / f"numba-{numba.__version__}-{_source_hash()}"


_CACHE_DIR = None if os.environ.get("NUMBA_CACHE_DIR") else str(_cache_root())


@contextmanager
def _cache_location():
    if _CACHE_DIR is None:
        yield
        return
    previous = numba.config.CACHE_DIR
    numba.config.CACHE_DIR = _CACHE_DIR
    try:
        yield
    finally:
        numba.config.CACHE_DIR = previous


def parallel_kernel(function, *, cache: bool = True):
    """Compile ``function`` with numba's ``parallel=True`` (its ``prange`` loops run on
    every core), cached like :func:`kernel`."""
    with _cache_location():
        return njit(cache=cache, parallel=True, error_model="numpy")(function)


def kernel(function=None, *, cache: bool = True, inline: bool = False):
    """Compile ``function`` as a (cached) no-Python numba kernel.

    ``inline=True`` inlines it into its callers at numba's IR level (``inline="always"``):
    for the kernels of the hot path, where a call's cost (the reference counting of
    every array argument) is a large part of the work.  An inlined kernel compiles once
    per caller: inlining MIF's tick (loop, plant step, target, RISE terms) cut its
    tick by a quarter (3.5 -> 2.6 us) and made its first, uncached compile 39 -> 55 s.
    """
    if function is None:
        return lambda f: kernel(f, cache=cache, inline=inline)
    with _cache_location():
        return njit(cache=cache, inline="always" if inline else "never", error_model="numpy")(
            function
        )
