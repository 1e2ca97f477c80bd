"""Evaluation of policies and baselines over seeded episodes, with 95% confidence
intervals: ``teleop-gym evaluate MODEL --episodes N`` (docs/training.md).

A *policy* is an SB3 model (a zip, or an object with ``predict``) or a baseline:

- ``zero``: the zero action;  ``random``: uniform in the action box (seeded);
- ``constant:a0,a1,...``: one action throughout;
- ``human:PRESET`` (operator ids): the scripted human of that preset as the operator
  (:class:`teleop_gym.operators.drive.OperatorPolicy`);
- ``no_assist`` / ``full_assist`` (assist ids): the levers off / the whole field on;
  ``scripted_assist``: the field's pull, and its drive following the slave's motion;
  ``boosted_follower[:GAIN[:DEAD]]``: the same at GAIN times the slave's speed, beyond
  the task pace through the target force;
  ``goal_inference_assist`` (AssistedGoal): a Bayesian filter over the goal stations
  (:mod:`teleop_gym.learning.goal_inference`); ``goal_blend_assist[:LOW:HIGH[:GAIN[:DEAD]]]``:
  that filter's levers blended with the boosted follower's by the filter's confidence
  (policy blending); ``oracle_assist``: the cell's oracle,
  which reads the hidden intent (docs/scoring.md); ``station_oracle[:WAIT[:HAND[:GIVE[:HOLD]]]]``
  (AssistedGoal): an oracle told at each station it reaches whether it is the goal,
  at once or WAIT seconds after reaching it (what the oracle's lead is made of), with
  HAND 1 as soon as the hand pushes on from it if that comes first; with GIVE > 0 it
  follows the hand for HOLD s (0.5) where the hand pushes beyond GIVE N against it.

Episode ``k`` of an evaluation resets with seed ``seed + k``: every policy meets the
same starts, humans and draws.  Torch is imported only to load a model.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np

from teleop_gym.core.config import ConfigError
from teleop_gym.learning.baselines import describe, make_baseline
from teleop_gym.learning.goal_inference import GoalInferenceAssist  # noqa: F401 (public here too)
from teleop_gym.learning.policies import (  # noqa: F401 (public here too)
    BoostedFollower,
    ConstantPolicy,
    OracleAssist,
    RandomPolicy,
    ScriptedAssist,
)
from teleop_gym.learning.references import cell_key, normalised, reference

# two-sided 95% quantiles of Student's t for 1..30 degrees of freedom
_T975 = (
    12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
    2.201, 2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
    2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042,
)  # fmt: skip
# the environment's running metrics an evaluation row keeps (the return is its own column)
METRICS = ("contour_error_rms_m", "contour_error_max_m", "progress_laps")


def t_quantile_975(df: int) -> float:
    """The 97.5% quantile of Student's t (df >= 1): table to 30, then a series in 1/df."""
    if df < 1:
        return float("nan")
    if df <= 30:
        return _T975[df - 1]
    z = 1.959964
    return z + (z**3 + z) / (4 * df) + (5 * z**5 + 16 * z**3 + 3 * z) / (96 * df**2)


def mean_ci(values) -> tuple[float, float]:
    """(mean, half-width of its 95% confidence interval) by Student's t."""
    v = np.asarray(list(values), dtype=np.float64)
    if len(v) == 0:
        return float("nan"), float("nan")
    if len(v) == 1:
        return float(v[0]), float("nan")
    return float(v.mean()), float(t_quantile_975(len(v) - 1) * v.std(ddof=1) / math.sqrt(len(v)))


def make_policy(spec, env):
    """A policy for ``env`` from a spec string (module docstring), a path or a model."""
    if hasattr(spec, "predict"):
        return spec
    spec = str(spec)
    baseline = make_baseline(spec, env)  # a name of the registry (learning/baselines.py)
    if baseline is not None:
        return baseline
    if Path(spec).suffix == ".zip" or Path(spec).is_file():
        from teleop_gym.learning.goal_belief import card_policy
        from teleop_gym.learning.models import load_card, load_model

        model, card = load_model(spec), load_card(spec)
        check_model_fits(spec, model, card, env)
        return card_policy(model, env, card)
    if re.fullmatch(r"[A-Za-z_][\w.]*:[A-Za-z_]\w*", spec):  # a user's module:Class
        return _user_policy(spec, env)
    names = ", ".join(usage for usage, _, _ in describe())
    raise ConfigError(
        f"policy {spec!r}: expected a model .zip, a training folder's model, {names}, "
        "or module:Class (a class of yours, built as Class(env))"
    )


def id_family(env_id: str) -> str:
    """An id without its version: ``TeleopGym/AssistedGoal-v2`` -> ``TeleopGym/AssistedGoal``."""
    return re.sub(r"-v\d+$", "", str(env_id))


