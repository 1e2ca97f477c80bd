"""Training seeds' aggregate over the cells of ``agents/evaluate_policies.py`` reports,
one report per seed (each run with ``--model`` that seed's model):

    python agents/aggregate_seeds.py runs/goal_eval_seed_0.json runs/goal_eval_seed_1.json \
        runs/goal_eval_seed_2.json --out runs/goal_seeds.json

Prints, per cell, each seed's normalised score (mean ± 95% CI over the report's
episodes) and its paired lead over the cell's best baseline other than the oracle;
then the interquartile mean over all seed-cell scores with its 95% stratified bootstrap
interval (the seeds resampled within each cell: rliable's method, Agarwal et al. 2021,
:func:`teleop_gym.learning.evaluation.stratified_aggregate`). ``--out`` writes it all
as JSON (atomically).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from teleop_gym.learning.evaluation import stratified_aggregate
from teleop_gym.learning.training import write_json_atomically

KEY = "normalised"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("reports", type=Path, nargs="+", help="one report per training seed")
    parser.add_argument("--out", type=Path)
    args = parser.parse_args()
    reports = [json.loads(p.read_text()) for p in args.reports]
    cells = list(reports[0]["sets"])
    for path, report in zip(args.reports, reports, strict=True):
        if list(report["sets"]) != cells or any(
            "learned" not in e for e in report["sets"].values()
        ):
            raise SystemExit(f"{path}: not a report of the same cells with a learned policy")
    scores = [[r["sets"][c]["learned"][KEY] for c in cells] for r in reports]
    rows = {}
    for cell in cells:
        rows[cell] = []
        for path, report in zip(args.reports, reports, strict=True):
            entry = report["sets"][cell]
            baselines = {
                p: v[KEY]
                for p, v in entry.items()
                if p not in ("learned", "learned_minus", "episodes", "oracle_assist")
                and isinstance(v, dict)
                and v.get(KEY) is not None
            }
            best = max(baselines, key=baselines.get)
            lead = entry["learned_minus"][best]
            rows[cell].append(
                {
                    "report": str(path),
                    KEY: entry["learned"][KEY],
                    f"{KEY}_ci95": entry["learned"][f"{KEY}_ci95"],
                    "best_baseline": best,
                    "best_baseline_normalised": baselines[best],
                    "paired_return_lead": lead,
                }
            )
            print(
                f"{cell:<8} {path.name:<28} {KEY} {entry['learned'][KEY]:6.1f} +- "
                f"{entry['learned'][f'{KEY}_ci95']:4.1f}   best baseline {best} "
                f"{baselines[best]:5.1f}, lead (return, paired) {lead['mean']:+7.1f} +- "
                f"{lead['ci95']:5.1f}"
            )
    aggregate = stratified_aggregate(scores)
    low, high = aggregate["iqm_ci95"]
    print(
        f"IQM over {aggregate['seeds']} seeds x {aggregate['tasks']} cells: "
        f"{aggregate['iqm']:.1f} [{low:.1f}, {high:.1f}] (95% stratified bootstrap)"
    )
    if args.out:
        write_json_atomically(
            args.out, {"cells": cells, "scores": scores, "rows": rows, "aggregate": aggregate}
        )
        print(f"written {args.out}")


if __name__ == "__main__":
    main()
