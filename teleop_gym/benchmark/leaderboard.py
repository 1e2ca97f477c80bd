"""``teleop-gym leaderboard``: policies and the id's baselines on every headline cell
of an assist id, on the normalised scale (docs/leaderboard.md, docs/scoring.md).

Every policy runs the same reference episodes (seeds 0 .. episodes - 1) of each cell
that has references (configs/references/: the cells `teleop-gym references` writes);
an episode's normalised score is ``100 (R - R_none) / (R_oracle - R_none)`` with the
cell's references. Reported, as rliable reports a benchmark (Agarwal et al. 2021,
computed here with numpy):

- per cell, the mean with its 95 % Student t interval;
- the **IQM** over every episode of every cell (the runs are the reference episodes:
  a folder of training seeds is scored as the mean of its seeds on each episode)
  with a 95 % **stratified bootstrap** interval (episodes resampled within each cell);
- per cell, the **paired difference** to each baseline (the same seeds) with its
  95 % interval, and whether it lies beyond it;
- the **probability of improvement** P(X > Y) over each baseline: per cell the
  Mann-Whitney share of episode pairs where X scores more (ties half), averaged over
  the cells, with its stratified bootstrap interval;
- the **performance profile**: the share of episodes scoring above each tau.

A policy is a model ``.zip``, a training folder of ``seed_*/model.zip``, a baseline
name (``teleop-gym evaluate``'s), or ``module:Class`` (a class built as
``Class(env)`` with a ``predict(observation)``; docs/leaderboard.md).
"""

from __future__ import annotations

import hashlib
import json
import math
import os
from pathlib import Path

import numpy as np

from teleop_gym.core.config import ConfigError
from teleop_gym.learning.artifacts import write_atomically

# the baselines every leaderboard of an id shows beside the given policies
GOAL_BASELINES = (
    "no_assist",
    "boosted_follower",
    "goal_inference_assist",
    "goal_blend_assist",
    "station_hopper",
    "oracle_assist",
)
ASSIST_BASELINES = (
    "no_assist",
    "full_assist",
    "scripted_assist",
    "boosted_follower",
    "oracle_assist",
)
DEFAULT_ENV = "TeleopGym/AssistedGoal-v2"
PROFILE_TAUS = np.linspace(-20.0, 120.0, 141)
RESAMPLES = 2000


def baselines_for(env_id: str) -> tuple[str, ...]:
    return GOAL_BASELINES if "AssistedGoal" in env_id else ASSIST_BASELINES


def headline_cells(env_id: str) -> dict[str, dict]:
    """The headline cells of an assist id (those `teleop-gym references` computes):
    name -> config."""
    import gymnasium as gym

    import teleop_gym  # noqa: F401
    from teleop_gym.learning.reference_runs import default_cells

    if not hasattr(gym.make(env_id).unwrapped, "hidden_intent"):
        raise ConfigError(
            f"--env {env_id}: no references (an operator id); the leaderboard is for the "
            "assist ids, whose normalised score has references"
        )
    return default_cells(env_id)


def policy_members(spec: str) -> list[str]:
    """The models a policy spec stands for: a training folder's ``seed_*/model.zip``, or
    the spec itself."""
    path = Path(spec)
    if path.is_dir():
        models = sorted(str(p) for p in path.glob("seed_*/model.zip"))
        if not models and (path / "model.zip").is_file():
            models = [str(path / "model.zip")]
        if not models:
            raise ConfigError(f"policy {spec!r}: a folder without seed_*/model.zip or model.zip")
        return models
    return [spec]


def _cell_scores(job) -> dict:
    """One policy member on one cell: each episode's return and normalised score."""
    import warnings

    from teleop_gym.learning.evaluation import evaluate_policy, make_policy
    from teleop_gym.learning.models import make_env

    try:  # a model's forward pass on one thread (two collapse beside another process)
        import torch

        torch.set_num_threads(1)
    except ImportError:
        pass
    member, env_id, config, episodes = job
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        env = make_env(env_id, config)
        try:
            policy = make_policy(member, env.unwrapped)
            rows = evaluate_policy(policy, env_id, config, episodes, 0, env=env, normalise=False)[
                "episodes"
            ]
        finally:
            env.close()
    return {
        "returns": [r["return"] for r in rows],
        "failures": sum(1 for r in rows if r["failed"]),
        "humans": [r.get("human_preset") for r in rows],  # each episode's preset or type
    }


