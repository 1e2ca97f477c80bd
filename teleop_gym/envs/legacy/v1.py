"""The first release's task (ids -v0 and -v1), kept unchanged so that their episodes
stay the same: a clipped progress term, a fixed failure penalty, unbounded
observations with near-duplicate positions (see each class's version history).
The current ids (-v2, AssistedIntent-v1) are in contour.py and assist.py.
"""

from __future__ import annotations

import math

import numpy as np

from teleop_gym.envs.base import TeleopEnv, base_config
from teleop_gym.envs.roles import Role, operator_hand
from teleop_gym.envs.task import new_metrics
from teleop_gym.simulation.build import default_config as simulation_config
from teleop_gym.simulation.sim import Simulation

FORCE_SCALE = 10.0  # [N] observation scale of forces
POSITION_SCALE = 1.0  # [m]
VELOCITY_SCALE = 1.0  # [m/s]


def legacy_base_config() -> dict:
    """The current environments' base config with the first release's 20 s episodes
    (the simulation schema's ``episode_length``)."""
    config = base_config()
    config["episode_length"] = simulation_config()["episode_length"]
    return config


class LegacyEpisodeTask:
    """Trace the contour at the pace, in the world, within the termination limits."""

    def __init__(self, sim: Simulation, config: dict):
        self.sim, self.config = sim, config
        self.contour = sim.task  # the geometry
        self.pace_step = sim.task.pace * config["dt_agent"]  # [m] arc at the pace per step
        self.perimeter = sim.task.perimeter()
        self.index = {k: sim.signal_index(k) for k in ("xs", "e11", "e12", "FE", "tau_m", "tau_s")}
        self.passivity = sim.column["P"]

    def reset(self, *_intent) -> None:
        self.position = self.sim.slave_position()
        # the first release called the summed reward "score" (the current ids: "return")
        self.metrics = {("score" if k == "return" else k): v for k, v in new_metrics().items()}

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

    def add_return(self, reward: float) -> None:
        self.metrics["score"] += reward

    def metrics_view(self, steps: int) -> dict:
        m = dict(self.metrics)
        m["contour_error_rms_m"] = math.sqrt(m.pop("contour_error_sq_sum") / max(steps, 1))
        return m


class LegacyOperatorRole(Role):
    """The agent's action ``a`` in [-1, 1]^2 is the hand force ``max_hand_force * a``."""

    def apply(self, action, env) -> None:
        env.sim.set_hand_force(self.config["max_hand_force"] * action)

    def terms(self, env, action, task_terms) -> dict:
        terms = dict(task_terms)
        return {
            "progress": terms.pop("progress"),
            "contour_error": terms.pop("contour_error"),
            "effort": -0.5 * float(action @ action),
            **terms,
        }


class LegacyAssistantRole(Role):
    """The operator of ``config["operator"]`` holds the master; the agent's action is
    ``(gamma lever, target force)``."""

    action_size = 3

    def reset(self, env) -> None:
        # the simulator reset the operator with the episode's generator
        self.gamma = float(self.config["velocity_field"]["gamma"])
        self.target_force = np.zeros(2)
        self.hand_force = np.zeros(2)

    def apply(self, action, env) -> None:
        sim = env.sim
        self.gamma = 0.5 * (float(action[0]) + 1.0)
        self.target_force = self.config["max_correction_force"] * action[1:3]
        sim.set_gamma(self.gamma)
        sim.set_target_force(self.target_force)
        self.hand_force = operator_hand(env, self.config["max_hand_force"])

    def observation_names(self) -> list[str]:
        return ["FH_x", "FH_y", "action_gamma", "action_u_x", "action_u_y"]

    def observation(self, env, row) -> list:
        hand, _ = env.sim.observed_forces(row)
        return [hand / FORCE_SCALE, env.previous_action]

    def terms(self, env, action, task_terms) -> dict:
        limit = self.config["max_hand_force"]
        if self.hand_force is not None:
            effort = (float(np.linalg.norm(self.hand_force)) / limit) ** 2
        else:  # the mean over the step's ticks of the hand force the plant received
            rows = env.step_rows
            hand = rows[:, env.sim.signal_index("FH")] if len(rows) else np.zeros((1, 2))
            effort = float(np.mean(np.sum(hand**2, axis=1))) / limit**2
        correction = self.target_force / self.config["max_correction_force"]
        return {
            **task_terms,
            "human_effort": -effort,
            "assist_effort": -0.5 * (self.gamma**2 + float(correction @ correction)),
        }

    def info(self) -> dict:
        return {"gamma": self.gamma, "target_force": self.target_force.copy()}