def check_model_fits(spec: str, model, card: dict, env) -> None:
    """Refuse a model made for another task, naming both ids: its card's id must be of
    ``env``'s family (another version of the same id is allowed: the leaderboard runs
    v1's policies on v2), and a model without a wrapper must take ``env``'s observation."""
    here = env.spec.id if env.spec is not None else type(env).__name__
    trained = card.get("env_id")
    if trained is not None and env.spec is not None and id_family(trained) != id_family(here):
        raise ConfigError(
            f"policy {spec!r} was trained on {trained}; this environment is {here}: "
            "give a policy of this id (teleop-gym list policies)"
        )
    if card.get("wrapper", "none") == "none":
        shape = getattr(getattr(model, "observation_space", None), "shape", None)
        if shape is not None and tuple(shape) != tuple(env.observation_space.shape):
            where = f"trained on {trained}" if trained else "with no card beside it"
            raise ConfigError(
                f"policy {spec!r} ({where}) takes observations of shape {tuple(shape)}; "
                f"{here} gives {tuple(env.observation_space.shape)}"
            )


def _user_policy(spec: str, env):
    """``module:Class``: ``Class(env)`` of an importable module, which must have a
    ``predict(observation, ...)`` returning ``(action, state)``."""
    import importlib

    module_name, class_name = spec.split(":")
    try:
        module = importlib.import_module(module_name)
    except ImportError as error:
        raise ConfigError(f"policy {spec!r}: cannot import {module_name!r} ({error})") from None
    cls = getattr(module, class_name, None)
    if cls is None:
        raise ConfigError(f"policy {spec!r}: {module_name!r} has no {class_name!r}")
    policy = cls(env)
    if not callable(getattr(policy, "predict", None)):
        raise ConfigError(f"policy {spec!r}: {class_name}(env) has no predict(observation)")
    return policy


def run_episode(env, policy, seed: int, deterministic: bool = True) -> dict:
    """One seeded episode; its return, length, end and the environment's metrics."""
    observation, info = env.reset(seed=seed)
    if isinstance(policy, RandomPolicy):
        policy.rng = np.random.default_rng(seed)
    total, steps, terms = 0.0, 0, {}
    while True:
        action, _ = policy.predict(observation, deterministic=deterministic)
        observation, reward, terminated, truncated, info = env.step(action)
        total += float(reward)
        steps += 1
        for key, value in info.get("reward_terms", {}).items():
            weight = info["reward_weights"][key]
            terms[key] = terms.get(key, 0.0) + weight * value
        if terminated or truncated:
            break
    metrics = info["metrics"]
    row = {
        "seed": seed,
        "return": total,
        "steps": steps,
        "termination_reason": info.get("termination_reason"),
        "failed": bool(terminated),
        "terms": terms,
    }
    for key in METRICS:
        if key in metrics:
            row[key] = float(metrics[key])
    if "human_preset" in info:
        row["human_preset"] = info["human_preset"]
    return row


def summarize(rows: list[dict]) -> dict:
    """Mean and 95% CI half-width of the return and the metrics over episodes."""
    out = {"episodes": len(rows)}
    for key in ("return", *METRICS):
        if rows and key in rows[0]:
            mean, half = mean_ci(r[key] for r in rows)
            out[key] = mean
            out[f"{key}_ci95"] = half
    out["failure_rate"] = float(np.mean([r["failed"] for r in rows])) if rows else float("nan")
    return out


def evaluate_policy(
    policy,
    env_id: str,
    env_config: dict | None = None,
    episodes: int = 50,
    seed: int = 0,
    env=None,
    progress: bool = False,
    on_episode=None,
    normalise: bool = True,
) -> dict:
    """``episodes`` seeded episodes (seeds ``seed``, ``seed + 1``, ...) of a policy;
    ``progress``: a progress line on stderr (:mod:`teleop_gym.core.progress`);
    ``on_episode``: called after each episode (a caller's own progress line);
    ``normalise``: the normalised score where the cell has references (the runs that
    write the references do without: a stale file must not stop them)."""
    from teleop_gym.core.progress import Progress
    from teleop_gym.learning.models import make_env

    own = env is None
    env = env or make_env(env_id, env_config)
    line = Progress("evaluate", episodes, " episodes", enabled=progress)
    try:
        policy = make_policy(policy, env.unwrapped)
        ref = cell_reference(env_id, env.unwrapped) if normalise else None
        rows = []
        for k in range(episodes):
            row = run_episode(env, policy, seed + k)
            if ref is not None:
                row["normalised"] = normalised(row["return"], ref)
            rows.append(row)
            line.update(k + 1)
            if on_episode is not None:
                on_episode()
        line.close()
    finally:
        if own:
            env.close()
    summary = summarize(rows)
    if ref is not None:  # the cell's normalised score (docs/scoring.md)
        summary["normalised"], summary["normalised_ci95"] = mean_ci(r["normalised"] for r in rows)
        summary["reference"] = {"cell": cell_key(env.unwrapped.config, env_id), **ref}
    return {"episodes": rows, "summary": summary}


