"""The scripted human measured as people are: ``teleop-gym reproduce human``
(configs/paper/human.yaml, docs/human.md).

Each preset of the scripted human holds the master of the coupled teleoperator with the
assist off (``velocity_field.gamma: 0``, free space) through five experiments, and each
logged run is reduced by :mod:`teleop_gym.papers.human_analysis` to the figure a
human-factors study reports:

1. **hold** -- holding still at a point (the intended point does not move): the
   handle's and the hand force's spectra, the peak in 3-30 Hz, the RMS displacement in
   the tremor band, the share of power below 2 Hz; and the same band RMS while it follows
   the contour at its pace (**moving**);
2. **reaches** -- the goal mode's trips between ``stations`` evenly spaced on the
   contour: Fitts' law with the effective width for each target width in ``widths`` (the
   human does not know a width: a trip ends at its first entry into the width that it
   keeps for ``dwell`` seconds), and the **reaction time**, from a goal's appearance to
   the onset of the handle's movement (5 % of the trip's peak speed);
3. **tracking** -- the contour's radius moved by a sum of sines: the open loop from the
   displayed error to the slave's radial position at the input frequencies, and the
   crossover model's crossover frequency, phase margin and effective delay;
4. **stiffness** -- during a hold the master is displaced by ``displacement`` in eight
   directions, one at a time, and the hand's force change one tick later gives the
   endpoint stiffness matrix.

``metrics.json`` holds every figure per preset beside the published range it is judged
on (the config's ``published``), and ``in_range`` for each.

A config may take another's experiments (``base``: its name in configs/paper/) and
measure humans drawn from a population (``draws``: configs/paper/human-population.yaml,
docs/reports/2026-12-24-population-vs-people.md): each draw's physiology
(:mod:`teleop_gym.papers.human_population`) with the draw's ``human`` options over it,
summarised per population in ``draws.md``.
"""

from __future__ import annotations

import copy
import math
import time
import warnings
from pathlib import Path

import numpy as np

from teleop_gym.core.config import ConfigError
from teleop_gym.papers import human_analysis as analysis
from teleop_gym.papers.files import write_atomic, write_json
from teleop_gym.papers.human_population import (
    check_draws,
    drawn_variants,
    draws_summary,
    draws_table,
    onset_summary,
)

EXPERIMENT_KEYS = {
    "presets",
    "controller",
    "target_damping",
    "seed",
    "hold",
    "reaches",
    "tracking",
    "stiffness",
    "published",
    "variants",
    "draws",
    "base",
}
OPTIONAL_KEYS = {"variants", "draws", "base"}
RATE = 1000.0  # [Hz] the log's (one row a tick of 1 ms)


def _with_base(e: dict, path: str) -> dict:
    """``e`` over the experiments of the reproduction it names as its ``base``."""
    if "base" not in e:
        return e
    from teleop_gym.core.config import load_yaml
    from teleop_gym.core.resources import config_dir, config_names

    base = e["base"]
    if base not in config_names("paper"):
        raise ConfigError(
            f"{path}: experiments.base = {base!r}: expected one of {config_names('paper')}"
        )
    under = load_yaml(config_dir() / "paper" / f"{base}.yaml").get("experiments") or {}
    if "base" in under:
        raise ConfigError(f"{path}: experiments.base = {base!r} has a base of its own")
    return {**under, **{k: v for k, v in e.items() if k != "base"}}


