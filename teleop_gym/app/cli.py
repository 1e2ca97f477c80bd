"""The ``teleop-gym`` command: reproduce the papers, run benchmark suites, train and
evaluate policies, measure speed, play, check conditions."""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import sys
import tempfile
import time
from pathlib import Path

PLAY_ID = "TeleopGym/AssistedContour-v4"  # play's id where --env is not given
# folders this command made (the outermost of each): removed again if it fails and
# leaves them empty, so that a typo leaves nothing behind
_MADE: list[Path] = []


def _writable_folder(path: str) -> Path:
    """``path`` as a folder this process can write into (made if missing), or an error."""
    folder = Path(path)
    if folder.exists() and not folder.is_dir():
        raise ValueError(f"--out {path!r} is a file, not a folder")
    missing = folder
    while not missing.parent.exists() and missing.parent != missing:
        missing = missing.parent
    if not folder.exists():
        _MADE.append(missing)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=folder):
            pass
    except OSError as error:
        raise ValueError(f"--out {path!r} is not a writable folder ({error.strerror})") from None
    return folder


def _remove_empty_made() -> None:
    """Remove the folders this command made if nothing was written into them."""
    for folder in reversed(_MADE):
        if folder.is_dir() and not any(p.is_file() for p in folder.rglob("*")):
            for sub in sorted(folder.rglob("*"), key=lambda p: -len(p.parts)):
                sub.rmdir()
            folder.rmdir()
    _MADE.clear()


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"{value} is not allowed: expected a whole number >= 1")
    return value


def _reproduce(args) -> int:
    from teleop_gym.papers.reproduce import (
        FIGURES_NEED,
        figures_possible,
        load_reproduction,
        reproduce,
    )

    if args.name != "all":
        load_reproduction(args.name)  # a bad name fails before any folder is made
    _writable_folder(args.out)
    if not figures_possible():
        print(f"teleop-gym: figures skipped ({FIGURES_NEED})", file=sys.stderr)
    started = time.perf_counter()
    result = reproduce(args.name, args.out, log=lambda text: print(text, file=sys.stderr))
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
        elif "presets" in metrics:  # the scripted human against people
            for label, m in metrics["presets"].items():
                rows = m["judged"]
                out = [r["figure"] for r in rows if not r["in_range"]]
                print(
                    f"{name + '/' + label:22s} {len(rows) - len(out)}/{len(rows)} in range"
                    + (f"; outside: {', '.join(out)}" if out else "")
                )
        elif "stability_boundary" in metrics:  # the delay sweep
            for label, b in metrics["stability_boundary"].items():
                first, last = b["first_unstable_delay"], b["last_stable_delay"]
                said = (
                    "stable at every delay swept"
                    if first is None
                    else f"first unstable at {first * 1e3:g} ms"
                    + ("" if last is None else f", stable up to {last * 1e3:g} ms")
                )
                print(f"{name + '/' + label:15s} press {said}")
        else:
            for label, m in metrics["controllers"].items():
                print(
                    f"{name + '/' + label:15s} rms error [10, 20] s = "
                    f"{m['rms_error_10_20_rad']}  peak tau = {m['peak_tau_Nm']}"
                )
    print(f"wrote {args.out}/ in {wall:.1f} s")
    return 0


def _timings(args) -> dict:
    from teleop_gym.benchmark import perf as timings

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
    from teleop_gym.benchmark import perf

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
        log=lambda text: print(text, file=sys.stderr, flush=True),
        ids=not args.no_ids,
    )
    if args.json:
        print(json.dumps(result))
    else:
        perf.print_result(result)
    return 0


def _bench(args) -> int:
    from teleop_gym.benchmark import runner as bench

    _writable_folder(args.out)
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
    from teleop_gym.core.config import load_yaml
    from teleop_gym.simulation.build import build_arms, build_controller, resolve_config

    override = load_yaml(args.config) if args.config else {"controller": args.controller}
    config = resolve_config(override)
    for condition in build_controller(config).conditions(build_arms(config)):
        print(condition)
    return 0


