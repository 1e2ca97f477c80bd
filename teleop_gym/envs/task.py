"""The contour-following task of an episode: features, progress, terms, ends, metrics.

The geometry (contour, direction, pace, closest points) is
:class:`teleop_gym.task.ContourTask`; this adds what an episode needs: the
reward terms every role shares, the termination checks and the running metrics,
all read from the ticks' log through the simulator's named columns.
"""

from __future__ import annotations

import math

import numpy as np

from teleop_gym.sim import Simulation


class EpisodeTask:
    """Trace the contour at the pace, in the world, within the termination limits."""

    def __init__(self, sim: Simulation, config: dict):
        self.sim, self.config = sim, config
        self.contour = sim.task  # the geometry
        self.pace_step = sim.task.pace * config["dt_agent"]  # [m] arc at the pace per step
        self.perimeter = sim.task.perimeter()
        self.index = {k: sim.signal_index(k) for k in ("xs", "e11", "e12", "FE", "tau_m", "tau_s")}
        self.passivity = sim.column["P"]

    def reset(self) -> None:
        self.position = self.sim.slave_position()
        self.metrics = {
            "arc_length_m": 0.0,
            "progress_laps": 0.0,
            "contour_error_max_m": 0.0,
            "contour_error_sq_sum": 0.0,
            "tracking_error_max_m": 0.0,
            "coordination_error_max_m": 0.0,
            "passivity": 0.0,
            "passivity_min": 0.0,
            "peak_tau_master_Nm": np.zeros(2),
            "peak_tau_slave_Nm": np.zeros(2),
            "peak_contact_force_N": 0.0,
            "score": 0.0,
        }

    def features(self, row) -> tuple[float, np.ndarray, float]:
        """(signed distance [m], unit tangent, phase [rad]) of the slave at a log row."""
        return self.contour.features(row[self.index["xs"]])

    def advance(self, rows: np.ndarray, last: np.ndarray, features) -> float:
        """Update the metrics with a step's ticks; returns the arc gained [m]."""
        distance = features[0]
        self._update_metrics(rows, distance)
        new_position = last[self.index["xs"]].copy()
        arc = self.contour.arc_progress(self.position, new_position)
        self.position = new_position
        self.metrics["arc_length_m"] += arc
        self.metrics["progress_laps"] = self.metrics["arc_length_m"] / self.perimeter
        return arc

    def termination(self, rows, distance) -> str | None:
        if self.sim.status != 0:
            return self.sim.reason
        limits = self.config["termination"]
        contact = np.linalg.norm(rows[:, self.index["FE"]], axis=1).max() if len(rows) else 0.0
        if not (np.isfinite(contact) and np.isfinite(distance)):
            return "non_finite"
        if contact > limits["max_contact_force"]:
            return "contact_force_limit"
        if abs(distance) > limits["max_contour_error"]:
            return "left_contour"
        return None

    def terms(self, arc, distance, rows, terminated) -> dict:
        """The terms every role shares: progress at the pace, contour error,
        coordination error over the step's ticks, failure."""
        r = self.config["reward"]
        e12 = rows[:, self.index["e12"]]
        coordination = float(np.linalg.norm(e12, axis=1).max()) if len(rows) else 0.0
        return {
            "progress": float(np.clip(arc / self.pace_step, -1.0, 1.0)),
            "contour_error": -abs(distance) / r["contour_error_scale"],
            "coordination": -coordination / r["coordination_scale"],
            "failure": -1.0 if terminated else 0.0,
        }

    def _update_metrics(self, rows, distance: float) -> None:
        m, i = self.metrics, self.index
        m["contour_error_max_m"] = max(m["contour_error_max_m"], abs(distance))
        m["contour_error_sq_sum"] += distance**2
        if not len(rows):
            return
        m["tracking_error_max_m"] = max(
            m["tracking_error_max_m"], float(np.linalg.norm(rows[:, i["e11"]], axis=1).max())
        )
        m["coordination_error_max_m"] = max(
            m["coordination_error_max_m"], float(np.linalg.norm(rows[:, i["e12"]], axis=1).max())
        )
        m["passivity"] = float(rows[-1, self.passivity])
        m["passivity_min"] = min(m["passivity_min"], float(rows[:, self.passivity].min()))
        m["peak_tau_master_Nm"] = np.maximum(
            m["peak_tau_master_Nm"], np.abs(rows[:, i["tau_m"]]).max(0)
        )
        m["peak_tau_slave_Nm"] = np.maximum(
            m["peak_tau_slave_Nm"], np.abs(rows[:, i["tau_s"]]).max(0)
        )
        m["peak_contact_force_N"] = max(
            m["peak_contact_force_N"], float(np.linalg.norm(rows[:, i["FE"]], axis=1).max())
        )

    def metrics_view(self, steps: int) -> dict:
        m = dict(self.metrics)
        m["contour_error_rms_m"] = math.sqrt(m.pop("contour_error_sq_sum") / max(steps, 1))
        return m
