"""One place that decides how kernels are compiled.

Every per-tick kernel of the suite is decorated with :func:`kernel`: numba's
``njit(cache=True)``, compiled once and cached on disk.  With
``NUMBA_DISABLE_JIT=1`` numba turns the decorator into a no-op and the same code
runs as Python, which the test suite also passes with.

Numba checks a cached kernel against its own source file only, so a kernel that
calls a changed kernel in another file would load stale machine code.  The cache
therefore lives in a folder named by a hash of the source of every kernel module
(unless ``NUMBA_CACHE_DIR`` is set): any change to any kernel starts a new cache.

Compiling is the one long silent wait of a first run (every kernel: several minutes
in one process, about 5 min on 2 cores through ``teleop-gym compile``; once per machine
and release).  A listener on numba's
compile events says so on stderr when the first kernel of a process compiles (the
cache's location included), and every ``PROGRESS_EVERY`` seconds while compiling
goes on (from a daemon thread: one kernel can take half a minute);
a run that finds every kernel cached prints nothing.  ``TELEOP_GYM_QUIET=1`` silences it.
"""

from __future__ import annotations

import copy
import hashlib
import os
import sys
import threading
import time
from contextlib import contextmanager
from pathlib import Path

import numba
from numba import njit

_PACKAGE = Path(__file__).resolve().parents[1]  # teleop_gym/


def _source_hash() -> str:
    """A hash of every module that defines kernels or numba intrinsics (the others
    cannot stale a cache)."""
    digest = hashlib.sha1()
    for path in sorted(_PACKAGE.rglob("*.py")):
        text = path.read_bytes()
        name = path.relative_to(_PACKAGE).as_posix()
        if b"@kernel" in text or b"@intrinsic" in text or name == "core/jit.py":
            digest.update(name.encode())
            digest.update(text)
    return digest.hexdigest()[:16]


def _cache_root() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "teleop_gym" / f"numba-{numba.__version__}-{_source_hash()}"


_CACHE_DIR = None if os.environ.get("NUMBA_CACHE_DIR") else str(_cache_root())


def cache_folder() -> Path | None:
    """The kernels' cache folder (None where ``NUMBA_CACHE_DIR`` chooses it)."""
    return None if _CACHE_DIR is None else Path(_CACHE_DIR)


def _compiled_all_mark() -> Path | None:
    folder = cache_folder()
    return None if folder is None else folder / "compiled-all"


def compiled_all() -> bool:
    """Whether ``teleop-gym compile`` has filled this cache (its mark is there)."""
    mark = _compiled_all_mark()
    return mark is not None and mark.is_file()


def mark_compiled_all() -> None:
    mark = _compiled_all_mark()
    if mark is not None:
        mark.parent.mkdir(parents=True, exist_ok=True)
        mark.write_text(f"numba {numba.__version__}\n")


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


PROGRESS_EVERY = 5.0  # [s] between the compile notices of one process


class _CompileNotice:
    """numba's ``numba:compile`` events -> a line on stderr at the first compile of a
    process and every :data:`PROGRESS_EVERY` s while a compile goes on.

    numba fires the event for a real compile only (a kernel loaded from the cache
    fires none), nested once per kernel that a kernel calls: the depth counts them.
    """

    def __init__(self, stream=None, watch: bool = True):
        self.stream = stream
        self.watch = watch  # False: no thread (tests call tick themselves)
        self.depth = 0
        self.kernels = 0  # outermost compiles finished in this process
        self.started = None  # time of the first compile
        self.last_notice = 0.0
        self.current = ""  # the outermost kernel compiling now

    def _say(self, text: str) -> None:
        stream = self.stream or sys.stderr
        print(f"teleop_gym: {text}", file=stream, flush=True)

    def on_start(self, name: str) -> None:
        now = time.perf_counter()
        if self.depth == 0:
            self.current = name
        if self.started is None:
            self.started = self.last_notice = now
            where = _CACHE_DIR or os.environ.get("NUMBA_CACHE_DIR") or "numba's default"
            self._say(
                "compiling the numba kernels (once per machine and release: several "
                f"minutes for every kernel in one process, `teleop-gym compile` does it "
                f"on every core in about 5 min on 2); cache: {where}"
            )
            if self.watch:
                threading.Thread(target=self._watch, name="compile-notice", daemon=True).start()
        self.depth += 1

    def on_end(self) -> None:
        self.depth = max(0, self.depth - 1)
        if self.depth == 0:
            self.kernels += 1

    def tick(self, now: float) -> None:
        """While a compile goes on, a line every :data:`PROGRESS_EVERY` s."""
        if self.depth > 0 and now - self.last_notice >= PROGRESS_EVERY:
            self.last_notice = now
            self._say(
                f"still compiling: {self.kernels} kernel(s) done in {now - self.started:.0f} s, "
                f"now {self.current}"
            )

    def _watch(self) -> None:  # a daemon thread: numba's compiler lets it run
        while True:
            time.sleep(0.5)
            self.tick(time.perf_counter())


