"""``teleop-gym perf``: the project's speed benchmark (the figures speed work is judged by).

Every figure is a median over ``repeats`` runs in this one process, with pre-drawn
actions (a gymnasium ``Box.sample()`` costs about as much as a cheap step) and one
warm-up step first (compilation excluded):

- single-environment steps per second of ContourFollowing-v2 for each controller
  in free space, in the spring field and in each pymunk scene (1 ms tick, 20 ms step);
- ticks per second of the bare simulator (``loop_speed``);
- aggregate steps per second of the native vector environment (``gym.make_vec`` in
  ``vector_entry_point`` mode) at N = 1, 16, 64 (256 with ``vector_sizes``), of
  Gymnasium's SyncVectorEnv at 64 for reference, and ``vector_speedup_64``: native
  at 64 over one ``gym.make`` environment (MIF, free space);
- the import time of ``teleop_gym`` and a warm ``gym.make`` + ``reset`` (subprocesses);
- where ``gymnasium[mujoco]`` is installed, Reacher-v5's steps per second in the same
  run, and the ratios ``ratio_vs_reacher_mif_spring``, ``ratio_vs_reacher_groove``,
  ``ratio_vs_reacher_spsd_free`` and ``ratio_vs_reacher_assist_intent`` (one
  AssistedIntent-v3 environment, scripted humans);
- the assist id's native vector env at the same N (``vector_assist_steps_per_second``)
  and ``vector_assist_speedup_16`` (at 16 over one of its environments);
- ``info_level``: for ContourFollowing-v2, AssistedIntent-v3, AssistedGoal-v3 and
  AssistedIntentDelay-v2, one environment and the native vector env at N = 16 with
  ``info_level: lean`` and ``full``, and the paired ratio lean / full;
- ``ids``: for every current id (the newest version of each), one environment and the
  native vector env at N = 16 and 64, with ``info_level: lean`` and ``full``; one lean
  environment over Reacher-v5 (``lean_vs_reacher``), for the delay ids over their
  base id (``lean_vs_base``) and, for an id whose step is one compiled call, over the
  same id stepping in Python (``compiled_vs_python``: the speed before it); the lean
  native vector env at N = 16 in aggregate over one Reacher-v5
  (``lean_vector_16_vs_reacher``) and, where its assist copies step in one compiled
  call, over its batched Python step (``vector_16_compiled_vs_python``), all paired;
- ``step_overhead_fraction``: 1 - the ticks' time over the step's (MIF, spring field);
  ``assist_step_us`` and ``assist_ticks_us_per_step``: the same split for the assist id;
- ``machine``: the processor, its cores and the versions of Python, numpy, numba,
  gymnasium and MuJoCo (:func:`machine`): a ratio to Reacher-v5 holds for its machine
  (ContourFollowing-v2 read 1.3 times Reacher-v5 on one machine here and 0.8 on another,
  docs/reports/2026-12-25-action-check.md).

Every ratio is **paired**: its two figures are measured back to back, ``rounds``
times, and the ratio is the median of the rounds' ratios (``*_rounds`` lists them).
On a shared machine whose speed drifts by a factor of two within a minute, a ratio
of figures taken minutes apart measures the drift more than the code.
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import time
import warnings

import numpy as np

ENV_ID = "TeleopGym/ContourFollowing-v2"
CONTROLLERS = ("mif", "umif", "spsd")


def _steps_per_second(env, actions: np.ndarray, repeats: int) -> float:
    env.reset(seed=0)
    env.step(actions[0])  # warm-up: compile, fill caches
    rates = []
    for _ in range(repeats):
        env.reset(seed=0)
        started = time.perf_counter()
        for action in actions:
            _, _, terminated, truncated, _ = env.step(action)
            if terminated or truncated:
                env.reset()
        rates.append(len(actions) / (time.perf_counter() - started))
    return statistics.median(rates)


def _actions(count: int, size: int, scale: float = 0.3) -> np.ndarray:
    rng = np.random.default_rng(0)
    return rng.uniform(-scale, scale, (count, size)).astype(np.float32)


def env_speeds(controllers=CONTROLLERS, worlds=None, steps: int = 1000, repeats: int = 3) -> dict:
    """{controller/world: steps per second} of ContourFollowing-v2."""
    import gymnasium as gym

    from teleop_gym.world import world_names

    rows = {}
    for world in worlds or world_names():
        for controller in controllers:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                env = gym.make(
                    ENV_ID,
                    config={
                        "controller": controller,
                        "world": {"type": world},
                        "randomize": {"enabled": False},
                        "termination": {"max_contour_error": 2.0},
                    },
                )
            rows[f"{controller}/{world}"] = _steps_per_second(env, _actions(steps, 2), repeats)
    return rows


def vector_speeds(
    sizes=(1, 16, 64),
    steps: int = 200,
    repeats: int = 3,
    mode: str = "vector_entry_point",
    env_id: str = ENV_ID,
    config: dict | None = None,
    python_step: bool = False,
) -> dict:
    """{N: aggregate steps per second} of gym.make_vec(env_id, N, mode): the native
    vector environment by default, or ``sync`` (Gymnasium's SyncVectorEnv); ``config``:
    the environments' config (the id's own by default); ``python_step``: the native
    env's assist copies in its batched Python step, not its compiled one (the same
    bits, ``TeleopVectorEnv.compiled_step``: the speed before it)."""
    import gymnasium as gym

    rows = {}
    for n in sizes:
        options = {} if config is None else {"config": config}
        envs = gym.make_vec(env_id, num_envs=n, vectorization_mode=mode, **options)
        if python_step:
            envs.unwrapped.compiled_step = False
        size = envs.single_action_space.shape[0]
        actions = _actions(steps * n, size).reshape(steps, n, size)
        envs.reset(seed=0)
        envs.step(actions[0])
        rates = []
        for _ in range(repeats):
            envs.reset(seed=0)
            started = time.perf_counter()
            for action in actions:
                envs.step(action)
            rates.append(steps * n / (time.perf_counter() - started))
        rows[n] = statistics.median(rates)
        envs.close()
    return rows


ASSIST_ID = "TeleopGym/AssistedIntent-v3"  # the current assist id the speed work targets


def assist_speed(steps: int = 1000, repeats: int = 3) -> float:
    """One AssistedIntent environment's steps per second (scripted humans, MIF)."""
    import gymnasium as gym

    env = gym.make(ASSIST_ID)
    return _steps_per_second(env, _actions(steps, 4), repeats)