def _check(spec: dict, path: str) -> dict:
    e = spec.get("experiments")
    if not isinstance(e, dict):
        raise ConfigError(f"{path}: experiments = {e!r}: expected a mapping")
    e = _with_base(e, path)
    if "draws" in e:
        check_draws(e["draws"], path)
    unknown = sorted(set(e) - EXPERIMENT_KEYS)
    if unknown:
        raise ConfigError(
            f"{path}: experiments: unknown key(s) {unknown}; allowed: {sorted(EXPERIMENT_KEYS)}"
        )
    missing = sorted(EXPERIMENT_KEYS - OPTIONAL_KEYS - set(e))
    if missing:
        raise ConfigError(f"{path}: experiments: missing {missing}")
    for section, (required, optional) in SECTION_KEYS.items():
        given = e[section]
        if not isinstance(given, dict):
            raise ConfigError(f"{path}: experiments.{section} = {given!r}: expected a mapping")
        unknown = sorted(set(given) - required - optional)
        lacking = sorted(required - set(given))
        if unknown or lacking:
            raise ConfigError(
                f"{path}: experiments.{section}: "
                + (f"unknown key(s) {unknown}; " if unknown else "")
                + (f"missing {lacking}; " if lacking else "")
                + f"allowed: {sorted(required | optional)}"
            )
    for name, row in e["published"].items():
        if not (isinstance(row, dict) and set(row) == {"range", "source"}):
            raise ConfigError(f"{path}: experiments.published.{name}: expected range and source")
    judged_names = {name for _, name in JUDGED}
    if set(e["published"]) != judged_names:
        raise ConfigError(
            f"{path}: experiments.published names {sorted(e['published'])}; "
            f"expected {sorted(judged_names)}"
        )
    for label, variant in (e.get("variants") or {}).items():
        if not (isinstance(variant, dict) and "preset" in variant):
            raise ConfigError(f"{path}: experiments.variants.{label}: expected {{preset, human}}")
        unknown = sorted(set(variant) - {"preset", "human"})
        if unknown:
            raise ConfigError(
                f"{path}: experiments.variants.{label}: unknown key(s) {unknown}; "
                "allowed: ['human', 'preset']"
            )
    return e


# each section's (required, optional) keys
SECTION_KEYS = {
    "hold": ({"seconds", "settle"}, set()),
    "reaches": ({"stations", "seconds", "goal_dwell", "widths", "dwell"}, {"contour"}),
    "tracking": (
        {
            "period",
            "periods",
            "run_in",
            "harmonics",
            "amplitude",
            "corner_hz",
            "high_ratio",
            "phase_seed",
        },
        set(),
    ),
    "stiffness": ({"settle", "displacement"}, set()),
}


def _config(e: dict, preset: str, human: dict) -> dict:
    """The simulation of one run: ``preset`` a preset's name (``default``: none) or a
    variant's label (a preset with human options over it, ``experiments.variants``)."""
    variant = (e.get("variants") or {}).get(preset)
    if variant is not None:
        preset, human = variant["preset"], {**variant.get("human", {}), **human}
    options = {} if preset == "default" else {"preset": preset}
    return {
        "controller": e["controller"],
        "world": {"type": "free"},
        "velocity_field": {"gamma": 0.0},
        "target_system": {"damping": e["target_damping"]},
        "initial": {"placement": "contour"},
        "episode_length": 3600.0,
        "operator": {"type": "human", "human": {**options, **human}},
    }


def _simulation(e: dict, preset: str, human: dict, seed: int, contour: dict | None = None):
    from teleop_gym.simulation.build import build

    config = _config(e, preset, human)
    if contour:
        config["contour"] = dict(contour)
    with warnings.catch_warnings():  # the paper's own gains: its conditions' warnings
        warnings.simplefilter("ignore")
        sim = build(config)
    sim.reset(rng=np.random.default_rng(seed))
    return sim


HOLD = {"pace_factor": 1e-6}  # the intended point stays where it starts


