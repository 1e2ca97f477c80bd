"""AssistedGoal: which station is the human after? An assist task that needs inference
over time (docs/envs/, docs/scoring.md)."""

from __future__ import annotations

import math

import numpy as np

from teleop_gym.core.config import require
from teleop_gym.envs.assist import AssistedIntentEnv
from teleop_gym.envs.assist_step import PROGRESS_BOUND  # its compiled step's bound too
from teleop_gym.envs.roles import AssistantRole
from teleop_gym.envs.task import EpisodeTask
from teleop_gym.operators.base import intent_holder

COST_TERMS = ("contour_error", "coordination", "human_effort", "lever_rate", "field_jolt")


class GoalTask(EpisodeTask):
    """The contour task's arithmetic, without its own progress, speed or ``alive``
    (the goal role scores the progress toward the human's goal), and a failure that
    forfeits the worst that every step left could have been."""

    @staticmethod
    def resolve_weights(weights: dict) -> dict:
        return dict(weights)

    def failure(self, terms: dict, weights: dict, steps_done: int) -> float:
        """``-(steps left) * (PROGRESS_BOUND * w_goal + the cost weights) / w_failure``:
        every step left at its worst (going from the goal as fast as the clip allows,
        every cost at -1), so that quitting never beats staying."""
        worst = PROGRESS_BOUND * weights["goal_progress"] + sum(weights[k] for k in COST_TERMS)
        return -(self.max_steps - steps_done) * worst / max(weights["failure"], 1e-12)


class GoalRole(AssistantRole):
    """The assist's levers of AssistedContour; it also sees where it is relative to the
    stations (the phase from station 0, where the episode starts); its reward is the
    progress toward the human's hidden goal station."""

    # its step in the assistant's compiled call, with its progress, reward and station
    # entries (teleop_gym/envs/assist_step.py: the arithmetic of goal_progress,
    # station_entries and AssistedIntentEnv.goal_arc below)
    compiled_assist_step = "goal"

    def start(self, env) -> None:
        super().start(env)
        xs = env.sim.slave_position()
        center = env.task.vector[0:2]
        self.start_phase = math.atan2(xs[1] - center[1], xs[0] - center[0])  # station 0
        self.previous_xs = xs.copy()

    def observation_names(self) -> list[str]:
        return [*super().observation_names(), "station_cos", "station_sin"]

    def station_entries(self, env, row) -> tuple[float, float]:
        """The observation's last two entries at a log row: cos, sin of the slave's
        phase from station 0."""
        xs = row[env.slave_columns]
        center = env.task.vector[0:2]
        phase = math.atan2(xs[1] - center[1], xs[0] - center[0]) - self.start_phase
        return math.cos(phase), math.sin(phase)

    def observation(self, env, row) -> list:
        return [*super().observation(env, row), np.array(self.station_entries(env, row))]

    @staticmethod
    def goal_progress(env, before_xs, xs) -> float:
        """goal_progress from the slave at ``before_xs`` to ``xs``: the decrease of its
        arc to the goal in force, over the task pace's arc per step, clipped."""
        progress = 0.0
        before, now = env.goal_arc(before_xs), env.goal_arc(xs)
        if before is not None and now is not None:  # both against the goal in force now
            step = env.task.pace * env.config["dt_agent"]
            progress = (abs(before) - abs(now)) / step
        return min(max(progress, -PROGRESS_BOUND), PROGRESS_BOUND)

    def terms(self, env, action, task_terms) -> dict:
        effort, rate, jolt = self.assist_costs(env)
        xs = env.last_row[env.slave_columns]
        progress = self.goal_progress(env, self.previous_xs, xs)
        self.previous_xs = xs.copy()
        return {
            "goal_progress": progress,
            "contour_error": task_terms["contour_error"],
            "coordination": task_terms["coordination"],
            "human_effort": effort,
            "lever_rate": rate,
            "field_jolt": jolt,
            "failure": task_terms["failure"],
        }