def vector_assist_speeds(sizes=(1, 16, 64), steps: int = 100, repeats: int = 3) -> dict:
    """{N: aggregate steps per second} of the native vector env of the assist id."""
    return vector_speeds(sizes, steps, repeats, env_id=ASSIST_ID)


# the ids whose info level `perf` compares: an operator id and the assist ids
INFO_IDS = (
    ENV_ID,
    ASSIST_ID,
    "TeleopGym/AssistedGoal-v3",
    "TeleopGym/AssistedIntentDelay-v2",
)


def _one(env_id: str, level: str, steps: int, repeats: int, python_step: bool = False) -> float:
    """One ``gym.make(env_id)`` environment's steps per second at an info level;
    ``python_step``: with its step in Python where it has a compiled one (the same
    bits, ``compiled_step``: the speed before it)."""
    import gymnasium as gym

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        env = gym.make(env_id, config={"info_level": level})
    if python_step:
        env.unwrapped.compiled_step = False
    size = env.action_space.shape[0]
    rate = _steps_per_second(env, _actions(steps, size), repeats)
    env.close()
    return rate


def info_level_speeds(steps: int = 1000, repeats: int = 3, rounds: int = 5) -> dict:
    """``info_level: lean`` against ``full`` (docs/configuration.md), paired: for each
    id of :data:`INFO_IDS` one environment's steps per second with each level and the
    ratio lean / full (the median of ``rounds`` back-to-back pairs); and the same for
    the native vector env at N = 16 (aggregate steps per second)."""

    def single(env_id, level):
        return _one(env_id, level, steps, 1)

    def vector(env_id, level):
        count = max(10, steps // 10)
        return vector_speeds((16,), count, 1, env_id=env_id, config={"info_level": level})[16]

    rows = {}
    for env_id in INFO_IDS:
        name = env_id.split("/")[1]
        for kind, speed in (("one", single), ("vector_16", vector)):
            lean = [speed(env_id, "lean") for _ in range(repeats)]
            full = [speed(env_id, "full") for _ in range(repeats)]
            ratio, ratios = paired_ratio(
                lambda e=env_id, f=speed: f(e, "lean"),
                lambda e=env_id, f=speed: f(e, "full"),
                rounds,
            )
            rows[f"{name}/{kind}"] = {
                "lean_steps_per_second": statistics.median(lean),
                "full_steps_per_second": statistics.median(full),
                "lean_over_full": ratio,
                "lean_over_full_rounds": ratios,
            }
    return rows


# each delay id beside the id it adds the channel to (issue of the delay ids' speed)
DELAY_BASES = {
    "TeleopGym/ContourFollowingDelay-v0": "TeleopGym/ContourFollowing-v2",
    "TeleopGym/AssistedIntentDelay-v2": "TeleopGym/AssistedIntent-v3",
}


def id_speeds(
    env_ids=None,
    steps: int = 1000,
    repeats: int = 3,
    sizes=(16, 64),
    rounds: int = 5,
    reacher: bool = True,
) -> dict:
    """For every current id (``teleop_gym.ENV_IDS``, the newest version of each), with
    ``info_level: lean`` and ``full``: one environment's steps per second and the native
    vector env's aggregate at each N of ``sizes``; ``lean_vs_reacher``, one lean
    environment over Reacher-v5 (paired, the median of ``rounds``; None without
    gymnasium[mujoco]); and for each delay id ``lean_vs_base``, one lean environment
    over one of its base id's (:data:`DELAY_BASES`, paired); and for an id whose step
    is one compiled call, ``compiled_vs_python``: one lean environment over one stepping
    in Python (paired)."""
    import teleop_gym

    anchor = reacher and reacher_speed(max(steps, 1000), 1) is not None
    rows = {}
    for env_id in env_ids or teleop_gym.ENV_IDS:
        row = {}
        for level in ("lean", "full"):
            row[f"{level}_one"] = _one(env_id, level, steps, repeats)
            vector = vector_speeds(
                sizes, max(10, steps // 10), repeats, env_id=env_id, config={"info_level": level}
            )
            for n, rate in vector.items():
                row[f"{level}_vector_{n}"] = rate
        if anchor:
            ratio, ratios = paired_ratio(
                lambda e=env_id: _one(e, "lean", steps, 1),
                lambda: reacher_speed(max(steps, 1000), 1),
                rounds,
            )
            row["lean_vs_reacher"], row["lean_vs_reacher_rounds"] = ratio, ratios
        else:
            row["lean_vs_reacher"] = None
        if anchor:  # the native vector env at N = 16 in aggregate over one Reacher-v5
            ratio, ratios = paired_ratio(
                lambda e=env_id: _vector_16(e, steps),
                lambda: reacher_speed(max(steps, 1000), 1),
                rounds,
            )
            row["lean_vector_16_vs_reacher"], row["lean_vector_16_vs_reacher_rounds"] = (
                ratio,
                ratios,
            )
        if _has_compiled_vector(env_id):  # its compiled batch against its Python batch
            ratio, ratios = paired_ratio(
                lambda e=env_id: _vector_16(e, steps),
                lambda e=env_id: _vector_16(e, steps, python_step=True),
                rounds,
            )
            row["vector_16_compiled_vs_python"] = ratio
            row["vector_16_compiled_vs_python_rounds"] = ratios
        if _has_compiled_step(env_id):  # the compiled step against the step in Python
            ratio, ratios = paired_ratio(
                lambda e=env_id: _one(e, "lean", steps, 1),
                lambda e=env_id: _one(e, "lean", steps, 1, python_step=True),
                rounds,
            )
            row["compiled_vs_python"], row["compiled_vs_python_rounds"] = ratio, ratios
        base = DELAY_BASES.get(env_id)
        if base is not None:
            ratio, ratios = paired_ratio(
                lambda e=env_id: _one(e, "lean", steps, 1),
                lambda b=base: _one(b, "lean", steps, 1),
                rounds,
            )
            row["base_id"], row["lean_vs_base"], row["lean_vs_base_rounds"] = base, ratio, ratios
        rows[env_id.split("/")[1]] = row
    return rows


def _vector_16(env_id: str, steps: int, python_step: bool = False) -> float:
    """The lean native vector env's aggregate steps per second at N = 16."""
    count = max(10, steps // 10)
    config = {"info_level": "lean"}
    return vector_speeds((16,), count, 1, env_id=env_id, config=config, python_step=python_step)[16]


def _has_compiled_vector(env_id: str) -> bool:
    """Whether the id's lean native vector env steps its copies in one compiled call
    (:mod:`teleop_gym.envs.vector_step`)."""
    import gymnasium as gym

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        config = {"episode_length": 0.1, "info_level": "lean"}
        envs = gym.make_vec(env_id, 2, vectorization_mode="vector_entry_point", config=config)
    envs.reset(seed=0)
    compiled = envs._compiled_kind() is not None
    envs.close()
    return compiled


def _has_compiled_step(env_id: str) -> bool:
    import gymnasium as gym

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        env = gym.make(env_id, config={"episode_length": 0.1})
    compiled = env.unwrapped.compiled_step
    env.close()
    return compiled


def step_overhead(steps: int = 1000, repeats: int = 3, env_id: str = ENV_ID) -> dict:
    """Where one step's time goes (``env_id``, default ContourFollowing-v2; MIF, the
    spring field, the lean info, as the speed targets are set): the ticks (the
    simulator's compiled loop) against the whole ``env.step``;
    ``step_overhead_fraction`` = 1 - ticks / step, the median over ``repeats``.

    An id whose step is one compiled call (``compiled_step``,
    :mod:`teleop_gym.envs.operator_step`) has no call of the loop alone to time, so
    each round runs the episode twice from the same seed: in Python with the loop's
    call timed (the ticks), then as the id steps (the step). Both run the same
    arithmetic (the same bits)."""
    import gymnasium as gym

    config = {"controller": "mif", "world": {"type": "paper_spring"}, "info_level": "lean"}
    env = gym.make(env_id, config=config)
    plain = env.unwrapped
    sim, compiled = plain.sim, plain.compiled_step
    advance, spent = sim.advance_into, [0.0]

    def timed(count, log):
        started = time.perf_counter()
        done = advance(count, log)
        spent[0] += time.perf_counter() - started
        return done

    def run(timing_ticks: bool) -> float:
        env.reset(seed=0)
        plain.compiled_step = compiled and not timing_ticks
        if timing_ticks:
            sim.advance_into = timed  # this instance only
        spent[0] = 0.0
        started = time.perf_counter()
        for action in actions:
            _, _, terminated, truncated, _ = env.step(action)
            if terminated or truncated:
                env.reset()
                plain.compiled_step = compiled and not timing_ticks
        total = time.perf_counter() - started
        if timing_ticks:
            del sim.advance_into
        return total

    actions = _actions(steps, env.action_space.shape[0])
    env.reset(seed=0)
    env.step(actions[0])
    fractions, step_us, tick_us = [], [], []
    for _ in range(repeats):
        total = run(True)  # in Python, the loop's call timed
        ticks = spent[0]
        if compiled:
            total = run(False)  # the step as the id takes it
        fractions.append(1.0 - ticks / total)
        step_us.append(total / steps * 1e6)
        tick_us.append(ticks / steps * 1e6)
    plain.compiled_step = compiled
    return {
        "step_overhead_fraction": statistics.median(fractions),
        "step_us": statistics.median(step_us),
        "ticks_us_per_step": statistics.median(tick_us),
        "compiled_step": compiled,
    }


def _subprocess_time(code: str, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        run = subprocess.run(
            [sys.executable, "-c", code], capture_output=True, text=True, check=True
        )
        times.append(float(run.stdout.strip().splitlines()[-1]))
    return statistics.median(times)


IMPORT = "import time; t = time.perf_counter(); import teleop_gym; print(time.perf_counter() - t)"
MAKE = (
    "import time, warnings; warnings.simplefilter('ignore'); import gymnasium as gym, teleop_gym; "
    f"t = time.perf_counter(); gym.make('{ENV_ID}').reset(seed=0); print(time.perf_counter() - t)"
)


def machine() -> dict:
    """What the figures were measured on: the processor's model (``/proc/cpuinfo``'s
    ``model name`` where there is one, else ``platform.processor()``), the cores, the
    platform and the versions of Python, numpy, numba, gymnasium and MuJoCo (None
    where it is not installed)."""
    import platform
    from importlib.metadata import PackageNotFoundError, version

    cpu = ""
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as info:
            cpu = next(
                (ln.split(":", 1)[1].strip() for ln in info if ln.startswith("model name")), ""
            )
    except OSError:
        pass
    versions = {}
    for package in ("numpy", "numba", "gymnasium", "mujoco"):
        try:
            versions[package] = version(package)
        except PackageNotFoundError:
            versions[package] = None
    return {
        "cpu": cpu or platform.processor() or platform.machine(),
        "cores": os.cpu_count(),
        "platform": platform.platform(),
        "python": platform.python_version(),
        **versions,
    }


def reacher_speed(steps: int = 5000, repeats: int = 3) -> float | None:
    """Reacher-v5's steps per second, or None without gymnasium[mujoco]."""
    import gymnasium as gym

    try:
        env = gym.make("Reacher-v5")
    except Exception:  # noqa: BLE001 - mujoco missing or broken: no anchor
        return None
    return _steps_per_second(env, _actions(steps, 2, 1.0), repeats)


def measure(
    steps: int = 1000,
    repeats: int = 3,
    controllers=CONTROLLERS,
    worlds=None,
    vector_sizes=(1, 16, 64),
    loop_ticks: int = 20000,
    rounds: int = 5,
    log=None,
    ids: bool = True,
) -> dict:
    """Every figure of the module docstring, as one flat-ish dict; ``log(text)``: a
    line as each stage starts (the CLI's progress on stderr); ``ids``: the figures of
    every current id (:func:`id_speeds`)."""
    started = time.perf_counter()

    def stage(text):
        if log is not None:
            log(f"perf: {text} ({time.perf_counter() - started:.0f} s so far)")

    stage("single environments, every controller and world")
    result = {"machine": machine()}
    result["env_steps_per_second"] = env_speeds(controllers, worlds, steps, repeats)
    stage("the bare simulator loop")
    result["loop_ticks_per_second"] = {
        k: v["ticks_per_second"] for k, v in loop_speed(controllers, loop_ticks, repeats).items()
    }
    stage(f"the native vector env at N = {', '.join(map(str, vector_sizes))}")
    vector = vector_speeds(vector_sizes, max(20, steps // 5), repeats)
    result["vector_steps_per_second"] = {str(k): v for k, v in vector.items()}
    if 64 in vector_sizes:
        sync = vector_speeds((64,), max(20, steps // 5), repeats, mode="sync")
        result["vector_sync_steps_per_second"] = {"64": sync[64]}
    stage("the assist id: one environment and the native vector env")
    result["assist_steps_per_second"] = assist_speed(steps, repeats)
    assist_vector = vector_assist_speeds(vector_sizes, max(10, steps // 10), repeats)
    result["vector_assist_steps_per_second"] = {str(k): v for k, v in assist_vector.items()}
    stage("where a step's time goes")
    result.update(step_overhead(steps, repeats))
    assist = step_overhead(steps, repeats, ASSIST_ID)  # the assist step: human, role, ticks
    result["assist_step_us"] = assist["step_us"]
    result["assist_ticks_us_per_step"] = assist["ticks_us_per_step"]
    stage("the lean info against the full one")
    result["info_level"] = info_level_speeds(steps, repeats, rounds)
    if ids:
        stage("every current id: one env and the native vector env, lean and full")
        result["ids"] = id_speeds(
            None, steps, repeats, tuple(n for n in vector_sizes if n > 1), rounds
        )
    stage("import and gym.make in fresh processes")
    result["import_s"] = _subprocess_time(IMPORT, repeats)
    result["warm_make_s"] = _subprocess_time(MAKE, repeats)
    stage("Reacher-v5, then the paired ratios")
    reacher = reacher_speed(max(steps, 1000), repeats)
    result["reacher_v5_steps_per_second"] = reacher
    single = result["env_steps_per_second"]
    if reacher:
        for key, world in (("mif_spring", "paper_spring"), ("groove", "groove")):
            if f"mif/{world}" in single:
                ratio, ratios = paired_ratio(
                    lambda w=world: env_speeds(("mif",), (w,), steps, 1)[f"mif/{w}"],
                    lambda: reacher_speed(max(steps, 1000), 1),
                    rounds,
                )
                result[f"ratio_vs_reacher_{key}"] = ratio
                result[f"ratio_vs_reacher_{key}_rounds"] = ratios
        ratio, ratios = paired_ratio(
            lambda: assist_speed(steps, 1), lambda: reacher_speed(max(steps, 1000), 1), rounds
        )
        result["ratio_vs_reacher_assist_intent"] = ratio
        result["ratio_vs_reacher_assist_intent_rounds"] = ratios
        if "spsd/free" in single:
            ratio, ratios = paired_ratio(
                lambda: env_speeds(("spsd",), ("free",), steps, 1)["spsd/free"],
                lambda: reacher_speed(max(steps, 1000), 1),
                rounds,
            )
            result["ratio_vs_reacher_spsd_free"] = ratio
            result["ratio_vs_reacher_spsd_free_rounds"] = ratios
    if 16 in assist_vector:  # the assist id's native vector env against one of its envs
        vector_steps = max(10, steps // 10)
        ratio, ratios = paired_ratio(
            lambda: vector_assist_speeds((16,), vector_steps, 1)[16],
            lambda: assist_speed(steps, 1),
            rounds,
        )
        result["vector_assist_speedup_16"] = ratio
        result["vector_assist_speedup_16_rounds"] = ratios
    if 64 in vector:  # against one environment of the same id, made by gym.make
        vector_steps = max(20, steps // 5)
        ratio, ratios = paired_ratio(
            lambda: vector_speeds((64,), vector_steps, 1)[64],
            lambda: env_speeds(("mif",), ("free",), steps, 1)["mif/free"],
            rounds,
        )
        result["vector_speedup_64"] = ratio
        result["vector_speedup_64_rounds"] = ratios
    return result


def paired_ratio(numerator, denominator, rounds: int = 5) -> tuple[float, list[float]]:
    """The median over ``rounds`` of ``numerator() / denominator()``, each pair measured
    back to back (see the module docstring); also the rounds' ratios."""
    ratios = [numerator() / denominator() for _ in range(rounds)]
    return statistics.median(ratios), ratios


def print_result(result: dict) -> None:
    if "ids" in result:
        sizes = sorted(
            {k.split("_")[-1] for row in result["ids"].values() for k in row if "_vector_" in k},
            key=int,
        )
        print("every current id, steps per second (lean / full; the vector env in aggregate):")
        for name, row in result["ids"].items():
            cells = [f"one {row['lean_one']:7,.0f} / {row['full_one']:7,.0f}"]
            cells += [
                f"N={n} {row[f'lean_vector_{n}']:7,.0f} / {row[f'full_vector_{n}']:7,.0f}"
                for n in sizes
            ]
            if row.get("lean_vs_reacher") is not None:
                cells.append(f"x Reacher {row['lean_vs_reacher']:.2f}")
            if "compiled_vs_python" in row:
                cells.append(f"compiled x python {row['compiled_vs_python']:.2f}")
            if row.get("lean_vector_16_vs_reacher") is not None:
                cells.append(f"N=16 x Reacher {row['lean_vector_16_vs_reacher']:.2f}")
            if "vector_16_compiled_vs_python" in row:
                cells.append(f"N=16 compiled x python {row['vector_16_compiled_vs_python']:.2f}")
            if "lean_vs_base" in row:
                cells.append(f"x {row['base_id'].split('/')[1]} {row['lean_vs_base']:.2f}")
            print(f"  {name:28s} " + "  ".join(cells))
    if "info_level" in result:
        print("info_level lean against full, steps per second (one env; vector env at N = 16):")
        for cell, row in result["info_level"].items():
            print(
                f"  {cell:34s} lean {row['lean_steps_per_second']:9,.0f}  full "
                f"{row['full_steps_per_second']:9,.0f}  lean / full {row['lean_over_full']:.2f}"
            )
    if "machine" in result:
        m = result["machine"]
        print(
            f"machine: {m['cpu']}, {m['cores']} cores; Python {m['python']}, numba "
            f"{m['numba']}, gymnasium {m['gymnasium']}, mujoco {m['mujoco']}"
        )
    print("ContourFollowing-v2 steps per second (20 ticks of 1 ms a step):")
    for cell, rate in result["env_steps_per_second"].items():
        print(f"  {cell:24s} {rate:10,.0f}")
    print("bare simulator ticks per second:")
    for controller, rate in result["loop_ticks_per_second"].items():
        print(f"  {controller:24s} {rate:10,.0f}")
    print("gym.make_vec (the native vector env), aggregate steps per second:")
    for n, rate in result["vector_steps_per_second"].items():
        print(f"  N = {n:20s} {rate:10,.0f}")
    for n, rate in result.get("vector_sync_steps_per_second", {}).items():
        print(f"  N = {n} (sync, for reference) {rate:10,.0f}")
    print(
        f"import teleop_gym: {result['import_s']:.3f} s; warm gym.make + reset: "
        f"{result['warm_make_s']:.3f} s"
    )
    reacher = result["reacher_v5_steps_per_second"]
    if reacher is None:
        print("Reacher-v5: not measured (pip install 'gymnasium[mujoco]')")
    else:
        print(f"Reacher-v5: {reacher:,.0f} steps per second")
    print(f"AssistedIntent-v3: {result['assist_steps_per_second']:,.0f} steps per second; vector:")
    for n, rate in result["vector_assist_steps_per_second"].items():
        print(f"  N = {n:20s} {rate:10,.0f}")
    print(
        f"a step (MIF, spring field): {result['step_us']:.0f} us, of which the ticks "
        f"{result['ticks_us_per_step']:.0f} us; step_overhead_fraction "
        f"{result['step_overhead_fraction']:.3f}"
    )
    print(
        f"a step of {ASSIST_ID} (MIF, spring field): {result['assist_step_us']:.0f} us, of "
        f"which the ticks {result['assist_ticks_us_per_step']:.0f} us"
    )
    for key in (
        "ratio_vs_reacher_mif_spring",
        "ratio_vs_reacher_groove",
        "ratio_vs_reacher_spsd_free",
        "ratio_vs_reacher_assist_intent",
        "vector_speedup_64",
        "vector_assist_speedup_16",
    ):
        if key in result:
            rounds = ", ".join(f"{r:.2f}" for r in result[f"{key}_rounds"])
            print(f"{key}: {result[key]:.3f} (median of paired rounds: {rounds})")


# -- the single timings of ``teleop-gym perf loop | envs | worlds`` --------------------
def loop_speed(controllers=CONTROLLERS, ticks: int = 20000, repeat: int = 3) -> dict:
    """Ticks per second of the bare compiled loop, in free space on the contour."""
    from teleop_gym.simulation.build import build

    rows = {}
    for controller in controllers:
        config = {
            "controller": controller,
            "target_system": {"start": "aligned", "damping": 2.0},
            "initial": {"slave_q": [np.pi / 3, np.pi / 2]},
            "gains": {"umif": {"target_input": "estimated_forces"}},
        }
        sim = build(config, warn=False)
        log = sim.new_log(ticks)
        sim.advance(min(10, ticks), log)  # compile and warm up
        best = float("inf")
        for _ in range(repeat):
            sim.reset()
            started = time.perf_counter()
            done = sim.advance(ticks, log)
            best = min(best, (time.perf_counter() - started) / max(done, 1))
        rows[controller] = {
            "ticks_per_second": 1.0 / best,
            "us_per_tick": best * 1e6,
            "realtime_factor": sim.dt / best,
        }
    return rows


def env_speed(env_ids=None, controllers=CONTROLLERS, steps: int = 2000) -> dict:
    """Environment steps per second with random pre-drawn actions."""
    import gymnasium as gym

    import teleop_gym

    rows = {}
    for env_id in env_ids or teleop_gym.ENV_IDS:
        for controller in controllers:
            env = gym.make(env_id, config={"controller": controller})
            actions = _actions(steps, env.action_space.shape[0])
            rate = _steps_per_second(env, actions, repeats=1)
            rows[f"{env_id}[{controller}]"] = {"steps_per_second": rate}
    return rows


WORLD_PUSH = {  # scene -> the hand's direction of push from the top of the circle
    "wall": (0.0, 1.0),  # into the wall
    "groove": (0.0, 1.0),  # into the outer wall
    "obstacles": (-0.88, -0.47),  # toward the disc at 135 degrees (inside the circle)
    "puck": (-0.986, -0.165),  # toward the puck at 1.9 rad, then pushing it
}


def world_costs(seconds: float = 6.0, force: float = 5.0) -> dict:
    """Per scene: cost per tick, force ripple and penetration while pushing (MIF)."""
    import gymnasium as gym

    import teleop_gym  # noqa: F401

    rows = {}
    for world in ("free", "paper_spring", *WORLD_PUSH):
        env = gym.make(
            "TeleopGym/ContourFollowing-v2",
            config={
                "world": {"type": world},
                "termination": {"max_contour_error": 2.0},
                "randomize": {"enabled": False},  # push from the top of the circle
            },
        ).unwrapped
        env.reset(seed=0)
        direction = np.asarray(WORLD_PUSH.get(world, (0.0, 0.0)))
        action = direction * force / env.config["max_hand_force"]
        steps = int(seconds / env.config["dt_agent"])
        magnitudes = []
        started = time.perf_counter()
        for _ in range(steps):
            _, _, terminated, _, info = env.step(action)
            magnitudes.append(np.linalg.norm(info["F_E"]))
            if terminated:
                break
        elapsed = time.perf_counter() - started
        late = np.array(magnitudes[len(magnitudes) // 2 :])
        row = {
            "us_per_tick": elapsed / (len(magnitudes) * env.ticks_per_step) * 1e6,
            "mean_F_E_N": float(late.mean()),
            "ripple_pp_N": float(np.ptp(late)),
        }
        if not env.world.static:
            row["max_penetration_m"] = env.world.max_penetration
        rows[world] = row
    return rows


def print_rows(title: str, rows: dict) -> None:
    print(title)
    for name, row in rows.items():
        values = "  ".join(f"{k} = {v:,.4g}" for k, v in row.items())
        print(f"  {name:48s} {values}")
