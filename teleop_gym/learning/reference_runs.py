"""``teleop-gym references``: the runs that write configs/references/ (docs/scoring.md).

Each cell's oracle variant is chosen on the selection seeds, then no assist and that
oracle run on the reference seeds; :mod:`teleop_gym.learning.references` reads the
files (and never imports this module, nor the evaluation it uses).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import yaml

from teleop_gym.learning.references import (
    NONE_POLICY,
    ORACLE_POLICY,
    REFERENCE_SEEDS,
    SELECTION_SEEDS,
    cell_key,
    oracle_variants,
    reference_path,
    reference_version,
)

# the cells `teleop-gym references` computes for every assist id: each controller with
# the id's default presets, and MIF with each preset alone and with each pilot
# (AssistedGoal: the noisy pilot at the rate of Reddy et al. 2018, 0.3)
GOAL_IDS = (
    "TeleopGym/AssistedGoal-v0",
    "TeleopGym/AssistedGoal-v1",
    "TeleopGym/AssistedGoal-v2",
    "TeleopGym/AssistedGoal-v3",
)
# cells per population: its headline cells
POPULATION_IDS = ("TeleopGym/AssistedGoal-v2", "TeleopGym/AssistedGoal-v3")
NOISY_GOAL = {"operator": {"pilot": {"type": "noisy", "probability": 0.3}}}
# the population ids' references run on blocks of REFERENCE_SEEDS more seeds until both 95 %
# intervals are under TARGET_CI normalised points, up to MAX_REFERENCE_EPISODES
TARGET_CI = 2.0  # [normalised points]
MAX_REFERENCE_EPISODES = 1000


def population_cells() -> dict[str, dict]:
    """The headline cells of a population id, for each population: the three
    controllers, and MIF with the laggy and with the noisy pilot."""
    cells = {}
    for population in ("train", "heldout"):
        human = {"operator": {"population": population}}
        for c in ("mif", "umif", "spsd"):
            cells[f"{c} {population}"] = {"controller": c, **human}
        cells[f"mif laggy {population}"] = {
            "operator": {"population": population, "pilot": {"type": "laggy"}}
        }
        cells[f"mif noisy 0.3 {population}"] = {
            "operator": {"population": population, "pilot": NOISY_GOAL["operator"]["pilot"]}
        }
    return cells


def default_cells(env_id: str | None = None) -> dict[str, dict]:
    if env_id in POPULATION_IDS:
        return population_cells()
    cells = {c: {"controller": c} for c in ("mif", "umif", "spsd")}
    if env_id in GOAL_IDS:
        for preset in ("expert", "novice", "fatigued"):
            cells[f"mif {preset}"] = {"human_presets": [preset]}
        cells["mif laggy"] = {"operator": {"pilot": {"type": "laggy"}}}
        cells["mif noisy 0.3"] = NOISY_GOAL
        return cells
    for preset in ("expert", "novice", "fatigued", "distracted"):
        cells[f"mif {preset}"] = {"human_presets": [preset]}
    for pilot in ("laggy", "noisy"):
        cells[f"mif {pilot}"] = {"operator": {"pilot": {"type": pilot}}}
    return cells


def _cell_episodes(job) -> int:
    """The episodes a cell runs: each oracle variant on the selection seeds, then the
    two reference policies on the reference seeds."""
    import warnings

    from teleop_gym.learning.models import make_env

    env_id, config, episodes, (_, count) = job
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        env = make_env(env_id, config)
    try:
        return len(oracle_variants(env.unwrapped.config)) * count + 2 * episodes
    finally:
        env.close()


def _cell_returns(job, on_episode=None) -> tuple[str, dict]:
    import warnings

    from teleop_gym.learning.evaluation import OracleAssist, evaluate_policy, mean_ci
    from teleop_gym.learning.models import make_env

    env_id, config, episodes, (first, count) = job
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        env = make_env(env_id, config)
        try:
            key = cell_key(env.unwrapped.config, env_id)
            tried = {}
            variants = oracle_variants(env.unwrapped.config)
            for name, options in variants.items():
                oracle = OracleAssist(env.unwrapped, **options)
                rows = evaluate_policy(
                    oracle,
                    env_id,
                    config,
                    count,
                    first,
                    env=env,
                    on_episode=on_episode,
                    normalise=False,
                )["episodes"]
                tried[name] = float(np.mean([r["return"] for r in rows]))
            best = max(tried, key=tried.get)
            out = {"oracle_variant": best}
            policies = {
                "none": NONE_POLICY,
                "oracle": OracleAssist(env.unwrapped, **variants[best]),
            }
            rows = {name: [] for name in policies}
            while True:  # blocks of `episodes` seeds, 0 .. until the intervals are small
                for name, policy in policies.items():
                    rows[name] += evaluate_policy(
                        policy,
                        env_id,
                        config,
                        episodes,
                        len(rows[name]),
                        env=env,
                        on_episode=on_episode,
                        normalise=False,
                    )["episodes"]
                stats = {name: mean_ci([r["return"] for r in rows[name]]) for name in rows}
                gap = stats["oracle"][0] - stats["none"][0]
                small = max(stats["none"][1], stats["oracle"][1]) < TARGET_CI / 100.0 * gap
                done = len(rows["none"])
                if env_id not in POPULATION_IDS or small or done >= MAX_REFERENCE_EPISODES:
                    break
            for name, (mean, half) in stats.items():
                out[name], out[f"{name}_ci95"] = float(mean), float(half)
            out["episodes"] = done
            out["ci95_points"] = {  # each interval on the normalised scale
                name: round(100.0 * stats[name][1] / gap, 2) if gap > 0 else None for name in stats
            }
            out["none_failures"] = sum(1 for r in rows["none"] if r.get("failed"))
            out["selection"] = {k: round(v, 1) for k, v in tried.items()}
        finally:
            env.close()
    return key, out


def generate_references(
    env_ids,
    episodes: int = REFERENCE_SEEDS,
    jobs: int = 1,
    root: Path | None = None,
    log=print,
    cells: dict | None = None,
    selection: tuple[int, int] = SELECTION_SEEDS,
    progress: bool = True,
) -> list[Path]:
    """Compute and write (atomically) the reference file of each id over ``cells``
    (:func:`default_cells`); ``jobs`` processes run the cells; ``selection`` the
    (first seed, episodes) on which each cell's oracle variant is chosen."""
    from concurrent.futures import ProcessPoolExecutor

    from teleop_gym.core.progress import Progress

    work = [
        (e, cfg, episodes, selection)
        for e in env_ids
        for cfg in (default_cells(e) if cells is None else cells).values()
    ]
    results: dict[str, dict] = {e: {} for e in env_ids}
    partials = {e: _partial_path(reference_path(e, root)) for e in env_ids}
    before = {e: _cells_done(partials[e]) for e in env_ids}  # a killed run's finished cells
    for job in list(work):
        found = before[job[0]].get(_signature(job))
        if found is not None:
            results[job[0]][found[0]] = found[1]
            log(f"{job[0]} {found[0]}: done before ({partials[job[0]].name})")
            work.remove(job)
    sizes = [_cell_episodes(job) for job in work]
    bar = Progress("references", sum(sizes), " episodes", enabled=progress)
    done = 0

    def tick(episodes: int = 1) -> None:
        nonlocal done
        done += episodes
        bar.update(done)

    def keep(job, key: str, out: dict) -> None:
        results[job[0]][key] = out
        _append_cell(partials[job[0]], _signature(job), key, out)
        log(f"{job[0]} {key}: none {out['none']:.1f}, oracle {out['oracle']:.1f}")

    if jobs > 1:  # the workers' episodes counted as each cell comes back
        from concurrent.futures import as_completed

        with ProcessPoolExecutor(jobs) as pool:
            futures = {
                pool.submit(_cell_returns, job): (job, size)
                for job, size in zip(work, sizes, strict=True)
            }
            for future in as_completed(futures):
                job, size = futures[future]
                tick(size)
                keep(job, *future.result())
    else:
        for job in work:
            keep(job, *_cell_returns(job, tick))
    bar.close()
    paths = []
    for env_id, cells in results.items():
        path = reference_path(env_id, root)
        path.parent.mkdir(parents=True, exist_ok=True)
        data = {
            "version": reference_version(env_id),
            "env_id": env_id,
            "seeds": (
                f"0 .. episodes - 1 of each cell: blocks of {episodes} until both intervals are "
                f"under {TARGET_CI:g} normalised points (at most {MAX_REFERENCE_EPISODES})"
                if env_id in POPULATION_IDS
                else f"0..{episodes - 1}"
            ),
            "none": NONE_POLICY,
            "oracle": f"{ORACLE_POLICY}, the cell's best variant on seeds "
            f"{selection[0]}..{selection[0] + selection[1] - 1}",
            "cells": dict(sorted(cells.items())),
        }
        text = (
            "# the reference returns of the normalised score (docs/scoring.md); written by\n"
            "# `teleop-gym references`: do not edit\n" + yaml.safe_dump(data, sort_keys=False)
        )
        tmp = path.with_suffix(".yaml.tmp")
        tmp.write_text(text)
        os.replace(tmp, path)
        partials[env_id].unlink(missing_ok=True)  # every cell is in the file now
        paths.append(path)
    return paths


