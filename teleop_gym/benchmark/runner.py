"""``teleop-gym bench SUITE --out DIR``: a benchmark suite's scored episodes.

Each episode of the suite (:mod:`teleop_gym.benchmark.suites`) becomes one JSON line of
``DIR/results.jsonl``: its suite, group, env id, controller, assist, operator, world
and seed, the score version, every metric of :mod:`teleop_gym.scoring` and the
score. Rows are appended in the suite's order, each with one write and an fsync, so a
killed run resumes where it stopped (the rows already there are skipped; a line cut
off mid-write is dropped) and the file is the same with any ``--jobs`` and either
backend (``local``: worker processes; ``ray``: Ray tasks, on a local instance or a
cluster). At the end: ``DIR/summary.csv`` and ``DIR/summary.md`` (mean and 95%
confidence interval per cell) and the plots (docs/benchmarks.md).
"""

from __future__ import annotations

import contextlib
import json
import os
import time
import warnings
from dataclasses import replace
from functools import lru_cache
from pathlib import Path

import numpy as np

from teleop_gym.benchmark.suites import AXES, Episode, episodes, load_suite
from teleop_gym.core.config import ConfigError
from teleop_gym.core.lock import FolderLock
from teleop_gym.papers.reproduce import jsonable


# -- one episode -------------------------------------------------------------------
def _repository_root() -> Path:
    return Path(__file__).resolve().parents[2]  # teleop_gym/benchmark/runner.py -> the repository


def policy_path(spec: str) -> str:
    """``policy:NAME`` is a shipped policy, ``agents/policies/NAME/model.zip`` of the
    repository (or of the current folder); anything else is passed through."""
    if not spec.startswith("policy:"):
        return spec
    name = spec.split(":", 1)[1]
    for root in (Path.cwd(), _repository_root()):
        path = root / "agents" / "policies" / name / "model.zip"
        if path.is_file():
            return str(path)
    raise ConfigError(
        f"policy {spec!r}: no agents/policies/{name}/model.zip here or in {_repository_root()}"
    )


@lru_cache(maxsize=8)
def _model(path: str):
    import torch

    from teleop_gym.learning.training import load_model

    torch.set_num_threads(1)
    return load_model(path)


def _policy(spec: str, env):
    """The episode's policy; a model behind the wrapper its card names (a goal filter
    of its own for each episode), the model itself loaded once per process."""
    from teleop_gym.learning.evaluation import make_policy

    path = policy_path(spec)
    if not path.endswith(".zip"):
        return make_policy(path, env)
    from teleop_gym.learning.goal_belief import card_policy
    from teleop_gym.learning.models import load_card

    return card_policy(_model(path), env, load_card(path))


def _run_env_episode(episode: Episode) -> dict:
    import gymnasium as gym

    import teleop_gym  # noqa: F401
    from teleop_gym.learning.evaluation import RandomPolicy
    from teleop_gym.scoring import EpisodeScore

    env = EpisodeScore(gym.make(episode.env_id, config=episode.config))
    policy = _policy(episode.source or episode.policy, env.unwrapped)
    if isinstance(policy, RandomPolicy):
        policy.rng = np.random.default_rng(episode.seed)
    observation, info = env.reset(seed=episode.seed)
    total, steps = 0.0, 0
    while True:
        action, _ = policy.predict(observation, deterministic=True)
        observation, reward, terminated, truncated, info = env.step(action)
        total += float(reward)
        steps += 1
        if terminated or truncated:
            break
    from teleop_gym.learning.evaluation import cell_reference
    from teleop_gym.learning.references import normalised

    ref = cell_reference(episode.env_id, env.unwrapped)
    delay = getattr(env.unwrapped, "delay", None)  # an id that draws its channel's delay
    env.close()
    extra = {"return": total, "steps": steps}
    if "channel" in info:  # over a channel: its episode (docs/scoring.md, "Over a channel")
        for key, value in info["channel"].items():
            if key != "ticks":
                extra[key if key.startswith("channel_") else f"channel_{key}"] = value
        if delay is not None:
            extra["channel_delay"] = float(delay)
    if ref is not None:  # docs/scoring.md: 0 no assist, 100 the oracle of the cell
        extra["normalised"] = normalised(total, ref)
    if "human_preset" in info:
        extra["human_preset"] = info["human_preset"]
    return {**extra, **info["episode_score"]}


