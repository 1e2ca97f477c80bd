"""Goal inference on AssistedGoal (docs/scoring.md, "Goal inference"): the Bayesian
baseline ``goal_inference_assist``, and the belief it keeps as a learned assist's
memory (:class:`GoalBeliefWrapper`, :class:`GoalResidualPolicy`).

The learned assist of AssistedGoal acts on the filter's belief and adds a residual
to the filter's own levers (residual policy learning for shared autonomy, Schaff and
Walter 2020): the belief is its memory of the episode (which stations the human went
past or held at), a recurrent state computed by a fixed Bayesian filter rather than
learned. :class:`StationMemory` adds what the hand did at each station (its dwell, its
pushes, the stations pushed on from), and :class:`GoalStationWrapper` an action over
goals: which station to drive to, the oracle's goal law driving (docs/scoring.md, "A
learner with the station memory").
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np

from teleop_gym.core.config import ConfigError
from teleop_gym.envs.task import FORCE_SCALE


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
    field's drive up to the task pace and the target force beyond it)."""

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
        here = math.atan2(float(observation[22]), float(observation[21]))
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
        if self.belief is None or start or float(observation[14]) >= 1.0:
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
    With ``give`` [N] > 0 it gives way to the hand: where the hand pushes beyond
    ``give`` against the way it drives, it follows the hand for ``hold`` [s] (the power
    assist's levers with goal_blend_assist's gain and dead band, :func:`blend_follower`;
    :attr:`arc` is None then): the label a choice of "follow" beside the stations
    would learn (docs/scoring.md, "A learner with the station memory": tried, not
    kept, since the noisy pilot's random forces look like such pushes)."""

    def __init__(
        self, env, wait=0.0, near=0.02, goal_time=0.3, hand=False, dead=1.0, give=0.0, hold=0.5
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
            },
        )
        self.env, self.filter = env, GoalInferenceAssist(env, near=near, goal_time=goal_time)
        self.give, self.hold, self.giving = float(give), float(hold), 0.0
        self.wait, self.dt = float(wait), float(env.config["dt_agent"])
        self.hand, self.dead, self.pushed = int(hand), float(dead), False
        # keeps the hand's leaky impulse [N s] along the task's direction (hand 2)
        self.memory = StationMemory(self.filter.stations, self.dt, dead, near)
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

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        f = self.filter
        intent = self.env.hidden_intent()
        start = bool(np.asarray(episode_start).any()) if episode_start is not None else False
        if start or float(observation[14]) >= 1.0:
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


# goal_blend_assist's arbitration (the belief range) and power assist (gain, dead band),
# chosen on the selection seeds (docs/scoring.md); the blend residual's base uses them
BLEND_DEFAULTS = {"low": 0.5, "high": 0.9, "gain": 1.25, "dead": 0.2}


class GoalBlendAssist(GoalInferenceAssist):
    """Goal inference with policy blending (Dragan and Srinivasa 2013): the filter of
    :class:`GoalInferenceAssist`, and an arbitration between its goal-directed levers
    and the power assist's (:class:`teleop_gym.learning.evaluation.BoostedFollower`,
    which amplifies what the human does) by the filter's confidence, the belief of its
    most likely station: the goal's levers in full above ``high``, the follower's
    (:func:`follower_action`) below ``low``, linearly between. ``follow_gain`` and
    ``follow_dead`` are the follower's.
    The other arguments are :class:`GoalInferenceAssist`'s."""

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


def blend(goal, follow, belief, low, high) -> np.ndarray:
    """Policy blending: the goal's levers in full where the most likely station's
    belief is above ``high``, the follower's below ``low``, linearly between."""
    share = min(max((float(belief.max()) - low) / (high - low), 0.0), 1.0)
    return (share * np.asarray(goal) + (1.0 - share) * np.asarray(follow)).astype(np.float32)