def _play(args) -> int:
    from teleop_gym.app.play import play
    from teleop_gym.core.config import load_yaml

    out = Path(args.out)
    _writable_folder(str(out.parent if str(out.parent) else "."))
    if args.record:
        _writable_folder(args.record)
    metrics = play(
        args.env,
        load_yaml(args.config) if args.config else None,
        args.assist,
        args.seconds,
        out,
        record=args.record,
        seed=args.seed,
        headless=args.headless,
        controller=args.controller,
        world=args.world,
        shape=args.shape,
    )
    scored = metrics.get("episode_score", {})
    score = f"score {scored['score']:.1f} / 100" if "score" in scored else "no score (no ticks)"
    normalised = metrics.get("normalised")
    extra = "" if normalised is None else f", normalised {normalised:.1f}"
    reached = sum(1 for _, kind in metrics.get("events", []) if kind.startswith("at "))
    goals = (
        f", {reached} goals reached"
        if any(kind.startswith("goal ") for _, kind in metrics.get("events", []))
        else ""
    )
    print(
        f"{metrics['termination_reason']}: contour error RMS "
        f"{1000 * metrics['contour_error_rms_m']:.1f} mm, max "
        f"{1000 * metrics['contour_error_max_m']:.1f} mm, {metrics['progress_laps']:.2f} laps"
        f"{goals}, return {metrics['return']:.1f}{extra}, {score} (docs/scoring.md); "
        f"log in {out}" + (f"; dataset in {args.record}" if args.record else "")
    )
    return 0


def _collect(args) -> int:
    from teleop_gym.core.config import load_yaml
    from teleop_gym.learning.datasets import collect, collect_file

    _writable_folder(args.out)
    if args.policy.endswith((".yaml", ".yml")):  # a datasets file: every dataset it names
        for path in collect_file(args.policy, args.out, jobs=args.jobs, force=args.force):
            _print_dataset(args.out, path)
        return 0
    if args.env is None:
        raise ValueError("--env: which id to collect on (a datasets file names its own)")
    path = collect(
        args.policy,
        args.env,
        args.episodes,
        args.out,
        config=load_yaml(args.config) if args.config else None,
        seed=args.seed,
        jobs=args.jobs,
        force=args.force,
        progress=True,
    )
    _print_dataset(args.out, path)
    return 0


def _print_dataset(out: str, path: Path) -> None:
    from teleop_gym.learning.datasets import load_dataset

    name = str(path.relative_to(Path(out)))
    dataset = load_dataset(out, name)
    meta = dataset.storage.metadata["teleop_gym"]
    scores = [v for v in meta["normalised"] if v is not None]
    mean = f", normalised {sum(scores) / len(scores):.1f}" if scores else ""
    print(
        f"{name}: {dataset.total_episodes} episodes, {dataset.total_steps} steps, mean return "
        f"{sum(meta['returns']) / len(meta['returns']):.1f}{mean}; load it with "
        f"MINARI_DATASETS_PATH={out} and minari.load_dataset({name!r}) (docs/datasets.md)"
    )


def _compile(args) -> int:
    import numba

    from teleop_gym.app.warmup import PARTS, compile_all
    from teleop_gym.core.jit import cache_folder

    if numba.config.DISABLE_JIT:
        raise ValueError("NUMBA_DISABLE_JIT is set: there is nothing to compile")
    wall = compile_all(
        args.jobs, tuple(args.parts or PARTS), log=lambda text: print(text, file=sys.stderr)
    )
    print(f"compiled in {wall:.0f} s; cache: {cache_folder() or 'NUMBA_CACHE_DIR'}")
    return 0


def _train(args) -> int:
    from teleop_gym.learning.training import (
        check_hyperparameters,
        check_training_config,
        load_training_config,
        train,
    )

    config = load_training_config(args.config)
    if args.timesteps is not None:
        config["timesteps"] = args.timesteps
    if args.seeds is not None:
        config["seeds"] = [s for group in args.seeds for s in group]
        if len(set(config["seeds"])) != len(config["seeds"]):
            raise ValueError(f"--seeds {config['seeds']}: each seed once")
    check_training_config(config, args.config)
    check_hyperparameters(config, args.config)
    out = _writable_folder(args.out or str(Path("runs") / Path(args.config).stem))
    train(
        config,
        out,
        resume=args.resume,
        jobs=args.jobs,
        backend=args.backend,
        address=args.address,
        force=args.force,
    )
    return 0


