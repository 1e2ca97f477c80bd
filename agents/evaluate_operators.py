"""The scripted operators' presets as baselines: contour error, progress and effort.

    python agents/evaluate_operators.py --seeds 20 [--controller mif] [--json out.json]

Each preset of configs/operators/ holds the master of AssistedContour-v1 alone
(gamma 0, no correction) and with the velocity-field assist (gamma 1 from the reset
on: a gamma switched on after an aligned start steps the target into the field, a
transient of its own); per cell the
mean and a 95 % confidence interval (Student t) over the seeds of: the slave's RMS
contour error [mm], progress [laps in 20 s], and the operator's effort, the integral
of |F_H|^2 over the episode [N^2 s].
"""

from __future__ import annotations

import argparse
import json
import math
import warnings

import gymnasium as gym
import numpy as np

import teleop_gym  # noqa: F401
from teleop_gym.core.resources import config_names

T_975 = {5: 2.776, 10: 2.262, 20: 2.093, 30: 2.045, 50: 2.010}  # t quantiles, n - 1 dof


def interval(values) -> tuple[float, float]:
    """(mean, half-width of the 95 % confidence interval)."""
    values = np.asarray(values, dtype=float)
    n = len(values)
    if n < 2:
        return float(values.mean()), float("nan")
    t = T_975.get(n, 1.96 + 2.4 / n)
    return float(values.mean()), float(t * values.std(ddof=1) / math.sqrt(n))


def run(preset: str, gamma: float, seed: int, controller: str) -> dict:
    env = gym.make(
        "TeleopGym/AssistedContour-v1",
        config={
            "controller": controller,
            "operator": {"type": "human", "human": {"preset": preset}},
            # the target starts aligned with the gamma it keeps: no step into the field
            "velocity_field": {"gamma": gamma},
        },
    ).unwrapped
    env.reset(seed=seed)
    action = np.array([2.0 * gamma - 1.0, 0.0, 0.0], np.float32)
    effort = 0.0
    while True:
        _, _, terminated, truncated, info = env.step(action)
        hand = env.step_rows[:, env.sim.signal_index("FH")]
        effort += float(np.sum(hand**2)) * env.sim.dt
        if terminated or truncated:
            break
    m = info["metrics"]
    return {
        "contour_error_rms_mm": 1000 * m["contour_error_rms_m"],
        "progress_laps": m["progress_laps"],
        "effort_N2s": effort,
        "ended": info["termination_reason"],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--controller", default="mif")
    parser.add_argument("--json", help="write the table as JSON here")
    args = parser.parse_args()
    warnings.simplefilter("ignore")
    table = {}
    print("| preset | assist | contour error RMS [mm] | progress [laps] | effort [N^2 s] | ends |")
    print("|---|---|---|---|---|---|")
    for preset in config_names("operators"):
        for label, gamma in (("off", 0.0), ("field", 1.0)):
            rows = [run(preset, gamma, seed, args.controller) for seed in range(args.seeds)]
            cell = {k: interval([r[k] for r in rows]) for k in rows[0] if k != "ended"}
            ends = sorted({r["ended"] for r in rows})
            table[f"{preset}/{label}"] = {**cell, "ends": ends}
            text = " | ".join(f"{m:.3g} +- {h:.2g}" for m, h in cell.values())
            print(f"| {preset} | {label} | {text} | {', '.join(ends)} |")
    if args.json:
        with open(args.json, "w") as handle:
            json.dump(table, handle, indent=1)


if __name__ == "__main__":
    main()