class LegacyObservation:
    """The first release's observation (indices 0-19, then the role's)."""

    observation_bounds = (-np.inf, np.inf)

    def observation_names(self) -> list[str]:
        return [
            "xm_x",
            "xm_y",
            "xm_dot_x",
            "xm_dot_y",
            "xs_x",
            "xs_y",
            "xs_dot_x",
            "xs_dot_y",
            "xid_x",
            "xid_y",
            "xid_dot_x",
            "xid_dot_y",
            "contour_distance",
            "tangent_x",
            "tangent_y",
            "phase_cos",
            "phase_sin",
            "progress",
            "FE_x",
            "FE_y",
        ] + self.role.observation_names()

    def task_observation(self, row, features=None) -> np.ndarray:
        """The observation's task part (indices 0-19 of every id) at a log row."""
        return np.concatenate(
            [np.asarray(p, dtype=np.float64) for p in self._task_parts(row, features)]
        ).astype(np.float32)

    def _task_parts(self, row, features=None) -> list:
        sim = self.sim
        if features is None:
            features = self.episode_task.features(row)
        distance, tangent, phase = features
        _, environment_force = sim.observed_forces(row)
        return [
            sim.signal(row, "xm") / POSITION_SCALE,
            sim.signal(row, "xm_dot") / VELOCITY_SCALE,
            sim.signal(row, "xs") / POSITION_SCALE,
            sim.signal(row, "xs_dot") / VELOCITY_SCALE,
            sim.signal(row, "xid") / POSITION_SCALE,
            sim.signal(row, "xid_dot") / VELOCITY_SCALE,
            [distance / self.config["reward"]["contour_error_scale"]],
            tangent,
            [math.cos(phase), math.sin(phase)],
            [self.episode_task.metrics["progress_laps"]],
            environment_force / FORCE_SCALE,
        ]

    def _observation(self, row, features=None) -> np.ndarray:
        """The observation at a log row; ``features`` are the slave's contour features."""
        parts = self._task_parts(row, features) + self.role.observation(self, row)
        return np.concatenate([np.asarray(p, dtype=np.float64) for p in parts]).astype(np.float32)

    def _end_step(self, a: np.ndarray, done: int):
        """The first release's step after the ticks (the legacy task, in Python)."""
        rows = self.step_rows = self._log[:done]
        task = self.episode_task
        features = self.last_features = task.features(self.last_row)
        arc = task.advance(rows, self.last_row, features)
        self.steps += 1
        reason = task.termination(rows, features[0])
        terminated = reason is not None
        truncated = not terminated and self.steps >= self.max_steps
        terms = self.role.terms(self, a, task.terms(arc, features[0], rows, terminated))
        return self._finish_step(a, done, terms, reason, terminated, truncated)


class LegacyContourFollowingEnv(LegacyObservation, TeleopEnv):
    """The agent's hand force on the master makes the slave trace a contour.

    The sampled-data teleoperator (controller at ``dt_control`` = 1 ms, RK4 plant)
    runs ``dt_agent / dt_control`` ticks per step with the agent's force held.  The
    slave must trace the task contour (default: the paper circle, r = 1 m about the
    base, counter-clockwise like its velocity field) at ``contour.pace`` in the
    chosen world.  The target system starts aligned with the master and the slave
    on the master (docs/model.md 5a), so no controller starts with a transient.

    ## Action space
    ``Box(-1, 1, (2,), float32)``: the hand force ``F_H = max_hand_force * a`` [N]
    (default 10 N) on the master, in the base frame. A NaN or infinite action raises
    ``ValueError``; an action outside the box is clipped and counted
    (``info["clipped_actions"]``).

    ## Observation space
    ``Box(-inf, inf, (22,), float32)``:

    | index | component | unit | scale |
    |---|---|---|---|
    | 0-1 | master end-effector position xm | m | 1 m |
    | 2-3 | master velocity xm' | m/s | 1 m/s |
    | 4-5 | slave end-effector position xs | m | 1 m |
    | 6-7 | slave velocity xs' | m/s | 1 m/s |
    | 8-9 | target system position xi_d (master part) | m | 1 m |
    | 10-11 | target system velocity xi_d' | m/s | 1 m/s |
    | 12 | slave's signed distance to the contour (+ outside) | m | reward.contour_error_scale (0.05 m) |
    | 13-14 | unit tangent of the contour at the slave, along the task direction | 1 | 1 |
    | 15-16 | cos, sin of the slave's polar angle about the contour centre | 1 | 1 |
    | 17 | progress along the contour since reset | laps | 1 |
    | 18-19 | F_E as the controller knows it: measured (MIF, SP-SD+), the observer's estimate -Fhat_3:4 (UMIF) | N | 10 N |
    | 20-21 | previous action | 1 | 1 |

    ## Reward
    ``sum_k reward[k] * term_k`` with the terms in ``info["reward_terms"]``:

    - ``progress``: arc length gained along the task direction over the step, over
      ``pace * dt_agent``, clipped to [-1, 1] (weight 1);
    - ``contour_error``: ``-|d| / contour_error_scale``, d the slave's distance (weight 1);
    - ``effort``: ``-|a|^2 / 2`` (weight 0.05);
    - ``coordination``: ``-max |e12| / coordination_scale`` over the step's ticks (weight 0.1);
    - ``failure``: -1 on a terminating failure (weight 20).

    ## Episode end
    Terminated, with ``info["termination_reason"]``: ``workspace_boundary`` (an arm
    near its singularity), ``non_finite``, ``runaway``, ``target_unreachable``
    (SP-SD+), ``contact_force_limit`` (|F_E| above ``termination.max_contact_force``,
    50 N), ``left_contour`` (distance above ``termination.max_contour_error``,
    0.5 m). Truncated at ``episode_length`` (20 s, 1000 steps), reason ``time_limit``;
    the environment owns its time limit (no TimeLimit wrapper in the registration).

    ## Info
    ``t``, ``metrics`` (arc length, laps, contour error max and RMS, tracking and
    coordination error max, passivity integral and its minimum, peak joint torques,
    peak contact force, score), ``F_H``, ``F_E``, ``controller_signals`` (UMIF ``Fhat_1..4``, SP-SD+ ``limited``), ``world`` (pymunk
    scenes: proxy, contact force, penetration), ``reward_terms``, ``reward_weights``.

    ## Version history
    - v2: the redesigned task (teleop_gym.envs.contour / assist); this class keeps v1.
    - v1: ``reset(seed=...)`` draws the start (a phase anywhere on the contour, a
      normal offset within 2 cm); no registered TimeLimit (the episode ends at
      ``episode_length``); a step after any end raises until ``reset``.
    - v0: first release (a fixed start), still registered.

    The full page: docs/envs/.
    """

    role_class = LegacyOperatorRole
    task_class = LegacyEpisodeTask

    @classmethod
    def default_config(cls) -> dict:
        config = legacy_base_config()
        config["reward"] = {
            "progress": 1.0,
            "contour_error": 1.0,
            "effort": 0.05,
            "coordination": 0.1,
            "failure": 20.0,
            "contour_error_scale": 0.05,
            "coordination_scale": 0.01,
        }
        return config