def _local_cells(work, todo, jobs: int):
    """(k, result) for each job ``work[k]`` of ``todo``: in this process, or in ``jobs``
    worker processes as each finishes."""
    if jobs <= 1 or not todo:
        for k in todo:
            yield k, _cell_scores(work[k][3])
        return
    from concurrent.futures import ProcessPoolExecutor, as_completed

    with ProcessPoolExecutor(jobs) as pool:
        futures = {pool.submit(_cell_scores, work[k][3]): k for k in todo}
        for future in as_completed(futures):
            yield futures[future], future.result()


def _ray_cells(work, todo, jobs: int, address: str | None):
    """(k, result) for each job ``work[k]`` of ``todo`` as Ray tasks, as each finishes."""
    if not todo:
        return
    from teleop_gym.benchmark.runner import ray_session

    with ray_session(jobs, address) as ray:
        task = ray.remote(num_cpus=1)(_cell_scores)
        pending = {task.remote(work[k][3]): k for k in todo}
        while pending:
            ready, _ = ray.wait(list(pending), num_returns=1)
            for ref in ready:
                yield pending.pop(ref), ray.get(ref)


def _fingerprint(member: str) -> str | None:
    """For a model on disk: the SHA-256 of its zip and of its card (what the policy is:
    a card's wrapper or hand-over changes it as a new zip does); None for a name."""
    path = Path(member)
    if not path.is_file():
        return None
    digest = hashlib.sha256(path.read_bytes())
    for candidate in (path.with_suffix(".json"), path.parent / "card.json"):
        if candidate.is_file():
            digest.update(candidate.read_bytes())
            break
    return digest.hexdigest()


def _job_key(job) -> str:
    """A (member, cell)'s key in the cache: a model on disk with its fingerprint, so
    that a model or card changed at the same path is run again, never taken stale."""
    member, env_id, config, episodes = job
    key = [member, env_id, config, episodes]
    fingerprint = _fingerprint(member)
    if fingerprint is not None:
        key.append(fingerprint)
    return json.dumps(key, sort_keys=True, default=str)


def _cached(path: Path | None) -> dict[str, dict]:
    """The (member, cell) results of earlier runs into the same folder (a torn last
    line is dropped)."""
    done = {}
    if path is not None and path.is_file():
        for line in path.read_text().splitlines():
            try:
                row = json.loads(line)
            except json.JSONDecodeError:
                continue
            done[row["job"]] = row["result"]
    return done


def _keep(path: Path | None, key: str, result: dict) -> None:
    if path is None:
        return
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "a") as f:  # one whole line per (member, cell), on the disk at once
        f.write(json.dumps({"job": key, "result": result}) + "\n")
        f.flush()
        os.fsync(f.fileno())


def _cell_references(env_id: str, cells: dict[str, dict]) -> dict[str, dict | None]:
    import warnings

    from teleop_gym.learning.models import make_env
    from teleop_gym.learning.references import reference

    out = {}
    for name, config in cells.items():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            env = make_env(env_id, config)
        out[name] = reference(env_id, env.unwrapped.config)
        env.close()
    return out


def _iqm(values: np.ndarray) -> float:
    v = np.sort(values.ravel())
    cut = int(0.25 * len(v))
    return float(v[cut : len(v) - cut].mean())


def _stratified(scores: np.ndarray, statistic, rng) -> tuple[float, float]:
    """95 % percentile interval of ``statistic`` over resamples of the episodes within
    each cell (``scores``: cells x episodes)."""
    cells, n = scores.shape
    boot = np.empty(RESAMPLES)
    for b in range(RESAMPLES):
        pick = rng.integers(0, n, (cells, n))
        boot[b] = statistic(np.take_along_axis(scores, pick, 1))
    low, high = np.percentile(boot, [2.5, 97.5])
    return float(low), float(high)


def probability_of_improvement(x: np.ndarray, y: np.ndarray) -> float:
    """P(X > Y): per cell (rows) the share of episode pairs with x above y (ties
    half), averaged over the cells."""
    greater = (x[:, :, None] > y[:, None, :]).mean((1, 2))
    ties = (x[:, :, None] == y[:, None, :]).mean((1, 2))
    return float((greater + 0.5 * ties).mean())