def speed_levers(speed, pace, damping, max_force, observation) -> np.ndarray:
    """The levers that move the slave along the contour (observation 1-2 the tangent)
    at ``speed`` task paces: the field's pull in full, its drive up to the task pace,
    the target force (``damping`` times the speed beyond it) along the tangent, to the
    levers' limits."""
    lever = float(np.clip(speed, -1.0, 1.0))
    action = np.array([1.0, lever, 0.0, 0.0], np.float32)
    force = damping * (speed - lever) * pace
    push = force / max_force * np.asarray(observation[1:3], np.float64)
    action[2:4] = push / max(1.0, float(np.abs(push).max()))
    return action


def check_ranges(policy: str, ranges: dict) -> None:
    """Refuse a policy's argument out of its range or not finite, by name:
    ``ranges`` maps each name to ``(value, in range, what is allowed)``; a value of
    None (a default left to the policy) is not checked for finiteness."""
    for key, (value, ok, allowed) in ranges.items():
        if not ok or (value is not None and not math.isfinite(value)):
            raise ConfigError(f"{policy} {key} = {value!r}: expected {allowed}")


def check_follower(gain, dead, gain_name: str, dead_name: str) -> None:
    """Refuse a power assist's gain (> 0) or dead band (>= 0) out of range, by name."""
    if not (math.isfinite(gain) and gain > 0) or not (math.isfinite(dead) and dead >= 0):
        raise ConfigError(
            f"{gain_name} = {gain!r}, {dead_name} = {dead!r}: "
            "expected a gain > 0 and a dead band >= 0"
        )


def tangential_speed(observation) -> float:
    """The slave's speed along the contour in task paces (observation 5, ``tanh(v / 2)``)."""
    return 2.0 * math.atanh(float(np.clip(observation[5], -0.999, 0.999)))


def hand_along(observation) -> float:
    """The hand force [N] along the contour's tangent in the task's direction
    (observation 15-16, ``tanh(F / FORCE_SCALE)``, on the tangent 1-2)."""
    tangent = np.asarray(observation[1:3], np.float64)
    hand = FORCE_SCALE * np.arctanh(
        np.clip(np.asarray(observation[15:17], np.float64), -0.999, 0.999)
    )
    return float(hand @ tangent)


def follower_action(observation, gain, dead, pace, damping, max_force) -> np.ndarray:
    """The power assist's levers (``boosted_follower``): :func:`speed_levers` at the
    slave's tangential speed (observation 5, in task paces) times ``gain``, none below
    ``dead`` paces."""
    measured = tangential_speed(observation)  # paces
    speed = gain * measured if abs(measured) > dead else 0.0
    return speed_levers(speed, pace, damping, max_force, observation)


def blend_follower(f: GoalInferenceAssist, observation) -> np.ndarray:
    """The power assist's levers (:func:`follower_action`) with goal_blend_assist's
    gain and dead band (:data:`BLEND_DEFAULTS`), for the task of filter ``f``."""
    d = BLEND_DEFAULTS
    return follower_action(observation, d["gain"], d["dead"], f.pace, f.damping, f.max_force)


