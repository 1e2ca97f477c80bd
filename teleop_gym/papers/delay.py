"""The classic results of teleoperation over a delayed channel: ``teleop-gym reproduce delay``.

A ``kind: delay`` reproduction (``configs/paper/delay.yaml``) runs every controller
(and named variants of one, ``sweep.variants``: UMIF per arm) with every passivity
tool (``none``, ``wave``, ``tdpa``, and where the motion goes forward and the force
back ``tdpa_coupled``: TDPA with the master site's spring to the slave,
``channel.position_coupling``) at every one-way delay of its sweep in two tasks:

- **press**: the slave pressed onto the wall scene by a constant hand force; the
  contact is *stable* when the run ends without a stop and the contact force's
  spread over the last half is under ``stable_spread`` of the push;
- **groove**: the scripted human traces the contour inside the groove scene; the
  slave's distance from the contour and the walls' peak force say how well.

Per run it records the channel's energy (the network's, from the passivity
observer, and the wave channel's), what the dampers dissipated, the packets, the
transparency (the stiffness the operator feels at the master against the one the
slave meets) and the drift between the arms. It then finds, per controller and
tool, the shortest delay at which the contact is not stable (the stability
boundary), runs both tasks again at the lower packet rates of ``sweep.rates`` (a
packet every tick above), and sweeps the virtual coupling's stiffness and damping per
delay for the Z-width (Colgate and Brown 1994): the couplings the delayed loop
renders stably. Files: ``metrics.json``, ``runs.csv``, ``zwidth.csv``, ``tables.md``
(the Markdown tables of docs/delay.md) and the figures.
"""

from __future__ import annotations

import copy
import time
import warnings
from pathlib import Path

import numpy as np

from teleop_gym.core.config import ConfigError, merge
from teleop_gym.simulation.build import build_resolved, resolve_config

SWEEP_KEYS = {
    "delays": [0.0, 0.01, 0.05, 0.1, 0.25, 0.5],  # [s] one way
    "controllers": ["mif", "umif", "spsd"],  # each a controller's name or a variant's
    # named variants of a controller: {name: {controller: NAME, gains: {NAME: {...}}}}
    "variants": {},
    # tools: none, wave, tdpa, and tdpa_coupled (TDPA with the master's spring to the
    # slave as received, ``position_coupling`` [N/m]; motion-force only: MIF, UMIF per arm)
    "passivity": ["none", "wave", "tdpa"],
    "position_coupling": 500.0,
    "press": {},  # a simulation config over the common one
    "groove": {},
    "press_seconds": 8.0,
    "groove_seconds": 10.0,
    "push": 5.0,  # [N] the press's hand force (+y)
    "surface": 1.0,  # [m] y where the proxy touches the wall
    "stable_spread": 0.2,  # the contact force's spread over the push, at most
    # the press and the groove at lower packet rates [Hz] (none listed: not run)
    "rates": {
        "controllers": ["mif", "umif_per_arm"],
        "passivity": ["tdpa_coupled"],
        "rates": [],
        "delays": [0.0, 0.1, 0.5],
    },
    "zwidth": {
        "controller": "mif",
        "passivity": "none",
        "delays": [0.0, 0.01, 0.05],
        "stiffness": [100.0, 300.0, 1000.0, 3000.0],
        "damping": [2.0, 10.0, 30.0],
    },
}


COUPLED = "tdpa_coupled"  # the sweep's name for TDPA with the master's position spring
MOTION_FORCE_ONLY = ("wave", COUPLED)  # tools for the motion-force exchange alone


def _config(spec: dict, task: str, name: str, passivity: str, delay: float) -> dict:
    """The simulation config of one run: ``name`` is a controller or a sweep variant."""
    from teleop_gym.controllers import CONTROLLERS

    config = merge(spec["simulation_defaults"], spec["sweep"][task], task)
    variant = spec["sweep"]["variants"].get(name)
    if variant is not None:
        config = merge(config, {"gains": variant.get("gains", {})}, f"sweep.variants.{name}")
    config = copy.deepcopy(config)
    controller = variant["controller"] if variant is not None else name
    config["controller"] = controller
    if "damping" not in spec["sweep"][task].get("target_system", {}):  # a pymunk coupling
        config["target_system"]["damping"] = CONTROLLERS[controller].default_target_damping
    config["channel"] = {  # two sites at every delay: the observer runs at 0 too (same bits)
        **config.get("channel", {}),
        "delay": delay,
        "passivity": "tdpa" if passivity == COUPLED else passivity,
        "two_sites": True,
    }
    if passivity == COUPLED:
        config["channel"]["position_coupling"] = spec["sweep"]["position_coupling"]
    return config


