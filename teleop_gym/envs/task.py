"""The contour-following task of an episode (ids -v2 and AssistedIntent-v0, -v1).

The geometry (contour, direction, pace, closest points) is
:class:`teleop_gym.model.contour_task.ContourTask`; this adds what an episode needs, read from the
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
from numba import prange

from teleop_gym.core.jit import kernel, parallel_kernel
from teleop_gym.model.contours import closest_point, contour_features
from teleop_gym.simulation.sim import Simulation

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


M_ARC, M_LAPS, M_CONTOUR_MAX, M_CONTOUR_SQ, M_TRACKING_MAX, M_COORDINATION_MAX = range(6)
M_PASSIVITY, M_PASSIVITY_MIN, M_TAU_MASTER, M_TAU_SLAVE, M_CONTACT, M_RETURN = 6, 7, 8, 10, 12, 13
METRIC_LAYOUT = (  # the running metrics (the first release's names): index, entries
    ("arc_length_m", M_ARC, 1),
    ("progress_laps", M_LAPS, 1),
    ("contour_error_max_m", M_CONTOUR_MAX, 1),
    ("contour_error_sq_sum", M_CONTOUR_SQ, 1),
    ("tracking_error_max_m", M_TRACKING_MAX, 1),
    ("coordination_error_max_m", M_COORDINATION_MAX, 1),
    ("passivity", M_PASSIVITY, 1),
    ("passivity_min", M_PASSIVITY_MIN, 1),
    ("peak_tau_master_Nm", M_TAU_MASTER, 2),
    ("peak_tau_slave_Nm", M_TAU_SLAVE, 2),
    ("peak_contact_force_N", M_CONTACT, 1),
    ("return", M_RETURN, 1),  # the reward summed so far (the benchmark score is docs/scoring.md's)
)
METRICS_SIZE = 14

# the task's running state (EpisodeTask.state), carried by the step kernel
K_DIRECTION, K_PACE, K_PACE_STEP, K_GOAL, K_ARC, K_NOMINAL, K_POSITION = 0, 1, 2, 3, 4, 5, 6
STATE_SIZE = 8
# the constants of an episode's task (EpisodeTask.constants)
C_TASK_DIRECTION, C_DT, C_PERIMETER, C_CONTOUR_SCALE, C_COORDINATION_SCALE = 0, 1, 2, 3, 4
C_TASK_PACE, C_EPISODE_LENGTH, C_FE_SIGN = 5, 6, 7
CONSTANTS_SIZE = 8
# the log columns the kernels read (EpisodeTask.columns): pairs, then the rest
COL_XM, COL_XS, COL_XS_DOT, COL_XID, COL_E12, COL_E11, COL_FE, COL_FE_OBSERVED = range(0, 16, 2)
COL_TAU, COL_P = 16, 20  # four torques (master, slave), the passivity column
COLUMNS_SIZE = 21
# what the step kernel writes (step_into): the features, the step's results, the observation
R_DISTANCE, R_TANGENT, R_PHASE, R_GAIN = 0, 1, 3, 4
R_SPEED, R_CONTOUR_ERROR, R_COORDINATION = 5, 6, 7  # the task's cost terms
R_CONTACT = 8  # peak |F_E| over the step (NaN if not finite; 0 without ticks)
R_OBSERVATION = 9
TASK_OBSERVATION_SIZE = 15  # the task's part of every id's observation
RESULT_SIZE = R_OBSERVATION + TASK_OBSERVATION_SIZE


@kernel
def new_metric_vector():
    return np.zeros(METRICS_SIZE)


@kernel
def _potential(state, arc):
    return min(max(arc, -state[K_GOAL]), state[K_GOAL]) / state[K_PACE_STEP]


@kernel
def _arc_progress(contour, direction, ax, ay, bx, by):
    """The arc [m] gained along ``direction`` from (ax, ay) to (bx, by): the
    tangent-projected displacement of their closest contour points."""
    p = np.empty(2)
    p[0], p[1] = ax, ay
    a = closest_point(contour, p)
    p[0], p[1] = bx, by
    b = closest_point(contour, p)
    _, tangent, _ = contour_features(contour, 0.5 * (a + b), direction)
    return tangent[0] * (b[0] - a[0]) + tangent[1] * (b[1] - a[1])


@kernel
def _tanh_over(x, scale):
    return np.tanh(x / scale)


@kernel
def _features_into(last, contour, cols, consts, result):
    """The slave's contour features at the log row ``last`` into ``result``."""
    p = np.empty(2)
    p[0], p[1] = last[cols[COL_XS]], last[cols[COL_XS + 1]]
    distance, tangent, phase = contour_features(contour, p, consts[C_TASK_DIRECTION])
    result[R_DISTANCE], result[R_TANGENT], result[R_TANGENT + 1] = distance, tangent[0], tangent[1]
    result[R_PHASE] = phase


