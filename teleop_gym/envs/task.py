"""The contour-following task of an episode (ids -v2 and AssistedIntent-v0, -v1).

The geometry (contour, direction, pace, closest points) is
:class:`teleop_gym.task.ContourTask`; this adds what an episode needs, read from the
ticks' log through the simulator's named columns (docs/envs/rewards.md):

- **progress** is potential-based: the difference over the step of
  ``Phi(s) = clip(s, -G, G) / (pace dt_agent)``, with ``s`` the arc travelled along
  the intended direction since reset and ``G = pace * episode_length``, the arc the
  pace covers in an episode (one step at the pace earns 1).  Its sum is the net arc,
  so going back and forth earns nothing, and nothing is earned past ``G``;
- **speed** tracks the pace: ``-min(((v - pace) / pace)^2, 1)``, ``v`` the step's
  arc over ``dt_agent``; with weights w_p, w_s the best speed is
  ``pace (1 + w_p / (2 w_s))`` (1.05 pace for the defaults 0.5, 5);
- **contour_error** ``-sqrt(min(|d| / contour_error_scale, 1))`` (the scale is the
  termination distance, 0.5 m: a gradient all the way out, steepest near the
  contour) and **coordination** ``-min(max |xs - xm| / coordination_scale, 1)``:
  every cost term lies in [-1, 0];
- **alive**: 1 a step, weighted by the sum of the cost terms' weights (by default),
  so that a step's reward is never negative but by going backwards: ending the
  episode forfeits every step left, however poor;
- **failure** (a terminating failure only) costs the progress still to earn,
  ``Phi(G) - Phi(s)`` (at least its weighted worth): with ``alive``, quitting never
  beats staying.

The intent (direction and pace) is the task's for an operator agent and the human's
for an assistant (the role says which).
"""

from __future__ import annotations

import math

import numpy as np

from teleop_gym._jit import kernel
from teleop_gym.sim import Simulation

FORCE_SCALE = 10.0  # [N] observation scale of forces
DISTANCE_SCALE = 0.05  # [m] observation scale of the contour distance
ERROR_SCALE = 0.01  # [m] observation scale of the coordination and tracking errors
SCHEDULE_SCALE = 1.0  # [s] observation scale of the lead over the pace, in seconds at the pace
COST_TERMS = ("speed", "contour_error", "coordination")  # the task's terms in [-1, 0]


@kernel
def step_statistics(rows, fe, e12, e11, tau, passivity):
    """One pass over a step's log rows: (peak |F_E|, peak |e12|, peak |e11|, the four
    peak |tau| (master, slave), min P) in a float vector (rows must be non-empty)."""
    out = np.zeros(8)
    out[7] = rows[0, passivity]
    finite = True
    for k in range(rows.shape[0]):
        r = rows[k]
        contact = r[fe[0]] * r[fe[0]] + r[fe[1]] * r[fe[1]]
        finite = finite and np.isfinite(contact)
        out[0] = max(out[0], contact)
        out[1] = max(out[1], r[e12[0]] * r[e12[0]] + r[e12[1]] * r[e12[1]])
        out[2] = max(out[2], r[e11[0]] * r[e11[0]] + r[e11[1]] * r[e11[1]])
        for j in range(4):
            out[3 + j] = max(out[3 + j], abs(r[tau[j]]))
        out[7] = min(out[7], r[passivity])
    for j in range(3):
        out[j] = np.sqrt(out[j])
    if not finite:  # max() would drop a NaN: the termination check must see it
        out[0] = np.nan
    return out


