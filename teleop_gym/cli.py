"""The ``teleop-gym`` command: reproduce the papers, run benchmark suites, train and
evaluate policies, measure speed, play, check conditions."""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path


def _writable_folder(path: str) -> Path:
    """``path`` as a folder this process can write into (made if missing), or an error."""
    folder = Path(path)
    if folder.exists() and not folder.is_dir():
        raise ValueError(f"--out {path!r} is a file, not a folder")
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=folder):
            pass
    except OSError as error:
        raise ValueError(f"--out {path!r} is not a writable folder ({error.strerror})") from None
    return folder


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"{value} is not allowed: expected a whole number >= 1")
    return value


def _reproduce(args) -> int:
    from teleop_gym.reproduce import reproduce

    _writable_folder(args.out)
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


def _timings(args) -> dict:
    from teleop_gym import timings

    results = {}
    unknown = sorted(set(args.what) - {"loop", "envs", "worlds"})
    if unknown:
        raise ValueError(f"unknown timing(s) {unknown}; allowed: loop, envs, worlds")
    if "loop" in args.what:
        results["loop"] = timings.loop_speed(args.controllers, args.ticks)
        timings.print_rows("bare loop (compiled), free space:", results["loop"])
    if "envs" in args.what:
        results["envs"] = timings.env_speed(controllers=args.controllers)
        timings.print_rows("environment steps (20 ticks each), random actions:", results["envs"])
    if "worlds" in args.what:
        results["worlds"] = timings.world_costs()
        timings.print_rows(
            "worlds, MIF, pushing with 5 N (ripple over the last 3 s):", results["worlds"]
        )
    return results


def _perf(args) -> int:
    from teleop_gym import perf

    if args.what:  # the older, separate timings
        result = _timings(args)
        if args.json:
            print(json.dumps(result))
        return 0
    result = perf.measure(
        steps=args.steps,
        repeats=args.repeats,
        controllers=args.controllers,
        worlds=args.worlds,
        vector_sizes=tuple(args.vector_sizes),
        rounds=args.rounds,
    )
    if args.json:
        print(json.dumps(result))
    else:
        perf.print_result(result)
    return 0


def _bench(args) -> int:
    from teleop_gym import bench

    summary = bench.run_suite(
        args.suite,
        args.out,
        jobs=args.jobs,
        backend=args.backend,
        address=args.address,
        plots=not args.no_plots,
    )
    print(summary)
    return 0


def _conditions(args) -> int:
    from teleop_gym.build import build_arms, build_controller, resolve_config
    from teleop_gym.config import load_yaml

    override = load_yaml(args.config) if args.config else {"controller": args.controller}
    config = resolve_config(override)
    for condition in build_controller(config).conditions(build_arms(config)):
        print(condition)
    return 0


def _play(args) -> int:
    from teleop_gym.play import play

    out = Path(args.out)
    _writable_folder(str(out.parent if str(out.parent) else "."))
    metrics = play(args.controller, args.world, args.shape, args.assist, args.seconds, out)
    print(
        f"{metrics['termination_reason']}: contour error RMS "
        f"{1000 * metrics['contour_error_rms_m']:.1f} mm, max "
        f"{1000 * metrics['contour_error_max_m']:.1f} mm, {metrics['progress_laps']:.2f} laps, "
        f"score {metrics['score']:.1f}; log in {out}"
    )
    return 0


def _train(args) -> int:
    from teleop_gym.training import check_training_config, load_training_config, train

    config = load_training_config(args.config)
    if args.timesteps is not None:
        config["timesteps"] = args.timesteps
    if args.seeds is not None:
        config["seeds"] = args.seeds
    check_training_config(config, args.config)
    out = _writable_folder(args.out or str(Path("runs") / Path(args.config).stem))
    train(config, out, resume=args.resume)
    return 0


