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


def leaderboard_table(result: dict, policy: str) -> str:
    """A leaderboard run (``teleop-gym leaderboard``'s JSON) as the card's table: every
    policy's normalised score per cell, then ``policy`` minus each baseline, paired."""
    cells, table = list(result["cells"]), result["table"]
    order = sorted(result["policies"], key=lambda n: -table[n]["iqm"])
    lines = [
        f"**{result['env_id']}, {', '.join(result.get('groups') or ['all'])} cells** "
        f"({result['episodes']} episodes a cell, seeds {result['seeds']}; "
        f"`{result.get('command', 'teleop-gym leaderboard')}`), normalised:",
        "",
        "| policy | " + " | ".join(cells) + " | IQM [95 % CI] |",
        "|---|" + "---|" * (len(cells) + 1),
    ]
    for name in order:
        entry = table[name]
        row = [f"{entry['cells'][c]['mean']:.1f} ± {entry['cells'][c]['ci95']:.1f}" for c in cells]
        low, high = entry["iqm_ci95"]
        shown = "**learned**" if name == policy else f"`{name}`"
        lines.append(
            f"| {shown} | " + " | ".join(row) + f" | {entry['iqm']:.1f} [{low:.1f}, {high:.1f}] |"
        )
    lines += [
        "",
        "The learned policy minus each baseline, paired seed by seed (normalised points; "
        "bold: beyond the 95 % interval):",
        "",
        "| baseline | " + " | ".join(cells) + " |",
        "|---|" + "---|" * len(cells),
    ]
    for base, by_cell in table[policy]["paired"].items():
        row = []
        for c in cells:
            d = by_cell[c]
            text = f"{d['mean']:+.1f} ± {d['ci95']:.1f}"
            row.append(f"**{text}**" if d["beyond"] else text)
        lines.append(f"| `{base}` | " + " | ".join(row) + " |")
    return "\n".join(lines) + "\n"


def slim_leaderboard(result: dict) -> dict:
    """A leaderboard result without its per-episode scores (kept in the run's folder)."""
    table = {
        name: {k: v for k, v in entry.items() if k not in ("scores", "profile")}
        for name, entry in result["table"].items()
    }
    return {**result, "table": table}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("run", type=Path, help="a run folder (runs/<name>/seed_<s>)")
    parser.add_argument("name", help="the policy's folder under agents/policies/")
    parser.add_argument("--config", type=Path, required=True, help="its training YAML")
    parser.add_argument("--evaluation", type=Path, help="agents/evaluate_policies.py's report")
    parser.add_argument(
        "--leaderboard",
        type=Path,
        nargs="+",
        help="instead of --evaluation: leaderboard.json files of teleop-gym leaderboard runs "
        "with this policy (the held-out population's first)",
    )
    parser.add_argument("--policy", help="with --leaderboard: the policy's name in them")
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
    if (args.evaluation is None) == (args.leaderboard is None):
        parser.error("give --evaluation or --leaderboard (one of them)")
    if args.leaderboard and not args.policy:
        parser.error("--leaderboard needs --policy (the policy's name in the leaderboard)")
    out = ROOT / "policies" / args.name
    card = json.loads((args.run / "card.json").read_text())
    if args.leaderboard:
        boards = [json.loads(p.read_text()) for p in args.leaderboard]
        for path, board in zip(args.leaderboard, boards, strict=True):
            if args.policy not in board["table"]:
                parser.error(f"{path}: no policy {args.policy!r}; it has {board['policies']}")
        report = {
            "episodes": boards[0]["episodes"],  # the first run's: the benchmark's cells
            "leaderboards": [slim_leaderboard(b) for b in boards],
        }
    else:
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
    if args.leaderboard:
        slim = report
        tables = "\n".join(leaderboard_table(b, args.policy) for b in report["leaderboards"])
        best_constant = ""
        how = f"the tables below: `{report['leaderboards'][0].get('command')}`"
    else:
        slim = {
            **report,
            "sets": {
                k: {p: v for p, v in e.items() if p != "episodes"}
                for k, e in report["sets"].items()
            },
        }
        tables = evaluation_table(report)
        best_constant = (
            f"| best constant action of the sweep | `{report['best_constant']['action']}` |\n"
        )
        how = (
            "the tables below: `python agents/evaluate_policies.py ... --model "
            f"agents/policies/{args.name}/model.zip`"
        )
    write_json_atomically(out / "evaluation.json", slim)
    if card["algorithm"] != "DAgger":
        algorithm = f"stable-baselines3 {card['algorithm']}"
    elif "rounds" in card or all("rounds" in m for m in card.get("members", [{}])):
        algorithm = "DAgger (`teleop-gym train`), stored as a stable-baselines3 PPO zip"
    else:
        algorithm = "DAgger (agents/train_goal_imitation.py), stored as a stable-baselines3 PPO zip"
    if card.get("wrapper", "none") != "none":
        algorithm += f", wrapper `{card['wrapper']}`"
    curve_section = (
        f"## Learning curve (deterministic policy, {args.curve_episodes} at each point)\n\n"
        + curve_table(curve)
        if curve is not None
        else "## Learning curves\n\nAn ensemble: its members' curves are in their cards "
        "(`members` in card.json).\n"
    )
    handover = ""
    if card.get("arbitration"):  # the card's hand-over (docs/training.md, "The hand-over")
        a = card["arbitration"]
        handover = (
            f"| hand-over | to the power assist where the ensemble's confidence is below "
            f"{a['high']:g}, in full at {a['low']:g} and below (card key `arbitration`) |\n"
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
{handover}{best_constant}
Load: `teleop_gym.learning.training.load_model("agents/policies/{args.name}/model.zip")`;
evaluate: `teleop-gym evaluate agents/policies/{args.name}/model.zip --episodes 50`;
{how}.

## Evaluation (mean ± 95% confidence half-width; the paired differences seed by seed)

{tables}
{curve_section}

## Known limits

{args.limits}
"""
    write_atomically(out / "README.md", lambda tmp: Path(tmp).write_text(text))
    print(f"written {out}")


if __name__ == "__main__":
    main()