def _ensemble(args) -> int:
    from teleop_gym.core.config import ConfigError
    from teleop_gym.learning.ensemble import ensemble_runs

    arbitration = None
    if args.arbitration is not None:
        parts = args.arbitration.split(",")
        try:
            low, high = (float(x) for x in parts)
        except ValueError:
            raise ConfigError(
                f"--arbitration {args.arbitration!r}: expected LOW,HIGH (two numbers, "
                "0 <= LOW < HIGH <= 1)"
            ) from None
        arbitration = {"low": low, "high": high}
    out = _writable_folder(args.out)
    path = ensemble_runs(args.members, out, arbitration)
    handover = "" if arbitration is None else f", handing over below {arbitration['high']:g}"
    print(f"written {path}: {len(args.members)} members (the mean of their logits{handover})")
    return 0


def _evaluate_seeds(args) -> int:
    """``teleop-gym evaluate FOLDER``: every ``seed_*/model.zip`` of a training folder,
    each seed's mean, and over the seeds the IQM with its bootstrap interval."""
    import json

    from teleop_gym.learning.evaluation import seed_aggregate

    models = sorted(Path(args.model).glob("seed_*/model.zip"))
    if not models:
        raise ValueError(f"{args.model}: a folder without seed_*/model.zip (train writes them)")
    rows = {}
    for model in models:
        one = argparse.Namespace(**{**vars(args), "model": str(model), "json": True})
        printed = io.StringIO()
        with contextlib.redirect_stdout(printed):
            _evaluate(one)
        rows[model.parent.name] = json.loads(printed.getvalue().strip().splitlines()[-1])
    key = "normalised" if all("normalised" in r for r in rows.values()) else "return"
    aggregate = seed_aggregate(r[key] for r in rows.values())
    if args.json:
        print(json.dumps({"seeds": rows, "metric": key, "aggregate": aggregate}))
        return 0
    for name, r in rows.items():
        print(
            f"{name:<10} {key} {r[key]:10.1f} +- {r[key + '_ci95']:.1f} ({args.episodes} episodes)"
        )
    low, high = aggregate["iqm_ci95"]
    if aggregate["seeds"] == 1:  # one seed: no interval over seeds
        print(f"over 1 seed: {key} {aggregate['mean']:.1f} (no interval over seeds with one)")
        return 0
    print(
        f"over {aggregate['seeds']} seeds: IQM {key} {aggregate['iqm']:.1f} "
        f"[{low:.1f}, {high:.1f}] (95% bootstrap), mean {aggregate['mean']:.1f} "
        f"+- {aggregate['mean_ci95']:.1f}"
    )
    return 0