def _run_reproduction(episode: Episode) -> dict:
    from teleop_gym.papers.reproduce import load_reproduction
    from teleop_gym.scoring import run_metrics
    from teleop_gym.simulation.build import build_resolved, resolve_config

    _, spec = load_reproduction(episode.run)
    config = resolve_config(spec["simulation"])
    result = build_resolved(config, warn=False).run(config["episode_length"])
    return {"steps": len(result.log), **run_metrics(result, config)}


def validate_cells(name: str, specs: list[Episode]) -> None:
    """Build every distinct cell of a suite (its environment with the cell's config and
    its policy, or its reproduction's config) once, so that a cell that cannot run
    fails with its group and labels before any episode runs or any row is written."""
    import gymnasium as gym

    import teleop_gym  # noqa: F401
    from teleop_gym.learning.evaluation import make_policy

    seen = set()
    for e in specs:
        key = (e.kind, e.env_id, e.run, json.dumps(e.config, sort_keys=True, default=str), e.source)
        if key in seen:
            continue
        seen.add(key)
        labels = ", ".join(f"{k}={v}" for k, v in e.labels.items())
        where = f"suite {name}: group {e.group!r} ({labels})"
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # the episode's row records the warnings
                if e.kind == "reproduction":
                    from teleop_gym.papers.reproduce import load_reproduction
                    from teleop_gym.simulation.build import build_resolved, resolve_config

                    build_resolved(resolve_config(load_reproduction(e.run)[1]["simulation"]))
                    continue
                env = gym.make(e.env_id, config=e.config)
                try:
                    source = e.source or e.policy
                    if not source.endswith(".zip"):  # a model file was found by policy_path
                        make_policy(source, env.unwrapped)
                finally:
                    env.close()
        except (ConfigError, ValueError, TypeError, KeyError) as error:
            message = str(error.args[0]) if error.args else str(error)
            raise ConfigError(f"{where}: {message}") from None