def _install_notice() -> _CompileNotice | None:
    if numba.config.DISABLE_JIT:  # numba's own reading of NUMBA_DISABLE_JIT
        return None
    if os.environ.get("TELEOP_GYM_QUIET", "0") not in ("", "0"):
        return None
    from numba.core import event

    notice = _CompileNotice()

    class _Listener(event.Listener):
        def on_start(self, ev):
            dispatcher = ev.data.get("dispatcher") if isinstance(ev.data, dict) else None
            function = getattr(dispatcher, "py_func", None)
            notice.on_start(getattr(function, "__qualname__", None) or "a kernel")

        def on_end(self, ev):
            notice.on_end()

    event.register("numba:compile", _Listener())
    return notice


COMPILE_NOTICE = _install_notice()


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


# -- a faster inliner for the suite's own processes -----------------------------------
#
# numba inlines a kernel marked ``inline="always"`` by copying the callee's IR block by
# block (``InlineWorker.inline_ir``), and each block's ``copy.deepcopy`` copies the
# function's whole scope, every variable of the callee and of everything inlined into
# it: blocks x variables per call site.  Deep in the tick (an RK4 step inlined into a
# loop, the plant's forces inlined into each stage) that is most of a loop's compile:
# for MIF's field loop, numba's inline pass took 21 s of its 41 s, 51 % of the calls
# profiled were ``deepcopy``.  :func:`share_scope_copies` makes the blocks of one
# copy share one copy of the scope, as a single ``deepcopy`` of all the blocks would.
# The IR that reaches typing is the same (each block still gets its own statements and
# variables; the copied scope is the caller's again once the blocks are merged), and
# so is the machine code: every kernel of the suite is checked bit for bit by the
# seeded-episode hashes, compiled this way in the test suite's pool.

_SHARED_SCOPES = threading.local()


def _scope_deepcopy(scope, memo):
    shared = getattr(_SHARED_SCOPES, "copies", None)
    if shared is not None and id(scope) in shared:
        result = shared[id(scope)][1]
        memo[id(scope)] = result
        return result
    result = type(scope).__new__(type(scope))
    memo[id(scope)] = result
    if shared is not None:
        shared[id(scope)] = (scope, result)  # (the original kept alive: its id is the key)
    for key, value in scope.__dict__.items():
        setattr(result, key, copy.deepcopy(value, memo))
    return result


def share_scope_copies() -> bool:
    """Install the inliner's shared scope copy (see above) in this process; returns
    whether it is installed.  Called in the processes that are this suite's own: the
    ``teleop-gym`` command and its compile pool.  A program that imports the package
    (``gym.make`` in a user's script) keeps numba as it is.  A numba whose inliner or
    scope differ from what this was written against (0.68) is left alone."""
    from numba.core import inline_closurecall, ir

    worker = inline_closurecall.InlineWorker
    if not hasattr(worker, "inline_ir"):
        return False
    if getattr(worker.inline_ir, "_teleop_gym_shared_scopes", False):
        return True
    if "__deepcopy__" in vars(ir.Scope):
        return False
    original = worker.inline_ir

    def inline_ir(self, *args, **kwargs):
        outer = getattr(_SHARED_SCOPES, "copies", None)
        _SHARED_SCOPES.copies = {}  # one inlining's copies share their scope copies
        try:
            return original(self, *args, **kwargs)
        finally:
            _SHARED_SCOPES.copies = outer

    inline_ir._teleop_gym_shared_scopes = True
    ir.Scope.__deepcopy__ = _scope_deepcopy
    worker.inline_ir = inline_ir
    return True