def goal_action(arc, goal_time, pace, damping, max_force, observation) -> np.ndarray:
    """The levers that take the slave ``arc`` [m] along the contour at the speed
    ``arc / goal_time`` (:func:`speed_levers`)."""
    return speed_levers(arc / goal_time / pace, pace, damping, max_force, observation)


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
    flags in the order of the stations' arcs (as :class:`GoalBelief`'s stations)."""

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


class GoalBelief:
    """The filter of :class:`GoalInferenceAssist` run on each observation, and what a
    learned assist sees of it: the observation, then (:attr:`names`) the filter's own
    levers (4), each station's belief and arc from the slave over half the contour,
    the stations in the order of their arcs (2 per station), the belief's median arc
    over half the contour, the chance that the goal is ahead along the task's
    direction and the chance that it is where the slave is (3); with ``memory``, then
    :class:`StationMemory`'s features (7 and 1 per station); the stations in the order
    of :meth:`order`."""

    def __init__(self, env, memory: bool = False, **options):
        self.filter = GoalInferenceAssist(env, **options)
        self.half = math.pi * self.filter.radius  # [m] half the contour's arc
        n = self.filter.stations
        human = env.config["operator"].get("human", {})
        self.memory = (
            StationMemory(
                n,
                float(env.config["dt_agent"]),
                self.filter.dead,
                self.filter.near,
                reach=float(human.get("release_tolerance", 0.15)),
            )
            if memory
            else None
        )
        self.names = (
            [f"assist_{k}" for k in ("normal", "tangential", "u_x", "u_y")]
            + [f"station_{i}_{q}" for i in range(n) for q in ("belief", "arc")]
            + ["belief_median_arc", "belief_ahead", "belief_here"]
            + (self.memory.names if memory else [])
        )

    @property
    def size(self) -> int:
        return len(self.names)

    def order(self, gaps) -> np.ndarray:
        """The stations in the order the learner sees them: by their arcs from the slave
        (0 the farthest back); with the memory, anchored on the nearest station, which
        is always third with three or more stations (two behind it, the rest ahead
        along the task's direction: three of six), so that no index jumps where the
        slave stops at a station and the one opposite wraps from behind to ahead."""
        gaps = np.asarray(gaps, np.float64)
        if self.memory is None:
            return np.argsort(gaps)
        n = self.filter.stations
        spacing = 2.0 * self.half / n
        nearest = int(np.argmin(np.abs(gaps)))
        key = (gaps - gaps[nearest] + 2.5 * spacing) % (n * spacing)
        return np.argsort(key)

    def blend_levers(self, observation, levers):
        """``goal_blend_assist``'s levers (:data:`BLEND_DEFAULTS`) from the filter's
        ``levers`` after :meth:`observe`: the same arithmetic as :class:`GoalBlendAssist`."""
        f, d = self.filter, BLEND_DEFAULTS
        return blend(levers, blend_follower(f, observation), f.belief, d["low"], d["high"])

    def observe(self, observation, start: bool) -> tuple[np.ndarray, np.ndarray]:
        """(the observation with the belief's entries, the filter's levers)."""
        f = self.filter
        if start or f.belief is None:
            f.reset()
            if self.memory is not None:
                self.memory.reset()
        gaps = f.update(observation)
        levers = f.act(observation, gaps)
        order = self.order(gaps)
        stations = np.stack([f.belief[order], gaps[order] / self.half], 1).ravel()
        summary = [
            f.target / self.half,
            float(f.belief[gaps > f.near].sum()),
            float(f.belief[np.abs(gaps) <= f.near].sum()),
        ]
        parts = [levers, stations, summary]
        if self.memory is not None:
            self.memory.update(hand_along(observation), tangential_speed(observation), gaps)
            parts.append(self.memory.features(order))
        extra = np.concatenate(parts)
        return np.concatenate([np.asarray(observation, np.float64), extra]).astype(
            np.float32
        ), levers


def residual_action(residual, levers) -> np.ndarray:
    """The filter's levers plus the learned residual, within the action box."""
    return np.clip(np.asarray(levers, np.float64) + np.asarray(residual, np.float64), -1, 1).astype(
        np.float32
    )


# what a learner's levers are added to: the filter's (a residual), nothing (the levers
# themselves) or goal_blend_assist's (a residual on the blend)
BASES = ("filter", "none", "blend")


def resolve_base(residual: bool, base: str | None, who: str) -> str:
    """The base of :data:`BASES` a wrapper or policy adds to: ``base``, or by the older
    flag ``residual`` the filter's levers (True) or none (False); refused by name."""
    base = base if base is not None else ("filter" if residual else "none")
    if base not in BASES:
        raise ConfigError(f"{who} base = {base!r}; allowed: {list(BASES)}")
    return base


def base_levers(belief: GoalBelief, base: str, observation, levers) -> np.ndarray:
    """The levers a learner's output is added to (:data:`BASES`), after ``observe``."""
    if base == "blend":
        return belief.blend_levers(observation, levers)
    return np.zeros(4, np.float32) if base == "none" else levers


class GoalBeliefWrapper(gym.Wrapper, gym.utils.RecordConstructorArgs):
    """An AssistedGoal env as a learner on the filter sees it: the observation with
    :class:`GoalBelief`'s entries; the action a residual added to the filter's levers
    (:func:`residual_action`, ``wrapper: goal_belief`` in a training file), with
    ``residual=False`` (``wrapper: goal_direct``) the four levers themselves, or with
    ``base="blend"`` (``wrapper: goal_blend_residual``) a residual added to
    ``goal_blend_assist``'s levers; ``memory=True`` adds :class:`StationMemory`'s
    entries (``wrapper: goal_station_residual``, on the blend). Reward, ends and info
    are the env's."""

    def __init__(self, env, residual: bool = True, base: str | None = None, memory: bool = False):
        gym.utils.RecordConstructorArgs.__init__(self, residual=residual, base=base, memory=memory)
        gym.Wrapper.__init__(self, env)
        self.belief = GoalBelief(env.unwrapped, memory=memory)
        self.base = resolve_base(residual, base, "GoalBeliefWrapper")
        size = env.observation_space.shape[0] + self.belief.size
        self.observation_space = gym.spaces.Box(-1.0, 1.0, (size,), np.float32)
        self.levers = np.zeros(4, np.float32)

    def _seen(self, observation, start: bool):
        seen, levers = self.belief.observe(observation, start=start)
        self.levers = base_levers(self.belief, self.base, observation, levers)
        return np.clip(seen, -1.0, 1.0)

    def reset(self, **kwargs):
        observation, info = self.env.reset(**kwargs)
        return self._seen(observation, True), info

    def step(self, action):
        action = np.asarray(action, np.float64)
        if action.shape != (4,) or not np.all(np.isfinite(action)):
            raise ValueError(f"action {action.tolist()}: expected 4 finite values in [-1, 1]")
        levers = residual_action(np.clip(action, -1.0, 1.0), self.levers)
        observation, reward, terminated, truncated, info = self.env.step(levers)
        return self._seen(observation, False), reward, terminated, truncated, info


class GoalResidualPolicy:
    """A model trained on :class:`GoalBeliefWrapper`, as a policy of the plain env: it
    keeps its own filter and adds the model's residual to the ``base`` levers
    (:data:`BASES`; ``residual=False``: none, the model's levers themselves), with
    ``memory`` :class:`StationMemory`'s entries in what the model sees."""

    def __init__(
        self, model, env, residual: bool = True, base: str | None = None, memory: bool = False
    ):
        self.model, self.belief = model, GoalBelief(env, memory=memory)
        self.base = resolve_base(residual, base, "GoalResidualPolicy")

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        start = bool(np.asarray(episode_start).any()) if episode_start is not None else False
        start = start or float(observation[14]) >= 1.0
        seen, levers = self.belief.observe(observation, start)
        out, _ = self.model.predict(np.clip(seen, -1.0, 1.0), deterministic=deterministic)
        return residual_action(out, base_levers(self.belief, self.base, observation, levers)), state


def station_levers(belief: GoalBelief, observation, choice: int) -> np.ndarray:
    """The levers that drive to station ``choice`` in the order the learner sees the
    stations (:meth:`GoalBelief.order`, after :meth:`GoalBelief.observe`; with the
    memory 2 is the nearest), with the oracle's goal law (:func:`goal_action`)."""
    f = belief.filter
    choice = int(choice)
    if not 0 <= choice < f.stations:
        raise ValueError(f"station choice {choice}: expected an integer in [0, {f.stations})")
    gaps = f.gaps(observation)
    arc = float(gaps[belief.order(gaps)[choice]])
    return goal_action(arc, f.goal_time, f.pace, f.damping, f.max_force, observation)


def station_choice(belief: GoalBelief, observation, arc: float) -> int:
    """The choice (:func:`station_levers`) of the station nearest ``arc`` [m]: what a
    teacher that drives to ``arc`` chose."""
    gaps = belief.filter.gaps(observation)
    return int(np.argmin(np.abs(gaps[belief.order(gaps)] - float(arc))))


class GoalStationWrapper(gym.Wrapper, gym.utils.RecordConstructorArgs):
    """An AssistedGoal env with an action of goals (``wrapper: goal_station_choice``):
    the learner sees :class:`GoalBelief`'s entries with the station memory (55) and
    chooses, ``Discrete(stations)``, which station to drive to, in the order of
    :meth:`GoalBelief.order` (the nearest station third, two behind it, three ahead);
    the oracle's goal law drives there (:func:`station_levers`). Acting over goals
    rather than levers is how hindsight optimisation for shared autonomy acts (Javdani
    et al. 2015): what is learned is the decision, the driving is the goal law's.
    Reward, ends and info are the env's."""

    def __init__(self, env):
        gym.utils.RecordConstructorArgs.__init__(self)
        gym.Wrapper.__init__(self, env)
        self.belief = GoalBelief(env.unwrapped, memory=True)
        size = env.observation_space.shape[0] + self.belief.size
        self.observation_space = gym.spaces.Box(-1.0, 1.0, (size,), np.float32)
        self.action_space = gym.spaces.Discrete(self.belief.filter.stations)
        self.observation = None

    def _seen(self, observation, start: bool):
        self.observation = observation
        seen, _ = self.belief.observe(observation, start=start)
        return np.clip(seen, -1.0, 1.0)

    def reset(self, **kwargs):
        observation, info = self.env.reset(**kwargs)
        return self._seen(observation, True), info

    def step(self, action):
        choice = np.asarray(action)
        if choice.size != 1 or not float(choice.reshape(-1)[0]).is_integer():
            raise ValueError(f"action {choice.tolist()}: expected one station choice, an integer")
        levers = station_levers(self.belief, self.observation, int(choice.reshape(-1)[0]))
        observation, reward, terminated, truncated, info = self.env.step(levers)
        return self._seen(observation, False), reward, terminated, truncated, info


class GoalStationPolicy:
    """A model trained on :class:`GoalStationWrapper`, as a policy of the plain env: it
    keeps its own filter and memory and drives to the station the model chooses."""

    def __init__(self, model, env):
        self.model, self.belief = model, GoalBelief(env, memory=True)
        self.seen, self.choice = None, None

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        start = bool(np.asarray(episode_start).any()) if episode_start is not None else False
        start = start or float(observation[14]) >= 1.0
        seen, _ = self.belief.observe(observation, start)
        self.seen = np.clip(seen, -1.0, 1.0)  # what it saw and chose: kept for a look inside
        choice, _ = self.model.predict(self.seen, deterministic=deterministic)
        self.choice = int(np.asarray(choice).reshape(-1)[0])
        return station_levers(self.belief, observation, self.choice), state


# none: the env as it is; goal_belief: the filter's belief seen, a residual on its
# levers; goal_direct: the belief seen, the levers put out directly (the DAgger student
# of v0); goal_blend_residual: the belief seen, a residual on goal_blend_assist's levers;
# goal_station_residual: that, and the station memory seen; each: (base, memory);
# goal_station_choice: the belief and the memory seen, the action a station to drive to
WRAPPERS = {
    "none": None,
    "goal_belief": ("filter", False),
    "goal_direct": ("none", False),
    "goal_blend_residual": ("blend", False),
    "goal_station_residual": ("blend", True),
    "goal_station_choice": "stations",
}


def wrap_env(env, name: str):
    """The env as a training file's ``wrapper`` names it."""
    if name not in WRAPPERS:
        raise ConfigError(f"wrapper = {name!r}; allowed: {list(WRAPPERS)}")
    if name == "none":
        return env
    if name == "goal_station_choice":
        return GoalStationWrapper(env)
    base, memory = WRAPPERS[name]
    return GoalBeliefWrapper(env, base=base, memory=memory)


def wrap_policy(model, env, name: str):
    """A model trained with ``wrapper`` as a policy of the plain env."""
    if name not in WRAPPERS:
        raise ConfigError(f"a model card's wrapper = {name!r}; allowed: {list(WRAPPERS)}")
    if name == "none":
        return model
    if name == "goal_station_choice":
        return GoalStationPolicy(model, env)
    base, memory = WRAPPERS[name]
    return GoalResidualPolicy(model, env, base=base, memory=memory)