def interquartile_mean(values) -> float:
    """The mean of the middle half (``scipy.stats.trim_mean(x, 0.25)``, rliable's IQM)."""
    v = np.sort(np.asarray(list(values), dtype=np.float64))
    cut = int(0.25 * len(v))
    return float(v[cut : len(v) - cut].mean())


def seed_aggregate(values, resamples: int = 2000, seed: int = 0) -> dict:
    """Over training seeds (one value each: a seed's mean score): the IQM and its 95%
    percentile-bootstrap interval over resampled seeds (rliable's method for one task,
    Agarwal et al. 2021), and the mean with its Student t interval."""
    v = np.asarray(list(values), dtype=np.float64)
    rng = np.random.default_rng(seed)
    boot = [interquartile_mean(rng.choice(v, len(v))) for _ in range(resamples)]
    mean, half = mean_ci(v)
    low, high = np.percentile(boot, [2.5, 97.5])
    return {
        "seeds": len(v),
        "iqm": interquartile_mean(v),
        "iqm_ci95": [float(low), float(high)],
        "mean": mean,
        "mean_ci95": half,
    }


def stratified_aggregate(scores, resamples: int = 2000, seed: int = 0) -> dict:
    """Over training seeds and tasks (``scores[s][t]``: seed s's mean score on task t):
    the IQM of all the seed-task scores and its 95% stratified percentile-bootstrap
    interval, which resamples the seeds within each task (rliable's
    ``StratifiedBootstrap`` with ``IQM``, Agarwal et al. 2021), and each task's mean
    over the seeds."""
    v = np.asarray(scores, dtype=np.float64)
    if v.ndim != 2 or v.size == 0:
        raise ValueError(f"scores of shape {v.shape}: expected (seeds, tasks)")
    runs, tasks = v.shape
    rng = np.random.default_rng(seed)
    boot = np.empty(resamples)
    for b in range(resamples):
        pick = rng.integers(0, runs, (runs, tasks))  # per task, its own seeds drawn
        boot[b] = interquartile_mean(np.take_along_axis(v, pick, 0).ravel())
    low, high = np.percentile(boot, [2.5, 97.5])
    return {
        "seeds": runs,
        "tasks": tasks,
        "iqm": interquartile_mean(v.ravel()),
        "iqm_ci95": [float(low), float(high)],
        "task_means": v.mean(0).tolist(),
    }


def cell_reference(env_id: str, env) -> dict | None:
    """The normalised score's references of an assist env's cell, or None (an
    operator id, or a cell ``teleop-gym references`` has not computed)."""
    if not hasattr(env, "hidden_intent"):
        return None
    return reference(env_id, env.config)


def constant_grid(size: int, levels: int = 3) -> list[np.ndarray]:
    """Every action of a grid with ``levels`` values per axis over [-1, 1]."""
    axis = np.linspace(-1.0, 1.0, levels)
    mesh = np.meshgrid(*[axis] * size, indexing="ij")
    return [np.array(a) for a in np.stack([m.ravel() for m in mesh], 1)]


def best_constant(
    env_id: str,
    env_config: dict | None = None,
    levels: int = 3,
    episodes: int = 5,
    seed: int = 50_000,
) -> tuple[np.ndarray, list[tuple[float, list]]]:
    """The constant action of a grid sweep with the highest mean return over
    ``episodes`` episodes from seeds *apart from* an evaluation's (no selection on
    the seeds it is then evaluated on); returns (best, [(mean return, action), ...])."""
    from teleop_gym.learning.models import make_env

    env = make_env(env_id, env_config)
    table = []
    try:
        for action in constant_grid(env.action_space.shape[0], levels):
            result = evaluate_policy(
                ConstantPolicy(action), env_id, episodes=episodes, seed=seed, env=env
            )
            table.append((result["summary"]["return"], action.tolist()))
    finally:
        env.close()
    table.sort(key=lambda x: -x[0])
    return np.array(table[0][1]), table


def format_summary(name: str, summary: dict) -> str:
    """One line: return and the main metrics, mean +- 95% CI."""

    def cell(key, scale=1.0, digits=1):
        if key not in summary:
            return "-"
        half = summary.get(f"{key}_ci95", float("nan"))
        return f"{summary[key] * scale:.{digits}f} +- {half * scale:.{digits}f}"

    score = f"   normalised {cell('normalised'):>14}" if "normalised" in summary else ""
    return (
        f"{name:<28} return {cell('return'):>18}{score}   contour RMS [mm] "
        f"{cell('contour_error_rms_m', 1e3, 2):>14}   laps {cell('progress_laps', 1, 3):>15}   "
        f"failures {summary['failure_rate']:.0%}"
    )