class LegacyAssistedContourEnv(LegacyObservation, TeleopEnv):
    """A scripted human operator holds the master; the agent shapes the assistance.

    The operator (``operator.type``: ``pursuit``, a human model with reaction delay,
    neuromuscular lag, tremor and a force limit; or the paper's open-loop force)
    supplies F_H every step. The agent blends the velocity-field assist of [TMDB]
    and adds a correction to the target system's input, the two levers a
    shared-autonomy scheme has over an admittance-type teleoperator.

    ## Action space
    ``Box(-1, 1, (3,), float32)``:

    | index | lever | mapping |
    |---|---|---|
    | 0 | assist gain gamma on the velocity field (docs/model.md 3b) | ``gamma = (a0 + 1) / 2`` in [0, 1] |
    | 1-2 | additive force on the target system's input | ``max_correction_force * a[1:3]`` [N] (5 N) |

    NaN or infinite actions raise ``ValueError``; actions outside the box are
    clipped and counted.

    ## Observation space
    ``Box(-inf, inf, (25,), float32)``: indices 0-19 as in ContourFollowing-v1, then

    | index | component | unit | scale |
    |---|---|---|---|
    | 20-21 | the operator's F_H as the controller knows it: measured (MIF, SP-SD+), estimated ``Fhat_1:2 + Fhat_3:4`` (UMIF) | N | 10 N |
    | 22-24 | previous action | 1 | 1 |

    ## Reward
    ``progress``, ``contour_error``, ``coordination`` and ``failure`` as in
    ContourFollowing-v1 (weights 1, 1, 0.1, 20), plus ``human_effort``:
    ``-(|F_H| / max_hand_force)^2`` (weight 0.2: the operator should not have to
    fight the assist) and ``assist_effort``: ``-(gamma^2 + |u / max_correction_force|^2) / 2``
    (weight 0.05: help no more than needed).

    ## Episode end and info
    As ContourFollowing-v1; ``info`` also carries ``gamma`` and ``target_force``.

    ## Version history
    - v2: the redesigned task (teleop_gym.envs.contour / assist); this class keeps v1.
    - v1: ``reset(seed=...)`` draws the start (a phase anywhere on the contour, a
      normal offset within 2 cm); no registered TimeLimit (the episode ends at
      ``episode_length``); a step after any end raises until ``reset``.
    - v0: first release (a fixed start), still registered.

    The full page: docs/envs/.
    """

    role_class = LegacyAssistantRole
    task_class = LegacyEpisodeTask

    @classmethod
    def default_config(cls) -> dict:
        config = legacy_base_config()
        config["max_correction_force"] = 5.0  # [N]
        config["operator"]["type"] = "pursuit"
        config["reward"] = {
            "progress": 1.0,
            "contour_error": 1.0,
            "coordination": 0.1,
            "failure": 20.0,
            "human_effort": 0.2,
            "assist_effort": 0.05,
            "contour_error_scale": 0.05,
            "coordination_scale": 0.01,
        }
        return config
