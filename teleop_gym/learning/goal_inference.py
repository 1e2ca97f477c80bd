"""AssistedGoal's goal-inference baselines (docs/scoring.md, "Goal inference"), from the
observation alone: Bayesian goal inference over the stations (``goal_inference_assist``)
and goal inference with policy blending (``goal_blend_assist``); beside them the station
oracle (``station_oracle``), which is told at each station whether it is the goal.
Their lever laws are in :mod:`teleop_gym.learning.levers`; a learner's inputs built on
the filter in :mod:`teleop_gym.learning.goal_belief`.
"""

from __future__ import annotations

import math

import numpy as np

from teleop_gym.core.config import ConfigError
from teleop_gym.learning.levers import (
    BLEND_DEFAULTS,
    STATION_COS,
    STATION_SIN,
    TIME_LEFT,
    blend,
    blend_follower,
    check_follower,
    check_ranges,
    follower_action,
    goal_action,
    hand_along,
    tangential_speed,
)
from teleop_gym.learning.station_memory import StationMemory


def goal_stations(env, policy: str, needs: str = "goal_arc") -> int:
    """The goal stations of an AssistedGoal env (``operator.human.goals``), for
    ``policy``; ConfigError naming the id where it has none (or lacks ``needs``: the
    privileged ``hidden_intent`` for an oracle)."""
    goals = env.config["operator"].get("human", {}).get("goals", 0)
    if not goals or not hasattr(env, needs):
        name = env.spec.id if env.spec else type(env).__name__
        raise ConfigError(f"policy {policy!r} needs an id with goal stations; {name} has none")
    return int(goals)


