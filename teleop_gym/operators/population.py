"""Human populations: a scripted human drawn per episode (docs/operators.md, "Population").

A population file (configs/populations/<file>.yaml) holds named populations; each has
``types`` that behave differently (a signaller, a steerer, one that pulses, ...), each
with a ``weight``, fixed ``human`` options and ``ranges`` of options drawn uniformly
per episode; the population's own ``human`` and ``ranges`` apply to every type, a
type's replace them; a population's ``reaction_floor`` [s] makes each human's
``goal_reaction`` its own drawn ``delay``, at least the floor. :func:`draw_human` turns
one episode's draws into the options of :class:`teleop_gym.operators.human.HumanOperator`.

Each version of the populations is a file of its own (:data:`POPULATION_FILES`): an id
draws from one version (``operator.population_version``), so a new version of the file
is a new version of the ids that draw from it and the old ids keep their humans.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from teleop_gym.core.config import ConfigError

# configs/populations/<file>.yaml by version: the goals human's populations
# (1: AssistedGoal-v2's; 2: AssistedGoal-v3's, aligned with people, docs/human.md)
POPULATION_FILES = {1: "goals", 2: "goals-v2"}
POPULATION_FILE = POPULATION_FILES[1]
TYPE_KEYS = {"description", "weight", "human", "ranges"}
POPULATION_KEYS = {"description", "human", "ranges", "types", "reaction_floor"}


@dataclass(frozen=True)
class HumanType:
    """One type of a population: its weight, fixed options and drawn ranges."""

    name: str
    description: str
    weight: float
    human: dict
    ranges: dict  # option -> (low, high)


@dataclass(frozen=True)
class Population:
    """A named population of a file: its types, in the file's order."""

    name: str
    file: str
    version: int
    description: str
    types: tuple[HumanType, ...]
    reaction_floor: float | None = None  # [s] goal_reaction = max(delay, floor); None: off

    @property
    def weights(self) -> np.ndarray:
        w = np.array([t.weight for t in self.types], dtype=np.float64)
        return w / w.sum()


def population_file(version) -> str:
    """The file of population ``version``; ConfigError naming the known versions."""
    if isinstance(version, bool) or version not in POPULATION_FILES:
        raise ConfigError(
            f"operator.population_version = {version!r}: expected one of {sorted(POPULATION_FILES)}"
        )
    return POPULATION_FILES[version]


def _check_ranges(where: str, ranges, known: set) -> dict:
    if not isinstance(ranges, dict):
        raise ConfigError(f"{where}.ranges: expected a mapping of option: [low, high]")
    out = {}
    for key, value in ranges.items():
        if key not in known:
            raise ConfigError(f"{where}.ranges.{key}: not a human option; known: {sorted(known)}")
        ok = (
            isinstance(value, list)
            and len(value) == 2
            and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)
            and value[0] <= value[1]
        )
        if not ok:
            raise ConfigError(
                f"{where}.ranges.{key} = {value!r}: expected [low, high], low <= high"
            )
        out[key] = (float(value[0]), float(value[1]))
    return out


def _check_fixed(where: str, human, known: set) -> dict:
    if not isinstance(human, dict):
        raise ConfigError(f"{where}.human: expected a mapping of human options")
    unknown = sorted(set(human) - known)
    if unknown:
        raise ConfigError(f"{where}.human: unknown option(s) {unknown}; known: {sorted(known)}")
    return dict(human)


@lru_cache(maxsize=4)
def _population_file(file: str) -> dict:
    """configs/populations/<file>.yaml, read once a process."""
    from teleop_gym.core.config import load_yaml
    from teleop_gym.core.resources import config_dir

    return load_yaml(config_dir() / "populations" / f"{file}.yaml")


@lru_cache(maxsize=8)
def load_population(name: str, file: str = POPULATION_FILE) -> Population:
    """Population ``name`` of configs/populations/<file>.yaml; ConfigError naming the
    known ones where there is none."""
    from teleop_gym.operators.human import HUMAN_DEFAULTS

    data = _population_file(file)
    populations = data.get("populations") or {}
    if name not in populations:
        raise ConfigError(
            f"operator.population = {name!r}: no such population in populations/{file}.yaml; "
            f"known: {sorted(populations)}"
        )
    known = set(HUMAN_DEFAULTS)
    where = f"populations/{file}.yaml: {name}"
    spec = populations[name]
    unknown = sorted(set(spec) - POPULATION_KEYS)
    if unknown:
        raise ConfigError(f"{where}: unknown key(s) {unknown}; allowed: {sorted(POPULATION_KEYS)}")
    base_fixed = _check_fixed(where, spec.get("human") or {}, known)
    base_ranges = _check_ranges(where, spec.get("ranges") or {}, known)
    types = []
    for type_name, t in (spec.get("types") or {}).items():
        at = f"{where}.types.{type_name}"
        unknown = sorted(set(t) - TYPE_KEYS)
        if unknown:
            raise ConfigError(f"{at}: unknown key(s) {unknown}; allowed: {sorted(TYPE_KEYS)}")
        weight = t.get("weight", 1)
        if not isinstance(weight, (int, float)) or weight <= 0:
            raise ConfigError(f"{at}.weight = {weight!r}: expected a number > 0")
        fixed = {**base_fixed, **_check_fixed(at, t.get("human") or {}, known)}
        ranges = {**base_ranges, **_check_ranges(at, t.get("ranges") or {}, known)}
        for key in fixed.keys() & ranges.keys():  # a type's fixed value beats a range
            if key in (t.get("human") or {}):
                del ranges[key]
            else:
                del fixed[key]
        types.append(
            HumanType(type_name, str(t.get("description", "")), float(weight), fixed, ranges)
        )
    if not types:
        raise ConfigError(f"{where}: no types")
    floor = spec.get("reaction_floor")
    if floor is not None and (
        not isinstance(floor, (int, float)) or isinstance(floor, bool) or not 0 <= floor <= 1
    ):
        raise ConfigError(f"{where}.reaction_floor = {floor!r}: expected a number in [0, 1] [s]")
    return Population(
        name,
        file,
        int(data.get("version", 1)),
        str(spec.get("description", "")),
        tuple(types),
        None if floor is None else float(floor),
    )


def draw_human(population: Population, rng: np.random.Generator) -> tuple[str, dict]:
    """One episode's human: (its type's name, its options): a type by weight, then each
    range in the type's order of keys, uniformly (one draw each); with the population's
    ``reaction_floor``, ``goal_reaction`` is the drawn ``delay``, at least the floor (no
    draw of its own, so a floor leaves the other draws as they were)."""
    index = int(rng.choice(len(population.types), p=population.weights))
    kind = population.types[index]
    options = dict(kind.human)
    for key, (low, high) in kind.ranges.items():
        options[key] = float(rng.uniform(low, high))
    if population.reaction_floor is not None:
        options["goal_reaction"] = floored_reaction(options, population.reaction_floor)
    return kind.name, options


def floored_reaction(options: dict, floor: float) -> float:
    """A human's reaction time to a new goal [s]: its ``delay`` (the human's default
    where ``options`` has none), at least ``floor``."""
    from teleop_gym.operators.human import HUMAN_DEFAULTS

    return max(float(options.get("delay", HUMAN_DEFAULTS["delay"])), float(floor))


def population_names(file: str = POPULATION_FILE) -> list[str]:
    """The populations of configs/populations/<file>.yaml."""
    return sorted(_population_file(file).get("populations") or {})