# -- 1. hold and move ------------------------------------------------------------------
def hold(e: dict, preset: str) -> dict:
    h = e["hold"]
    band = tuple(e["published"]["tremor_peak_hz"]["range"])
    out = {}
    for name, human in (("hold", HOLD), ("moving", {})):
        sim = _simulation(e, preset, human, e["seed"])
        result = sim.run(h["seconds"])
        if result.reason != "ok":
            out[name] = {"reason": result.reason}
            continue
        keep = result.t >= h["settle"]
        xm, fh = result.pair("xm")[keep], result.pair("FH")[keep]
        if name == "moving":  # the voluntary path removed: what is left about it
            xm = xm - _smooth(xm, int(RATE / band[0]))
        position = analysis.tremor(xm, RATE, band=band)
        force = analysis.tremor(fh, RATE, band=band)
        out[name] = {
            "reason": "ok",
            "peak_hz": position["peak_hz"],
            "tremor_rms_um": 1e6 * position["rms"],
            "voluntary_share": position["voluntary_share"],
            "force_peak_hz": force["peak_hz"],
            "force_tremor_rms_N": force["rms"],
            "displacement_sd_mm": 1e3 * float(np.sqrt(np.sum(np.var(xm, axis=0)))),
        }
        if name == "hold":
            out["_spectrum"] = analysis.spectrum(xm, RATE)
    return out


