"""Benchmark suites: YAML files of scored episodes (docs/benchmarks.md).

A suite (``configs/bench/NAME.yaml`` or a path) is a list of *groups*; a group is
either a grid of environment episodes (an env id, a base config, a driving policy,
and up to four axes: ``controller``, ``assist``, ``operator``, ``world``, times the
seeds) or the paper reproductions (``kind: reproduction``). :func:`load_suite`
validates a file (an unknown key or a bad value is an error naming it) and
:func:`episodes` expands it into :class:`Episode` specs, in a fixed order: the order
of the rows in ``results.jsonl``.
"""

from __future__ import annotations

import copy
import itertools
from dataclasses import dataclass, field
from pathlib import Path

from teleop_gym.core.config import ConfigError, load_yaml
from teleop_gym.core.resources import config_dir

SUITE_VERSION = 1
SUITE_KEYS = ("version", "description", "groups")
GROUP_KEYS = ("name", "kind", "env", "config", "policy", "seeds", "axes", "labels", "runs")
AXES = ("controller", "assist", "operator", "world")  # every row names all four
VALUE_KEYS = ("config", "policy")
KINDS = ("episodes", "reproduction")


@dataclass(frozen=True)
class Episode:
    """One row of a suite: where it runs and what it is called."""

    suite: str
    group: str
    kind: str
    env_id: str
    labels: dict  # controller, assist, operator, world -> label
    seed: int
    config: dict = field(default_factory=dict)
    policy: str = "zero"
    run: str = ""  # a reproduction's name
    source: str = ""  # the policy as resolved where the suite was read (a model's path)

    @property
    def key(self) -> tuple:
        return (self.group, self.env_id, *(self.labels[a] for a in AXES), self.seed)


def suite_names() -> list[str]:
    return sorted(p.stem for p in (config_dir() / "bench").glob("*.yaml") if p.stem != "score")


def suite_path(name_or_path: str | Path) -> Path:
    path = Path(name_or_path)
    if path.suffix in (".yaml", ".yml"):
        if not path.is_file():
            raise ConfigError(f"suite file {str(path)!r} does not exist")
        return path
    path = config_dir() / "bench" / f"{name_or_path}.yaml"
    if name_or_path == "score" or not path.is_file():
        raise ConfigError(f"unknown suite {str(name_or_path)!r}; known: {suite_names()}")
    return path


def _unknown(where: str, data: dict, allowed) -> None:
    if not isinstance(data, dict):
        raise ConfigError(f"{where}: expected a mapping, got {data!r}")
    unknown = sorted(set(data) - set(allowed))
    if unknown:
        raise ConfigError(f"{where}: unknown key(s) {unknown}; allowed: {list(allowed)}")


