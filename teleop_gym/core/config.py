"""Configuration: defaults, deep merge, YAML loading, validation with clear errors.

A configuration is a nested dict.  User values are deep-merged over a defaults
dict; every key must exist in the defaults (an unknown key fails with the keys
allowed there) and keep the default's type (an int is accepted for a float, a
list of numbers for a list of numbers; a default of ``None`` accepts a number,
a list or ``None``).
"""

from __future__ import annotations

import copy
import math
import os
from collections.abc import Mapping
from pathlib import Path


class ConfigError(ValueError):
    """A configuration value or key is not allowed; the message names it."""


def load_yaml(path: str | os.PathLike) -> dict:
    """A YAML mapping from ``path`` (an empty file is an empty mapping)."""
    import yaml  # lazily: gym.make of a YAML-free config needs no YAML parser

    path = Path(path)
    if path.is_dir():
        raise ConfigError(f"config file {str(path)!r} is a folder, not a YAML file")
    if not path.is_file():
        raise ConfigError(f"config file {str(path)!r} does not exist")
    try:
        with path.open(encoding="utf-8") as handle:
            data = yaml.load(handle, Loader=_unique_key_loader(yaml)) or {}
    except UnicodeDecodeError as error:
        raise ConfigError(f"config file {str(path)!r} is not UTF-8 text: {error}") from None
    except yaml.YAMLError as error:
        detail = " ".join(str(error).split())  # one line: PyYAML's marks span three
        raise ConfigError(f"config file {str(path)!r} is not valid YAML: {detail}") from None
    if not isinstance(data, Mapping):
        raise ConfigError(
            f"config file {str(path)!r} must hold a mapping, got {type(data).__name__}"
        )
    return dict(data)


def _unique_key_loader(yaml):
    """PyYAML's safe loader, refusing a key twice in one mapping (plain PyYAML keeps the
    last one silently, so a typo'd copy of a block would win unseen)."""

    class UniqueKeyLoader(yaml.SafeLoader):
        def construct_mapping(self, node, deep=False):
            seen = set()
            for key_node, _ in node.value:
                key = self.construct_object(key_node, deep=deep)
                if key in seen:
                    raise yaml.constructor.ConstructorError(
                        None, None, f"duplicate key {key!r}", key_node.start_mark
                    )
                seen.add(key)
            return super().construct_mapping(node, deep=deep)

    return UniqueKeyLoader


def load_json(path: str | os.PathLike, what: str = "JSON file") -> dict:
    """A JSON object from ``path``; a missing, damaged or foreign file is refused in one
    line that names it (``what``: what the file should be, for the message)."""
    import json

    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"{what} {str(path)!r} does not exist")
    try:
        data = json.loads(path.read_bytes().decode("utf-8"))
    except UnicodeDecodeError:
        raise ConfigError(f"{what} {str(path)!r} is not UTF-8 text (a binary file?)") from None
    except json.JSONDecodeError as error:
        raise ConfigError(f"{what} {str(path)!r} is not valid JSON: {error}") from None
    if not isinstance(data, Mapping):
        raise ConfigError(
            f"{what} {str(path)!r} must hold a JSON object, got a {type(data).__name__}"
        )
    return dict(data)


def _type_name(value) -> str:
    if isinstance(value, bool):
        return "bool"
    if isinstance(value, (int, float)):
        return "number"
    if isinstance(value, str):
        return "string"
    if isinstance(value, (list, tuple)):
        return "list"
    if isinstance(value, Mapping):
        return "mapping"
    if value is None:
        return "null"
    return type(value).__name__


# what a key whose default is null accepts besides null, by the key's last names
NULLABLE = {
    "contour.a": "number",  # [m] the half-axes default to the radius
    "contour.b": "number",
    "target_system.damping": "number",  # [N s/m] null: the controller's default
    "coupling.stiffness": "number",  # [N/m] null: the scene's
    "coupling.damping": "number",  # [N s/m]
    "reward.alive": "number",  # null: the sum of the cost terms' weights
    "center": "point",  # [m] a scene shape's centre; null: placed on the contour
    "operator.population": "string",  # a population's name; null: the presets (AssistedGoal)
}