def run_episode(episode: Episode) -> dict:
    """The row of one episode (the function every backend calls)."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        if episode.kind == "reproduction":
            body = _run_reproduction(episode)
        else:
            body = _run_env_episode(episode)
    row = {
        "suite": episode.suite,
        "group": episode.group,
        "env_id": episode.env_id,
        **episode.labels,
        "seed": episode.seed,
        "policy": episode.policy if episode.kind == "episodes" else "",
        **body,
        "warnings": sorted({str(w.message).splitlines()[0] for w in caught}),
    }
    return jsonable(row)


# -- the results file --------------------------------------------------------------
def row_key(row: dict) -> tuple:
    return (row["group"], row["env_id"], *(row[a] for a in AXES), row["seed"])


def read_rows(path: Path) -> list[dict]:
    """The rows of ``results.jsonl``; a last line cut off mid-write is truncated away."""
    if not path.exists():
        return []
    data = path.read_bytes()
    end = data.rfind(b"\n") + 1
    if end != len(data):  # killed within a write: drop the fragment
        with open(path, "r+b") as f:
            f.truncate(end)
        data = data[:end]
    rows = []
    for number, line in enumerate(data.decode(errors="replace").splitlines(), 1):
        if not line.strip():
            continue
        try:
            row = json.loads(line)
        except json.JSONDecodeError as error:
            raise ConfigError(_damaged(path, number, f"not a JSON row ({error.msg})")) from None
        if not isinstance(row, dict):
            raise ConfigError(_damaged(path, number, f"a {type(row).__name__}, not a row"))
        rows.append(row)
    return rows


def _damaged(path: Path, number: int, what: str) -> str:
    return (
        f"{path}, line {number}: {what}. To recover, move the damaged line(s) aside "
        f"(for example into {path.name}.damaged) and run the same command again: it "
        "resumes and runs the episodes they held"
    )


def check_rows(rows: list[dict], path: Path) -> None:
    """Every row has the keys that place it in its suite, each a name or a whole number
    (a damaged row says where)."""
    needed = ("suite", "group", "env_id", *AXES, "seed")
    for number, row in enumerate(rows, 1):
        missing = [k for k in needed if k not in row]
        if missing:
            raise ConfigError(_damaged(path, number, f"a row without {missing}"))
        for key in needed:
            value = row[key]
            ok = (
                isinstance(value, int) and not isinstance(value, bool)
                if key == "seed"
                else value is None or isinstance(value, (str, int, float))
            )
            if not ok:
                kind = "a whole number" if key == "seed" else "a name"
                what = f"a row whose {key} {value!r} is not {kind}"
                raise ConfigError(_damaged(path, number, what))


def append_row(path: Path, row: dict) -> None:
    """One JSON line, written with a single ``write`` on an O_APPEND descriptor, then
    fsynced: a reader sees whole rows, a kill leaves at most one cut-off line."""
    line = (json.dumps(row, allow_nan=False) + "\n").encode()
    fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
    try:
        os.write(fd, line)
        os.fsync(fd)
    finally:
        os.close(fd)


# -- backends ----------------------------------------------------------------------
def _local(todo: list[Episode], jobs: int):
    if jobs == 1:
        for episode in todo:
            yield run_episode(episode)
        return
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    # spawn: no forked copy of torch's or numba's threads
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=jobs, mp_context=context) as pool:
        futures = [pool.submit(run_episode, e) for e in todo]
        try:
            for future in futures:  # in the suite's order
                yield future.result()
        except BaseException:
            for future in futures:
                future.cancel()
            raise


@contextlib.contextmanager
def ray_session(jobs: int, address: str | None):
    """Ray, started for the block (on the cluster at ``address``, or a local instance of
    ``jobs`` CPUs) unless it runs already, and shut down after it if it was started here."""
    try:
        import ray
    except ImportError:
        raise ConfigError(
            "--backend ray needs Ray: pip install 'teleop-gym[ray]' (or pip install ray)"
        ) from None
    started = not ray.is_initialized()
    if started:
        if address:
            ray.init(address=address, log_to_driver=False)
        else:
            ray.init(num_cpus=jobs, include_dashboard=False, log_to_driver=False)
    try:
        yield ray
    finally:
        if started:
            ray.shutdown()


def _ray(todo: list[Episode], jobs: int, address: str | None):
    with ray_session(jobs, address) as ray:
        task = ray.remote(num_cpus=1)(run_episode)
        refs = [task.remote(e) for e in todo]
        for ref in refs:  # in the suite's order
            yield ray.get(ref)


def run_suite(
    suite: str | Path,
    out: str | Path,
    jobs: int = 1,
    backend: str = "local",
    address: str | None = None,
    plots: bool = True,
    progress: bool = True,
    limit: int | None = None,
) -> str:
    """Run (or resume) a suite into ``out``; returns the summary table (markdown).
    ``limit``: stop after that many new rows (tests of the resume)."""
    if backend not in ("local", "ray"):
        raise ConfigError(f"backend {backend!r}; allowed: ['local', 'ray']")
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise ConfigError(f"jobs = {jobs!r}: expected a whole number >= 1")
    name, data = load_suite(suite)
    # shipped policies resolved here, so that a worker on any machine or in any folder
    # loads the same file (a row keeps the suite's name for it)
    specs = [replace(e, source=policy_path(e.policy)) for e in episodes(name, data)]
    validate_cells(name, specs)  # every cell builds before the first episode runs
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    with FolderLock(out, "bench"):  # one run at a time writes into a folder
        return _run_rows(name, specs, out, jobs, backend, address, plots, progress, limit)


def _run_rows(name, specs, out, jobs, backend, address, plots, progress, limit) -> str:
    """:func:`run_suite` once it holds the folder: resume, run, report."""
    from teleop_gym.benchmark.report import write_reports
    from teleop_gym.core.progress import Progress

    results = out / "results.jsonl"
    rows = read_rows(results)
    check_rows(rows, results)  # a damaged row is named before the rows are read as a suite's
    other = sorted({str(r["suite"]) for r in rows} - {name})
    if other:
        raise ConfigError(f"{results} holds rows of suite(s) {other}, not {name!r}")
    done = {row_key(r) for r in rows}
    todo = [e for e in specs if e.key not in done]
    before = len(specs) - len(todo)
    bar = Progress(name, len(specs), " episodes", enabled=progress, start=before)
    if limit is not None:
        todo = todo[:limit]
    started = time.perf_counter()
    runner = _local(todo, jobs) if backend == "local" else _ray(todo, jobs, address)
    for k, (episode, row) in enumerate(zip(todo, runner, strict=False)):
        append_row(results, row)
        bar.update(before + k + 1, f"{episode.group} {' '.join(map(str, episode.labels.values()))}")
    bar.close()
    wall = time.perf_counter() - started
    rows = read_rows(results)
    text = write_reports(name, rows, out, plots=plots)
    already = f", {before} already done" if before else ""
    return (
        f"{text}\n{len(todo)} of {len(specs)} episode(s) run in {wall:.1f} s{already} "
        f"({backend}, --jobs {jobs}); {out}/"
    )