class GoalInferenceAssist:
    """The field's standard opponent on AssistedGoal (docs/scoring.md): Bayesian goal
    inference over the stations (Dragan and Srinivasa 2013; Javdani et al. 2015), from
    the observation alone.

    A belief over which station the human is after is filtered each step as a hidden
    Markov model: the goal may change (probability ``switch`` a step, to any other
    station), and the hand force along the contour (observation 15-16 on the tangent
    1-2) is the evidence: a push beyond ``dead`` [N] one way is likely (``agree``)
    for a goal lying that way and unlikely for one the other way (a goal within
    ``near`` [m] explains either); a hand that holds (under ``dead``) is likely for
    the station the slave is at and unlikely elsewhere. It starts at station 0 and
    knows the stations (observation 21-22, the phase from station 0), never the goal.
    It drives to the belief's ``point``: the ``median`` of the goal's arc (the point
    that minimises the expected distance) or the ``map`` station, with the oracle's
    goal law (:meth:`OracleAssist._to_goal`: the arc left over ``goal_time``, the
    field's drive up to the task pace and the target force beyond it).

    :param env: an AssistedGoal environment (its station count and task pace)
    :param switch: the probability a step that the goal changes
    :param dead: [N] the hand force along the contour below which the hand holds
    :param agree: the likelihood of a push toward a goal that lies that way
    :param near: [m] the arc within which a goal explains a push either way
    :param goal_time: [s] the goal law's time constant
    :param point: ``median`` (the belief's ``quantile`` of the goal's arc) or ``map``
    :param quantile: the quantile of the belief's arc that ``median`` drives to, in (0, 1)
    :param smooth: the smoothing of the commanded speed a step, in [0, 1) (0: none)
    """

    def __init__(
        self,
        env,
        switch=0.01,
        dead=1.0,
        agree=0.85,
        near=0.02,
        goal_time=0.3,
        point="median",
        quantile=0.5,
        smooth=0.0,
    ):
        config = env.config
        goals = goal_stations(env, "goal_inference_assist")
        if point not in ("median", "map"):
            raise ConfigError(f"goal_inference_assist point = {point!r}; allowed: median, map")
        ranges = {
            "switch": (switch, 0.0 <= switch < 1.0, "in [0, 1)"),
            "dead": (dead, dead >= 0.0, ">= 0 [N]"),
            "agree": (agree, 0.5 < agree < 1.0, "in (0.5, 1)"),
            "near": (near, near > 0.0, "> 0 [m]"),
            "goal_time": (goal_time, goal_time > 0.0, "> 0 [s]"),
            "quantile": (quantile, 0.0 < quantile < 1.0, "in (0, 1)"),
            "smooth": (smooth, 0.0 <= smooth < 1.0, "in [0, 1)"),
        }
        check_ranges("goal_inference_assist", ranges)
        self.stations, self.point = int(goals), point
        self.radius, self.direction = float(env.task.vector[2]), float(env.task.direction)
        self.pace, self.max_force = float(env.task.pace), float(config["max_correction_force"])
        self.damping = float(env.sim.controller.target.damping)
        self.switch, self.dead, self.agree = float(switch), float(dead), float(agree)
        self.near, self.goal_time = float(near), float(goal_time)
        self.quantile, self.smooth = float(quantile), float(smooth)
        self.belief = None
        self.angles = 2.0 * math.pi * np.arange(self.stations) / self.stations

    def reset(self) -> None:
        """At the episode's start: the human at station 0, any other its goal."""
        self.belief = np.full(self.stations, 1.0 / (self.stations - 1))
        self.belief[0] = 0.0
        self.speed = 0.0  # the commanded speed [task paces], smoothed

    def gaps(self, observation) -> np.ndarray:
        """Each station's arc [m] from the slave along the task's direction."""
        here = math.atan2(float(observation[STATION_SIN]), float(observation[STATION_COS]))
        wrapped = (self.angles - here + math.pi) % (2.0 * math.pi) - math.pi
        return wrapped * self.radius * self.direction

    def update(self, observation) -> np.ndarray:
        """One step of the filter; the belief after it."""
        gaps = self.gaps(observation)
        along = hand_along(observation)
        n, b = self.stations, self.belief
        b = b * (1.0 - self.switch) + self.switch * (1.0 - b) / (n - 1)
        here = np.abs(gaps) < self.near
        if abs(along) > self.dead:  # a push one way
            that_way = np.sign(gaps) == math.copysign(1.0, along)
            b = b * np.where(here, 0.5, np.where(that_way, self.agree, 1.0 - self.agree))
        else:  # a hand that holds
            b = b * np.where(here, self.agree, 1.0 - self.agree)
        self.belief = b / b.sum()
        return gaps

    def target_arc(self, gaps) -> float:
        """The arc [m] it drives to: the belief's median or its most likely station."""
        if self.point == "map":
            return float(gaps[int(np.argmax(self.belief))])
        order = np.argsort(gaps)
        cumulative = np.cumsum(self.belief[order])
        at = min(int(np.searchsorted(cumulative, self.quantile)), self.stations - 1)
        return float(gaps[order][at])

    def act(self, observation, gaps) -> np.ndarray:
        """The levers toward :meth:`target_arc` (after :meth:`update`)."""
        arc = self.target = self.target_arc(gaps)  # kept for GoalBelief's entries
        self.speed += (1.0 - self.smooth) * (arc / self.goal_time / self.pace - self.speed)
        arc = self.speed * self.goal_time * self.pace
        return goal_action(
            arc, self.goal_time, self.pace, self.damping, self.max_force, observation
        )

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        start = bool(np.asarray(episode_start).any()) if episode_start is not None else False
        if self.belief is None or start or float(observation[TIME_LEFT]) >= 1.0:
            self.reset()
        return self.act(observation, self.update(observation)), state