class AssistedGoalEnv(AssistedIntentEnv):
    """The human goes from station to station on the contour; the assist must work out
    which one it is after.

    ``stations`` (``operator.human.goals``, default 6) are evenly spaced on the
    contour from where the episode starts (station 0). The scripted human
    (docs/operators.md, goals mode) draws each trip's goal among the other stations,
    hidden, goes there the shorter way round (either way to the opposite one) at its
    own pace (``pace_factor`` 0.6 of the task's, within +-40 %), holds there for 1-2 s
    and draws the next; on the way it changes its mind at 0.05 per second. The
    device is AssistedIntent-v1's heavy one (target damping 40 N s/m), so the human
    alone is slow, and an assist that knows the goal carries it there at up to the
    field's drive plus the target force's share (1.5 task paces).

    The direction of the hand force tells which half of the contour the goal lies in
    at once; which of the stations on that side it is shows only over time (the human
    going on past a station, or holding at one). A follower that copies the slave's
    motion never runs ahead of the human; an assist that guesses a station and runs
    there pays for every metre past the goal.

    In v1 the human signals and then lets go (``operator.human.goal_release`` 0.5 s,
    ``release_gain`` 0, ``release_tolerance`` 0.15 m; docs/operators.md): it pushes
    toward its goal for 0.5 s, then rests its hand without force and leaves the trip
    and the hold to the assist. It takes over (and signals again) where the slave is
    0.15 m off where it means it to be, or stops anywhere but at its goal; where the
    slave stops within 0.15 m of the goal it has arrived. After the signal the motion
    no longer shows the goal: an assist must remember the signal and infer it. In v0
    the human steers all the way and brakes at its goal, so that amplifying its
    motion takes about 90 % of the oracle's gain.

    ## Action space
    As AssistedContour-v2: four rate-limited levers (the field's pull, its drive along
    the contour, a force on the target system).

    ## Observation space
    ``Box(-1, 1, (23,), float32)``: AssistedContour-v2's 21 entries, then the slave's
    polar phase from station 0 as ``cos``, ``sin`` (21-22): the stations are at the
    multiples of ``2 pi / stations``. The goal is never observed.

    ## Reward
    No constant term; weights in ``reward``:

    - ``goal_progress`` (1): the step's decrease of the slave's arc distance to the
      human's goal in force, over the task pace's arc per step (one step toward the
      goal at the task pace earns 1; away from it costs), clipped to +-2; while the
      human holds at a station, that station is the goal; when it draws a new goal
      both ends of the step are measured to the new one (a new goal earns nothing);
    - ``contour_error`` (1), ``coordination`` (0.2) as ContourFollowing-v2, and
      ``human_effort`` (0.5), ``lever_rate`` (0.05), ``field_jolt`` (0.1) as
      AssistedContour-v2, each in [-1, 0];
    - ``failure`` (1): a failure forfeits every step left at its worst (``-2 - the cost
      weights`` each), so quitting never pays.

    ``info["goals_reached"]``: the stations the human has reached this episode.

    ## Episode end
    As AssistedContour-v2 (30 s).

    ## Version history
    - v3: the human drawn from the populations' version 2 (configs/populations/
      goals-v2.yaml: its humans react, hold their arm and tremble as people do), the
      target system in two RK4 sub-steps a tick and its field's ellipse squared by
      products (``velocity_field.square: product``); references of its own.
    - v2: the human drawn per episode from a population (version 1: goals.yaml), the
      held-out one by default; references per population.
    - v1: the human signals and lets go (its goal hidden from its motion); references
      of its own (configs/references/AssistedGoal-v1.yaml).
    - v0: first release: the human steers all the way (in LEGACY_ENV_IDS).

    The full page: docs/envs/.
    """

    role_class = GoalRole
    task_class = GoalTask

    @classmethod
    def default_config(cls) -> dict:
        config = super().default_config()
        config["target_system"]["damping"] = 40.0  # AssistedIntent-v1's heavy device
        human = config["operator"]["human"]
        human["goals"] = 6
        human["pace_factor"] = 0.6
        human["goal_change"] = 0.05  # [1/s]
        # a population (configs/populations/goals.yaml: train, heldout) draws the human
        # per episode in place of human_presets (v2: heldout), from the populations'
        # version population_version (1: configs/populations/goals.yaml, v2's; 2:
        # goals-v2.yaml, v3's, aligned with people: docs/human.md)
        config["operator"]["population"] = None
        config["operator"]["population_version"] = 1
        config["reward"] = {
            "goal_progress": 1.0,
            "contour_error": 1.0,
            "coordination": 0.2,
            "human_effort": 0.5,
            "lever_rate": 0.05,
            "field_jolt": 0.1,
            "failure": 1.0,
            "contour_error_scale": 0.5,  # [m] the termination distance
            "coordination_scale": 0.005,  # [m]
        }
        return config

    def _check(self, config: dict) -> None:
        super()._check(config)
        goals = config["operator"]["human"]["goals"]
        require(
            config["operator"]["type"] == "human" and isinstance(goals, int) and goals >= 3,
            "operator.human.goals",
            goals,
            "a human with 3-24 stations (AssistedGoal's task is which station)",
        )
        population = config["operator"]["population"]
        from teleop_gym.operators.population import population_file, population_names

        file = population_file(config["operator"]["population_version"])
        if population is not None:
            known = population_names(file)
            require(
                population in known, "operator.population", population, f"one of {known} or null"
            )
            require(
                not config.get("human_presets"),
                "human_presets",
                config.get("human_presets"),
                f"[] with operator.population {population!r} (the population draws the human)",
            )
        missing = sorted({"goal_progress", "failure", *COST_TERMS} - set(config["reward"]))
        require(not missing, "reward", sorted(config["reward"]), f"the weights {missing} too")

    def _info(self, extra: dict) -> dict:
        info = super()._info(extra)
        info["goals_reached"] = self.goals_reached()
        return info

    def goals_reached(self) -> int:
        """The stations the human has reached this episode."""
        events = intent_holder(self.sim.operator).events
        return sum(1 for _, kind in events if kind.startswith("at "))