def _seed_list(text: str) -> list[int]:
    """``0,1,2`` (or one seed) as a list of whole numbers >= 0."""
    try:
        seeds = [int(part) for part in text.split(",") if part.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected seeds like 0,1,2") from None
    if not seeds or min(seeds) < 0:
        raise argparse.ArgumentTypeError(f"{text!r}: expected seeds >= 0 like 0,1,2")
    return seeds


def _references(args) -> int:
    import teleop_gym
    from teleop_gym.learning.reference_runs import generate_references

    assist = [e for e in teleop_gym.ENV_IDS if e.split("/")[-1].startswith("Assisted")]
    env_ids = args.env or assist
    for env_id in env_ids:
        if env_id not in teleop_gym.ENV_IDS + teleop_gym.LEGACY_ENV_IDS:
            raise ValueError(f"--env {env_id!r}: not a teleop_gym id; assist ids: {assist}")
    root = Path(args.out) if args.out else None
    for path in generate_references(env_ids, args.episodes, args.jobs, root):
        print(f"wrote {path}")
    return 0


def _leaderboard(args) -> int:
    import teleop_gym
    from teleop_gym.benchmark.leaderboard import run_leaderboard, write

    if args.env not in teleop_gym.ENV_IDS + teleop_gym.LEGACY_ENV_IDS:
        raise ValueError(f"--env {args.env!r}: not a teleop_gym id")
    baselines = None
    if args.baselines is not None:
        baselines = [b.strip() for b in args.baselines.split(",") if b.strip()]
    cells = None
    if args.population:
        from teleop_gym.benchmark.leaderboard import headline_cells

        cells = {
            name: config
            for name, config in headline_cells(args.env).items()
            if (config.get("operator") or {}).get("population") == args.population
        }
        if not cells:
            raise ValueError(f"--population {args.population!r}: {args.env} has no such cells")
    out = Path(args.out)
    result = run_leaderboard(
        args.policies,
        args.env,
        args.episodes,
        args.jobs,
        baselines,
        cells=cells,
        cache=out / "cells.jsonl",  # a killed run goes on from its finished cells
        backend=args.backend,
        address=args.address,
    )
    result["command"] = " ".join(["teleop-gym leaderboard", *sys.argv[2:]])
    result["date"] = time.strftime("%Y-%m-%d")
    for path in write(result, out):
        print(f"wrote {path}")
    return 0


def _baselines():
    from teleop_gym.learning.baselines import describe

    return describe()


LIST_KINDS = ("ids", "baselines", "policies", "suites", "worlds", "controllers", "operators")


def _list(args) -> int:
    """``teleop-gym list [KIND]``: the names the commands take, one line each."""
    kinds = [args.kind] if args.kind else list(LIST_KINDS)
    for kind in kinds:
        if len(kinds) > 1:
            print(f"{kind}:")
        for line in _list_lines(kind):
            print(("  " if len(kinds) > 1 else "") + line)
    return 0


def _list_lines(kind: str) -> list[str]:
    import teleop_gym

    if kind == "ids":
        legacy = [f"{e}  (earlier version)" for e in teleop_gym.LEGACY_ENV_IDS]
        return [*teleop_gym.ENV_IDS, *legacy]
    if kind == "baselines":
        from teleop_gym.learning.baselines import describe

        return [f"{usage:<48} {role:<8} {text}" for usage, role, text in describe()]
    if kind == "policies":
        from teleop_gym.core.resources import config_dir

        root = config_dir().parent / "agents" / "policies"  # a checkout's shipped policies
        lines = []
        found = [*sorted(root.glob("*")), *sorted(root.glob("legacy/*"))]  # current, then earlier
        for folder in (p for p in found if (p / "card.json").is_file()):
            card = json.loads((folder / "card.json").read_text())
            name = str(folder.relative_to(root))
            lines.append(f"{name:<36} {card.get('env_id', '?')} ({card.get('algorithm')})")
        return lines or ["(none: agents/policies/ is in a checkout, not in the wheel)"]
    if kind == "suites":
        from teleop_gym.benchmark.suites import suite_names

        return suite_names()
    if kind == "worlds":
        from teleop_gym.world import world_names

        return world_names()
    if kind == "controllers":
        from teleop_gym.controllers import CONTROLLERS

        return list(CONTROLLERS)
    from teleop_gym.operators import OPERATORS

    return list(OPERATORS)


def _evaluate(args) -> int:
    import json

    import teleop_gym
    from teleop_gym.core.config import load_yaml
    from teleop_gym.learning.evaluation import evaluate_policy, format_summary
    from teleop_gym.learning.training import load_card

    looks_like_a_path = args.model.endswith(".zip") or os.sep in args.model or "/" in args.model
    if looks_like_a_path and not Path(args.model).exists():  # (a baseline is a bare name)
        raise ValueError(f"model {args.model!r}: no such file or folder")
    if Path(args.model).is_dir():  # a folder of seeds: each evaluated, then aggregated
        return _evaluate_seeds(args)
    card = load_card(args.model) if args.model.endswith(".zip") else {}
    env_id = args.env or card.get("env_id")
    if env_id is None:
        raise ValueError(f"{args.model}: no card names its environment; pass --env ID")
    known = teleop_gym.ENV_IDS + teleop_gym.LEGACY_ENV_IDS
    if env_id not in known:
        raise ValueError(f"--env {env_id!r}: not a teleop_gym id; known: {', '.join(known)}")
    config = dict(card.get("env_config") or {})
    if args.config:
        config = load_yaml(args.config)
    from teleop_gym.core.config import ConfigError
    from teleop_gym.learning.training import make_env

    try:
        env = make_env(env_id, config)
    except ConfigError as error:  # name the file as well as the key
        raise ConfigError(f"{args.config or 'the card'}: {error}") from None
    try:
        result = evaluate_policy(
            args.model, env_id, config, args.episodes, args.seed, env=env, progress=True
        )
    finally:
        env.close()
    if args.json:
        print(json.dumps(result["summary"]))
    else:
        print(f"{env_id}, {args.episodes} episodes from seed {args.seed} (mean +- 95% CI):")
        print(format_summary(Path(args.model).name, result["summary"]))
    return 0


class _DefaultsFormatter(argparse.HelpFormatter):
    """Help that shows every option's default: "(default: X)" where the help text does
    not say it already and the default is a value (not None, not a flag left off)."""

    def _get_help_string(self, action):
        text = action.help or ""
        if (
            "default" not in text
            and action.default is not None
            and action.default is not False  # a flag left off (0 is a default shown)
            and action.default != argparse.SUPPRESS
            and action.option_strings
        ):
            text += " (default: %(default)s)"
        return text


def build_parser() -> argparse.ArgumentParser:
    """The command line: every subcommand, its options and their defaults."""
    from teleop_gym import __version__

    parser = argparse.ArgumentParser(prog="teleop-gym", description=__doc__)
    parser.add_argument("--version", action="version", version=f"teleop-gym {__version__}")
    parser.add_argument(
        "--debug", action="store_true", help="show the traceback of an error (default: one line)"
    )
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("reproduce", help="reproduce a paper run and write its figures")
    p.add_argument(
        "name",
        help="delay, human, human-population, mif, mif-noassist, umif, umif-noassist, "
        "umif-reflect, spsd, all, or a YAML path",
    )
    p.add_argument("--out", default="out", help="output folder (default: out)")
    p.set_defaults(func=_reproduce)
    p = sub.add_parser("perf", help="the speed benchmark (medians in one process)")
    p.add_argument(
        "what", nargs="*", help="only the older timings: any of loop, envs, worlds (default: perf)"
    )
    p.add_argument(
        "--steps", type=_positive_int, default=1000, help="steps per timing (default: 1000)"
    )
    p.add_argument(
        "--repeats",
        type=_positive_int,
        default=3,
        help="timings per figure, the median reported (default: 3)",
    )
    p.add_argument(
        "--controllers",
        nargs="+",
        default=["mif", "umif", "spsd"],
        help="controllers to time (default: mif umif spsd)",
    )
    p.add_argument("--worlds", nargs="+", help="worlds to time (default: every world)")
    p.add_argument(
        "--vector-sizes",
        nargs="+",
        type=_positive_int,
        default=[1, 16, 64],
        help="numbers of copies N for the native vector env (default: 1 16 64)",
    )
    p.add_argument(
        "--ticks", type=_positive_int, default=20000, help="ticks per loop timing (default: 20000)"
    )
    p.add_argument(
        "--no-ids",
        action="store_true",
        help="skip the figures of every current id (one env and N = 16, 64, lean and full; "
        "about 5 min)",
    )
    p.add_argument(
        "--rounds", type=_positive_int, default=5, help="paired rounds of each ratio (median)"
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=_perf)
    p = sub.add_parser("bench", help="run a benchmark suite: scored episodes, summary, plots")
    p.add_argument("suite", help="smoke, paper, operators, policies, or a suite YAML path")
    p.add_argument("--out", required=True, help="results folder (a rerun resumes it)")
    p.add_argument("--jobs", type=_positive_int, default=1, help="parallel episodes")
    p.add_argument(
        "--backend", choices=["local", "ray"], default="local", help="where the episodes run"
    )
    p.add_argument("--address", help="a Ray cluster's address (default: a local instance)")
    p.add_argument("--no-plots", action="store_true", help="skip the matplotlib figures")
    p.set_defaults(func=_bench)
    p = sub.add_parser(
        "play",
        help="a person at the mouse in any id, in a pygame window (hold the left button "
        "over the master panel to grab the handle)",
    )
    p.add_argument("--env", default=PLAY_ID, help="any current id (teleop-gym list ids)")
    p.add_argument("--config", help="a YAML or JSON of overrides of the id's config")
    p.add_argument("--controller", help="mif, umif or spsd (default: the id's)")
    p.add_argument("--world", help="free, paper_spring or a scene (default: the id's)")
    p.add_argument("--shape", help="circle, ellipse or superellipse (default: the id's)")
    p.add_argument(
        "--assist",
        default="0",
        help="an assist id's levers: a gamma in [0, 1], a policy zip of that id, a baseline "
        "(teleop-gym list baselines) or module:Class",
    )
    p.add_argument("--seconds", type=float, help="the episode's length [s] (default: the id's)")
    p.add_argument("--seed", type=int, default=0, help="the episode's seed")
    p.add_argument("--out", default="play.csv", help="the episode's log (CSV)")
    p.add_argument("--record", help="also write the session as a Minari dataset in this folder")
    p.add_argument(
        "--headless",
        action="store_true",
        help="run --seconds without a window on purpose (otherwise no display is an error)",
    )
    p.set_defaults(func=_play)
    p = sub.add_parser(
        "collect", help="a policy's or baseline's seeded episodes as a Minari dataset"
    )
    p.add_argument(
        "policy",
        help="a model .zip, a baseline (teleop-gym list baselines), module:Class, or a "
        "datasets file (configs/datasets/*.yaml: every dataset it names)",
    )
    p.add_argument("--env", help="the environment id (a datasets file names its own)")
    p.add_argument("--config", help="a YAML or JSON of overrides of the id's config")
    p.add_argument("--episodes", type=_positive_int, default=50, help="episodes to collect")
    p.add_argument("--seed", type=int, default=0, help="episode k resets with seed + k")
    p.add_argument("--out", required=True, help="the datasets' folder (MINARI_DATASETS_PATH)")
    p.add_argument("--jobs", type=_positive_int, default=1, help="worker processes")
    p.add_argument("--force", action="store_true", help="replace a dataset of the same id")
    p.set_defaults(func=_collect)
    p = sub.add_parser("conditions", help="a controller's sufficient conditions")
    p.add_argument("--controller", default="mif", help="mif, umif or spsd (see: list controllers)")
    p.add_argument("--config", help="a simulation config YAML")
    p.set_defaults(func=_conditions)
    p = sub.add_parser(
        "compile", help="compile every numba kernel now, on every core (once per machine)"
    )
    p.add_argument("parts", nargs="*", help="only these parts (default: all)")
    p.add_argument("--jobs", type=_positive_int, help="processes (default: one per core)")
    p.set_defaults(func=_compile)
    p = sub.add_parser("train", help="train an SB3 policy from a configs/train/ YAML")
    p.add_argument("config", help="a training YAML (configs/train/)")
    p.add_argument("--out", help="output folder (default: runs/<config name>)")
    p.add_argument("--resume", action="store_true", help="continue from the checkpoints")
    p.add_argument(
        "--timesteps",
        type=_positive_int,
        help="override the file's timesteps; a run ends on a whole rollout (PPO: n_steps x "
        "n_envs steps), so it may run past this to the next multiple",
    )
    p.add_argument(
        "--seeds", type=_seed_list, nargs="+", help="override the file's seeds: 0,1,2 or 0 1 2"
    )
    p.add_argument("--jobs", type=_positive_int, default=1, help="seeds trained at once")
    p.add_argument(
        "--force",
        action="store_true",
        help="train a seed again whose run is finished (model.zip and card.json); without "
        "it such a seed is refused (--resume skips it)",
    )
    p.add_argument(
        "--backend", choices=["local", "ray"], default="local", help="where the seeds train"
    )
    p.add_argument("--address", help="a Ray cluster's address (--backend ray)")
    p.set_defaults(func=_train)
    p = sub.add_parser(
        "ensemble",
        help="DAgger station students as one policy (the mean of their logits)",
    )
    p.add_argument("members", nargs="+", help="run folders of model.zip and card.json (2 or more)")
    p.add_argument("--out", required=True, help="folder of the ensemble's model.zip and card.json")
    p.add_argument(
        "--arbitration",
        metavar="LOW,HIGH",
        help="hand over to the follower where the ensemble's confidence is below HIGH "
        "(in full at LOW and below): the card's arbitration (docs/training.md)",
    )
    p.set_defaults(func=_ensemble)
    p = sub.add_parser(
        "references", help="the assist ids' reference returns of the normalised score"
    )
    p.add_argument("--env", nargs="+", help="assist ids (default: every current one)")
    p.add_argument("--episodes", type=_positive_int, default=50, help="seeds 0 .. N-1")
    p.add_argument("--jobs", type=_positive_int, default=1, help="processes")
    p.add_argument("--out", help="folder of the files (default: configs/references/)")
    p.set_defaults(func=_references)
    p = sub.add_parser("list", help="the ids, baselines, shipped policies, suites, worlds, ...")
    p.add_argument("kind", nargs="?", choices=LIST_KINDS, help="one kind (default: all)")
    p.set_defaults(func=_list)
    p = sub.add_parser(
        "leaderboard",
        help="policies beside the id's baselines on every headline cell, normalised",
    )
    p.add_argument(
        "policies",
        nargs="*",
        metavar="POLICY",
        help="model .zip, training folder of seed_*/model.zip, baseline name, or "
        "module:Class (each beside the id's baselines)",
    )
    p.add_argument("--env", default="TeleopGym/AssistedGoal-v2", help="an assist id")
    p.add_argument("--episodes", type=_positive_int, default=50, help="seeds 0 .. N-1 a cell")
    p.add_argument("--jobs", type=_positive_int, default=1, help="processes")
    p.add_argument(
        "--baselines",
        help="comma-separated baselines (default: the id's: for AssistedGoal no_assist, "
        "boosted_follower, goal_inference_assist, goal_blend_assist, station_hopper, "
        "oracle_assist)",
    )
    p.add_argument(
        "--population",
        choices=["train", "heldout"],
        help="only the cells of one population (default: every headline cell)",
    )
    p.add_argument(
        "--backend", choices=["local", "ray"], default="local", help="where the cells run"
    )
    p.add_argument("--address", help="a Ray cluster's address (default: a local instance)")
    p.add_argument(
        "--out", default="runs/leaderboard", help="folder of leaderboard.json, .md, profile.png"
    )
    p.set_defaults(func=_leaderboard)
    p = sub.add_parser("evaluate", help="a policy's metrics with 95%% confidence intervals")
    p.add_argument(
        "model",
        help="a model .zip or a training folder of seeds, module:Class, or a baseline: "
        + ", ".join(usage for usage, _, _ in _baselines())
        + " (teleop-gym list baselines)",
    )
    p.add_argument("--env", help="environment id (default: the model card's)")
    p.add_argument("--config", help="an environment config YAML (default: the card's)")
    p.add_argument("--episodes", type=_positive_int, default=50, help="episodes to run")
    p.add_argument("--seed", type=int, default=0, help="episode k resets with seed + k")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(func=_evaluate)
    for command in sub.choices.values():
        command.formatter_class = _DefaultsFormatter
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    _MADE.clear()
    from teleop_gym.core.jit import share_scope_copies

    share_scope_copies()  # a command's own first compile: numba's inliner, without its
    # quadratic copies (the same machine code; teleop_gym.core.jit)
    try:
        return args.func(args)
    except KeyboardInterrupt:
        _remove_empty_made()
        print("teleop-gym: interrupted", file=sys.stderr)
        return 130
    except Exception as error:
        _remove_empty_made()
        if args.debug:
            raise
        print(f"teleop-gym: error: {_one_line(error)}", file=sys.stderr)
        return 2


def _one_line(error: BaseException) -> str:
    """An error as one line: our own errors (ValueError, ConfigError, OSError) as they
    are, anything else with its type and the hint to run with --debug."""
    text = " ".join(str(error).split()) or type(error).__name__
    if isinstance(error, (ValueError, OSError)) or getattr(error, "user_facing", False):
        return text
    return f"{type(error).__name__}: {text} (teleop-gym --debug ... shows the traceback)"


if __name__ == "__main__":
    sys.exit(main())
