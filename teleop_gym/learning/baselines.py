"""The registry of baselines and oracles by name, with typed arguments (docs/scoring.md):
what ``make_policy``, ``evaluate``, ``bench``, ``leaderboard`` and ``teleop-gym list``
read, as controllers, worlds and operators have theirs.

A spec is ``NAME`` or ``NAME:a:b...``: the numbers fill the baseline's arguments in
order, each optional from the end (``boosted_follower:1.5``); ``constant:a0,a1,...``
and ``human:PRESET`` take their own forms.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from teleop_gym.core.config import ConfigError


@dataclass(frozen=True)
class Baseline:
    """A baseline: how to build it for an env, its arguments and what it is for."""

    name: str
    build: Callable  # build(env, **arguments) -> a policy with predict(observation)
    arguments: tuple[str, ...]
    role: str  # "any", "assist" (4 levers), "goal" (goal stations), "operator" (2 actions)
    description: str
    syntax: str = ""  # a form of its own (constant, human); else NAME[:ARG...]

    @property
    def usage(self) -> str:
        if self.syntax:
            return self.syntax
        tail = "".join(f"[:{a.upper()}" for a in self.arguments) + "]" * len(self.arguments)
        return self.name + tail


BASELINES: dict[str, Baseline] = {}


def register_baseline(name: str, arguments=(), role="any", description="", syntax=""):
    """Register ``build(env, **arguments)`` under ``name`` (a decorator)."""

    def add(build):
        BASELINES[name] = Baseline(name, build, tuple(arguments), role, description, syntax)
        return build

    return add


def baseline_names() -> list[str]:
    return list(BASELINES)


def _numbers(spec: str, baseline: Baseline) -> dict:
    """``NAME:a:b...`` as keyword arguments of the baseline, each optional from the end."""
    parts = spec.split(":")[1:]
    usage = ":".join([baseline.name, *(a.upper() for a in baseline.arguments)])
    try:
        values = [float(v) for v in parts]
    except ValueError:
        raise ConfigError(
            f"policy {spec!r}: expected {usage} (numbers, each optional from the end)"
        ) from None
    if len(values) > len(baseline.arguments):
        raise ConfigError(f"policy {spec!r}: expected {usage} (each optional, from the end)")
    return dict(zip(baseline.arguments, values, strict=False))


def _check_role(spec: str, baseline: Baseline, env) -> None:
    size = env.action_space.shape[0]
    if baseline.role == "assist" and size != 4:
        raise ConfigError(f"policy {spec!r} is for the assist ids (4 levers), not {size}")
    if baseline.role == "operator" and size != 2:
        raise ConfigError(f"policy {spec!r} drives an operator id (2 actions), not {size}")


def make_baseline(spec: str, env):
    """The baseline a spec names, built for ``env``; None where ``spec`` names none."""
    baseline = BASELINES.get(spec.split(":")[0])
    if baseline is None:
        return None
    _check_role(spec, baseline, env)
    if baseline.syntax:  # a form of its own: the builder parses the spec
        return baseline.build(env, spec)
    return baseline.build(env, **_numbers(spec, baseline))


def describe() -> list[tuple[str, str, str]]:
    """(usage, what it is for, description) of every baseline, in registry order."""
    return [(b.usage, b.role, b.description) for b in BASELINES.values()]


# -- the registry ------------------------------------------------------------------------
@register_baseline("zero", role="any", description="the zero action")
def _zero(env):
    from teleop_gym.learning.policies import ConstantPolicy

    return ConstantPolicy(np.zeros(env.action_space.shape[0]))


@register_baseline(
    "random", role="any", description="uniform actions in the box (seeded per episode)"
)
def _random(env):
    from teleop_gym.learning.policies import RandomPolicy

    return RandomPolicy(env.action_space)


@register_baseline(
    "constant",
    role="any",
    description="one action at every step",
    syntax="constant:A0,A1,...",
)
def _constant(env, spec):
    from teleop_gym.learning.policies import ConstantPolicy

    size = env.action_space.shape[0]
    try:
        values = [float(v) for v in spec.split(":", 1)[1].split(",")]
    except (ValueError, IndexError):
        raise ConfigError(f"policy {spec!r}: expected constant:a0,a1,...") from None
    if len(values) != size or not all(-1 <= v <= 1 for v in values):
        raise ConfigError(f"policy {spec!r}: needs {size} values in [-1, 1]")
    return ConstantPolicy(values)


@register_baseline(
    "human",
    role="operator",
    description="the scripted human with a preset as the operator (configs/operators/)",
    syntax="human:PRESET",
)
def _human(env, spec):
    from teleop_gym.operators.drive import OperatorPolicy

    return OperatorPolicy(env, "human", preset=spec.split(":", 1)[1] if ":" in spec else None)


@register_baseline(
    "no_assist", role="assist", description="the levers at zero: the 0 of the normalised score"
)
def _no_assist(env):
    from teleop_gym.learning.policies import ConstantPolicy

    return ConstantPolicy(np.array([-1.0, 0.0, 0.0, 0.0]))


@register_baseline("full_assist", role="assist", description="the whole velocity field on")
def _full_assist(env):
    from teleop_gym.learning.policies import ConstantPolicy

    return ConstantPolicy(np.array([1.0, 1.0, 0.0, 0.0]))


@register_baseline(
    "scripted_assist", role="assist", description="the field's pull, its drive following the slave"
)
def _scripted(env):
    from teleop_gym.learning.policies import ScriptedAssist

    return ScriptedAssist()


@register_baseline(
    "boosted_follower",
    arguments=("gain", "dead"),
    role="assist",
    description="a power assist: the slave's own speed times GAIN, none below DEAD paces",
)
def _boosted(env, **kwargs):
    from teleop_gym.learning.policies import BoostedFollower

    return BoostedFollower(env, **kwargs)


@register_baseline(
    "goal_inference_assist",
    role="goal",
    description="Bayesian goal inference over the stations from the observation alone",
)
def _goal_inference(env):
    from teleop_gym.learning.goal_inference import GoalInferenceAssist

    return GoalInferenceAssist(env)


@register_baseline(
    "goal_blend_assist",
    arguments=("low", "high", "follow_gain", "follow_dead"),
    role="goal",
    description="goal inference blended with the power assist by its confidence",
)
def _goal_blend(env, **kwargs):
    from teleop_gym.learning.goal_inference import GoalBlendAssist

    return GoalBlendAssist(env, **kwargs)


@register_baseline(
    "station_hopper",
    arguments=("impulse", "leak", "near", "goal_time"),
    role="goal",
    description="hop to the next station the way the hand pushes, hold where it stops",
)
def _hopper(env, **kwargs):
    from teleop_gym.learning.station_hopper import StationHopper

    return StationHopper(env, **kwargs)


@register_baseline(
    "station_oracle",
    arguments=("wait", "hand", "give", "hold", "signal"),
    role="goal",
    description="privileged: told at each station reached whether it is the goal",
)
def _station_oracle(env, **kwargs):
    from teleop_gym.learning.goal_inference import StationOracle

    return StationOracle(env, **kwargs)


@register_baseline(
    "oracle_assist",
    arguments=("feedback", "pace_gain", "lead", "pull", "via_force"),
    role="any",
    description="privileged: reads the human's hidden intent; without arguments the cell's "
    "variant (the 100 of the normalised score)",
)
def _oracle(env, **kwargs):
    from teleop_gym.learning.policies import OracleAssist
    from teleop_gym.learning.references import oracle_for

    if kwargs or not hasattr(env, "hidden_intent"):
        return OracleAssist(env, **kwargs)  # refused there where the env has no intent
    return OracleAssist(env, **oracle_for(env.spec.id if env.spec else "", env))
