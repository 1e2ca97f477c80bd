"""Humans drawn from a population through the human-factors experiments
(``experiments.draws`` of a ``reproduce human`` config: configs/paper/human-population.yaml,
docs/reports/2026-12-24-population-vs-people.md).

Each draw keeps its population's physiology (:data:`DRAWN_OPTIONS`; the goals and
release options are the experiments' own), takes a reaction time of its own delay (at
least ``reaction_floor``) and the draw's ``human`` options over it, and is measured as
a variant of the default preset; the figures are summarised per population.
"""

from __future__ import annotations

import numpy as np

from teleop_gym.core.config import ConfigError
from teleop_gym.operators.population import (
    draw_human,
    floored_reaction,
    load_population,
    population_file,
    population_names,
)

# the physiology a draw keeps (version 2 of the populations also draws the arm's
# ellipse and sets the reaction time: kept where drawn)
DRAWN_OPTIONS = (
    "delay",
    "lag",
    "stiffness",
    "damping",
    "max_force",
    "tremor",
    "motor_noise",
    "stiffness_ratio",
    "stiffness_angle",
    "goal_reaction",
)
DRAW_KEYS = {"population", "count", "seed", "human", "reaction_floor", "version"}


def check_draws(draws, path: str) -> None:
    """ConfigError where ``experiments.draws`` is not a list of draws (:data:`DRAW_KEYS`)."""
    if not isinstance(draws, list):
        raise ConfigError(f"{path}: experiments.draws = {draws!r}: expected a list")
    for i, draw in enumerate(draws):
        at = f"{path}: experiments.draws[{i}]"
        if not isinstance(draw, dict) or not {"population", "count", "seed"} <= set(draw):
            raise ConfigError(
                f"{at}: expected {{population, count, seed[, human, reaction_floor, version]}}"
            )
        unknown = sorted(set(draw) - DRAW_KEYS)
        if unknown:
            raise ConfigError(f"{at}: unknown key(s) {unknown}; allowed: {sorted(DRAW_KEYS)}")
        try:
            file = population_file(draw.get("version", 1))
        except ConfigError as error:
            raise ConfigError(f"{at}.version: {error}") from None
        if draw["population"] not in population_names(file):
            raise ConfigError(
                f"{at}.population = {draw['population']!r}; known: {population_names(file)}"
            )
        count = draw["count"]
        if not (isinstance(count, int) and not isinstance(count, bool) and count >= 1):
            raise ConfigError(f"{at}.count = {count!r}: expected a whole number >= 1")
        if not (isinstance(draw["seed"], int) and not isinstance(draw["seed"], bool)):
            raise ConfigError(f"{at}.seed = {draw['seed']!r}: expected a whole number")
        if not isinstance(draw.get("human", {}), dict):
            raise ConfigError(f"{at}.human = {draw['human']!r}: expected a mapping")
        floor = draw.get("reaction_floor", 0.0)
        if not (isinstance(floor, (int, float)) and not isinstance(floor, bool) and floor >= 0):
            raise ConfigError(f"{at}.reaction_floor = {floor!r}: expected a number >= 0 [s]")


def drawn_variants(e: dict) -> dict[str, dict]:
    """The humans of ``experiments.draws`` as variants, ``"<population> <i>"``: each
    ``{preset: default, human, population, type}``, its population's draw (of the
    populations' ``version``, 1 unless given) of :data:`DRAWN_OPTIONS`, with
    ``goal_reaction`` its own delay (at least the draw's ``reaction_floor``, if given)
    and the draw's ``human`` options over them."""
    out = {}
    for draw in e.get("draws") or []:
        population = load_population(draw["population"], population_file(draw.get("version", 1)))
        rng = np.random.default_rng(draw["seed"])
        for i in range(draw["count"]):
            kind, options = draw_human(population, rng)
            human = {k: options[k] for k in DRAWN_OPTIONS if k in options}
            if "reaction_floor" in draw:
                human["goal_reaction"] = floored_reaction(human, draw["reaction_floor"])
            human.update(draw.get("human") or {})
            out[f"{draw['population']} {i}"] = {
                "preset": "default",
                "human": human,
                "population": draw["population"],
                "type": kind,
            }
    return out


def _spread(values: np.ndarray) -> dict:
    """The median, minimum and maximum of ``values``' finite entries (None without any)."""
    finite = values[np.isfinite(values)]
    if not finite.size:
        return {"median": None, "min": None, "max": None}
    return {
        "median": float(np.median(finite)),
        "min": float(finite.min()),
        "max": float(finite.max()),
    }


def draws_summary(humans: dict, names: list[str]) -> dict:
    """Per population: how many drawn humans have each judged figure (``names``, in the
    order of each human's ``judged`` rows) in range, its median, minimum and maximum,
    and how many have every figure in range."""
    out = {}
    for population in dict.fromkeys(h["population"] for h in humans.values()):
        mine = [h for h in humans.values() if h["population"] == population]
        figures = {}
        for i, name in enumerate(names):
            values = np.array([h["judged"][i]["value"] for h in mine], dtype=float)
            figures[name] = {
                "in_range": int(sum(h["judged"][i]["in_range"] for h in mine)),
                **_spread(values),
            }
        every = sum(all(row["in_range"] for row in h["judged"]) for h in mine)
        out[population] = {"humans": len(mine), "all_in_range": int(every), "figures": figures}
    return out


def onset_summary(humans: dict, population: str, published) -> dict:
    """The throughput timed from each trip's onset (``from_onset``) of one population's
    drawn humans: how many are within, above and below ``published`` (low, high), and
    its median, minimum and maximum (None where no human has the fit)."""
    low, high = published
    values = np.array(
        [
            h["from_onset"]["throughput_bits_s"]
            for h in humans.values()
            if h["population"] == population and h.get("from_onset")
        ],
        dtype=float,
    )
    values = values[np.isfinite(values)]
    return {
        "humans": int(values.size),
        "in_range": int(np.sum((values >= low) & (values <= high))),
        "above": int(np.sum(values > high)),
        "below": int(np.sum(values < low)),
        **_spread(values),
    }


def draws_table(result: dict, names: list[str]) -> str:
    """The drawn humans per population: a row per judged figure, its published range,
    and for each population the humans in range and the median (min-max)."""
    summary = result["draws"]["summary"]
    populations = list(summary)
    head = " | ".join(f"{p}: in range | {p}: median (min-max)" for p in populations)
    lines = [f"| figure | published | {head} |", "|---" * (2 * len(populations) + 2) + "|"]
    for figure in names:
        low, high = result["published"][figure]["range"]
        cells = []
        for p in populations:
            row, count = summary[p]["figures"][figure], summary[p]["humans"]
            spread = (
                "n/a"
                if row["median"] is None
                else f"{row['median']:.3g} ({row['min']:.3g}-{row['max']:.3g})"
            )
            cells += [f"{row['in_range']}/{count}", spread]
        lines.append(f"| {figure} | {low:g}-{high:g} | " + " | ".join(cells) + " |")
    every = ", ".join(
        f"{p} {summary[p]['all_in_range']}/{summary[p]['humans']}" for p in populations
    )
    return "\n".join(lines) + f"\n\nEvery figure in range: {every}.\n"