@kernel
def observe_into(last, contour, cols, consts, state, t, result):
    """The slave's contour features at the log row ``last`` and the task's 15
    observation entries (:attr:`EpisodeTask.observation_names`) into ``result``."""
    _features_into(last, contour, cols, consts, result)
    _observation_into(last, cols, consts, state, t, result)


@kernel
def _observation_into(last, cols, consts, state, t, result):
    """The task's 15 observation entries from the features already in ``result``."""
    direction = consts[C_TASK_DIRECTION]
    distance, phase = result[R_DISTANCE], result[R_PHASE]
    tangent = result[R_TANGENT : R_TANGENT + 2]
    obs = result[R_OBSERVATION : R_OBSERVATION + 15]
    outward0, outward1 = tangent[1] * direction, -tangent[0] * direction
    v0, v1 = last[cols[COL_XS_DOT]], last[cols[COL_XS_DOT + 1]]
    pace = consts[C_TASK_PACE]  # the task's (an assistant does not know the human's)
    obs[0] = np.tanh(distance / DISTANCE_SCALE)
    obs[1], obs[2] = tangent[0], tangent[1]
    obs[3], obs[4] = np.cos(phase), np.sin(phase)
    obs[5] = np.tanh((v0 * tangent[0] + v1 * tangent[1]) / (2.0 * pace))
    obs[6] = np.tanh((v0 * outward0 + v1 * outward1) / (2.0 * pace))
    for i in range(2):
        xm = last[cols[COL_XM + i]]
        obs[7 + i] = _tanh_over(last[cols[COL_XS + i]] - xm, ERROR_SCALE)
        obs[9 + i] = _tanh_over(last[cols[COL_XID + i]] - xm, ERROR_SCALE)
        obs[11 + i] = _tanh_over(consts[C_FE_SIGN] * last[cols[COL_FE_OBSERVED + i]], FORCE_SCALE)
    lead = (state[K_NOMINAL] - pace * t) / (pace * SCHEDULE_SCALE)
    obs[13] = np.tanh(lead)
    obs[14] = max(0.0, 1.0 - t / consts[C_EPISODE_LENGTH])


@kernel
def step_into(rows, last, contour, cols, consts, state, metrics, t, result):
    """One step of the task from its ticks' log ``rows`` (``last``: the last row):
    the features, the metrics (in place), the arc and the potential's gain, the cost
    terms and the observation into ``result`` (the ``R_`` layout)."""
    _features_into(last, contour, cols, consts, result)
    distance = result[R_DISTANCE]
    metrics[M_CONTOUR_MAX] = max(metrics[M_CONTOUR_MAX], abs(distance))
    metrics[M_CONTOUR_SQ] += distance**2
    coordination = 0.0
    result[R_CONTACT] = 0.0
    if rows.shape[0]:
        st = step_statistics(
            rows,
            cols[COL_FE : COL_FE + 2],
            cols[COL_E12 : COL_E12 + 2],
            cols[COL_E11 : COL_E11 + 2],
            cols[COL_TAU : COL_TAU + 4],
            cols[COL_P],
        )
        metrics[M_TRACKING_MAX] = max(metrics[M_TRACKING_MAX], st[2])
        metrics[M_COORDINATION_MAX] = max(metrics[M_COORDINATION_MAX], st[1])
        metrics[M_PASSIVITY] = rows[rows.shape[0] - 1, cols[COL_P]]
        metrics[M_PASSIVITY_MIN] = min(metrics[M_PASSIVITY_MIN], st[7])
        for j in range(2):
            metrics[M_TAU_MASTER + j] = max(metrics[M_TAU_MASTER + j], st[3 + j])
            metrics[M_TAU_SLAVE + j] = max(metrics[M_TAU_SLAVE + j], st[5 + j])
        metrics[M_CONTACT] = max(metrics[M_CONTACT], st[0])
        result[R_CONTACT] = st[0]
        coordination = st[1]
        for k in range(rows.shape[0]):  # a NaN must reach the reward (max drops it)
            if not np.isfinite(rows[k, cols[COL_E12]] + rows[k, cols[COL_E12 + 1]]):
                coordination = np.nan
    bx, by = last[cols[COL_XS]], last[cols[COL_XS + 1]]
    nominal = _arc_progress(
        contour, consts[C_TASK_DIRECTION], state[K_POSITION], state[K_POSITION + 1], bx, by
    )
    state[K_POSITION], state[K_POSITION + 1] = bx, by
    state[K_NOMINAL] += nominal
    arc = nominal * state[K_DIRECTION] * consts[C_TASK_DIRECTION]
    before = _potential(state, state[K_ARC])
    state[K_ARC] += arc
    metrics[M_ARC] = state[K_ARC]
    metrics[M_LAPS] = state[K_ARC] / consts[C_PERIMETER]
    result[R_GAIN] = _potential(state, state[K_ARC]) - before
    pace = state[K_PACE]
    speed = arc / consts[C_DT]
    result[R_SPEED] = -min(((speed - pace) / pace) ** 2, 1.0)
    result[R_CONTOUR_ERROR] = -np.sqrt(min(abs(distance) / consts[C_CONTOUR_SCALE], 1.0))
    result[R_COORDINATION] = -min(coordination / consts[C_COORDINATION_SCALE], 1.0)
    _observation_into(last, cols, consts, state, t, result)


