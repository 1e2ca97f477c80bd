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
    REFERENCE_VERSION,
    SELECTION_SEEDS,
    cell_key,
    oracle_variants,
    reference_path,
)

# the cells `teleop-gym references` computes for every assist id: each controller with
# the id's default presets, and MIF with each preset alone and with each pilot
# (AssistedGoal: the noisy pilot at the rate of Reddy et al. 2018, 0.3)
GOAL_IDS = ("TeleopGym/AssistedGoal-v0", "TeleopGym/AssistedGoal-v1")
NOISY_GOAL = {"operator": {"pilot": {"type": "noisy", "probability": 0.3}}}


def default_cells(env_id: str | None = None) -> dict[str, dict]:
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
                    oracle, env_id, config, count, first, env=env, on_episode=on_episode
                )["episodes"]
                tried[name] = float(np.mean([r["return"] for r in rows]))
            best = max(tried, key=tried.get)
            out = {"oracle_variant": best}
            policies = (
                ("none", NONE_POLICY),
                ("oracle", OracleAssist(env.unwrapped, **variants[best])),
            )
            for name, policy in policies:
                rows = evaluate_policy(
                    policy, env_id, config, episodes, 0, env=env, on_episode=on_episode
                )["episodes"]
                mean, half = mean_ci([r["return"] for r in rows])
                out[name], out[f"{name}_ci95"] = float(mean), float(half)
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
    sizes = [_cell_episodes(job) for job in work]
    bar = Progress("references", sum(sizes), " episodes", enabled=progress)
    done = 0

    def tick(episodes: int = 1) -> None:
        nonlocal done
        done += episodes
        bar.update(done)

    def keep(job, key: str, out: dict) -> None:
        results[job[0]][key] = out
        log(f"{job[0]} {key}: none {out['none']:.1f}, oracle {out['oracle']:.1f}")

    if jobs > 1:  # the workers' episodes counted as each cell comes back
        with ProcessPoolExecutor(jobs) as pool:
            for job, size, cell in zip(work, sizes, pool.map(_cell_returns, work), strict=True):
                tick(size)
                keep(job, *cell)
    else:
        for job in work:
            keep(job, *_cell_returns(job, tick))
    bar.close()
    paths = []
    for env_id, cells in results.items():
        path = reference_path(env_id, root)
        path.parent.mkdir(parents=True, exist_ok=True)
        data = {
            "version": REFERENCE_VERSION,
            "env_id": env_id,
            "seeds": f"0..{episodes - 1}",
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
        paths.append(path)
    return paths
