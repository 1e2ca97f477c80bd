"""From an episode's log to documented metrics and a score in [0, 100] (docs/scoring.md).

:func:`episode_metrics` takes a log (one row per tick, named columns: an
environment episode's ticks, a ``teleop-gym play`` CSV, a reproduction's
:class:`~teleop_gym.simulation.sim.RunResult`) and the task it was run on; :func:`score`
turns the metrics into a number with the weights and reference scales of
``configs/bench/score.yaml``; :class:`EpisodeScore` is a ``gymnasium.Wrapper`` that
puts both in ``info["episode_score"]`` at the end of every episode, as Gymnasium's
``RecordEpisodeStatistics`` does with its return. A change of the formula is a new
:data:`SCORE_VERSION`; every result carries it.

May import: core, model, controllers, world, channel, operators, simulation.
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np

from teleop_gym.core.config import load_yaml, merge
from teleop_gym.core.resources import config_dir

SCORE_VERSION = 1
SCORE_DEFAULTS = {
    "version": SCORE_VERSION,
    # each term: exp(-weight * value / scale); the score is 100 times their product
    "terms": {
        "contour_error_rms_m": {"weight": 1.0, "scale": 0.005},
        "coordination_error_rms_m": {"weight": 0.5, "scale": 0.005},
        "pace_deviation": {"weight": 1.0, "scale": 0.25},
        "effort_per_second_N2": {"weight": 0.25, "scale": 25.0},
        "chatter_rms_N": {"weight": 0.25, "scale": 1.0},
    },
    "failure_score": 0.0,  # any end but time_limit scores this
}


def score_config(path=None) -> dict:
    """The score's weights and scales: ``configs/bench/score.yaml`` or ``path``."""
    data = load_yaml(path or config_dir() / "bench" / "score.yaml")
    config = merge(SCORE_DEFAULTS, data, "score")
    if config["version"] != SCORE_VERSION:
        raise ValueError(
            f"score.version = {config['version']!r}: this teleop_gym computes version "
            f"{SCORE_VERSION}"
        )
    return config


def _pair(log, column, prefix):
    suffixes = ("1", "2") if prefix in ("tau_m", "tau_s") else ("_x", "_y")
    return log[:, [column[prefix + s] for s in suffixes]]


def _ripple_rms(signal: np.ndarray, dt: float) -> float:
    """RMS of a signal minus its 20 ms moving average (the sampled sign term's chatter)."""
    width = max(3, int(round(0.02 / dt)) | 1)
    if len(signal) <= 2 * width:
        return 0.0
    kernel = np.ones(width) / width
    slow = np.stack([np.convolve(signal[:, i], kernel, mode="same") for i in range(2)], 1)
    residual = (signal - slow)[width:-width]
    return float(np.sqrt(np.mean(np.sum(residual**2, axis=1))))


