"""Learning curves of a multi-seed training folder: the periodic evaluations'
normalised score (or return) against environment steps, the mean over seeds with its
95% confidence band (Student t over the seeds), one thin line per seed, and the
baselines of an ``agents/evaluate_policies.py`` report as horizontal lines (its
trained set's, or with ``--all-sets`` each baseline's mean over the report's sets, for
curves evaluated over all the cells).

    python agents/plot_learning_curves.py runs/goal_residual \\
        --report runs/goal_report.json --out docs/figures/goal_learning_curves.png
"""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path

import numpy as np

from teleop_gym.learning.evaluation import mean_ci


def curves(folder: Path, key: str) -> dict[int, dict[int, float]]:
    """{seed: {timesteps: value}} from every ``seed_*/evaluations.jsonl``."""
    out = {}
    for path in sorted(folder.glob("seed_*/evaluations.jsonl")):
        seed = int(path.parent.name.split("_")[1])
        rows = [json.loads(line) for line in path.read_text().splitlines() if line.strip()]
        out[seed] = {r["timesteps"]: r[key] for r in rows if r.get(key) is not None}
    if not out:
        raise SystemExit(f"{folder}: no seed_*/evaluations.jsonl")
    return out


def main() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("folder", type=Path)
    parser.add_argument("--key", default="normalised", help="normalised (default) or return")
    parser.add_argument("--report", type=Path, help="evaluate_policies.py's JSON: baselines")
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--title", help="the figure's title (default: the folder's name)")
    parser.add_argument(
        "--all-sets", action="store_true", help="baselines: the mean over the report's sets"
    )
    args = parser.parse_args()
    data = curves(args.folder, args.key)
    common = sorted(set.intersection(*(set(c) for c in data.values())))
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for seed, c in data.items():
        steps = sorted(c)
        ax.plot(steps, [c[s] for s in steps], lw=0.7, alpha=0.5, label=f"seed {seed}")
    stats = [mean_ci(data[seed][s] for seed in data) for s in common]
    mean = np.array([m for m, _ in stats])
    half = np.nan_to_num(np.array([h for _, h in stats]))
    ax.plot(common, mean, color="k", lw=2, label=f"mean of {len(data)} seeds")
    ax.fill_between(common, mean - half, mean + half, color="k", alpha=0.15, label="95% CI")
    if args.report:
        report = json.loads(args.report.read_text())
        sets = list(report["sets"].values()) if args.all_sets else [report["sets"]["trained"]]
        trained = {
            name: {args.key: float(np.mean([e[name][args.key] for e in sets]))}
            for name in sets[0]
            if isinstance(sets[0][name], dict)
            and all(e.get(name, {}).get(args.key) is not None for e in sets)
        }
        for name, style, color in (
            ("scripted_assist", "--", "gray"),
            ("boosted_follower", (0, (5, 1, 1, 1)), "gray"),
            ("goal_inference_assist", "-.", "gray"),
            ("goal_blend_assist", "--", "tab:red"),  # the strongest baseline on v1
            ("oracle_assist", ":", "gray"),
            ("no_assist", ":", "gray"),
        ):
            if name in trained and trained[name].get(args.key) is not None:
                ax.axhline(trained[name][args.key], ls=style, color=color, lw=1)
                ax.annotate(
                    name,
                    (common[-1] if common else 0, trained[name][args.key]),
                    fontsize=7,
                    ha="right",
                    va="bottom",
                    color=color,
                )
    ax.set_xlabel("environment steps")
    ax.set_ylabel(f"{args.key} (evaluation episodes)")
    ax.set_title(args.title or f"{args.folder.name}: learning curves", fontsize=10)
    ax.legend(fontsize=7, loc="lower left", bbox_to_anchor=(0.01, 0.12))
    ax.grid(alpha=0.3)
    fig.tight_layout()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    tmp = args.out.with_suffix(".tmp.png")
    fig.savefig(tmp, dpi=120)
    os.replace(tmp, args.out)
    print(f"written {args.out}")


if __name__ == "__main__":
    main()
