"""``teleop-gym compile``: compile every kernel once, ahead of use, on every core.

A first run on a machine compiles the numba kernels as it meets them, one core, a
minute or more for each controller's loop (numba's typing of the loop with its
inlined tick is most of it). This command meets them all at once instead: a pool of
``jobs`` processes takes the parts below, the longest first, each part a path
through the suite (a controller's field loop through every current id, its pymunk
scene loop through the groove, its batched loop through the native vector env, its
two sites over a channel (free and in a scene), and
the papers' runs). What they compile lands in the cache of :mod:`teleop_gym.core.jit`,
which every later process loads. The test suite calls it before its workers start
(tests/conftest.py), so that no two workers compile the same kernel.

The pool's processes run with SciPy hidden (as on a machine without it): numba
would send a kernel's 2-D ``@`` or ``np.linalg`` to SciPy's BLAS, a dependency
nobody declared, and such a kernel fails to compile here instead of on a user's
machine.  They also run numba's inliner without its quadratic copies of a scope
(:func:`teleop_gym.core.jit.share_scope_copies`: the same machine code, a cold
compile of every part 332 -> 186 s on 2 cores), and a scene's loop calls its
controller's loop with a typed count, not a literal 1 that would compile that loop
a second time (186 -> 156 s).
"""

from __future__ import annotations

import os
import sys
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool

HEARTBEAT = 5.0  # [s] between "still compiling" lines (no silent wait over 5 s)
# every part, the longest first (seconds to compile, measured cold on 2 cores with the
# pool's inliner, 2026-12-24, with the vector env's compiled batches: 289 s in all)
PARTS = (
    "mif_channel",  # ~130 s: the two sites over the channel (teleop_gym.channel), free
    "umif_channel",  # and in a scene, their batched loop and the delay ids' compiled steps
    "spsd_channel",  # ~100 s
    "mif",  # ~40 s: a controller's tick is inlined into each of its loops
    "umif",  # ~30 s
    "spsd",  # ~25 s
    "mif_batch",  # ~30-35 s each: the native vector env's loop and compiled batches
    "umif_batch",
    "spsd_batch",
    "mif_scene",  # ~5 s each (a pymunk scene's loop calls the field loop too)
    "umif_scene",
    "spsd_scene",
    "papers",  # ~5 s: the [ZAS] tracking experiment
)
FIELD_IDS = (
    "TeleopGym/ContourFollowing-v2",
    "TeleopGym/ContourFollowingAssisted-v4",
    "TeleopGym/ContourFollowingPaper-v3",
    "TeleopGym/AssistedContour-v4",
    "TeleopGym/AssistedIntent-v3",
)
SCENE_IDS = ("TeleopGym/ContourFollowingGroove-v2",)
DELAY_IDS = ("TeleopGym/ContourFollowingDelay-v0", "TeleopGym/AssistedIntentDelay-v2")


def _steps(env, count: int = 2) -> None:
    import numpy as np

    env.reset(seed=0)
    action = np.zeros(env.action_space.shape, np.float32)
    for _ in range(count):
        env.step(action)
    env.close()


def warm_part(part: str) -> None:
    """Meet every kernel of one part (see :data:`PARTS`)."""
    import gymnasium as gym

    import teleop_gym  # noqa: F401  (registers the ids)

    if part not in PARTS:
        raise ValueError(f"compile part {part!r}; allowed: {list(PARTS)}")
    if part == "papers":
        from teleop_gym.controllers import make_controller
        from teleop_gym.model.arms import zas_arm
        from teleop_gym.papers.tracking import track

        track(zas_arm(), make_controller("spsd"), [0.7, 0, 1, 1, 1, 1, 0, 1.5], 0.01)
        return
    controller, _, kind = part.partition("_")
    config = {"controller": controller}
    if kind == "channel":
        from teleop_gym.simulation.build import build

        for world in ("free", "wall"):
            channel = {"two_sites": True}
            build({**config, "world": {"type": world}, "channel": channel}, warn=False).run(0.01)
        lean = {**config, "info_level": "lean"}  # one compiled call (envs/vector_step.py)
        for env_id in DELAY_IDS:  # and the channel's batched loop
            _steps(gym.make(env_id, config=config))
            for options in (config, lean):
                _steps(
                    gym.make_vec(env_id, 2, vectorization_mode="vector_entry_point", config=options)
                )
    elif kind == "":
        from teleop_gym.simulation.build import build

        build(config, warn=False).run(0.01)
        for env_id in FIELD_IDS:
            _steps(gym.make(env_id, config=config))
    elif kind == "scene":
        for env_id in SCENE_IDS:
            _steps(gym.make(env_id, config=config))
    else:  # the native vector env's batched loop, and the assistants' compiled batch
        lean = {**config, "info_level": "lean"}  # one compiled call (envs/vector_step.py)
        for env_id in FIELD_IDS:
            for options in (config, lean):
                _steps(
                    gym.make_vec(env_id, 2, vectorization_mode="vector_entry_point", config=options)
                )