def episode_metrics(
    log: np.ndarray,
    columns,
    task,
    dt: float,
    reason: str = "time_limit",
    torque_bounds=None,
    assist_off: bool | None = None,
    stride: int | None = None,
    intent=None,
) -> dict:
    """The metrics of docs/scoring.md for one episode's log.

    ``columns`` names the log's columns (the simulator's); ``task`` is the
    :class:`~teleop_gym.model.contour_task.ContourTask`; ``torque_bounds`` [N m] per joint, or None
    where the arms have none; ``assist_off``: whether the velocity field was off all
    episode (then the passivity integral must stay bounded below); ``stride``: the
    contour error is evaluated every ``stride`` ticks (default: at 100 Hz); ``intent``:
    per tick, the (direction, pace) the progress counts along (an assisted human's
    own, which may reverse), default the task's.
    """
    log = np.asarray(log, dtype=np.float64)
    column = {name: i for i, name in enumerate(columns)}
    ticks = len(log)
    duration = ticks * dt
    stride = stride or max(1, int(round(0.01 / dt)))
    xs = _pair(log, column, "xs")
    index = np.arange(0, ticks, stride)
    if ticks and index[-1] != ticks - 1:
        index = np.append(index, ticks - 1)  # the episode's last tick, too
    sampled = xs[index]
    distance = np.array([task.features(p)[0] for p in sampled]) if ticks else np.zeros(0)
    arc = np.array(
        [task.arc_progress(a, b) for a, b in zip(sampled[:-1], sampled[1:], strict=True)]
    )
    pace = task.pace
    if intent is not None and ticks:
        intent = np.asarray(intent, dtype=np.float64).reshape(ticks, 2)
        arc = arc * (intent[index[1:], 0] * task.direction)  # + along the intent
        pace = float(np.mean(intent[:, 1]))
    travelled = np.concatenate([[0.0], np.cumsum(arc)]) if len(sampled) else np.zeros(1)
    perimeter = task.perimeter()
    lap = np.nonzero(travelled >= perimeter)[0]
    e11 = np.linalg.norm(_pair(log, column, "e11"), axis=1)
    e12 = np.linalg.norm(_pair(log, column, "e12"), axis=1)
    hand = _pair(log, column, "FH")
    contact = np.linalg.norm(_pair(log, column, "FE"), axis=1)
    tau = {side: np.abs(_pair(log, column, side)) for side in ("tau_m", "tau_s")}

    def rms(values):
        return float(np.sqrt(np.mean(values**2))) if len(values) else 0.0

    metrics = {
        "score_version": SCORE_VERSION,
        "termination_reason": reason,
        "duration_s": duration,
        "contour_error_rms_m": rms(distance),
        "contour_error_max_m": float(np.abs(distance).max()) if len(distance) else 0.0,
        "coordination_error_rms_m": rms(e12),
        "tracking_error_rms_m": rms(e11),
        "progress_laps": float(travelled[-1] / perimeter),
        "pace_fraction": float(travelled[-1] / (pace * duration)) if duration else 0.0,
        "lap_time_s": float(index[lap[0]] * dt) if len(lap) else None,
        "effort_N2s": float(np.sum(hand**2) * dt),
        "contact_force_peak_N": float(contact.max()) if ticks else 0.0,
        "contact_force_rms_N": rms(contact),
        "peak_tau_master_Nm": tau["tau_m"].max(axis=0).tolist() if ticks else [0.0, 0.0],
        "peak_tau_slave_Nm": tau["tau_s"].max(axis=0).tolist() if ticks else [0.0, 0.0],
        "passivity_min": float(log[:, column["P"]].min()) if ticks else 0.0,
        "chatter_rms_N": _ripple_rms(_pair(log, column, "T1"), dt),
    }
    metrics["pace_deviation"] = abs(1.0 - metrics["pace_fraction"])
    metrics["effort_per_second_N2"] = metrics["effort_N2s"] / duration if duration else 0.0
    if torque_bounds is not None:
        bound = np.asarray(torque_bounds, dtype=float) - 1e-9
        at = np.any(tau["tau_m"] >= bound, axis=1) | np.any(tau["tau_s"] >= bound, axis=1)
        metrics["torque_bound_fraction"] = float(at.mean()) if ticks else 0.0
    else:
        metrics["torque_bound_fraction"] = None
    metrics["passivity_violated"] = (
        None if not assist_off else bool(metrics["passivity_min"] < -1e-6)
    )
    if "Fhat_1" in column:
        fhat = log[:, [column[f"Fhat_{i}"] for i in range(1, 5)]]
        fbar = log[:, [column[f"Fbar_{i}"] for i in range(1, 5)]]
        late = slice(ticks // 2, None)  # after the observer's transient
        error = np.linalg.norm(fhat - fbar, axis=1)[late]
        metrics["observer_error_rms_N"] = rms(error)
        metrics["observer_error_max_N"] = float(error.max()) if len(error) else 0.0
    return metrics


def score(metrics: dict, config: dict | None = None) -> float:
    """The score in [0, 100] of docs/scoring.md (version :data:`SCORE_VERSION`)."""
    config = config or score_config()
    if metrics["termination_reason"] != "time_limit":
        return float(config["failure_score"])
    exponent = 0.0
    for name, term in config["terms"].items():
        exponent += term["weight"] * float(metrics[name]) / term["scale"]
    return 100.0 * math.exp(-exponent)


def _torque_bounds(controller):
    gains = getattr(controller, "gains", None)
    return gains.get("torque_bounds") if isinstance(gains, dict) else None


def env_episode_metrics(env, log, reason: str, assist_off: bool, config=None, intent=None) -> dict:
    """Metrics and score of an environment's episode from its ticks (``log``); the
    function :class:`EpisodeScore` and ``teleop-gym play`` call. ``intent``: per tick,
    the (direction, pace) its role scores the task along (an assisted human's own)."""
    base = env.unwrapped
    sim = base.sim
    metrics = episode_metrics(
        log,
        sim.columns,
        base.task,
        sim.dt,
        reason,
        _torque_bounds(sim.controller),
        assist_off,
        intent=intent,
    )
    metrics["score"] = score(metrics, config)
    return metrics


def run_metrics(result, config: dict, score_settings=None) -> dict:
    """Metrics and score of a simulator run (a reproduction's
    :class:`~teleop_gym.simulation.sim.RunResult`) on the contour task of its resolved
    ``config``."""
    from teleop_gym.simulation.build import build_task

    bounds = config["gains"].get(config["controller"], {}).get("torque_bounds")
    metrics = episode_metrics(
        result.log,
        result.column_names,
        build_task(config),
        config["dt_control"],
        "time_limit" if result.reason == "ok" else result.reason,  # ran its full length
        bounds,
        config["velocity_field"]["gamma"] == 0.0,
    )
    metrics["score"] = score(metrics, score_settings)
    return metrics


class EpisodeScore(gym.Wrapper):
    """Puts the episode's metrics and score in ``info["episode_score"]`` when it ends
    (not ``info["episode"]``, which RecordEpisodeStatistics and SB3's Monitor write).

    Wraps a teleop_gym environment (it reads each step's ticks, ``step_rows``).
    """

    def __init__(self, env: gym.Env, config: dict | None = None):
        super().__init__(env)
        self.score_config = config or score_config()
        self._rows: list[np.ndarray] = []

    def reset(self, **kwargs):
        self._rows, self._intent = [], []
        self._assist_off = True
        return super().reset(**kwargs)

    def step(self, action):
        observation, reward, terminated, truncated, info = super().step(action)
        base = self.env.unwrapped
        self._rows.append(base.step_rows.copy())
        role = getattr(base, "role", None)
        if role is not None:  # the intent the step was scored on, for each of its ticks
            self._intent.append(np.tile(role.intent(base), (len(base.step_rows), 1)))
        # gamma is 0 while no field acts (the assist ids' levers both at zero, too)
        self._assist_off = self._assist_off and base.sim.gamma == 0.0
        if terminated or truncated:
            info["episode_score"] = env_episode_metrics(
                base,
                np.concatenate(self._rows),
                info.get("termination_reason", "time_limit"),
                self._assist_off,
                self.score_config,
                np.concatenate(self._intent) if self._intent else None,
            )
        return observation, reward, terminated, truncated, info