def aggregate(scores: dict[str, np.ndarray], cells: list[str], baselines: list[str]) -> dict:
    """The leaderboard's numbers from each policy's scores (cells x episodes)."""
    from teleop_gym.learning.evaluation import mean_ci

    rng = np.random.default_rng(0)
    out = {}
    for name, s in scores.items():
        entry = {"cells": {}}
        for c, cell in enumerate(cells):
            mean, half = mean_ci(s[c])
            entry["cells"][cell] = {"mean": mean, "ci95": half}
        entry["iqm"] = _iqm(s)
        entry["iqm_ci95"] = list(_stratified(s, _iqm, rng))
        entry["mean"] = float(s.mean())
        entry["paired"], entry["improvement"] = {}, {}
        for base in baselines:
            if base == name or base not in scores:
                continue
            b = scores[base]
            paired = {}
            for c, cell in enumerate(cells):
                mean, half = mean_ci(s[c] - b[c])
                paired[cell] = {"mean": mean, "ci95": half, "beyond": bool(abs(mean) > half)}
            entry["paired"][base] = paired
            both = np.stack([s, b], 0)

            count = len(cells)

            def improvement(resampled, count=count):
                return probability_of_improvement(resampled[:count], resampled[count:])

            low, high = _stratified(both.reshape(2 * len(cells), -1), improvement, rng)
            entry["improvement"][base] = {
                "p": probability_of_improvement(s, b),
                "ci95": [low, high],
            }
        entry["profile"] = [float((s > tau).mean()) for tau in PROFILE_TAUS]
        out[name] = entry
    return out


def _by_human(scores: np.ndarray, humans: list[list], cells: dict, groups: dict) -> dict:
    """The mean score of each human (preset or population type) over the cells of each
    population (or of all cells), with how many episodes it had."""
    out = {}
    for group, rows in (groups or {"all": list(range(len(cells)))}).items():
        pooled: dict[str, list[float]] = {}
        for c in rows:
            for value, human in zip(scores[c], humans[c], strict=True):
                pooled.setdefault(str(human), []).append(float(value))
        out[group] = {
            h: {"mean": float(np.mean(v)), "episodes": len(v)} for h, v in sorted(pooled.items())
        }
    return out


def population_groups(cells: dict[str, dict]) -> dict[str, list[int]]:
    """The cells' indices by the population their humans are drawn from (none where
    the cells do not draw from one)."""
    groups: dict[str, list[int]] = {}
    for k, config in enumerate(cells.values()):
        population = (config.get("operator") or {}).get("population")
        if population:
            groups.setdefault(population, []).append(k)
    return groups