# [low, high] of a number key (of each entry of a list of numbers), by its path below
# the root, "*" for any one name: past them the machine is useless (an hour's episode
# of ticks, or more) or the arithmetic overflows; each is far beyond what a study runs
# (docs/configuration.md, "Limits"). The parts check what is physical within them.
LIMITS = {
    "episode_length": (0.0, 3600.0),  # [s]
    "max_joint_speed": (0.0, 1e3),  # [rad/s]
    "target_system.mass": (0.0, 1e4),  # [kg]
    "target_system.damping": (0.0, 1e5),  # [N s/m]
    "target_system.stiffness": (0.0, 1e5),  # [N/m]
    "contour.center": (-10.0, 10.0),  # [m]
    "contour.radius": (0.0, 10.0),  # [m]
    "contour.a": (0.0, 10.0),
    "contour.b": (0.0, 10.0),
    "contour.exponent": (2.0, 40.0),  # the superellipse's (docs/model.md 3a)
    "contour.pace": (0.0, 10.0),  # [m/s]
    "contour.start_phase": (-100.0, 100.0),  # [rad]
    "velocity_field.gamma": (0.0, 1.0),
    "velocity_field.k_o": (0.0, 1e3),  # [m/s]
    "velocity_field.eps": (0.0, 1e3),  # [m^3]
    "velocity_field.mu": (0.0, 1e4),  # [1/m]
    "velocity_field.normal": (0.0, 1.0),
    "velocity_field.tangential": (0.0, 1.0),
    "world.stiffness": (0.0, 1e6),  # [N/m]
    "world.damping": (0.0, 1e4),  # [N s/m]
    "world.coupling.stiffness": (0.0, 1e6),
    "world.coupling.damping": (0.0, 1e4),
    "reward.*": (-1e6, 1e6),  # weights and scales: a return stays far from overflow
    "max_hand_force": (0.0, 1e3),  # [N]
    "max_correction_force": (0.0, 1e3),  # [N]
    "assist_rates.*": (0.0, 1e6),  # [1/s]
    "termination.*": (0.0, 1e6),  # [N], [m]
    "operator.*.max_force": (0.0, 1e3),  # [N]
    "operator.*.stiffness": (0.0, 1e5),  # [N/m]
    "operator.*.damping": (0.0, 1e4),  # [N s/m]
    "operator.pursuit.lookahead": (0.0, 100.0),  # [s]
    "operator.pursuit.delay": (0.0, 10.0),  # [s]
    "operator.pursuit.lag": (0.0, 10.0),  # [s]
    "operator.pursuit.tremor": (0.0, 100.0),  # [N]
    "operator.harmonic.omega": (0.0, 1e3),  # [rad/s]
    "operator.paper.omega": (0.0, 1e3),  # [rad/s]
}


def _bare(path: str) -> str:
    return path.split(".", 1)[1] if path.startswith(("config.", "preset.")) else path


_LIMIT_PATHS = [(key.split("."), bounds) for key, bounds in LIMITS.items()]


def limits_of(path: str) -> tuple[float, float] | None:
    """The [low, high] of a number key (:data:`LIMITS`), None where it has none."""
    names = _bare(path).split(".")
    for parts, bounds in _LIMIT_PATHS:
        if len(parts) != len(names):
            continue
        if all(p in ("*", n) for p, n in zip(parts, names, strict=True)):
            return bounds
    return None


def _check_limits(path: str, value):
    bounds = limits_of(path)
    values = value if isinstance(value, list) else [value]
    if bounds is not None and not all(bounds[0] <= v <= bounds[1] for v in values):
        raise ConfigError(
            f"config key {path!r} = {value!r} is not allowed: expected "
            f"{'each in ' if isinstance(value, list) else ''}[{bounds[0]:g}, {bounds[1]:g}]"
        )
    return value


def _nullable_kind(path: str) -> str | None:
    bare = _bare(path)
    for key, kind in NULLABLE.items():
        if bare == key or bare.endswith("." + key):
            return kind
    return None


def _check_nullable(path: str, value):
    if value is None:
        return None
    kind = _nullable_kind(path)
    got = _type_name(value)
    if kind == "number":
        if got != "number" or not math.isfinite(value):
            raise ConfigError(
                f"config key {path!r}: expected a finite number or null, got {value!r}"
            )
        return _check_limits(path, float(value))
    if kind == "point":
        if (
            got != "list"
            or len(value) != 2
            or not all(_type_name(v) == "number" and math.isfinite(v) for v in value)
        ):
            raise ConfigError(f"config key {path!r}: expected [x, y] in m or null, got {value!r}")
        return _check_limits(path, [float(v) for v in value])
    if kind == "string":
        if got != "string":
            raise ConfigError(f"config key {path!r}: expected a name or null, got {value!r}")
        return value
    if got not in ("number", "list", "string"):
        raise ConfigError(f"config key {path!r}: expected a number, a list or null, got {value!r}")
    return copy.deepcopy(value)


def _check_value(path: str, default, value):
    expected = _type_name(default)
    got = _type_name(value)
    if default is None or (value is None and _nullable_kind(path) is not None):
        return _check_nullable(path, value)
    if expected != got:
        raise ConfigError(
            f"config key {path!r}: expected a {expected} (like {default!r}), got {got} {value!r}"
        )
    if got == "number":
        if not math.isfinite(value):
            raise ConfigError(f"config key {path!r}: expected a finite number, got {value!r}")
        return _check_limits(path, float(value) if isinstance(default, float) else value)
    if got == "list":
        if default and all(_type_name(v) == "number" for v in default):
            for v in value:
                if _type_name(v) != "number" or not math.isfinite(v):
                    raise ConfigError(
                        f"config key {path!r}: expected finite numbers, got {value!r}"
                    )
            if len(value) != len(default):
                raise ConfigError(
                    f"config key {path!r}: expected {len(default)} numbers, "
                    f"got {len(value)} ({value!r})"
                )
            return _check_limits(path, [float(v) for v in value])
        return copy.deepcopy(list(value))
    return copy.deepcopy(value)


