"""A new id version's speed over the version it replaces, paired: the two measured back
to back in each round, one lean environment and the native vector env at N = 16, and
Reacher-v5 in the same rounds (docs/reports/2026-12-25-field-products.md).

    python agents/speed_new_over_old.py --rounds 7 --out runs/speed.json

Each pair is (new id, old id, the old id's config over it or null). AssistedGoal-v3
took the field's products before it was first released, so its "old" is itself with
``velocity_field.square: pow``. The machine must be otherwise idle.
"""

from __future__ import annotations

import argparse
import json
import statistics
import warnings
from pathlib import Path

import gymnasium as gym

from teleop_gym.benchmark import perf
from teleop_gym.learning.artifacts import write_json_atomically

PAIRS = (
    ("TeleopGym/ContourFollowingAssisted-v4", "TeleopGym/ContourFollowingAssisted-v3", None),
    ("TeleopGym/ContourFollowingPaper-v3", "TeleopGym/ContourFollowingPaper-v2", None),
    ("TeleopGym/AssistedContour-v4", "TeleopGym/AssistedContour-v3", None),
    ("TeleopGym/AssistedIntent-v3", "TeleopGym/AssistedIntent-v2", None),
    ("TeleopGym/AssistedIntentDelay-v2", "TeleopGym/AssistedIntentDelay-v1", None),
    (
        "TeleopGym/AssistedGoal-v3",
        "TeleopGym/AssistedGoal-v3",
        {"velocity_field": {"square": "pow"}},
    ),
)


def one(env_id: str, config: dict | None, steps: int) -> float:
    """One lean environment's steps per second (pre-drawn actions, median of 3)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        env = gym.make(env_id, config={"info_level": "lean", **(config or {})})
    rate = perf._steps_per_second(env, perf._actions(steps, env.action_space.shape[0]), 3)
    env.close()
    return rate


def vector(env_id: str, config: dict | None, steps: int) -> float:
    """The lean native vector env's aggregate steps per second at N = 16."""
    merged = {"info_level": "lean", **(config or {})}
    return perf.vector_speeds((16,), steps, 1, env_id=env_id, config=merged)[16]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument("--steps", type=int, default=1500)
    parser.add_argument("--out", default=None)
    args = parser.parse_args()
    rows = {}
    for new, old, old_config in PAIRS:
        rounds = []
        for _ in range(args.rounds):
            reacher = perf.reacher_speed(steps=3000, repeats=1)
            new_one, old_one = one(new, None, args.steps), one(old, old_config, args.steps)
            new_16 = vector(new, None, args.steps // 10)
            old_16 = vector(old, old_config, args.steps // 10)
            rounds.append((new_one, old_one, new_16, old_16, reacher))
        med = statistics.median
        row = {
            "old": old + (" " + json.dumps(old_config) if old_config else ""),
            "new_over_old_one": med(r[0] / r[1] for r in rounds),
            "new_over_old_vector_16": med(r[2] / r[3] for r in rounds),
            "rounds_one": sorted(r[0] / r[1] for r in rounds),
        }
        if rounds[0][4]:
            row["new_vs_reacher"] = med(r[0] / r[4] for r in rounds)
            row["old_vs_reacher"] = med(r[1] / r[4] for r in rounds)
            row["new_16_vs_reacher"] = med(r[2] / r[4] for r in rounds)
            row["old_16_vs_reacher"] = med(r[3] / r[4] for r in rounds)
        row["new_us_per_step"] = 1e6 / med(r[0] for r in rounds)
        row["old_us_per_step"] = 1e6 / med(r[1] for r in rounds)
        rows[new.split("/")[1]] = row
        print(new.split("/")[1], {k: v for k, v in row.items() if k != "rounds_one"}, flush=True)
    result = {"machine": perf.machine(), "rounds": args.rounds, "pairs": rows}
    if args.out:
        write_json_atomically(Path(args.out), result)


if __name__ == "__main__":
    main()