def run_leaderboard(
    policies: list[str],
    env_id: str = DEFAULT_ENV,
    episodes: int = 50,
    jobs: int = 1,
    baselines: list[str] | None = None,
    cells: dict[str, dict] | None = None,
    progress: bool = True,
    cache: Path | None = None,
    backend: str = "local",
    address: str | None = None,
) -> dict:
    """Every policy and baseline on every headline cell; the result :func:`write`s.
    ``cache``: a JSON-lines file of each (policy, cell)'s episodes, appended as each
    comes back; a run into it again (killed, or waiting for references) takes those
    and runs the rest. The episodes keep their returns; the cells' references
    normalise them at the end. ``backend``: ``local`` (``jobs`` worker processes) or
    ``ray`` (each (policy, cell) a Ray task, on the cluster at ``address`` or a local
    instance of ``jobs`` CPUs)."""
    from teleop_gym.core.progress import Progress
    from teleop_gym.learning.references import normalised

    if episodes < 2:
        raise ConfigError(f"--episodes {episodes}: expected at least 2 (an interval needs two)")
    if backend not in ("local", "ray"):
        raise ConfigError(f"backend {backend!r}; allowed: ['local', 'ray']")
    cells = headline_cells(env_id) if cells is None else cells
    baselines = list(baselines_for(env_id) if baselines is None else baselines)
    names = list(dict.fromkeys([*policies, *baselines]))
    members = {name: policy_members(name) for name in names}
    work = [
        (name, m, cell, (m, env_id, config, episodes))
        for name in names
        for m in members[name]
        for cell, config in cells.items()
    ]
    done = _cached(cache)
    keys = [_job_key(w[3]) for w in work]  # once each: a model's key hashes its files
    results = {k: done[key] for k, key in enumerate(keys) if key in done}
    todo = [k for k in range(len(work)) if k not in results]
    bar = Progress(
        "leaderboard",
        len(work) * episodes,
        " episodes",
        enabled=progress,
        start=len(results) * episodes,
    )
    bar.update(len(results) * episodes)
    if backend == "ray":
        finished = _ray_cells(work, todo, jobs, address)
    else:
        finished = _local_cells(work, todo, jobs)
    for k, result in finished:
        results[k] = result
        _keep(cache, keys[k], result)
        bar.update(len(results) * episodes)
    bar.close()
    refs = _cell_references(env_id, cells)
    missing = [c for c, ref in refs.items() if ref is None]
    if missing:
        raise ConfigError(
            f"{env_id}: no references for the cells {missing} (`teleop-gym references "
            f"--env {env_id}`); the episodes run so far are kept in {cache}"
        )
    for k, w in enumerate(work):
        results[k] = {
            **results[k],
            "normalised": [normalised(r, refs[w[2]]) for r in results[k]["returns"]],
        }
    results = [results[k] for k in range(len(work))]
    cell_names = list(cells)
    scores, returns, failures, humans = {}, {}, {}, {}
    for name in names:
        per_member = []
        for m in members[name]:
            rows = [r for w, r in zip(work, results, strict=True) if w[0] == name and w[1] == m]
            per_member.append(rows)
        unscaled = [
            c for c, r in zip(cell_names, per_member[0], strict=True) if None in r["normalised"]
        ]
        if unscaled:  # references whose oracle does not beat no assist: no scale
            raise ConfigError(f"{env_id}: the cells {unscaled} have no scale (has_scale)")
        s = np.array([[r["normalised"] for r in rows] for rows in per_member], np.float64)
        scores[name] = s.mean(0)  # cells x episodes, the members averaged per episode
        returns[name] = np.array([[r["returns"] for r in rows] for rows in per_member]).mean(0)
        failures[name] = int(sum(r["failures"] for rows in per_member for r in rows))
        humans[name] = [r["humans"] for r in per_member[0]]  # the same seeds: the same humans
    table = aggregate(scores, cell_names, baselines)
    groups = population_groups(cells)
    rng = np.random.default_rng(1)
    for name in names:  # the IQM of each population's cells apart
        table[name]["groups"] = {}
        for group, rows in groups.items():
            s = scores[name][rows]
            table[name]["groups"][group] = {
                "iqm": _iqm(s),
                "iqm_ci95": list(_stratified(s, _iqm, rng)),
            }
    for name in names:
        table[name]["members"] = members[name]
        table[name]["failures"] = failures[name]
        table[name]["return"] = {
            cell: float(returns[name][c].mean()) for c, cell in enumerate(cell_names)
        }
        table[name]["by_human"] = _by_human(scores[name], humans[name], cells, groups)
        table[name]["scores"] = {  # each episode's normalised score, seed by seed
            cell: [round(float(v), 3) for v in scores[name][c]] for c, cell in enumerate(cell_names)
        }
    return {
        "env_id": env_id,
        "episodes": episodes,
        "seeds": f"0..{episodes - 1}",
        "cells": {name: config for name, config in cells.items()},
        "baselines": baselines,
        "policies": names,
        "groups": {g: [cell_names[k] for k in rows] for g, rows in groups.items()},
        "profile_taus": PROFILE_TAUS.tolist(),
        "table": table,
    }


def _fmt(mean: float, half: float) -> str:
    return f"{mean:.1f} ± {half:.1f}" if math.isfinite(half) else f"{mean:.1f}"