def controller_of(spec: dict, name: str):
    """The controller (with its gains) that ``name``, a controller or a variant, runs."""
    from teleop_gym.controllers import CONTROLLERS

    config = _config(spec, "press", name, "none", 0.0)
    c = config["controller"]
    return CONTROLLERS[c](**config["gains"].get(c, {}))


def tools_for(spec: dict, name: str) -> list:
    """The sweep's passivity tools that ``name`` (a controller or a variant) runs with:
    waves and the master's spring need the motion forward and the force back, and waves
    a force at the slave's port that its controller does not build from the command."""
    controller = controller_of(spec, name)
    motion_force = controller.channel_exchange == "motion-force"
    out = []
    for tool in spec["sweep"]["passivity"]:
        if tool in MOTION_FORCE_ONLY and not motion_force:
            continue
        if tool == "wave" and controller.estimates_environment_force:
            continue
        out.append(tool)
    return out


def run_one(config: dict, seconds: float, seed: int = 0):
    """(run, metrics) of one channel run, with the lowest energies over it (read every
    operator period, when a scripted operator is asked for its force)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the papers' conditions; the sweep runs past them
        sim = build_resolved(resolve_config(config), warn=False)
    sim.reset(rng=np.random.default_rng(seed))
    lowest = {"network_energy": 0.0, "wave_energy": 0.0, "channel_energy": 0.0}

    def track():
        m = sim.channel_metrics()
        for key in lowest if m else ():
            lowest[key] = min(lowest[key], m[key])

    run = sim.run(seconds, each_period=track)
    metrics = dict(sim.channel_metrics())
    metrics.update({f"lowest_{key}": value for key, value in lowest.items()})
    return run, metrics


def press_metrics(run, spec: dict, seconds: float) -> dict:
    push, surface = spec["sweep"]["push"], spec["sweep"]["surface"]
    fe = run.pair("FE")[:, 1]
    xm, xs = run.pair("xm"), run.pair("xs")
    half = slice(len(fe) // 2, None)
    finished = run.reason == "ok" and run.t_end >= seconds - 1e-9
    spread = float(np.std(fe[half])) if len(fe) else float("nan")
    depth_m = float(np.mean(xm[half, 1]) - surface) if len(fe) else float("nan")
    depth_s = float(np.mean(xs[half, 1]) - surface) if len(fe) else float("nan")
    return {
        "reason": run.reason,
        "t_end": float(run.t_end),
        "stable": bool(finished and spread < spec["sweep"]["stable_spread"] * push),
        "contact_force_mean": float(-np.mean(fe[half])) if len(fe) else float("nan"),
        "contact_force_spread": spread,
        "peak_contact_force": float(np.max(np.abs(fe))) if len(fe) else float("nan"),
        # the stiffness each side meets: the push over the depth past the surface
        "stiffness_felt": push / depth_m if depth_m > 1e-6 else float("inf"),
        "stiffness_slave": push / depth_s if depth_s > 1e-6 else float("inf"),
        "drift": float(np.linalg.norm(xm[-1] - xs[-1])) if len(fe) else float("nan"),
    }


def groove_metrics(run, config: dict, seconds: float) -> dict:
    from teleop_gym.model.contours import contour_features
    from teleop_gym.simulation.build import build_contour

    contour = build_contour(config)
    xs = run.pair("xs")
    distance = np.array([abs(contour_features(contour.vector, p, 1.0)[0]) for p in xs[::10]])
    fe = np.linalg.norm(run.pair("FE"), axis=1)
    return {
        "reason": run.reason,
        "t_end": float(run.t_end),
        "finished": bool(run.reason == "ok" and run.t_end >= seconds - 1e-9),
        "rms_distance": float(np.sqrt(np.mean(distance**2))) if len(xs) else float("nan"),
        "peak_wall_force": float(np.max(fe)) if len(fe) else float("nan"),
        "drift": float(np.linalg.norm(run.pair("xm")[-1] - xs[-1])) if len(xs) else float("nan"),
    }


def _known(defaults: dict, given: dict, where: str) -> dict:
    """``given`` over ``defaults`` (lists of any length), unknown keys named."""
    if not isinstance(given, dict):
        raise ConfigError(f"{where} = {given!r}: expected a mapping")
    unknown = sorted(set(given) - set(defaults))
    if unknown:
        raise ConfigError(f"unknown key(s) {unknown} in {where}; allowed: {sorted(defaults)}")
    return {**copy.deepcopy(defaults), **copy.deepcopy(given)}


def check_spec(spec: dict) -> dict:
    sweep = _known(SWEEP_KEYS, spec.get("sweep") or {}, "sweep")
    sweep["zwidth"] = _known(SWEEP_KEYS["zwidth"], sweep["zwidth"], "sweep.zwidth")
    sweep["rates"] = _known(SWEEP_KEYS["rates"], sweep["rates"], "sweep.rates")
    bad = [r for r in sweep["rates"]["rates"] if not isinstance(r, (int, float)) or r <= 0]
    if bad:
        raise ConfigError(f"sweep.rates.rates has {bad}: expected packets a second > 0")
    if any(d < 0 for d in sweep["rates"]["delays"]):
        raise ConfigError(
            f"sweep.rates.delays = {sweep['rates']['delays']!r}: expected delays >= 0 [s]"
        )
    if not sweep["delays"] or any(d < 0 for d in sweep["delays"]):
        raise ConfigError(f"sweep.delays = {sweep['delays']!r}: expected delays >= 0 [s]")
    tools = ("none", "wave", "tdpa", COUPLED)
    bad = [t for t in sweep["passivity"] if t not in tools]
    if bad:
        raise ConfigError(f"sweep.passivity has {bad}; allowed: {list(tools)}")
    from teleop_gym.controllers import CONTROLLERS

    for name, variant in sweep["variants"].items():
        if not isinstance(variant, dict) or variant.get("controller") not in CONTROLLERS:
            raise ConfigError(
                f"sweep.variants.{name} = {variant!r}: expected a mapping with controller "
                f"one of {sorted(CONTROLLERS)} (and gains)"
            )
        extra = sorted(set(variant) - {"controller", "gains"})
        if extra:
            raise ConfigError(
                f"unknown key(s) {extra} in sweep.variants.{name}; allowed: controller, gains"
            )
    names = sorted(set(CONTROLLERS) | set(sweep["variants"]))
    for where, given in (("controllers", sweep["controllers"]),
                         ("rates.controllers", sweep["rates"]["controllers"])):  # fmt: skip
        unknown = [c for c in given if c not in names]
        if unknown:
            raise ConfigError(f"sweep.{where} has {unknown}; allowed: {names}")
    bad = [t for t in sweep["rates"]["passivity"] if t not in tools]
    if bad:
        raise ConfigError(f"sweep.rates.passivity has {bad}; allowed: {list(tools)}")
    return {**spec, "sweep": sweep, "simulation_defaults": resolve_config(spec["simulation"])}


def run_tasks(spec: dict, name: str, passivity: str, delay: float, entry: dict, rate=None):
    """Both tasks of one sweep point into ``entry`` (``press``, ``groove``: the metrics
    with the channel's); ``rate`` [Hz] a packet rate (None: a packet every tick).
    Returns the press's run, for its trace."""
    for task in ("press", "groove"):
        config = _config(spec, task, name, passivity, delay)
        if rate is not None:
            config["channel"]["rate"] = rate
        seconds = spec["sweep"][f"{task}_seconds"]
        run, channel = run_one(config, seconds)
        if task == "press":
            found, press_run = press_metrics(run, spec, seconds), run
        else:
            found = groove_metrics(run, spec["simulation_defaults"], seconds)
        entry[task] = {**found, "channel": channel}
    return press_run


def run_delay(name: str, spec: dict, out: Path, log=None) -> dict:
    """The sweep of the module docstring into ``out``; returns its metrics."""
    from teleop_gym.papers.files import figures_possible, write_atomic, write_csv, write_json

    started = time.perf_counter()
    spec = check_spec(spec)
    sweep = spec["sweep"]
    rows, table, traces = [], {}, {}
    for controller in sweep["controllers"]:
        for passivity in tools_for(spec, controller):
            for delay in sweep["delays"]:
                key = f"{controller}/{passivity}/{delay:g}"
                entry = {
                    "controller": controller,
                    "exchange": controller_of(spec, controller).channel_exchange,
                    "passivity": passivity,
                    "delay": delay,
                }
                press_run = run_tasks(spec, controller, passivity, delay, entry)
                traces[key] = (press_run.t, press_run.pair("FE")[:, 1].copy())
                table[key] = entry
                rows.append(entry)
                if log is not None:
                    p = entry["press"]
                    log(
                        f"delay: {key}: press {'stable' if p['stable'] else 'unstable'} "
                        f"({p['reason']}, spread {p['contact_force_spread']:.2f} N), "
                        f"groove rms {entry['groove']['rms_distance'] * 1e3:.1f} mm"
                    )
    boundary = stability_boundary(rows, sweep)
    rates = packet_rates(spec, log)
    zwidth = z_width(spec)
    metrics = {
        "name": name,
        "description": spec["description"],
        "runs": table,
        "stability_boundary": boundary,
        "rates": rates,
        "zwidth": zwidth,
        "wall_time_s": time.perf_counter() - started,
    }
    lines = [",".join(RUN_COLUMNS)] + [",".join(_row(r)) for r in rows]
    write_atomic(out / "runs.csv", "\n".join(lines) + "\n")
    write_atomic(out / "tables.md", delay_tables(rows, sweep) + rate_table(rates, sweep))
    write_csv(
        out / "zwidth.csv",
        ("delay", "stiffness", "damping", "stable", "lowest_network_energy"),
        np.array(
            [[z["delay"], z["stiffness"], z["damping"], z["stable"], z["energy"]] for z in zwidth]
        ),
    )
    if figures_possible():
        from teleop_gym.papers import figures as plots

        metrics["figures"] = plots.delay_figures(rows, traces, zwidth, sweep, out)
    else:
        from teleop_gym.papers.files import FIGURES_NEED

        metrics["figures"], metrics["figures_skipped"] = [], FIGURES_NEED
    write_json(out / "metrics.json", metrics)
    return metrics


RUN_COLUMNS = (
    "controller",
    "passivity",
    "delay_s",
    "press_stable",
    "contact_force_spread_N",
    "stiffness_felt_N_per_m",
    "stiffness_slave_N_per_m",
    "press_drift_m",
    "press_network_energy_J",
    "press_lowest_network_energy_J",
    "press_lowest_channel_energy_J",
    "press_dissipated_J",
    "press_wave_energy_J",
    "groove_finished",
    "groove_rms_distance_m",
    "groove_peak_wall_force_N",
)


def _row(entry: dict) -> list[str]:
    p, g = entry["press"], entry["groove"]
    values = [
        entry["delay"],
        float(p["stable"]),
        p["contact_force_spread"],
        p["stiffness_felt"],
        p["stiffness_slave"],
        p["drift"],
        p["channel"]["network_energy"],
        p["channel"]["lowest_network_energy"],
        p["channel"]["lowest_channel_energy"],
        p["channel"]["dissipated"],
        p["channel"]["wave_energy"],
        float(g["finished"]),
        g["rms_distance"],
        g["peak_wall_force"],
    ]
    return [entry["controller"], entry["passivity"], *(f"{v:.10g}" for v in values)]


def delay_tables(rows: list, sweep: dict) -> str:
    """docs/delay.md's four tables (press, lowest energy, transparency, groove) as
    Markdown, one row per controller and tool, one column per delay."""
    from teleop_gym.papers.figures import passive_energy

    delays = sweep["delays"]
    keys = list(dict.fromkeys(f"{r['controller']} / {r['passivity']}" for r in rows))
    cell = {(f"{r['controller']} / {r['passivity']}", r["delay"]): r for r in rows}
    head = "| controller / tool | " + " | ".join(f"{d * 1e3:g} ms" for d in delays) + " |"
    rule = "|---|" + "---|" * len(delays)

    def reason(run: dict) -> str:
        why = run["reason"].replace("workspace_boundary", "boundary")
        return "" if run["reason"] == "ok" else f" ({why})"

    def press(r):
        p = r["press"]
        word = "**stable**" if p["stable"] else "unstable"
        return f"{word} {p['contact_force_spread']:.2f}{reason(p)}"

    def energy(r):
        return f"{r['press']['channel'][passive_energy(r)]:.3g}"

    def felt(r):
        p = r["press"]
        k = f"{p['stiffness_felt']:.0f}" if p["stable"] else "-"
        return f"{k} / {p['drift'] * 1e3:.0f}"

    def groove(r):
        g = r["groove"]
        return f"{g['rms_distance'] * 1e3:.1f}{reason(g)}"

    out = []
    for title, form in (
        ("Press: stable or not, and the contact force's spread [N]", press),
        ("The lowest energy of the two-port the tool keeps passive [J]", energy),
        ("The stiffness felt at the master [N/m] / the master-slave drift [mm]", felt),
        ("The groove: the slave's RMS distance from the contour [mm]", groove),
    ):
        out += [f"{title}:", "", head, rule]
        for key in keys:
            values = [form(cell[key, d]) if (key, d) in cell else "" for d in delays]
            out.append(f"| {key} | " + " | ".join(values) + " |")
        out.append("")
    return "\n".join(out)


def stability_boundary(rows: list, sweep: dict) -> dict:
    """Per controller and tool: the shortest delay with an unstable press (None: stable
    at every delay of the sweep) and the longest stable one below it."""
    found = {}
    for r in rows:
        k = f"{r['controller']}/{r['passivity']}"
        found.setdefault(k, []).append((r["delay"], r["press"]["stable"]))
    out = {}
    for k, points in found.items():
        points.sort()
        unstable = [d for d, ok in points if not ok]
        first = unstable[0] if unstable else None
        stable_below = [d for d, ok in points if ok and (first is None or d < first)]
        out[k] = {
            "first_unstable_delay": first,
            "last_stable_delay": stable_below[-1] if stable_below else None,
        }
    return out


def packet_rates(spec: dict, log=None) -> list:
    """The press and the groove at each packet rate of ``sweep.rates`` (a packet every
    tick in the main sweep), per controller, tool and delay: what a lower rate costs."""
    r = spec["sweep"]["rates"]
    found = []
    for controller in r["controllers"]:
        tools = [t for t in r["passivity"] if t in tools_for(spec, controller)]
        for passivity in tools:
            for rate in r["rates"]:
                for delay in r["delays"]:
                    entry = {"controller": controller, "passivity": passivity,
                             "rate": float(rate), "delay": delay}  # fmt: skip
                    run_tasks(spec, controller, passivity, delay, entry, rate=float(rate))
                    found.append(entry)
                    if log is not None:
                        p = entry["press"]
                        log(
                            f"delay: {controller}/{passivity} at {rate:g} Hz, "
                            f"{delay * 1e3:g} ms: press {p['contact_force_mean']:.2f} N "
                            f"(spread {p['contact_force_spread']:.2f}, {p['reason']})"
                        )
    return found


def rate_table(rates: list, sweep: dict) -> str:
    """The packet-rate table of docs/delay.md: per controller, tool and rate, at each
    delay the press's mean force / spread [N] (stable or not) and the groove [mm]."""
    if not rates:
        return ""
    delays = sweep["rates"]["delays"]
    head = "| controller / tool / rate | " + " | ".join(f"{d * 1e3:g} ms" for d in delays)
    out = [
        "Packet rate: the press's force / spread [N] and the groove's RMS distance [mm]:",
        "",
        head + " |",
        "|---|" + "---|" * len(delays),
    ]
    keys = list(dict.fromkeys((e["controller"], e["passivity"], e["rate"]) for e in rates))
    cell = {(e["controller"], e["passivity"], e["rate"], e["delay"]): e for e in rates}
    for key in keys:
        values = []
        for d in delays:
            e = cell.get((*key, d))
            if e is None:
                values.append("")
                continue
            p, g = e["press"], e["groove"]
            word = "**stable**" if p["stable"] else "unstable"
            why = "" if p["reason"] == "ok" else f" ({p['reason']})"
            values.append(
                f"{word} {p['contact_force_mean']:.2f} / {p['contact_force_spread']:.2f}{why}, "
                f"{g['rms_distance'] * 1e3:.1f}"
            )
        out.append(f"| {key[0]} / {key[1]} / {key[2]:g} Hz | " + " | ".join(values) + " |")
    return "\n".join(out + [""])


def z_width(spec: dict) -> list:
    """The press with the scene's coupling set to each (stiffness, damping) per delay."""
    z = spec["sweep"]["zwidth"]
    found = []
    for delay in z["delays"]:
        for k in z["stiffness"]:
            for b in z["damping"]:
                config = _config(spec, "press", z["controller"], z["passivity"], delay)
                config["world"] = {
                    **config.get("world", {}),
                    "coupling": {"stiffness": k, "damping": b},
                }
                seconds = spec["sweep"]["press_seconds"]
                run, channel = run_one(config, seconds)
                p = press_metrics(run, spec, seconds)
                found.append(
                    {
                        "delay": delay,
                        "stiffness": k,
                        "damping": b,
                        "stable": float(p["stable"]),
                        "energy": channel["lowest_network_energy"],
                    }
                )
    return found