class StationOracle:
    """What the oracle's lead is made of (docs/scoring.md, "What the oracle knows"): an
    oracle that knows about what an assist could learn from the v1 human's hand, told
    without error. It knows the trip's direction (what the signal shows) and,
    privileged, whether the station it has reached is the goal. On each trip it drives
    with the oracle's goal law to the nearest station ahead that it has not yet ruled
    out (the one a trip starts at is ruled out) and holds there; ``wait`` [s] after the
    slave came within ``near`` [m] of a station that is not the goal (or stopped within
    three times that), it rules it out (0: at once; the human takes over where the
    slave stops short after its perception delay, 0.15 s, and a stop of its own). With
    ``hand`` it rules such a station out as soon as the hand pushes on from it (beyond
    ``dead`` [N] along the trip's way), if that comes before the wait: the moment a
    learner sees the takeover, so that a student's label changes where its inputs do;
    with ``hand`` 2, as soon as the hand's leaky impulse along the trip's way passes
    :class:`StationMemory`'s push threshold (a push as the memory sees it: a noisy
    pilot's random spikes at a station do not rule it out).
    At the goal it holds the goal. It never uses the goal's arc before it arrives.
    With ``signal`` it does not use the trip's direction before the hand shows it
    either: at the start of each trip it holds where the slave is until the hand's
    push along the trip's way shows (by its ``hand`` rule: a push beyond ``dead``, or
    the leaky impulse past the memory's threshold; with ``hand`` 0, the leaky impulse),
    so that a student's label turns to "go" where its inputs do (the label before the
    signal is a guess from its inputs: docs/reports/2026-12-24-heldout-learners.md).
    With ``give`` [N] > 0 it gives way to the hand: where the hand pushes beyond
    ``give`` against the way it drives, it follows the hand for ``hold`` [s] (the power
    assist's levers with goal_blend_assist's gain and dead band, :func:`blend_follower`;
    :attr:`arc` is None then): the label a choice of "follow" beside the stations
    would learn (docs/reports/2026-12-24-assistedgoal-learners.md, "A learner with the station
    memory": tried, not kept, since the noisy pilot's random forces look like such pushes).

    :param env: an AssistedGoal environment with ``hidden_intent``
    :param wait: [s] the wait at a station that is not the goal before it is ruled out
    :param near: [m] how close the slave must come to a station for it to count
    :param goal_time: [s] the goal law's time constant
    :param hand: rule a station out as the hand pushes on from it (1: beyond ``dead``;
        2: by the leaky impulse)
    :param dead: [N] the push along the trip's way that ``hand`` 1 reads
    :param give: [N] give way to a hand pushing this hard against the drive (0: never)
    :param hold: [s] how long it follows the hand once it gives way
    :param signal: hold at each trip's start until the hand's push shows its way
    :param impulse: [N s] the leaky impulse's threshold of ``hand`` 2 and of the signal
        (None: the station memory's own, 0.4)
    """

    def __init__(
        self,
        env,
        wait=0.0,
        near=0.02,
        goal_time=0.3,
        hand=False,
        dead=1.0,
        give=0.0,
        hold=0.5,
        signal=False,
        impulse=None,
    ):
        goal_stations(env, "station_oracle", needs="hidden_intent")
        check_ranges(
            "station_oracle",
            {
                "wait": (wait, wait >= 0.0, ">= 0 [s]"),
                "hand": (
                    hand,
                    hand in (0, 1, 2),
                    "0, 1 (a push beyond dead rules a station out) or 2 (the leaky impulse)",
                ),
                "dead": (dead, dead >= 0.0, ">= 0 [N]"),
                "give": (give, give >= 0.0, ">= 0 [N] (0: it never gives way)"),
                "hold": (hold, hold > 0.0, "> 0 [s]"),
                "impulse": (
                    impulse,
                    impulse is None or (math.isfinite(impulse) and impulse > 0.0),
                    "> 0 [N s], or None for the station memory's own",
                ),
            },
        )
        self.env, self.filter = env, GoalInferenceAssist(env, near=near, goal_time=goal_time)
        self.give, self.hold, self.giving = float(give), float(hold), 0.0
        self.wait, self.dt = float(wait), float(env.config["dt_agent"])
        self.hand, self.dead, self.pushed = int(hand), float(dead), False
        self.signal, self.shown = bool(signal), False  # wait for the signal; seen on this trip
        # keeps the hand's leaky impulse [N s] along the task's direction (hand 2)
        extra = {} if impulse is None else {"impulse": float(impulse)}
        self.memory = StationMemory(self.filter.stations, self.dt, dead, near, **extra)
        self.trip = None
        self.ruled_out: set[int] = set()
        self.at, self.since = None, 0.0  # the station reached, and [s] near it since
        self.direction, self.reached = 1.0, False  # the trip's way; at its goal yet
        self.arc = self.drive = 0.0  # [m] the arc it drove to at the last step (None: followed)

    def target(self, observation, goal: int, goal_arc: float) -> float:
        """The arc [m] to drive: the nearest station ahead not ruled out (the goal's arc
        once it is the one)."""
        f = self.filter
        gaps = f.gaps(observation)
        while True:
            ahead = [
                i
                for i in range(f.stations)
                if i not in self.ruled_out and gaps[i] * self.direction > -f.near
            ]
            if not ahead:
                return goal_arc
            station = min(ahead, key=lambda i: abs(gaps[i]))
            if station == goal or self.reached or abs(goal_arc) < f.near:
                self.reached = True  # at the goal: held, however the slave moves
                return goal_arc
            speed = abs(tangential_speed(observation))
            stopped = abs(gaps[station]) < 3.0 * f.near and speed < 0.2  # short of it
            if abs(gaps[station]) >= f.near and not stopped:
                return float(gaps[station])
            if station != self.at:  # reached a station: the wait starts
                self.at, self.since, self.pushed = station, 0.0, False
            if self.hand == 1 and hand_along(observation) * self.direction > self.dead:
                self.pushed = True  # the hand pushes on: the takeover shows
            if self.hand == 2 and self.memory.integral * self.direction > self.memory.impulse:
                self.pushed = True  # the hand's impulse pushes on
            if self.since < self.wait - 1e-9 and not self.pushed:
                self.since += self.dt
                return float(gaps[station])
            self.ruled_out.add(station)

    def _signalled(self, observation) -> bool:
        """Whether the hand shows the trip's way now (``signal``): a push beyond ``dead``
        along it (``hand`` 1), else the leaky impulse along it past the threshold."""
        if self.hand == 1:
            return hand_along(observation) * self.direction > self.dead
        return self.memory.integral * self.direction > self.memory.impulse

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        f = self.filter
        intent = self.env.hidden_intent()
        start = bool(np.asarray(episode_start).any()) if episode_start is not None else False
        if start or float(observation[TIME_LEFT]) >= 1.0:
            self.trip = None
            self.memory.reset()
        self.memory.integrate(hand_along(observation))
        if "goal_arc" not in intent:  # before the human's first step: hold
            arc = 0.0
        else:
            if intent["goal"] != self.trip:  # a new trip: its direction, nothing ruled out
                self.trip, self.at, self.reached = intent["goal"], None, False
                here = np.abs(f.gaps(observation)) < f.near  # where the trip starts: not it
                self.ruled_out = {int(i) for i in np.flatnonzero(here)}
                self.direction = 1.0 if intent["goal_arc"] >= 0.0 else -1.0
                self.shown = False
            if self.signal and not self.shown:
                self.shown = self._signalled(observation)
            if self.signal and not self.shown:
                arc = 0.0  # the trip's way not shown yet: hold where the slave is
            else:
                arc = self.target(observation, intent["goal"], intent["goal_arc"])
        if start or self.trip is None:
            self.giving = 0.0
        self.drive = arc  # [m] where the goal law would drive
        if self.give > 0.0:  # the hand pushes hard against the way it drives: follow it
            if (
                abs(arc) >= f.near
                and hand_along(observation) * math.copysign(1.0, arc) < -self.give
            ):
                self.giving = self.hold
            if self.giving > 1e-9:
                self.giving -= self.dt
                self.arc = None  # it follows (a DAgger student's label: "follow")
                return blend_follower(f, observation), state
        self.arc = arc  # [m] where it drives (a DAgger student's label)
        return goal_action(arc, f.goal_time, f.pace, f.damping, f.max_force, observation), state