# -- a killed run keeps its finished cells ----------------------------------------------
def _partial_path(path: Path) -> Path:
    """Where the cells finished so far are kept while a reference file is made."""
    return path.with_name(path.stem + ".partial.jsonl")


def _signature(job) -> str:
    """What a cell's references depend on: the id, its config, the seeds, the selection,
    the reference version and the interval's rule."""
    import json

    env_id, config, episodes, selection = job
    what = [env_id, config, episodes, list(selection), reference_version(env_id)]
    if env_id in POPULATION_IDS:
        what += [TARGET_CI, MAX_REFERENCE_EPISODES]
    return json.dumps(what, sort_keys=True, default=str)


def _append_cell(path: Path, signature: str, key: str, out: dict) -> None:
    import json

    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "a") as f:  # one whole line per cell, flushed to the disk
        f.write(json.dumps({"job": signature, "key": key, "out": out}) + "\n")
        f.flush()
        os.fsync(f.fileno())


def _cells_done(path: Path) -> dict[str, tuple[str, dict]]:
    """The finished cells of a killed run (a torn last line is ignored)."""
    import json

    done = {}
    if path.is_file():
        for line in path.read_text().splitlines():
            try:
                row = json.loads(line)
            except json.JSONDecodeError:
                continue
            done[row["job"]] = (row["key"], row["out"])
    return done