def markdown(result: dict) -> str:
    """The leaderboard as Markdown: the cells' table, then the aggregates."""
    cells, table = list(result["cells"]), result["table"]
    order = sorted(result["policies"], key=lambda n: -table[n]["iqm"])
    lines = [
        f"# Leaderboard: {result['env_id']}",
        "",
        f"Normalised score (0 no assist, 100 the oracle), {result['episodes']} reference "
        f"episodes a cell (seeds {result['seeds']}), mean ± 95 % interval; IQM over every "
        "episode of every cell (and of each population's cells) with its stratified "
        "bootstrap interval. Written by "
        + (f"`{result['command']}`" if result.get("command") else "`teleop-gym leaderboard`")
        + (f" on {result['date']}" if result.get("date") else "")
        + "; the statistics are defined in docs/scoring.md.",
        "",
        "| policy | "
        + " | ".join(cells)
        + "".join(f" | IQM {g}" for g in result.get("groups", {}))
        + " | IQM [95 % CI] |",
        "|---|" + "---|" * (len(cells) + len(result.get("groups", {}))) + "---|",
    ]
    for name in order:
        entry = table[name]
        row = [_fmt(entry["cells"][c]["mean"], entry["cells"][c]["ci95"]) for c in cells]
        for group in result.get("groups", {}):
            g = entry["groups"][group]
            row.append(f"{g['iqm']:.1f} [{g['iqm_ci95'][0]:.1f}, {g['iqm_ci95'][1]:.1f}]")
        low, high = entry["iqm_ci95"]
        lines.append(
            f"| `{name}` | " + " | ".join(row) + f" | {entry['iqm']:.1f} [{low:.1f}, {high:.1f}] |"
        )
    lines += ["", "Probability of improvement P(row > baseline), averaged over the cells:", ""]
    bases = result["baselines"]
    lines += [
        "| policy | " + " | ".join(f"`{b}`" for b in bases) + " |",
        "|---|" + "---|" * len(bases),
    ]
    for name in order:
        imp = table[name]["improvement"]
        row = [f"{imp[b]['p']:.2f}" if b in imp else "" for b in bases]
        lines.append(f"| `{name}` | " + " | ".join(row) + " |")
    lines += [
        "",
        "Cells where the paired difference to a baseline lies beyond its 95 % interval, "
        "ahead (+) or behind (-), out of " + str(len(cells)) + ":",
        "",
    ]
    lines += [
        "| policy | " + " | ".join(f"`{b}`" for b in bases) + " |",
        "|---|" + "---|" * len(bases),
    ]
    for name in order:
        paired = table[name]["paired"]
        row = []
        for b in bases:
            if b not in paired:
                row.append("")
                continue
            ahead = sum(1 for p in paired[b].values() if p["beyond"] and p["mean"] > 0)
            behind = sum(1 for p in paired[b].values() if p["beyond"] and p["mean"] < 0)
            row.append(f"+{ahead} / -{behind}")
        lines.append(f"| `{name}` | " + " | ".join(row) + " |")
    for group in result.get("groups", {}) or ["all"]:
        kinds = sorted({h for n in order for h in table[n].get("by_human", {}).get(group, {})})
        if not kinds:
            continue
        lines += ["", f"Mean score by human ({group} cells; episodes each in the header):", ""]
        first = table[order[0]]["by_human"][group]
        header = [f"`{h}` ({first[h]['episodes'] if h in first else 0})" for h in kinds]
        lines += ["| policy | " + " | ".join(header) + " |", "|---|" + "---|" * len(kinds)]
        for name in order:
            by = table[name]["by_human"][group]
            row = [f"{by[h]['mean']:.1f}" if h in by else "" for h in kinds]
            lines.append(f"| `{name}` | " + " | ".join(row) + " |")
    return "\n".join(lines) + "\n"


def plot_profile(result: dict, path: Path) -> None:
    """The performance profile: the share of episodes above each tau, per policy."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    taus = np.asarray(result["profile_taus"])
    fig, ax = plt.subplots(figsize=(6.4, 4.0), dpi=120)
    table = result["table"]
    for name in sorted(result["policies"], key=lambda n: -table[n]["iqm"]):
        ax.plot(taus, table[name]["profile"], label=name)
    ax.set_xlabel("normalised score tau")
    ax.set_ylabel("share of episodes scoring above tau")
    ax.set_title(f"Performance profile, {result['env_id']}")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    write_atomically(path, lambda tmp: fig.savefig(tmp, format="png"))
    plt.close(fig)


def write(result: dict, out: Path) -> list[Path]:
    """``leaderboard.json``, ``leaderboard.md`` and ``profile.png`` into ``out``, each
    atomically."""
    out = Path(out)
    paths = [out / "leaderboard.json", out / "leaderboard.md", out / "profile.png"]

    def dump(tmp):
        with open(tmp, "w") as f:
            json.dump(result, f, indent=1)

    write_atomically(paths[0], dump)
    text = markdown(result)
    write_atomically(paths[1], lambda tmp: Path(tmp).write_text(text))
    plot_profile(result, paths[2])
    return paths