def deep_merge(*layers: Mapping) -> dict:
    """The layers merged, a later one's keys over an earlier one's, nested mappings key
    by key; no key or type is checked (the id presets, where :func:`merge` checks the
    result against an environment's defaults later)."""
    out: dict = {}
    for layer in layers:
        for key, value in layer.items():
            if isinstance(value, Mapping) and isinstance(out.get(key), dict):
                out[key] = deep_merge(out[key], value)
            else:
                out[key] = value
    return out


def merge(defaults: Mapping, override: Mapping | None, path: str = "") -> dict:
    """Deep-merge ``override`` over ``defaults``, validating keys and types."""
    result = copy.deepcopy(dict(defaults))
    if override is None:
        return result
    if not isinstance(override, Mapping):
        raise ConfigError(f"config {path or 'root'!r}: expected a mapping, got {override!r}")
    for key, value in override.items():
        where = f"{path}.{key}" if path else str(key)
        if key not in defaults:
            import difflib

            close = difflib.get_close_matches(str(key), [str(k) for k in defaults], n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise ConfigError(
                f"unknown config key {where!r}{hint}; allowed here: {sorted(defaults)}"
            )
        default = defaults[key]
        if isinstance(default, Mapping) and default:
            result[key] = merge(default, value, where)
        else:
            result[key] = _check_value(where, default, value)
    return result


def require(condition: bool, path: str, value, allowed: str) -> None:
    """Raise ConfigError naming ``path`` and what is allowed unless ``condition``."""
    if not condition:
        raise ConfigError(f"config key {path!r} = {value!r} is not allowed: expected {allowed}")


# -- old key names ---------------------------------------------------------------------
def _deprecated(old: str, new: str) -> None:
    import warnings

    warnings.warn(
        f"config key {old!r} is deprecated: use {new!r} (docs/configuration.md)",
        DeprecationWarning,
        stacklevel=4,
    )


def upgrade(config: Mapping | None) -> dict | None:
    """A config with the names before 0.2 rewritten to today's, warning for each.

    ``assist`` -> ``velocity_field`` (its ``contour``, ``c_o`` and ``direction`` ->
    ``contour``, ``contour.pace``, ``contour.direction``); ``target`` ->
    ``target_system`` (``start: paper`` -> ``given``); ``duration`` ->
    ``episode_length``; ``initial.arms_on_target: true`` -> ``initial.placement:
    target``; an operator's options beside ``type`` -> under its type's name.
    """
    if config is None or not isinstance(config, Mapping):
        return config
    c = copy.deepcopy(dict(config))
    if "assist" in c:
        _deprecated("assist", "velocity_field")
        old = c.pop("assist")
        if isinstance(old, Mapping):
            old = dict(old)
            contour = dict(c.get("contour") or {})
            contour.update(old.pop("contour", None) or {})
            for before, after in (("c_o", "pace"), ("direction", "direction")):
                if before in old:
                    contour[after] = old.pop(before)
            if contour:
                c["contour"] = contour
            c["velocity_field"] = {**old, **(c.get("velocity_field") or {})}
        else:
            c["velocity_field"] = old  # merge names the wrong type
    if "target" in c:
        _deprecated("target", "target_system")
        c["target_system"] = c.pop("target")
    target = c.get("target_system")
    if isinstance(target, Mapping) and target.get("start") == "paper":
        _deprecated("target_system.start: paper", "target_system.start: given")
        c["target_system"] = {**target, "start": "given"}
    if "duration" in c:
        _deprecated("duration", "episode_length")
        c["episode_length"] = c.pop("duration")
    initial = c.get("initial")
    if isinstance(initial, Mapping) and "arms_on_target" in initial:
        _deprecated("initial.arms_on_target", "initial.placement")
        initial = dict(initial)
        if initial.pop("arms_on_target"):
            initial["placement"] = "target"
        c["initial"] = initial
    operator = c.get("operator")
    if isinstance(operator, Mapping):
        flat = {k: v for k, v in operator.items() if k in ("force", "sin", "cos", "omega")}
        if flat:
            kind = operator.get("type", "harmonic")
            _deprecated(f"operator.{sorted(flat)[0]}", f"operator.{kind}.{sorted(flat)[0]}")
            rest = {k: v for k, v in operator.items() if k not in flat}
            rest[kind] = {**flat, **(operator.get(kind) or {})}
            c["operator"] = rest
    return c
