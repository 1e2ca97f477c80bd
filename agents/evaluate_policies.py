"""The baselines beside a learned policy, as in the model cards of agents/policies/.

    python agents/evaluate_policies.py operator --model agents/policies/operator_ppo/model.zip
    python agents/evaluate_policies.py assist --model agents/policies/assist_intent_ppo/model.zip
    python agents/evaluate_policies.py goal --jobs 2 \
        --model agents/policies/assist_goal_residual_ppo/model.zip

For each policy: ``--episodes`` seeded episodes (seed k for episode k, the same for
every policy) of the task's id, the mean and 95% confidence half-width of the return,
the contour error RMS, the laps and the failure rate, and the paired difference of the
learned policy's return to each baseline's (mean and 95% CI over the seeds). The best
constant action comes from a grid sweep over the action box on seeds 50,000 on, apart
from the evaluation's. ``--out`` writes everything as JSON (atomically).
"""

from __future__ import annotations

import argparse
import json
import time
import warnings
from pathlib import Path

import numpy as np

from teleop_gym.learning.evaluation import best_constant, evaluate_policy, mean_ci
from teleop_gym.learning.reference_runs import NOISY_GOAL
from teleop_gym.learning.training import write_json_atomically

TASKS = {
    "operator": {
        "env_id": "TeleopGym/ContourFollowing-v2",
        "sets": {"trained": {}},
        "baselines": ["random", "zero", "best_constant", "human:expert", "human:novice"],
        "held_out_baselines": [],
        "levels": 5,
    },
    "assist": {
        "env_id": "TeleopGym/AssistedIntent-v1",
        "sets": {
            "trained": {"human_presets": ["expert", "novice", "fatigued"]},
            "tremor": {"human_presets": ["tremor"]},
            "distracted": {"human_presets": ["distracted"]},
        },
        "baselines": [
            "random",
            "zero",
            "no_assist",
            "full_assist",
            "best_constant",
            "scripted_assist",
        ],
        "held_out_baselines": ["no_assist", "best_constant"],
        "levels": 3,
    },
    # the assist benchmark's headline cells (docs/scoring.md): every baseline in each
    "goal": {
        "env_id": "TeleopGym/AssistedGoal-v1",
        "sets": {
            "trained": {},
            "umif": {"controller": "umif"},
            "spsd": {"controller": "spsd"},
            "laggy": {"operator": {"pilot": {"type": "laggy"}}},
            "noisy": NOISY_GOAL,
        },
        "baselines": [
            "no_assist",
            "full_assist",
            "best_constant",
            "scripted_assist",
            "boosted_follower",
            "goal_inference_assist",
            "goal_blend_assist",
            "oracle_assist",
        ],
        "held_out_baselines": None,  # the same baselines in every cell
        "levels": 3,
    },
}


def _evaluate(job):
    import warnings

    warnings.simplefilter("ignore")
    spec, env_id, config, episodes = job
    return evaluate_policy(spec, env_id, config, episodes, 0)


def paired(learned: list[dict], baseline: list[dict]) -> tuple[float, float]:
    """Mean and 95% CI half-width of learned - baseline return, paired by seed."""
    return mean_ci(a["return"] - b["return"] for a, b in zip(learned, baseline, strict=True))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("task", choices=sorted(TASKS))
    parser.add_argument("--model", help="the learned policy (zip)")
    parser.add_argument("--episodes", type=int, default=50)
    parser.add_argument("--sweep-episodes", type=int, default=3)
    parser.add_argument("--out", type=Path)
    parser.add_argument("--jobs", type=int, default=1, help="processes for the evaluations")
    parser.add_argument(
        "--reuse", type=Path, help="a report of this script: keep its sweep and baselines"
    )
    args = parser.parse_args()
    warnings.simplefilter("ignore")
    task = TASKS[args.task]
    env_id = task["env_id"]
    report = {"env_id": env_id, "episodes": args.episodes, "sets": {}}
    started = time.perf_counter()
    old = json.loads(args.reuse.read_text()) if args.reuse else None
    if old:
        constant, table = np.array(old["best_constant"]["action"]), old["best_constant"]["sweep"]
    else:
        constant, table = best_constant(
            env_id, task["sets"]["trained"], task["levels"], args.sweep_episodes
        )
    report["best_constant"] = {"action": constant.tolist(), "sweep": table[:10]}
    print(f"best constant of {len(table)}: {np.round(constant, 2).tolist()} ({table[0][0]:.1f})")
    jobs = []  # (set, policy, spec) in the report's order
    for name in task["sets"]:
        held_out = task["held_out_baselines"]
        baselines = task["baselines"] if name == "trained" or held_out is None else held_out
        for policy in list(baselines) + (["learned"] if args.model else []):
            spec = {"best_constant": "constant:" + ",".join(f"{v:g}" for v in constant)}.get(
                policy, args.model if policy == "learned" else policy
            )
            jobs.append((name, policy, spec))
    results = {}
    todo = []
    for name, policy, spec in jobs:
        if old and policy != "learned" and policy in old["sets"].get(name, {}).get("episodes", {}):
            episodes = old["sets"][name]["episodes"][policy]
            results[name, policy] = {"episodes": episodes, "summary": old["sets"][name][policy]}
        else:
            todo.append((name, policy, (spec, env_id, task["sets"][name], args.episodes)))
    if args.jobs > 1:
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(args.jobs) as pool:
            for (name, policy, _), result in zip(
                todo, pool.map(_evaluate, [j for _, _, j in todo]), strict=True
            ):
                results[name, policy] = result
    else:
        for name, policy, job in todo:
            results[name, policy] = _evaluate(job)
    for name in task["sets"]:
        rows = {}
        for set_name, policy, _ in jobs:
            if set_name != name:
                continue
            result = results[name, policy]
            rows[policy] = result
            s = result["summary"]
            score = (
                f"  normalised {s['normalised']:6.1f} +- {s['normalised_ci95']:5.1f}"
                if s.get("normalised") is not None
                else ""
            )
            print(
                f"[{name}] {policy:<22} return {s['return']:9.1f} +- "
                f"{s['return_ci95']:6.1f}{score}  "
                f"contour RMS {1e3 * s['contour_error_rms_m']:6.2f} +- "
                f"{1e3 * s['contour_error_rms_m_ci95']:5.2f} mm  failures {s['failure_rate']:.0%}",
                flush=True,
            )
        entry = {p: r["summary"] for p, r in rows.items()}
        if args.model:
            entry["learned_minus"] = {
                p: dict(
                    zip(
                        ("mean", "ci95"),
                        paired(rows["learned"]["episodes"], r["episodes"]),
                        strict=True,
                    )
                )
                for p, r in rows.items()
                if p != "learned"
            }
            for p, d in entry["learned_minus"].items():
                print(f"[{name}] learned - {p:<14} {d['mean']:8.1f} +- {d['ci95']:6.1f}")
        entry["episodes"] = {p: r["episodes"] for p, r in rows.items()}
        report["sets"][name] = entry
    report["wall_time_s"] = time.perf_counter() - started
    if args.out:
        write_json_atomically(args.out, report)
        print(f"written {args.out}")
    else:
        print(json.dumps({k: v for k, v in report.items() if k != "sets"}))


if __name__ == "__main__":
    main()