def new_metrics() -> dict:
    """The running metrics of an episode at its start (the first release's names)."""
    return metrics_dict(np.zeros(METRICS_SIZE))


def metrics_dict(m: np.ndarray) -> dict:
    """The metrics vector as the named dict of ``info["metrics"]`` (floats, and arrays
    for the two-entry metrics)."""
    v = m.tolist()  # every entry a float at once
    return {name: v[i] if size == 1 else m[i : i + size].copy() for name, i, size in METRIC_LAYOUT}


def metrics_view(m: np.ndarray, steps) -> dict:
    """``info["metrics"]``: the metrics without the squared sum, then the contour
    error's RMS over the steps; ``m`` one episode's vector (``steps`` an int) or N
    copies' rows (``steps`` an array: each entry an array over the copies)."""
    if m.ndim == 1:
        view = metrics_dict(m)
        view["contour_error_rms_m"] = math.sqrt(view.pop("contour_error_sq_sum") / max(steps, 1))
        return view
    view = {
        name: m[:, i].copy() if size == 1 else m[:, i : i + size].copy()
        for name, i, size in METRIC_LAYOUT
        if i != M_CONTOUR_SQ
    }
    view["contour_error_rms_m"] = np.sqrt(m[:, M_CONTOUR_SQ] / np.maximum(steps, 1))
    return view


def result_features(result: np.ndarray) -> tuple[float, np.ndarray, float]:
    """(signed distance, unit tangent, phase) of the slave from a step's result."""
    return (
        float(result[R_DISTANCE]),
        result[R_TANGENT : R_TANGENT + 2].copy(),
        float(result[R_PHASE]),
    )


