"""The ``teleop-gym`` command: reproduce the papers, measure the loop, check conditions."""

from __future__ import annotations

import argparse
import json
import sys
import time


def _reproduce(args) -> int:
    from teleop_gym.reproduce import reproduce

    started = time.perf_counter()
    result = reproduce(args.name, args.out)
    wall = time.perf_counter() - started
    runs = result if args.name == "all" else {args.name: result}
    for name, metrics in runs.items():
        if not isinstance(metrics, dict):
            continue
        if "main" in metrics:
            m = metrics["main"]
            print(
                f"{name:15s} {m['reason']:20s} t_end = {m['t_end_s']:6.3f} s  "
                f"|e11|(10 s) = {m['e11_at_s']['10']}  peak |T1| = {m['peak_T1_N']:.3g} N"
            )
        else:
            for label, m in metrics["controllers"].items():
                print(
                    f"{name + '/' + label:15s} rms error [10, 20] s = "
                    f"{m['rms_error_10_20_rad']}  peak tau = {m['peak_tau_Nm']}"
                )
    print(f"wrote {args.out}/ in {wall:.1f} s")
    return 0


def _bench(args) -> int:
    """Ticks per second of the bare loop (compiled; compile time excluded)."""
    import numpy as np

    from teleop_gym.build import build_simulation
    from teleop_gym.sim import LOG_WIDTH

    rows = {}
    for controller in args.controllers:
        config = {"controller": controller, "assist": {"gamma": 1.0}}
        if controller == "umif":
            config["gains"] = {"umif": {"target_input": "estimated_forces"}}
            config["target"] = {"start": "aligned", "damping": 2.0}
            config["initial"] = {"slave_q": [np.pi / 3, np.pi / 2]}
        sim = build_simulation(config, warn=False)
        log = np.empty((args.ticks, LOG_WIDTH))
        sim.advance(10, log)  # compile
        best = float("inf")
        for _ in range(args.repeat):
            sim.reset()
            started = time.perf_counter()
            done = sim.advance(args.ticks, log)
            best = min(best, (time.perf_counter() - started) / max(done, 1))
        rows[controller] = {
            "ticks_per_second": 1.0 / best,
            "us_per_tick": best * 1e6,
            "realtime_factor_at_1kHz": 1.0 / best * sim.dt,
        }
        print(
            f"{controller:6s} {1.0 / best:12,.0f} ticks/s  {best * 1e6:7.2f} us/tick  "
            f"{1.0 / best * sim.dt:7.1f} x real time"
        )
    if args.json:
        print(json.dumps(rows))
    return 0


def _conditions(args) -> int:
    from teleop_gym.build import build_arms, build_controller, resolve_config
    from teleop_gym.config import load_yaml

    override = load_yaml(args.config) if args.config else {"controller": args.controller}
    config = resolve_config(override)
    for condition in build_controller(config).conditions(build_arms(config)):
        print(condition)
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="teleop-gym", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("reproduce", help="reproduce a paper run and write its figures")
    p.add_argument(
        "name",
        help="mif, mif-noassist, umif, umif-noassist, umif-reflect, spsd, all, or a YAML path",
    )
    p.add_argument("--out", default="out", help="output folder (default: out)")
    p.set_defaults(func=_reproduce)
    p = sub.add_parser("bench", help="ticks per second of the bare loop")
    p.add_argument("--controllers", nargs="+", default=["mif", "umif", "spsd"])
    p.add_argument("--ticks", type=int, default=20000)
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=_bench)
    p = sub.add_parser("conditions", help="a controller's sufficient conditions")
    p.add_argument("--controller", default="mif")
    p.add_argument("--config", help="a simulation config YAML")
    p.set_defaults(func=_conditions)
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except (ValueError, FileNotFoundError) as error:
        print(f"teleop-gym: error: {error}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