def _deep_update(base: dict, override: dict) -> dict:
    out = copy.deepcopy(base)
    for key, value in override.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _deep_update(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def _seeds(where: str, value) -> list[int]:
    if isinstance(value, bool) or not isinstance(value, (int, list)):
        raise ConfigError(f"{where}.seeds = {value!r}: expected a count >= 1 or a list of seeds")
    seeds = list(range(value)) if isinstance(value, int) else value
    if not seeds or not all(isinstance(s, int) and not isinstance(s, bool) for s in seeds):
        raise ConfigError(f"{where}.seeds = {value!r}: expected a count >= 1 or whole numbers")
    if any(s < 0 for s in seeds) or len(set(seeds)) != len(seeds):
        raise ConfigError(f"{where}.seeds = {value!r}: seeds must be distinct and >= 0")
    return seeds


def _shorthand(axis: str, label: str, assist_env: bool) -> dict:
    """A bare label of an axis: what it sets."""
    if axis == "controller":
        return {"config": {"controller": label}}
    if axis == "world":
        return {"config": {"world": {"type": label}}}
    if axis == "operator":
        if assist_env:  # the scripted human holds the master
            return {"config": {"human_presets": [label]}}
        return {"policy": f"human:{label}"}  # it drives the operator id
    raise ConfigError(f"axis {axis!r}: give each value as a mapping (config, policy)")


def _axis_values(where: str, axis: str, values, assist_env: bool) -> dict:
    if isinstance(values, list):
        if not values or not all(isinstance(v, str) for v in values):
            raise ConfigError(f"{where}: expected a list of labels or a mapping label -> value")
        return {v: _shorthand(axis, v, assist_env) for v in values}
    if not isinstance(values, dict) or not values:
        raise ConfigError(f"{where}: expected a list of labels or a mapping label -> value")
    out = {}
    for label, value in values.items():
        if not isinstance(label, (str, int)) or isinstance(label, bool):
            raise ConfigError(
                f"{where}: label {label!r} is not a name (YAML reads off, on, yes, no as "
                "booleans: quote them)"
            )
        if value is None or isinstance(value, str):  # a bare label in mapping form
            out[str(label)] = _shorthand(axis, value or str(label), assist_env)
            continue
        _unknown(f"{where}.{label}", value, VALUE_KEYS)
        out[str(label)] = value
    return out


def _check_policy(where: str, spec) -> None:
    if not isinstance(spec, str) or not spec:
        raise ConfigError(f"{where}.policy = {spec!r}: expected a policy name or a model path")


def _is_assist_env(env_id: str) -> bool:
    import teleop_gym

    entry = {**teleop_gym.ENVIRONMENTS, **teleop_gym.LEGACY_ENVIRONMENTS}[env_id][0]
    return "Assist" in entry.split(":")[1]


def load_suite(name_or_path: str | Path) -> tuple[str, dict]:
    """(name, validated suite) from a suite name or YAML path; a bad suite's error
    names its file."""
    path = suite_path(name_or_path)
    data = load_yaml(path)
    try:
        return _validated_suite(path.stem, data)
    except ConfigError as error:
        raise ConfigError(f"{path}: {error}") from None


def _validated_suite(name: str, data: dict) -> tuple[str, dict]:
    import teleop_gym

    _unknown(f"suite {name}", data, SUITE_KEYS)
    if data.get("version", SUITE_VERSION) != SUITE_VERSION:
        raise ConfigError(f"suite {name}: version = {data['version']!r}; expected {SUITE_VERSION}")
    groups = data.get("groups")
    if not isinstance(groups, list) or not groups:
        raise ConfigError(f"suite {name}: groups = {groups!r}: expected a non-empty list")
    names = set()
    for i, group in enumerate(groups):
        where = f"suite {name}: groups[{i}]"
        _unknown(where, group, GROUP_KEYS)
        label = group.get("name")
        if not isinstance(label, str) or not label or label in names:
            raise ConfigError(f"{where}.name = {label!r}: expected a distinct, non-empty name")
        names.add(label)
        where = f"suite {name}: group {label}"
        kind = group.get("kind", "episodes")
        if kind not in KINDS:
            raise ConfigError(f"{where}.kind = {kind!r}; allowed: {list(KINDS)}")
        if kind == "reproduction":
            from teleop_gym.papers.reproduce import reproduction_names

            runs = group.get("runs")
            known = reproduction_names()
            from teleop_gym.papers.reproduce import load_reproduction

            known = [n for n in known if load_reproduction(n)[1]["kind"] == "teleoperator"]
            if not isinstance(runs, list) or not runs or not set(runs) <= set(known):
                raise ConfigError(
                    f"{where}.runs = {runs!r}: expected a list of the teleoperator "
                    f"reproductions {known}"
                )
            continue
        env_id = group.get("env")
        if env_id not in teleop_gym.ENV_IDS + teleop_gym.LEGACY_ENV_IDS:
            raise ConfigError(f"{where}.env = {env_id!r}; allowed: {list(teleop_gym.ENV_IDS)}")
        if not isinstance(group.get("config", {}), dict):
            raise ConfigError(f"{where}.config = {group['config']!r}: expected a mapping")
        _check_policy(where, group.get("policy", "zero"))
        _seeds(where, group.get("seeds", 5))
        axes = group.get("axes", {})
        _unknown(f"{where}.axes", axes, AXES)
        assist_env = _is_assist_env(env_id)
        for axis, values in axes.items():
            checked = _axis_values(f"{where}.axes.{axis}", axis, values, assist_env)
            for lab, value in checked.items():
                if "policy" in value:
                    _check_policy(f"{where}.axes.{axis}.{lab}", value["policy"])
                if not isinstance(value.get("config", {}), dict):
                    raise ConfigError(f"{where}.axes.{axis}.{lab}.config: expected a mapping")
        labels = group.get("labels", {})
        _unknown(f"{where}.labels", labels, AXES)
        for axis, value in labels.items():
            if axis in axes or not isinstance(value, str):
                raise ConfigError(
                    f"{where}.labels.{axis} = {value!r}: a label (str) of an axis not in axes"
                )
    return name, data


def _default_labels(config: dict, policy: str, assist_env: bool) -> dict:
    world = config.get("world", {}).get("type", "free")
    presets = config.get("human_presets")
    operator = presets[0] if assist_env and presets and len(presets) == 1 else "agent"
    if not assist_env and policy.startswith("human:"):
        operator = policy.split(":", 1)[1]
    return {
        "controller": config.get("controller", "mif"),
        "assist": policy if assist_env else "-",
        "operator": operator if not (assist_env and not presets) else "presets",
        "world": world,
    }


def reproduction_labels(run: str) -> dict:
    """A reproduction's row labels: its controller, assist (the field on or off),
    operator (the paper's force) and world, from its resolved config."""
    from teleop_gym.papers.reproduce import load_reproduction
    from teleop_gym.simulation.build import resolve_config

    config = resolve_config(load_reproduction(run)[1]["simulation"])
    gamma = config["velocity_field"]["gamma"]
    return {
        "controller": config["controller"],
        "assist": "field" if gamma > 0 else "off",
        "operator": "paper",
        "world": config["world"]["type"],
    }


def episodes(name: str, suite: dict) -> list[Episode]:
    """Every episode of a validated suite, in the order of its rows."""
    out: list[Episode] = []
    for group in suite["groups"]:
        label = group["name"]
        if group.get("kind", "episodes") == "reproduction":
            for run in group["runs"]:
                labels = reproduction_labels(run)
                out.append(Episode(name, label, "reproduction", f"paper:{run}", labels, 0, run=run))
            continue
        env_id = group["env"]
        assist_env = _is_assist_env(env_id)
        where = f"suite {name}: group {label}.axes"
        axes = {
            a: _axis_values(f"{where}.{a}", a, v, assist_env)
            for a, v in group.get("axes", {}).items()
        }
        order = [a for a in AXES if a in axes]
        for combo in itertools.product(*(axes[a].items() for a in order)):
            config, policy = dict(group.get("config", {})), group.get("policy", "zero")
            for _axis, (_lab, value) in zip(order, combo, strict=True):
                config = _deep_update(config, value.get("config", {}))
                policy = value.get("policy", policy)
            labels = _default_labels(config, policy, assist_env)
            labels.update(group.get("labels", {}))
            labels.update({a: lab for a, (lab, _v) in zip(order, combo, strict=True)})
            for seed in _seeds(label, group.get("seeds", 5)):
                out.append(Episode(name, label, "episodes", env_id, labels, seed, config, policy))
    keys = [e.key for e in out]
    if len(set(keys)) != len(keys):
        raise ConfigError(f"suite {name}: two episodes share a group, env, labels and seed")
    return out