class EpisodeTask:
    """Trace the contour at the intended pace, in the world, within the limits.

    The per-step arithmetic is one compiled call (:func:`step_into`) on three
    vectors: ``state`` (the intent, the arc, the last position), ``metric_vector``
    (``METRIC_LAYOUT``) and ``result`` (the step's features, terms and observation).
    """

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
        fe_observed, fe_sign = sim.controller.observed_force_columns(c)
        columns = []
        for k in ("xm", "xs", "xs_dot", "xid", "e12"):
            columns += self.cols[k]
        columns += [c["e11_x"], c["e11_y"], *self.cols["FE"], *fe_observed]
        columns += [c["tau_m1"], c["tau_m2"], c["tau_s1"], c["tau_s2"], c["P"]]
        self.columns = np.array(columns, dtype=np.int64)
        assert self.columns.shape == (COLUMNS_SIZE,)
        r = config["reward"]
        self.constants = np.zeros(CONSTANTS_SIZE)
        self.constants[C_TASK_DIRECTION] = sim.task.direction
        self.constants[C_DT] = self.dt
        self.constants[C_PERIMETER] = self.perimeter
        self.constants[C_CONTOUR_SCALE] = r["contour_error_scale"]
        self.constants[C_COORDINATION_SCALE] = r["coordination_scale"]
        self.constants[C_TASK_PACE] = sim.task.pace
        self.constants[C_EPISODE_LENGTH] = config["episode_length"]
        self.constants[C_FE_SIGN] = fe_sign
        self.vector = sim.task.vector
        self.state = np.zeros(STATE_SIZE)
        self.result = np.zeros(RESULT_SIZE)
        self.metric_vector = np.zeros(METRICS_SIZE)

    def reset(self, direction: float, pace: float) -> None:
        """A new episode with the intent ``direction`` (+1 counter-clockwise), ``pace``."""
        self.state = np.zeros(STATE_SIZE)
        self.state[K_POSITION : K_POSITION + 2] = self.sim.slave_position()
        self.state[K_GOAL] = float(pace) * self.config["episode_length"]  # G [m]
        self.set_intent(direction, pace)
        self.metric_vector = new_metric_vector()

    def set_intent(self, direction: float, pace: float) -> None:
        """The intent in force from now on (a human may reverse or change pace)."""
        s = self.state
        s[K_DIRECTION], s[K_PACE] = float(direction), float(pace)
        s[K_PACE_STEP] = s[K_PACE] * self.dt  # [m] the arc of one step at the pace

    direction = property(lambda self: float(self.state[K_DIRECTION]))
    pace = property(lambda self: float(self.state[K_PACE]))
    goal = property(lambda self: float(self.state[K_GOAL]))
    arc = property(lambda self: float(self.state[K_ARC]))  # s [m] along the intent
    nominal_arc = property(lambda self: float(self.state[K_NOMINAL]))  # along the task's way

    @property
    def metrics(self) -> dict:
        """The running metrics (a snapshot: ``metric_vector`` is the live store)."""
        return metrics_dict(self.metric_vector)

    def add_return(self, reward: float) -> None:
        self.metric_vector[M_RETURN] += reward

    def potential(self, arc: float) -> float:
        return float(_potential(self.state, arc))

    def features(self, row) -> tuple[float, np.ndarray, float]:
        """(signed distance [m], unit tangent along the task's direction, phase [rad])."""
        return self.contour.features(row[self.cols["xs"]])

    def step(self, rows: np.ndarray, last: np.ndarray, t: float) -> np.ndarray:
        """A step's ticks into the metrics and the arc; ``result`` (the ``R_`` layout)."""
        step_into(
            rows,
            last,
            self.vector,
            self.columns,
            self.constants,
            self.state,
            self.metric_vector,
            t,
            self.result,
        )
        return self.result

    def termination(self, rows, distance) -> str | None:
        if self.sim.status != 0:
            return self.sim.reason
        limits = self.config["termination"]
        contact = float(self.result[R_CONTACT]) if len(rows) else 0.0
        if not (math.isfinite(contact) and math.isfinite(distance)):
            return "non_finite"
        if contact > limits["max_contact_force"]:
            return "contact_force_limit"
        if abs(distance) > limits["max_contour_error"]:
            return "left_contour"
        return None

    def terms(self, result, terminated) -> dict:
        """The terms every role shares (the failure term is set by :meth:`failure`)."""
        return {
            "progress": float(result[R_GAIN]),
            "alive": 1.0,
            "speed": float(result[R_SPEED]),
            "contour_error": float(result[R_CONTOUR_ERROR]),
            "coordination": float(result[R_COORDINATION]),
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
        """The task part of every id's observation (15 entries, each in [-1, 1]) at a
        log row (``features`` are recomputed from it)."""
        result = np.zeros(RESULT_SIZE)
        observe_into(row, self.vector, self.columns, self.constants, self.state, t, result)
        return result[R_OBSERVATION:]

    def metrics_view(self, steps: int) -> dict:
        return metrics_view(self.metric_vector, steps)


def _step_batch(rows, done, lasts, contour, cols, consts, states, metrics, t, results):
    """:func:`step_into` for every copy i of a vector environment (``rows[i, :done[i]]``
    its step's ticks, ``lasts[i]`` its last row), the copies on every core; each copy
    runs exactly the single environment's arithmetic."""
    for i in prange(rows.shape[0]):
        step_into(
            rows[i, : done[i]],
            lasts[i],
            contour,
            cols,
            consts[i],
            states[i],
            metrics[i],
            t[i],
            results[i],
        )


step_batch = parallel_kernel(_step_batch)