def _evaluate(args) -> int:
    import json

    from teleop_gym.config import load_yaml
    from teleop_gym.evaluation import evaluate_policy, format_summary
    from teleop_gym.training import load_card

    card = load_card(args.model) if args.model.endswith(".zip") else {}
    env_id = args.env or card.get("env_id")
    if env_id is None:
        raise ValueError(f"{args.model}: no card names its environment; pass --env ID")
    config = dict(card.get("env_config") or {})
    if args.config:
        config = load_yaml(args.config)
    result = evaluate_policy(args.model, env_id, config, args.episodes, args.seed)
    if args.json:
        print(json.dumps(result["summary"]))
    else:
        print(f"{env_id}, {args.episodes} episodes from seed {args.seed} (mean +- 95% CI):")
        print(format_summary(Path(args.model).name, result["summary"]))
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
    p = sub.add_parser("perf", help="the speed benchmark (medians in one process)")
    p.add_argument(
        "what", nargs="*", help="only the older timings: any of loop, envs, worlds (default: perf)"
    )
    p.add_argument("--steps", type=_positive_int, default=1000, help="steps per timing")
    p.add_argument("--repeats", type=_positive_int, default=3)
    p.add_argument("--controllers", nargs="+", default=["mif", "umif", "spsd"])
    p.add_argument("--worlds", nargs="+", help="default: every world")
    p.add_argument("--vector-sizes", nargs="+", type=_positive_int, default=[1, 16, 64])
    p.add_argument("--ticks", type=_positive_int, default=20000, help="ticks per loop timing")
    p.add_argument(
        "--rounds", type=_positive_int, default=5, help="paired rounds of each ratio (median)"
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=_perf)
    p = sub.add_parser("bench", help="run a benchmark suite: scored episodes, summary, plots")
    p.add_argument("suite", help="smoke, paper, operators, policies, or a suite YAML path")
    p.add_argument("--out", required=True, type=_writable_folder, help="results folder")
    p.add_argument("--jobs", type=_positive_int, default=1, help="parallel episodes")
    p.add_argument("--backend", choices=["local", "ray"], default="local")
    p.add_argument("--address", help="a Ray cluster's address (default: a local instance)")
    p.add_argument("--no-plots", action="store_true", help="skip the matplotlib figures")
    p.set_defaults(func=_bench)
    p = sub.add_parser("play", help="drive the master with the mouse in a pygame window")
    p.add_argument("--controller", default="mif")
    p.add_argument("--world", default="free", help="free, paper_spring or a scene")
    p.add_argument("--shape", default="circle", help="circle, ellipse or superellipse")
    p.add_argument("--assist", default="0", help="a gamma in [0, 1] or an assistant policy zip")
    p.add_argument("--seconds", type=float, default=60.0)
    p.add_argument("--out", default="play.csv", help="the episode's log (CSV)")
    p.set_defaults(func=_play)
    p = sub.add_parser("conditions", help="a controller's sufficient conditions")
    p.add_argument("--controller", default="mif")
    p.add_argument("--config", help="a simulation config YAML")
    p.set_defaults(func=_conditions)
    p = sub.add_parser("train", help="train an SB3 policy from a configs/train/ YAML")
    p.add_argument("config", help="a training YAML (configs/train/)")
    p.add_argument("--out", help="output folder (default: runs/<config name>)")
    p.add_argument("--resume", action="store_true", help="continue from the checkpoints")
    p.add_argument("--timesteps", type=_positive_int, help="override the file's timesteps")
    p.add_argument("--seeds", type=int, nargs="+", help="override the file's seeds")
    p.set_defaults(func=_train)
    p = sub.add_parser("evaluate", help="a policy's metrics with 95%% confidence intervals")
    p.add_argument(
        "model",
        help="a model .zip, or zero, random, constant:a0,..., human:PRESET, no_assist, full_assist",
    )
    p.add_argument("--env", help="environment id (default: the model card's)")
    p.add_argument("--config", help="an environment config YAML (default: the card's)")
    p.add_argument("--episodes", type=_positive_int, default=50)
    p.add_argument("--seed", type=int, default=0, help="episode k resets with seed + k")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(func=_evaluate)
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except (ValueError, OSError) as error:  # ConfigError is a ValueError
        print(f"teleop-gym: error: {error}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