class GoalBlendAssist(GoalInferenceAssist):
    """Goal inference with policy blending (Dragan and Srinivasa 2013): the filter of
    :class:`GoalInferenceAssist`, and an arbitration between its goal-directed levers
    and the power assist's (:class:`teleop_gym.learning.evaluation.BoostedFollower`,
    which amplifies what the human does) by the filter's confidence, the belief of its
    most likely station: the goal's levers in full above ``high``, the follower's
    (:func:`follower_action`) below ``low``, linearly between. ``follow_gain`` and
    ``follow_dead`` are the follower's.
    The other arguments are :class:`GoalInferenceAssist`'s.

    :param env: an AssistedGoal environment
    :param low: the confidence at and below which the follower's levers act alone
    :param high: the confidence at and above which the goal's levers act alone
    :param follow_gain: the follower's gain
    :param follow_dead: [N] the follower's dead band
    :param options: :class:`GoalInferenceAssist`'s arguments
    """

    def __init__(
        self,
        env,
        low=BLEND_DEFAULTS["low"],
        high=BLEND_DEFAULTS["high"],
        follow_gain=BLEND_DEFAULTS["gain"],
        follow_dead=BLEND_DEFAULTS["dead"],
        **options,
    ):
        super().__init__(env, **options)
        if not (0.0 <= low < high <= 1.0):
            raise ConfigError(
                f"goal_blend_assist low = {low!r}, high = {high!r}: expected 0 <= low < high <= 1"
            )
        check_follower(follow_gain, follow_dead, "goal_blend_assist follow_gain", "follow_dead")
        self.low, self.high = float(low), float(high)
        self.follow_gain, self.follow_dead = float(follow_gain), float(follow_dead)

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        goal, _ = super().predict(observation, state, episode_start, deterministic)
        follow = follower_action(
            observation,
            self.follow_gain,
            self.follow_dead,
            self.pace,
            self.damping,
            self.max_force,
        )
        return blend(goal, follow, self.belief, self.low, self.high), state
