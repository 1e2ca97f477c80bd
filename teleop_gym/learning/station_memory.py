"""What the hand has said at AssistedGoal's stations, kept from the observation alone
(docs/reports/2026-12-24-assistedgoal-learners.md, "A learner with the station memory"): the station
oracle's hand rule and a learned assist's memory
(:class:`teleop_gym.learning.goal_belief.GoalBelief`)."""

from __future__ import annotations

import math

import numpy as np


class StationMemory:
    """What the hand has said at the stations, kept from the observation alone: the
    memory a station search needs (docs/scoring.md, "What the oracle knows"), as
    features for a learned assist. Each step it reads the hand force along the
    contour (observation 15-16 on the tangent 1-2), the slave's tangential speed and
    each station's arc (:meth:`GoalInferenceAssist.gaps`). A *push* is the hand's
    leaky impulse (the force where beyond ``dead`` [N], time constant ``tau`` [s])
    rising past ``impulse`` [N s] one way: a signal or a takeover (0.5-1.5 N s), not
    the hand's sag after one nor, mostly, a noisy pilot's spikes of either sign. It
    keeps:

    - ``way``: the trip's direction along the task's (+1, -1; 0 before any push): the
      last push's;
    - the station the slave is at (within ``near`` [m], or stopped, under a fifth of
      the task pace, within ``reach`` [m]: the v1 human's release tolerance, where it
      takes a stop for an arrival), and since it arrived: the time there, the time the
      hand pushed beyond ``dead`` along ``way`` and the time against it;
    - the time since the hand last pushed beyond ``dead``;
    - the time the hand has pushed beyond ``dead`` against the slave's motion (over a
      fifth of the task pace) without a break: a takeover the assist drives against;
    - the leaky impulse itself (``tanh`` of it in N s): how hard and how long;
    - each station pushed on from (a push along ``way`` while the slave is at it, or
      within ``grace`` [s] of leaving it: a takeover moves the slave off at once):
      passed over on this trip. All are cleared when ``way`` turns, or when the push
      comes after a dwell of ``trip_dwell`` [s] (the human dwells 1-2 s at a goal and
      then signals the next trip; at a station not its goal it takes over within
      about 0.4 s).

    :attr:`features` gives them in [-1, 1] (times over ``horizon`` [s]), the passed
    flags in the order of the stations' arcs (as :class:`GoalBelief`'s stations).

    :param stations: the task's number of stations
    :param dt: [s] the agent step (the impulse's and the timers' step)

    The others are named above: ``dead``, ``near``, ``reach``, ``tau``, ``impulse``,
    ``grace``, ``trip_dwell`` and ``horizon``.
    """

    def __init__(
        self,
        stations,
        dt,
        dead=1.0,
        near=0.02,
        reach=0.15,
        tau=0.5,
        impulse=0.4,
        grace=0.5,
        trip_dwell=0.8,
        horizon=2.0,
    ):
        self.stations, self.dt = int(stations), float(dt)
        self.dead, self.near, self.reach = float(dead), float(near), float(reach)
        self.decay, self.impulse = math.exp(-self.dt / float(tau)), float(impulse)
        self.grace, self.trip_dwell, self.horizon = float(grace), float(trip_dwell), float(horizon)
        self.names = [
            "memory_way",
            "memory_dwell",
            "memory_push_on",
            "memory_push_back",
            "memory_quiet",
            "memory_against",
            "memory_impulse",
        ] + [f"memory_passed_{i}" for i in range(self.stations)]
        self.reset()

    def reset(self) -> None:
        self.way, self.integral, self.pushing = 0.0, 0.0, 0.0
        self.at, self.dwell, self.push_on, self.push_back = -1, 0.0, 0.0, 0.0
        self.last, self.left = -1, self.horizon  # the station last at, [s] since it was left
        self.last_dwell = 0.0  # [s] the dwell there
        self.quiet = self.horizon
        self.against = 0.0  # [s] the hand pushing against the slave's motion, unbroken
        self.passed = np.zeros(self.stations, bool)

    def integrate(self, along: float) -> float:
        """One step of the leaky impulse from ``along``, the hand force [N] along the
        task's direction; the force counted (``along`` where beyond ``dead``, else 0)."""
        beyond = along if abs(along) > self.dead else 0.0
        self.integral = self.integral * self.decay + beyond * self.dt
        return beyond

    def update(self, along: float, speed: float, gaps) -> None:
        """One step: ``along`` the hand force [N] along the task's direction, ``speed``
        the slave's tangential speed [task paces], ``gaps`` each station's arc [m]."""
        beyond = self.integrate(along)
        self.quiet = 0.0 if beyond else min(self.quiet + self.dt, self.horizon)
        opposed = beyond * speed < 0.0 and abs(speed) > 0.2  # against a moving slave
        self.against = min(self.against + self.dt, self.horizon) if opposed else 0.0
        sign = math.copysign(1.0, self.integral) if abs(self.integral) > self.impulse else 0.0
        push = sign if sign and sign != self.pushing else 0.0  # a push begins
        self.pushing = sign
        nearest = int(np.argmin(np.abs(gaps)))
        gap = abs(float(gaps[nearest]))
        at = nearest if gap < self.near or (gap < self.reach and abs(speed) < 0.2) else -1
        if at != self.at:
            self.at, self.dwell, self.push_on, self.push_back = at, 0.0, 0.0, 0.0
        if at >= 0:
            self.last, self.left = at, 0.0
            self.dwell = min(self.dwell + self.dt, self.horizon)
            self.last_dwell = self.dwell
            if beyond and math.copysign(1.0, beyond) == self.way:
                self.push_on = min(self.push_on + self.dt, self.horizon)
            elif beyond:
                self.push_back = min(self.push_back + self.dt, self.horizon)
        else:
            self.left = min(self.left + self.dt, self.horizon)
        if push:
            recent = self.last >= 0 and self.left < self.grace
            if push != self.way or (recent and self.last_dwell >= self.trip_dwell):
                self.passed[:] = False  # a new trip
            self.way = push
            if recent:
                self.passed[self.last] = True

    def features(self, order) -> np.ndarray:
        """The memory as features in [-1, 1], the passed flags in ``order``."""
        times = [self.dwell, self.push_on, self.push_back, self.quiet, self.against]
        return np.concatenate(
            [
                [self.way],
                np.array(times) / self.horizon,
                [math.tanh(self.integral)],
                self.passed[order].astype(np.float64),
            ]
        )