def _smooth(x: np.ndarray, n: int) -> np.ndarray:
    """A centred moving average of ``n`` samples along axis 0 (ends held)."""
    n = max(1, n | 1)
    padded = np.pad(x, ((n // 2, n // 2), (0, 0)), mode="edge")
    kernel = np.ones(n) / n
    return np.stack([np.convolve(padded[:, i], kernel, mode="valid") for i in range(2)], 1)


# -- 2. reaches: Fitts' law and the reaction time --------------------------------------
SETTLED = 0.5  # [s] a trip's endpoint: the median of where it is over its last 0.5 s


def _shown_widths(e: dict, preset: str) -> bool:
    """Whether the human uses a target's width (``goal_width`` needs its iterative
    corrections, ``goal_approach``): then each width is a block of its own, the width
    shown; a human that aims at the station, a point, is scored on every width from
    the same trips."""
    from teleop_gym.operators.human import HumanOperator

    options = dict(_config(e, preset, {})["operator"]["human"])
    return HumanOperator(options.pop("preset", None), **options).options["goal_approach"] > 0


def _reach_trips(e: dict, preset: str, shown: dict) -> tuple[list, str, float]:
    """The trips of one run of the goal mode (``shown``: human options over the run's),
    each with its time, signed position along the way, and endpoint; the run's end
    reason and the contour's radius [m]."""
    r = e["reaches"]
    human = {"goals": int(r["stations"]), "goal_dwell": list(r["goal_dwell"]), **shown}
    sim = _simulation(e, preset, human, e["seed"], r.get("contour"))
    contour = sim.task.vector
    center, radius = contour[0:2], float(contour[2])
    result = sim.run(r["seconds"])
    op = sim.operator
    events = getattr(op, "events", getattr(getattr(op, "inner", None), "events", []))
    goals = [(t, int(kind.split()[1])) for t, kind in events if kind.startswith("goal ")]
    xm, t = result.pair("xm"), result.t
    angle = np.arctan2(xm[:, 1] - center[1], xm[:, 0] - center[0])
    holder = op if hasattr(op, "station_phase") else op.inner
    trips = []
    for i, (start, goal) in enumerate(goals):
        stop = goals[i + 1][0] if i + 1 < len(goals) else t[-1]
        inside = (t >= start) & (t < stop)
        if inside.sum() < 10:
            continue
        # the way it went: the station's turn nearest to where the trip ends (the
        # opposite station may be reached either way round)
        turned = np.unwrap(angle[inside])
        there = holder.station_phase(goal)
        there += 2 * math.pi * round((turned[-1] - there) / (2 * math.pi))
        sense = math.copysign(1.0, there - turned[0])  # it moves toward the station
        s = radius * (turned - there) * sense  # negative before it, 0 on it
        trip_t = t[inside] - start
        trips.append(
            {
                "t": trip_t,
                "s": s,
                "endpoint": float(np.median(s[trip_t >= trip_t[-1] - SETTLED])),
                "distance": radius * abs(there - turned[0]),
            }
        )
    return trips, result.reason, radius


def reaches(e: dict, preset: str) -> dict:
    r = e["reaches"]
    shown = _shown_widths(e, preset)
    if shown:  # a block of trips for each width, the width shown
        runs = [_reach_trips(e, preset, {"goal_width": w}) for w in r["widths"]]
    else:  # one run, scored on every width
        runs = [_reach_trips(e, preset, {})] * len(r["widths"])
    every = [trip for trips, _, _ in (runs if shown else runs[:1]) for trip in trips]
    reasons = sorted({reason for _, reason, _ in runs})
    spacing = 2 * math.pi * runs[0][2] / r["stations"]
    for trip in every:  # the onset of the movement toward the station, within 1 s
        early = trip["t"] <= 1.0
        trip["onset"] = analysis.onset(trip["t"][early], trip["s"][early], 0.0)
    reaction = np.array([trip["onset"] for trip in every if np.isfinite(trip["onset"])])
    conditions = []
    dwell = int(round(r["dwell"] * RATE))
    for width, (trips, _, _) in zip(r["widths"], runs, strict=True):
        for k in range(1, r["stations"] // 2 + 1):
            mine = [trip for trip in trips if abs(trip["distance"] / spacing - k) < 0.25]
            times, ends, moved, from_onset = [], [], [], []
            for trip in mine:
                end = _first_kept_entry(trip["s"], width / 2, dwell)
                if end is None:
                    continue
                times.append(trip["t"][end])
                ends.append(trip["endpoint"])
                moved.append(trip["distance"] + trip["endpoint"])
                if np.isfinite(trip["onset"]) and trip["t"][end] > trip["onset"]:
                    from_onset.append(trip["t"][end] - trip["onset"])
            if len(times) < 3:
                continue
            conditions.append(
                {
                    "width_m": width,
                    "distance_m": k * spacing,
                    "trips": len(times),
                    "missed": len(mine) - len(times),
                    "mt_s": float(np.mean(times)),
                    # timed from the movement's onset (the reaction left out), as a
                    # serial ISO 9241-9 task times it: NaN where no trip has an onset
                    "mt_onset_s": float(np.mean(from_onset)) if from_onset else float("nan"),
                    "effective_width_m": analysis.effective_width(ends),
                    "effective_distance_m": float(np.mean(moved)),
                }
            )
    out = {
        "trips": len(every),
        "widths_shown": shown,
        "conditions": conditions,
        "reason": reasons[0] if len(reasons) == 1 else ", ".join(reasons),
    }
    if reaction.size:
        out["reaction_time_s"] = float(np.median(reaction))
        out["reaction_time_iqr_s"] = np.percentile(reaction, [25, 75]).tolist()
    if len(conditions) >= 3:
        fit = analysis.fitts(
            [c["effective_distance_m"] for c in conditions],
            [c["effective_width_m"] for c in conditions],
            [c["mt_s"] for c in conditions],
        )
        out.update(fit)
        nominal = analysis.fitts(
            [c["distance_m"] for c in conditions],
            [c["width_m"] for c in conditions],
            [c["mt_s"] for c in conditions],
        )
        out["nominal_r2"] = nominal["r2"]
        out["nominal_b_s_per_bit"] = nominal["b_s_per_bit"]
        timed = [c for c in conditions if np.isfinite(c["mt_onset_s"])]
        if len(timed) >= 3:  # the same fit with the movement timed from its onset
            onset = analysis.fitts(
                [c["effective_distance_m"] for c in timed],
                [c["effective_width_m"] for c in timed],
                [c["mt_onset_s"] for c in timed],
            )
            keys = ("a_s", "b_s_per_bit", "r2", "throughput_bits_s")
            out["from_onset"] = {k: onset[k] for k in keys}
    return out


def _first_kept_entry(s: np.ndarray, half: float, dwell: int) -> int | None:
    """The first index from which ``|s| <= half`` holds for ``dwell`` samples."""
    inside = np.abs(s) <= half
    run = 0
    for i, flag in enumerate(inside):
        run = run + 1 if flag else 0
        if run >= dwell:
            return i - dwell + 1
    return None


# -- 3. tracking: the crossover model --------------------------------------------------
def tracking(e: dict, preset: str) -> dict:
    c = e["tracking"]
    sim = _simulation(e, preset, HOLD, e["seed"])
    period = float(c["period"])
    frequencies = np.array(c["harmonics"], dtype=float) / period
    amplitudes = np.array(
        [c["amplitude"] * (1.0 if f <= c["corner_hz"] else c["high_ratio"]) for f in frequencies]
    )
    phases = np.random.default_rng(c["phase_seed"]).uniform(0, 2 * math.pi, len(frequencies))
    op = sim.operator
    holder = op if hasattr(op, "show_contour") else op.inner
    shown = np.array(sim.task.vector, dtype=float)  # the display's contour, not the task's
    base = float(shown[2])  # a circle's: both half-axes

    def move():  # the displayed target: the contour's radius from now on, seen late
        shown[2:4] = base + float(
            analysis.sum_of_sines([sim.t], frequencies, amplitudes, phases)[0]
        )
        holder.show_contour(shown, sim.t)

    move()
    result = sim.run(c["run_in"] + period * c["periods"], each_period=move)
    if result.reason != "ok":
        return {"reason": result.reason}
    keep = result.t >= c["run_in"] - 1e-9
    keep &= np.arange(result.t.size) < np.argmax(keep) + int(round(period * c["periods"] * RATE))
    t = result.t[keep]
    center = sim.task.vector[0:2]
    xs = result.pair("xs")[keep]
    output = np.hypot(xs[:, 0] - center[0], xs[:, 1] - center[1]) - base
    target = analysis.sum_of_sines(t, frequencies, amplitudes, phases)
    error = target - output
    loop = analysis.describing_function(t, error, output, frequencies)
    figures = analysis.crossover(frequencies, loop)
    figures["frequencies_hz"] = frequencies.tolist()
    figures["error_rms_mm"] = 1e3 * float(np.sqrt(np.mean(error**2)))
    figures["target_rms_mm"] = 1e3 * float(np.sqrt(np.mean(target**2)))
    figures["reason"] = "ok"
    return figures


# -- 4. stiffness ----------------------------------------------------------------------
def stiffness(e: dict, preset: str) -> dict:
    from teleop_gym.model.arms import jacobian

    s = e["stiffness"]
    sim = _simulation(e, preset, HOLD, e["seed"])
    sim.run(s["settle"])
    moves, forces = [], []
    for k in range(8):
        trial = copy.deepcopy(sim)
        before = trial.run(trial.dt)  # one tick unperturbed: the force before
        angle = math.pi * k / 4
        dx = s["displacement"] * np.array([math.cos(angle), math.sin(angle)])
        q = trial.y[0:2]
        trial.y[0:2] = q + np.linalg.solve(jacobian(trial._arm_vectors[0], q), dx)
        after = trial.run(trial.dt)
        moves.append(after.pair("xm")[-1] - before.pair("xm")[-1])
        forces.append(after.pair("FH")[-1] - before.pair("FH")[-1])
    return analysis.stiffness(np.array(moves), np.array(forces))


# -- the reproduction ------------------------------------------------------------------
EXPERIMENTS = {"hold": hold, "reaches": reaches, "tracking": tracking, "stiffness": stiffness}
# the figures judged on a published range: (metrics path, name in ``published``)
JUDGED = (
    (("hold", "hold", "peak_hz"), "tremor_peak_hz"),
    (("hold", "hold", "tremor_rms_um"), "tremor_rms_hold_um"),
    (("hold", "moving", "tremor_rms_um"), "tremor_rms_moving_um"),
    (("reaches", "throughput_bits_s"), "throughput_bits_s"),
    (("reaches", "r2"), "fitts_r2"),
    (("reaches", "nominal_r2"), "fitts_nominal_r2"),
    (("reaches", "reaction_time_s"), "reaction_time_s"),
    (("tracking", "crossover_rad_s"), "crossover_rad_s"),
    (("tracking", "phase_margin_deg"), "phase_margin_deg"),
    (("tracking", "tau_s"), "tau_s"),
    (("stiffness", "magnitude_N_m"), "stiffness_N_m"),
    (("stiffness", "ratio"), "stiffness_ratio"),
)


def _get(metrics: dict, path: tuple):
    value = metrics
    for key in path:
        if not isinstance(value, dict) or key not in value:
            return None
        value = value[key]
    return value


def judged(metrics: dict, published: dict) -> list[dict]:
    """Every judged figure of one preset beside its published range."""
    rows = []
    for path, name in JUDGED:
        value = _get(metrics, path)
        low, high = published[name]["range"]
        ok = value is not None and np.isfinite(value) and low <= value <= high
        rows.append(
            {
                "figure": name,
                "value": value,
                "range": [low, high],
                "in_range": bool(ok),
                "source": published[name]["source"],
            }
        )
    return rows


def _measured(e: dict, label: str, log) -> dict:
    """Every experiment on one preset or variant, its judged figures; the hold's
    spectrum under ``_spectrum`` (for the figures)."""
    metrics = {name: experiment(e, label) for name, experiment in EXPERIMENTS.items()}
    metrics["_spectrum"] = metrics["hold"].pop("_spectrum", None)
    metrics["judged"] = judged(metrics, e["published"])
    if log is not None:
        inside = sum(row["in_range"] for row in metrics["judged"])
        log(f"reproduce human: {label}: {inside}/{len(JUDGED)} figures in range")
    return metrics


def run_human(stem: str, spec: dict, target: Path, log=None) -> dict:
    """Every experiment for every preset; ``metrics.json`` and the figures in ``target``."""
    e = _check(spec, f"configs/paper/{stem}.yaml")
    started = time.perf_counter()
    presets = {}
    spectra = {}
    for preset in [*e["presets"], *(e.get("variants") or {})]:
        presets[preset] = _measured(e, preset, log)
        spectra[preset] = presets[preset].pop("_spectrum")
    drawn = drawn_variants(e)
    if drawn:  # each drawn human as a variant of its own, judged as the presets are
        e = {**e, "variants": {**(e.get("variants") or {}), **drawn}}
    humans = {}
    for label, variant in drawn.items():
        measured = _measured(e, label, log)
        humans[label] = {
            "population": variant["population"],
            "type": variant["type"],
            "human": variant["human"],
            "judged": measured["judged"],
            # reported beside the judged figures: the fit timed from each trip's onset
            "from_onset": measured["reaches"].get("from_onset"),
        }
    result = {
        "reason": "ok",
        "presets": presets,
        "published": e["published"],
        "wall_time_s": time.perf_counter() - started,
    }
    names = [name for _, name in JUDGED]
    if drawn:
        summary = draws_summary(humans, names)
        for population, row in summary.items():  # the throughput timed from the onset
            row["from_onset_throughput_bits_s"] = onset_summary(
                humans, population, e["published"]["throughput_bits_s"]["range"]
            )
        result["draws"] = {"humans": humans, "summary": summary}
    write_json(target / "metrics.json", result)
    write_atomic(target / "table.md", markdown_table(result))
    if drawn:
        write_atomic(target / "draws.md", draws_table(result, names))
    from teleop_gym.papers.files import figures_possible

    if figures_possible():
        from teleop_gym.papers.figures import human_figures

        human_figures(result, spectra, target)
    return result


def markdown_table(result: dict) -> str:
    """The "model against published" table of docs/human.md: a row per judged figure,
    a column per preset (a value outside its published range marked "out")."""
    presets = list(result["presets"])
    first = result["presets"][presets[0]]["judged"]
    lines = [
        "| figure | published | " + " | ".join(presets) + " |",
        "|---" * (len(presets) + 2) + "|",
    ]
    for i, row in enumerate(first):
        low, high = row["range"]
        cells = []
        for preset in presets:
            judged_row = result["presets"][preset]["judged"][i]
            value = judged_row["value"]
            text = "n/a" if value is None or not np.isfinite(value) else f"{value:.3g}"
            cells.append(text if judged_row["in_range"] else f"{text} (out)")
        lines.append(f"| {row['figure']} | {low:g}-{high:g} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"
