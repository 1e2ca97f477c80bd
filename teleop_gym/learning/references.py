"""Reference returns and the normalised score of the assist ids (docs/scoring.md).

As D4RL stores the returns of its reference policies, ``configs/references/`` holds,
per assist id and cell, the mean return of two references on fixed seeds: **no
assist** (the 0 of the scale) and the **oracle** assist
(:class:`teleop_gym.learning.evaluation.OracleAssist`, which reads the human's
hidden intent: the 100). A policy's normalised score on an episode of that cell is

    100 * (R - R_none) / (R_oracle - R_none)

so a constant part of the return cancels and the gap that only knowing the intent
closes is the scale. ``teleop-gym references`` regenerates the files.

A **cell** is what the references depend on: the controller, the human presets the
episodes draw from, the pilot and the world (:func:`cell_key`). A cell without a
reference has no normalised score (None), never a guessed one.
"""

from __future__ import annotations

import hashlib
import json
import os
from functools import lru_cache
from pathlib import Path

import numpy as np
import yaml

from teleop_gym.core.config import ConfigError

REFERENCE_VERSION = 1  # an id's reference version unless REFERENCE_VERSIONS says otherwise
# bump an id's when its oracle or its reference seeds change: AssistedGoal v0 and v1 at 2
# (the oracle follows the human through a reversal that draws no new goal)
REFERENCE_VERSIONS = {"TeleopGym/AssistedGoal-v0": 2, "TeleopGym/AssistedGoal-v1": 2}
NONE_POLICY, ORACLE_POLICY = "no_assist", "oracle_assist"
REFERENCE_SEEDS = 50  # episodes with seeds 0 .. 49: `teleop-gym evaluate`'s default


AXIS_KEYS = (
    "controller",
    "human_presets",
    "operator.population",
    "operator.pilot.type",
    "world.type",
)


def reference_version(env_id: str) -> int:
    """The version of ``env_id``'s reference file (:data:`REFERENCE_VERSIONS`)."""
    return REFERENCE_VERSIONS.get(env_id, REFERENCE_VERSION)


def _flat(config: dict, prefix: str = "") -> dict:
    out = {}
    for key, value in config.items():
        if isinstance(value, dict):
            out.update(_flat(value, f"{prefix}{key}."))
        else:
            out[f"{prefix}{key}"] = value
    return out


@lru_cache(maxsize=16)
def _id_defaults(env_id: str) -> dict:
    import warnings

    import gymnasium as gym

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return _flat(gym.make(env_id).unwrapped.config)


def cell_key(config: dict, env_id: str | None = None) -> str:
    """``controller/presets/pilot/world`` of an assist env's resolved config; with
    ``env_id``, followed by a fingerprint of every other key that differs from the
    id's defaults (an episode length or a reward weight changes the returns: such a
    cell has references of its own, never the default cell's)."""
    presets = config.get("human_presets") or [config["operator"]["human"].get("preset") or "custom"]
    population = config["operator"].get("population")
    if population is not None:  # the human drawn from a population
        presets = [f"{population} population"]
    pilot = config["operator"].get("pilot", {}).get("type", "none")
    key = f"{config['controller']}/{'+'.join(presets)}/{pilot}/{config['world']['type']}"
    if env_id is None:
        return key
    defaults, flat = _id_defaults(env_id), _flat(config)
    changed = {
        k: v
        for k, v in sorted(flat.items())
        if k not in AXIS_KEYS and k != "operator.human.preset" and defaults.get(k, None) != v
    }
    if not changed:
        return key
    digest = hashlib.sha1(json.dumps(changed, default=str).encode()).hexdigest()[:8]
    return f"{key} {digest}"


def reference_path(env_id: str, root: Path | None = None) -> Path:
    """``root`` (or the folder in ``TELEOP_GYM_REFERENCES``, or configs/references/)
    / ``<id name>.yaml``."""
    from teleop_gym.core.resources import config_dir

    if root is None:
        root = Path(os.environ.get("TELEOP_GYM_REFERENCES") or config_dir() / "references")
    return Path(root) / (env_id.split("/")[-1] + ".yaml")


def load_references(env_id: str, root: Path | None = None) -> dict:
    """The cells of ``env_id``'s reference file ({} where there is none)."""
    path = reference_path(env_id, root)
    if not path.is_file():
        return {}
    data = yaml.safe_load(path.read_text()) or {}
    version = reference_version(env_id)
    if data.get("version") != version or data.get("env_id") != env_id:
        raise ConfigError(
            f"{path}: version {data.get('version')!r} for {data.get('env_id')!r}; expected "
            f"version {version} for {env_id!r} (`teleop-gym references` rewrites it)"
        )
    return data["cells"]


def reference(env_id: str, config: dict, root: Path | None = None) -> dict | None:
    """The cell's references ``{"none": R_none, "oracle": R_oracle, ...}`` or None."""
    return load_references(env_id, root).get(cell_key(config, env_id))


def has_scale(ref: dict) -> bool:
    """Whether the oracle beats no assist by more than their intervals combined
    (sqrt(ci_none^2 + ci_oracle^2)): below it the cell has nothing measurable to
    assist, and a scale over that gap would be noise."""
    margin = float(np.hypot(ref.get("none_ci95", 0.0), ref.get("oracle_ci95", 0.0)))
    return ref["oracle"] - ref["none"] > max(margin, 1e-9)


def normalised(value: float, ref: dict | None) -> float | None:
    """100 (R - R_none) / (R_oracle - R_none), or None without a reference or where
    the cell has no scale (:func:`has_scale`)."""
    if ref is None or not has_scale(ref):
        return None
    return 100.0 * (float(value) - ref["none"]) / (ref["oracle"] - ref["none"])


# the oracle's variants (OracleAssist's arguments): the field's pull in full, half or
# not at all, and the drive at the human's pace by the field or by the target force.
# Which one knowing the intent makes best depends on the cell (with UMIF on the light
# device the pull fights the human), so each cell's oracle is the best of these on
# SELECTION_SEEDS, apart from the reference seeds (docs/scoring.md)
ORACLE_VARIANTS = {
    f"pull {pull:g}, drive by {'force' if via else 'field'}": {"pull": pull, "via_force": via}
    for pull in (1.0, 0.5, 0.0)
    for via in (0.0, 1.0)
}
SELECTION_SEEDS = (10_000, 10)  # first seed, episodes
# goals mode (AssistedGoal): the oracle takes the slave to the goal over its arc left
# over a time constant; the cell's reference picks the time
GOAL_ORACLE_VARIANTS = {f"goal time {t:g} s": {"goal_time": t} for t in (0.2, 0.3, 0.5, 1.0)}


def oracle_variants(config: dict) -> dict:
    """The oracle's variants for a cell's config: the goal times where the human has
    goal stations, else :data:`ORACLE_VARIANTS`."""
    goals = config["operator"].get("human", {}).get("goals", 0)
    return GOAL_ORACLE_VARIANTS if goals else ORACLE_VARIANTS


def oracle_for(env_id: str, env) -> dict:
    """OracleAssist's arguments for an env's cell: the variant its reference chose,
    or the first variant where the cell has no reference."""
    ref = reference(env_id, env.config)
    variants = oracle_variants(env.config)
    name = ref["oracle_variant"] if ref else next(iter(variants))
    return dict(variants[name])
