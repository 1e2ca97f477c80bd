"""The station hopper: the rule a researcher writes for AssistedGoal in an afternoon
(docs/scoring.md, "Baselines"): hop to the next station in the way the hand pushes,
hold where it stops pushing. It reads the observation alone, by name.
"""

from __future__ import annotations

import math

import numpy as np

from teleop_gym.learning.goal_inference import goal_stations
from teleop_gym.learning.levers import check_ranges, goal_action, hand_along


class StationHopper:
    """``station_hopper[:IMPULSE[:LEAK[:NEAR[:GOAL_TIME]]]]``: a push begins where the
    leaky impulse of the hand along the contour (the hand force's tangential part
    integrated with a leak of time constant ``leak`` [s]) passes ``impulse`` [N s]
    either way; at each beginning it targets the nearest station more than ``near``
    [m] ahead in the push's way, and while the push goes on past a target it hops on
    to the next. It drives to its target with the oracle's goal law (the arc left
    over ``goal_time`` [s]) and holds there until the next push.

    Args:
        env: an AssistedGoal environment (unwrapped), for its stations and task.
        impulse: the push's threshold [N s]; a push ends below half of it.
        leak: the impulse's leak time constant [s].
        near: a station within this arc [m] counts as reached.
        goal_time: the goal law's time constant [s].
    """

    # the defaults: tuned on the training population's selection seeds (docs/scoring.md)
    def __init__(self, env, impulse=0.7, leak=0.2, near=0.03, goal_time=0.3):
        goals = goal_stations(env, "station_hopper")
        check_ranges(
            "station_hopper",
            {
                "impulse": (impulse, impulse > 0.0, "> 0 [N s]"),
                "leak": (leak, leak > 0.0, "> 0 [s]"),
                "near": (near, near > 0.0, "> 0 [m]"),
                "goal_time": (goal_time, goal_time > 0.0, "> 0 [s]"),
            },
        )
        names = env.observation_names()
        self.time_left = names.index("time_left")
        self.station_cos, self.station_sin = names.index("station_cos"), names.index("station_sin")
        self.stations = int(goals)
        self.angles = 2.0 * math.pi * np.arange(self.stations) / self.stations
        self.radius, self.direction = float(env.task.vector[2]), float(env.task.direction)
        self.pace, self.max_force = float(env.task.pace), float(env.config["max_correction_force"])
        self.damping = float(env.sim.controller.target.damping)
        self.dt = float(env.config["dt_agent"])
        self.impulse, self.leak, self.near = float(impulse), float(leak), float(near)
        self.goal_time = float(goal_time)
        self.reset()

    def reset(self) -> None:
        self.impulse_now, self.pushing, self.target = 0.0, 0.0, 0  # it starts at station 0

    def gaps(self, observation) -> np.ndarray:
        """Each station's arc [m] from the slave along the task's direction."""
        here = math.atan2(
            float(observation[self.station_sin]), float(observation[self.station_cos])
        )
        wrapped = (self.angles - here + math.pi) % (2.0 * math.pi) - math.pi
        return wrapped * self.radius * self.direction

    def _next_station(self, gaps, sense: float) -> int:
        ahead = gaps * sense
        ahead = np.where(ahead > self.near, ahead, np.inf)
        return int(np.argmin(ahead))

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        start = bool(np.asarray(episode_start).any()) if episode_start is not None else False
        if start or float(observation[self.time_left]) >= 1.0:  # a new episode
            self.reset()
        gaps = self.gaps(observation)
        self.impulse_now = self.impulse_now * math.exp(-self.dt / self.leak)
        self.impulse_now += hand_along(observation) * self.dt
        sense = math.copysign(1.0, self.impulse_now)
        if abs(self.impulse_now) > self.impulse:
            reached = abs(gaps[self.target]) < self.near
            if sense != self.pushing or reached:
                self.target = self._next_station(gaps, sense)  # a push begins, or goes on
            self.pushing = sense
        elif abs(self.impulse_now) < 0.5 * self.impulse:
            self.pushing = 0.0
        action = goal_action(
            float(gaps[self.target]),
            self.goal_time,
            self.pace,
            self.damping,
            self.max_force,
            observation,
        )
        return action, state
