"""Ship a trained policy: copy a run's model into agents/policies/<name>/ with its card.

    python agents/write_card.py runs/operator_ppo/seed_0 operator_ppo \
        --config configs/train/operator_ppo.yaml --evaluation runs/operator_eval.json \
        --limits "..."

Writes ``model.zip``, ``card.json`` (what made it), ``evaluations.jsonl`` (its learning
curve), ``evaluation.json`` (agents/evaluate_policies.py's report) and ``README.md``,
the model card: config, seed, steps, wall time, the evaluation with 95% confidence
intervals, the learning curve in numbers and the known limits. Every file is written
atomically.
"""

from __future__ import annotations

import argparse
import json
import shutil
from pathlib import Path

from teleop_gym.learning.training import write_atomically, write_json_atomically

ROOT = Path(__file__).resolve().parent


def _cell(summary: dict, key: str, scale: float = 1.0, digits: int = 1) -> str:
    half = summary.get(f"{key}_ci95", float("nan"))
    return f"{summary[key] * scale:.{digits}f} ± {half * scale:.{digits}f}"


def evaluation_table(report: dict) -> str:
    lines = []
    for name, entry in report["sets"].items():
        lines += [
            f"**{name}** ({report['episodes']} episodes, seeds 0-{report['episodes'] - 1}):",
            "",
            "| policy | return | normalised | contour error RMS [mm] | laps | failures "
            "| learned - this (paired return) |",
            "|---|---|---|---|---|---|---|",
        ]
        for policy, summary in entry.items():
            if policy in ("learned_minus", "episodes"):
                continue
            diff = entry.get("learned_minus", {}).get(policy)
            paired = f"{diff['mean']:+.1f} ± {diff['ci95']:.1f}" if diff else ""
            score = _cell(summary, "normalised") if summary.get("normalised") is not None else ""
            lines.append(
                f"| {policy} | {_cell(summary, 'return')} | {score} | "
                f"{_cell(summary, 'contour_error_rms_m', 1e3, 2)} | "
                f"{_cell(summary, 'progress_laps', 1, 3)} | {summary['failure_rate']:.0%} | {paired} |"
            )
        lines.append("")
    return "\n".join(lines)


def curve_table(rows: list[dict]) -> str:
    if rows and "return" not in rows[0]:  # a curve of the normalised score (DAgger's)
        lines = ["| steps | wall [min] | normalised |", "|---|---|---|"]
        for r in rows:
            lines.append(
                f"| {r['timesteps']:,} | {r['wall_time_s'] / 60:.1f} | {_cell(r, 'normalised')} |"
            )
        return "\n".join(lines)
    lines = [
        "| steps | wall [min] | return | contour error RMS [mm] | laps |",
        "|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['timesteps']:,} | {r['wall_time_s'] / 60:.1f} | {_cell(r, 'return')} | "
            f"{_cell(r, 'contour_error_rms_m', 1e3, 2)} | {_cell(r, 'progress_laps', 1, 3)} |"
        )
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("run", type=Path, help="a run folder (runs/<name>/seed_<s>)")
    parser.add_argument("name", help="the policy's folder under agents/policies/")
    parser.add_argument("--config", type=Path, required=True, help="its training YAML")
    parser.add_argument("--evaluation", type=Path, required=True)
    parser.add_argument("--title", default="")
    parser.add_argument("--limits", default="", help="known limits (markdown)")
    parser.add_argument(
        "--curve-episodes",
        default="5 episodes from seed 100000",
        help="what each learning-curve point evaluated",
    )
    parser.add_argument(
        "--load",
        default="another training run on the other core",
        help="what else ran on the machine during training",
    )
    args = parser.parse_args()
    out = ROOT / "policies" / args.name
    card = json.loads((args.run / "card.json").read_text())
    report = json.loads(args.evaluation.read_text())
    curve_path = args.run / "evaluations.jsonl"  # none for an ensemble: its members' cards
    curve = (
        [json.loads(line) for line in curve_path.read_text().splitlines()]
        if curve_path.exists()
        else None
    )
    write_atomically(out / "model.zip", lambda tmp: shutil.copyfile(args.run / "model.zip", tmp))
    write_json_atomically(out / "card.json", {**card, "training_config": str(args.config)})
    if curve is not None:
        write_atomically(out / "evaluations.jsonl", lambda tmp: shutil.copyfile(curve_path, tmp))
    slim = {
        **report,
        "sets": {
            k: {p: v for p, v in e.items() if p != "episodes"} for k, e in report["sets"].items()
        },
    }
    write_json_atomically(out / "evaluation.json", slim)
    algorithm = (
        "DAgger (agents/train_goal_imitation.py), stored as a stable-baselines3 PPO zip"
        if card["algorithm"] == "DAgger"
        else f"stable-baselines3 {card['algorithm']}"
    )
    if card.get("wrapper", "none") != "none":
        algorithm += f", wrapper `{card['wrapper']}`"
    curve_section = (
        f"## Learning curve (deterministic policy, {args.curve_episodes} at each point)\n\n"
        + curve_table(curve)
        if curve is not None
        else "## Learning curves\n\nAn ensemble: its members' curves are in their cards "
        "(`members` in card.json).\n"
    )
    text = f"""# {args.title or args.name}

| | |
|---|---|
| environment | `{card["env_id"]}` with `{json.dumps(card["env_config"])}` |
| algorithm | {algorithm}, `{json.dumps(card["hyperparameters"])}` |
| training config | `{args.config}` |
| seed | {card["seed"]} |
| steps | {card["timesteps"]:,} at the default rate (dt_control 1 ms, dt_agent 20 ms) |
| wall time | {card["wall_time_s"] / 60:.1f} min on 2 cores ({card["threads"]} torch thread, {args.load}) |
| best constant action of the sweep | `{report["best_constant"]["action"]}` |

Load: `teleop_gym.learning.training.load_model("agents/policies/{args.name}/model.zip")`;
evaluate: `teleop-gym evaluate agents/policies/{args.name}/model.zip --episodes 50`;
the tables below: `python agents/evaluate_policies.py ... --model agents/policies/{args.name}/model.zip`.

## Evaluation (mean ± 95% confidence half-width; the paired column: the learned policy's return minus the baseline's, seed by seed)

{evaluation_table(report)}
{curve_section}

## Known limits

{args.limits}
"""
    write_atomically(out / "README.md", lambda tmp: Path(tmp).write_text(text))
    print(f"written {out}")


if __name__ == "__main__":
    main()