def new_metrics() -> dict:
    """The running metrics of an episode at its start (the first release's names)."""
    return {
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


def _squash(x, scale):
    return np.tanh(np.asarray(x, dtype=np.float64) / scale)


class EpisodeTask:
    """Trace the contour at the intended pace, in the world, within the limits."""

    observation_names = (
        "contour_distance",
        "tangent_x",
        "tangent_y",
        "phase_cos",
        "phase_sin",
        "slave_speed_tangential",
        "slave_speed_normal",
        "coordination_error_x",
        "coordination_error_y",
        "tracking_error_x",
        "tracking_error_y",
        "FE_x",
        "FE_y",
        "schedule",
        "time_left",
    )

    def __init__(self, sim: Simulation, config: dict):
        self.sim, self.config = sim, config
        self.contour = sim.task  # the geometry (its direction and pace are the task's)
        self.dt = config["dt_agent"]
        self.max_steps = int(round(config["episode_length"] / self.dt))
        self.perimeter = sim.task.perimeter()
        c = sim.column
        self.cols = {
            k: [c[f"{k}_x"], c[f"{k}_y"]] for k in ("xm", "xs", "xs_dot", "xid", "e12", "FE")
        }
        self.cols_e11 = [c["e11_x"], c["e11_y"]]
        self.cols_tau = [c["tau_m1"], c["tau_m2"], c["tau_s1"], c["tau_s2"]]
        self.cols_tau4 = np.array(self.cols_tau, dtype=np.int64)  # for step_statistics
        self.cols_fe = np.array(self.cols["FE"], dtype=np.int64)
        self.cols_e12 = np.array(self.cols["e12"], dtype=np.int64)
        self.cols_e11 = np.array(self.cols_e11, dtype=np.int64)
        self.passivity = c["P"]

    def reset(self, direction: float, pace: float) -> None:
        """A new episode with the intent ``direction`` (+1 counter-clockwise), ``pace``."""
        self.position = self.sim.slave_position()
        self.stats = None  # the last step's statistics (step_statistics)
        self.direction, self.pace = float(direction), float(pace)
        self.pace_step = self.pace * self.dt  # [m] the arc of one step at the pace
        self.goal = self.pace * self.config["episode_length"]  # G [m]
        self.arc = 0.0  # s [m] along the intent
        self.nominal_arc = 0.0  # [m] along the task's direction (what the motion shows)
        self.metrics = new_metrics()

    def set_intent(self, direction: float, pace: float) -> None:
        """The intent in force from now on (a human may reverse or change pace)."""
        self.direction, self.pace = float(direction), float(pace)
        self.pace_step = self.pace * self.dt

    def potential(self, arc: float) -> float:
        return min(max(arc, -self.goal), self.goal) / self.pace_step

    def features(self, row) -> tuple[float, np.ndarray, float]:
        """(signed distance [m], unit tangent along the task's direction, phase [rad])."""
        return self.contour.features(row[self.cols["xs"]])

    def advance(self, rows: np.ndarray, last: np.ndarray, features) -> tuple[float, float]:
        """Update the metrics with a step's ticks; returns (arc gained along the intent
        [m], the potential's change)."""
        self.stats = None
        if len(rows):
            self.stats = step_statistics(
                rows, self.cols_fe, self.cols_e12, self.cols_e11, self.cols_tau4, self.passivity
            )
        self._update_metrics(rows, features[0])
        new_position = last[self.cols["xs"]]
        nominal = self.contour.arc_progress(self.position, new_position)
        self.position = new_position.copy()
        self.nominal_arc += nominal
        arc = nominal * self.direction * self.contour.direction
        before = self.potential(self.arc)
        self.arc += arc
        m = self.metrics
        m["arc_length_m"] = self.arc
        m["progress_laps"] = self.arc / self.perimeter
        return arc, self.potential(self.arc) - before

    def termination(self, rows, distance) -> str | None:
        if self.sim.status != 0:
            return self.sim.reason
        limits = self.config["termination"]
        contact = float(self.stats[0]) if self.stats is not None else 0.0
        if not (math.isfinite(contact) and math.isfinite(distance)):
            return "non_finite"
        if contact > limits["max_contact_force"]:
            return "contact_force_limit"
        if abs(distance) > limits["max_contour_error"]:
            return "left_contour"
        return None

    def terms(self, arc_and_gain, distance, rows, terminated) -> dict:
        """The terms every role shares (the failure term is set by :meth:`failure`)."""
        arc, gain = arc_and_gain
        r = self.config["reward"]
        e12 = rows[:, self.cols["e12"]]
        coordination = (
            math.sqrt(float(np.max(np.einsum("ij,ij->i", e12, e12)))) if len(rows) else 0.0
        )
        speed = arc / self.dt
        return {
            "progress": gain,
            "alive": 1.0,
            "speed": -min(((speed - self.pace) / self.pace) ** 2, 1.0),
            "contour_error": -math.sqrt(min(abs(distance) / r["contour_error_scale"], 1.0)),
            "coordination": -min(coordination / r["coordination_scale"], 1.0),
            "failure": 0.0,
        }

    def failure(self, terms: dict, weights: dict, steps_done: int) -> float:
        """The failure term: the progress still to earn (the potential left to ``G``).
        The steps left would each have earned ``alive`` (at least the sum of the cost
        weights) on top, so quitting forfeits more than any way of staying could lose."""
        return -(self.potential(self.goal) - self.potential(self.arc))

    @staticmethod
    def resolve_weights(weights: dict) -> dict:
        """The reward weights with ``alive`` resolved: null gives the sum of the cost
        terms' weights, so that no step's reward but by progress is negative."""
        resolved = dict(weights)
        if resolved.get("alive") is None:
            resolved["alive"] = sum(
                v
                for k, v in weights.items()
                if not k.endswith("_scale") and k not in ("progress", "alive", "failure")
            )
        return resolved

    def observation(self, row, features, t: float) -> np.ndarray:
        """The task part of every id's observation (15 entries, each in [-1, 1])."""
        distance, tangent, phase = features
        sim, cols = self.sim, self.cols
        outward = np.array([tangent[1], -tangent[0]]) * self.contour.direction
        velocity = row[cols["xs_dot"]]
        xm = row[cols["xm"]]
        e12 = row[cols["xs"]] - xm
        e11 = row[cols["xid"]] - xm
        _, fe = sim.observed_forces(row)
        pace = self.contour.pace  # the task's (an assistant does not know the human's)
        lead = (self.nominal_arc - pace * t) / (pace * SCHEDULE_SCALE)
        out = np.empty(15)
        out[0] = math.tanh(distance / DISTANCE_SCALE)
        out[1:3] = tangent
        out[3], out[4] = math.cos(phase), math.sin(phase)
        out[5] = math.tanh(float(velocity @ tangent) / (2.0 * pace))
        out[6] = math.tanh(float(velocity @ outward) / (2.0 * pace))
        out[7:9] = _squash(e12, ERROR_SCALE)
        out[9:11] = _squash(e11, ERROR_SCALE)
        out[11:13] = _squash(fe, FORCE_SCALE)
        out[13] = math.tanh(lead)
        out[14] = max(0.0, 1.0 - t / self.config["episode_length"])
        return out

    def _update_metrics(self, rows, distance: float) -> None:
        m = self.metrics
        m["contour_error_max_m"] = max(m["contour_error_max_m"], abs(distance))
        m["contour_error_sq_sum"] += distance**2
        if self.stats is None:
            return
        st = self.stats
        m["tracking_error_max_m"] = max(m["tracking_error_max_m"], float(st[2]))
        m["coordination_error_max_m"] = max(m["coordination_error_max_m"], float(st[1]))
        m["passivity"] = float(rows[-1, self.passivity])
        m["passivity_min"] = min(m["passivity_min"], float(st[7]))
        m["peak_tau_master_Nm"] = np.maximum(m["peak_tau_master_Nm"], st[3:5])
        m["peak_tau_slave_Nm"] = np.maximum(m["peak_tau_slave_Nm"], st[5:7])
        m["peak_contact_force_N"] = max(m["peak_contact_force_N"], float(st[0]))

    def metrics_view(self, steps: int) -> dict:
        m = dict(self.metrics)
        m["contour_error_rms_m"] = math.sqrt(m.pop("contour_error_sq_sum") / max(steps, 1))
        return m