def _prepare_process() -> None:
    """A pool process: SciPy hidden, quiet, numba's inliner without its quadratic
    copies (:func:`teleop_gym.core.jit.share_scope_copies`)."""
    sys.modules["scipy"] = None  # as on a machine without SciPy
    os.environ["TELEOP_GYM_QUIET"] = "1"  # the pool reports for its processes
    from teleop_gym.core.jit import share_scope_copies

    share_scope_copies()


def _timed(part: str) -> tuple[str, float]:
    started = time.perf_counter()
    warm_part(part)
    return part, time.perf_counter() - started


def compile_all(jobs: int | None = None, parts=PARTS, log=None, work=None) -> float:
    """Compile the kernels of ``parts`` in a pool of ``jobs`` processes (default: one
    per core); returns the wall time [s]. A part that fails raises its error: a
    kernel that does not compile (without SciPy) is a bug. A process that dies (a
    kernel that crashes) raises a RuntimeError naming the parts left, not a wait
    without end (a ``multiprocessing.Pool`` would replace the process and lose its
    part). ``work``: what a process runs on a part (default: compile it; tests)."""
    import multiprocessing

    jobs = (os.cpu_count() or 1) if jobs is None else jobs
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise ValueError(f"jobs = {jobs!r}: expected a whole number >= 1")
    unknown = sorted(set(parts) - set(PARTS))
    if unknown:
        raise ValueError(f"compile part(s) {unknown}; allowed: {list(PARTS)}")
    started = time.perf_counter()
    if log is not None:
        log(
            f"compiling {len(parts)} parts of the kernels in {min(jobs, len(parts))} "
            "process(es) (a few minutes on 2 cores, once per machine and release)"
        )
    context = multiprocessing.get_context("spawn")  # no numba state inherited
    workers = min(jobs, len(parts))
    with ProcessPoolExecutor(workers, mp_context=context, initializer=_prepare_process) as pool:
        pending = {pool.submit(work or _timed, part): part for part in parts}
        done, last = 0, time.perf_counter()
        while pending:
            finished, _ = wait(pending, timeout=1.0, return_when=FIRST_COMPLETED)
            if not finished:
                if log is not None and time.perf_counter() - last >= HEARTBEAT:
                    last = time.perf_counter()
                    log(f"still compiling ({done}/{len(parts)} parts, {last - started:.0f} s)")
                continue
            for future in finished:
                name = pending.pop(future)
                try:
                    part, seconds = future.result()
                except BrokenProcessPool as error:  # a process died (a crash in a kernel)
                    left = sorted([name, *pending.values()])
                    raise RuntimeError(
                        f"a compile process died while compiling; parts not compiled: {left}; "
                        "`python -m teleop_gym.app.warmup PART` runs one in this process "
                        "and shows the crash"
                    ) from error
                done += 1
                last = time.perf_counter()
                if log is not None:
                    log(
                        f"compiled {part} in {seconds:.0f} s ({done}/{len(parts)}, "
                        f"{last - started:.0f} s so far)"
                    )
    if tuple(sorted(parts)) == tuple(sorted(PARTS)):
        from teleop_gym.core.jit import mark_compiled_all

        mark_compiled_all()
    return time.perf_counter() - started


if __name__ == "__main__":  # python -m teleop_gym.app.warmup [PART ...]: one process
    _prepare_process()
    for name in sys.argv[1:] or PARTS:
        warm_part(name)
