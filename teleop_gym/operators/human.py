"""A scripted human operator with an intent of its own (docs/operators.md).

Each agent step the operator perceives the remote site (the slave's position and
velocity, as on a video link) and the master in its hand, *late* by a reaction
delay, and chooses an aim point on its intended path (below), plus a slow
Ornstein-Uhlenbeck drift.
The aim passes a first-order neuromuscular lag. The arm then acts on the master
as an impedance about the aim, ``F_H = K (aim - xm) + B (aim' - xm')``, evaluated
on the master's *current* state inside every RK4 stage (the arm's mechanics are not
delayed, its intent is), and limited to ``max_force``: a device force that opposes
the intent moves the master off the aim and the hand force rises, up to the limit.
On top: signal-dependent motor noise (standard deviation ``motor_noise`` times the
commanded force, held over the step) and physiological tremor, a sinusoid of a
frequency drawn in ``tremor_band`` whose phase wanders, which reaches the plant as
a harmonic within the step (``hs sin(omega t) + hc cos(omega t)`` of the hand
vector), not as a staircase at the agent rate.

The intended point runs along the contour at the preferred pace and waits where it
gets ``max_lead`` ahead of the slave (a human waits for a device that lags); the aim
is that point, corrected by ``correction`` times the path error of the *perceived*
slave.

The intent is drawn per episode from the operator's generator (which way round,
the preferred pace) and changes at random times (``change_rate`` per second): a
reversal, a pause, or a detour off the path. ``fatigue_time`` makes the arm's
gains and force limit decay over the episode; ``lapse_rate`` gives lapses of
attention during which perception is stale. No assistant observes the intent.
Presets (``preset: expert | novice | tremor | fatigued | distracted``) are YAML
files in configs/operators/, each citing where its numbers come from.
"""

from __future__ import annotations

import math
from collections import deque

import numpy as np

from teleop_gym.model.contours import contour_features, polar_point
from teleop_gym.model.plant import H_AIM, H_AIM_VELOCITY, H_DAMPING, H_LIMIT, H_STIFFNESS, HAND_SIZE
from teleop_gym.operators.base import Operator, OperatorView, register_operator

HUMAN_DEFAULTS = {
    "delay": 0.15,  # [s] perception and reaction delay (0.1-0.25 s)
    "lag": 0.1,  # [s] neuromuscular lag, first order
    "stiffness": 300.0,  # [N/m] arm endpoint stiffness
    "damping": 25.0,  # [N s/m] arm endpoint damping
    "max_force": 10.0,  # [N] force limit
    "max_lead": 0.1,  # [m] the intended point waits when it is this far ahead of the slave
    "correction": 0.5,  # gain of the visual correction of the perceived slave's path error
    "pace_spread": 0.1,  # preferred pace = task pace * (1 + U(-spread, spread))
    "reverse_start": 0.0,  # probability that the intended direction opposes the task's
    "tremor": 0.2,  # [N] tremor amplitude
    "tremor_band": [8.0, 12.0],  # [Hz]
    "motor_noise": 0.05,  # standard deviation / commanded force
    "drift": 0.003,  # [m] stationary standard deviation of the aim's drift
    "drift_time": 2.0,  # [s] its correlation time
    "change_rate": 0.0,  # [1/s] intent changes: reversal, pause or detour, equally likely
    "pause_time": [0.5, 1.5],  # [s]
    "detour": 0.05,  # [m] a detour's offset off the path
    "detour_time": [1.0, 2.0],  # [s]
    "fatigue_time": 0.0,  # [s] time constant of the gains' decay (0: no fatigue)
    "fatigue_floor": 0.5,  # what is left of the gains and the force limit
    "lapse_rate": 0.0,  # [1/s] lapses of attention
    "lapse_time": [1.0, 2.0],  # [s] during a lapse perception is frozen
    # goals (0: off): the human goes from station to station of ``goals`` evenly spaced
    # on the contour from its start phase, each trip to one drawn among the others and
    # hidden, the shorter way round (either at the opposite one), holds there for a
    # time in ``goal_dwell``, then draws the next; ``goal_change`` [1/s] changes its
    # mind on the way (a new goal drawn among the others)
    "goals": 0,
    "pace_factor": 1.0,  # its preferred pace over the task's (before pace_spread)
    "goal_dwell": [1.0, 2.0],  # [s]
    "goal_change": 0.0,  # [1/s]
    # signal and release (0: off): after pushing toward its goal for ``goal_release``
    # [s] the human lets go (its arm's gains times ``release_gain``, its intended point
    # only carried with the slave) and leaves the rest of the trip and the hold to the
    # assist; it takes over again, for another ``goal_release``, where the slave is more
    # than ``release_tolerance`` [m] from where it means it to be, or stalls (below a
    # fifth of its pace) anywhere but within ``release_tolerance`` of the goal, where
    # it has arrived
    "goal_release": 0.0,  # [s]
    "release_gain": 0.1,
    "release_tolerance": 0.05,  # [m]
}
INTERVAL_KEYS = ("tremor_band", "pause_time", "detour_time", "goal_dwell")


def point_on(contour: np.ndarray, phase: float) -> np.ndarray:
    """The contour's point at a polar angle about its centre."""
    return polar_point(contour, phase)


def preset_options(name: str) -> dict:
    """The human options of configs/operators/<name>.yaml."""
    from teleop_gym.core.config import ConfigError, load_yaml, merge
    from teleop_gym.core.resources import config_dir, config_names

    if name not in config_names("operators"):
        raise ConfigError(
            f"operator.human.preset = {name!r}: no such preset; known: {config_names('operators')}"
        )
    data = load_yaml(config_dir() / "operators" / f"{name}.yaml")
    unknown = sorted(set(data) - {"description", "sources", "human"})
    if unknown:
        raise ConfigError(
            f"operators/{name}.yaml: unknown key(s) {unknown}; allowed: description, sources, human"
        )
    return merge(HUMAN_DEFAULTS, data.get("human") or {}, f"operators/{name}.yaml: human")


@register_operator
class HumanOperator(Operator):
    """The scripted human of the module docstring; options in :data:`HUMAN_DEFAULTS`.

    With ``preset``, the preset's values replace the defaults, and an option given
    here with a value other than its default replaces the preset's.
    """

    name = "human"
    default_options = {"preset": None, **HUMAN_DEFAULTS}

    def __init__(self, preset: str | None = None, **options):
        from teleop_gym.core.config import merge

        base = preset_options(preset) if preset else dict(HUMAN_DEFAULTS)
        given = {k: v for k, v in options.items() if HUMAN_DEFAULTS.get(k, object()) != v}
        o = merge(base, given, "operator.human")
        self._check(o)
        self.preset = preset
        self.options = o

    @staticmethod
    def _check(o: dict) -> None:
        def need(ok, key, allowed):
            if not ok:
                raise ValueError(f"operator.human.{key} = {o[key]!r}: expected {allowed}")

        for key in ("stiffness", "max_force", "drift_time", "lag"):
            need(o[key] > 0, key, "> 0")
        for key in ("delay", "damping", "max_lead", "correction", "tremor", "motor_noise", "drift"):
            need(o[key] >= 0, key, ">= 0")
        for key in ("change_rate", "detour", "fatigue_time", "lapse_rate"):
            need(o[key] >= 0, key, ">= 0")
        need(0 <= o["pace_spread"] < 1, "pace_spread", "in [0, 1)")
        need(0 <= o["reverse_start"] <= 1, "reverse_start", "a probability in [0, 1]")
        need(0 < o["fatigue_floor"] <= 1, "fatigue_floor", "in (0, 1]")
        need(
            isinstance(o["goals"], int) and (o["goals"] == 0 or 3 <= o["goals"] <= 24),
            "goals",
            "0 (off) or a whole number of stations in [3, 24]",
        )
        need(o["goal_change"] >= 0, "goal_change", ">= 0 [1/s]")
        need(0 < o["pace_factor"] <= 4, "pace_factor", "in (0, 4]")
        need(o["goal_release"] >= 0, "goal_release", ">= 0 [s] (0: off)")
        need(0 <= o["release_gain"] <= 1, "release_gain", "in [0, 1]")
        need(o["release_tolerance"] > 0, "release_tolerance", "> 0 [m]")
        need(o["goal_release"] == 0 or o["goals"], "goal_release", "0 unless goals is on")
        for key in INTERVAL_KEYS:
            low, high = o[key]
            need(0 <= low <= high, key, "[low, high] with 0 <= low <= high")

    # -- the episode --------------------------------------------------------------------
    def reset(self, rng: np.random.Generator, task) -> None:
        super().reset(rng, task)
        o = self.options
        self.task = task
        reverse = rng.random() < o["reverse_start"]
        self.direction = float(task.direction) * (-1.0 if reverse else 1.0)
        pace = float(task.pace) * o["pace_factor"]  # x 1.0 is exact: the default's bits
        self.pace = pace * (1.0 + rng.uniform(-1, 1) * o["pace_spread"])
        self.frequency = rng.uniform(*o["tremor_band"])  # [Hz]
        self.tremor_phase = rng.uniform(0, 2 * np.pi, 2)
        axes = rng.normal(size=(2, 2))
        self.tremor_axes = axes / np.linalg.norm(axes, axis=1, keepdims=True)
        self.drift_state = rng.normal(size=2) * o["drift"]
        self.memory = deque()
        self.phase = None  # the intended point's polar angle on the contour
        self.aim = None
        self.aim_velocity = np.zeros(2)
        self.pause_until = self.detour_until = self.lapse_until = -1.0
        self.detour_offset = 0.0
        self.frozen = None
        self.events: list[tuple[float, str]] = []  # (t, kind) of every intent change
        self.goal = self.goal_phase = None  # the station it is after (goals mode)
        self.station, self.start_phase = 0, None  # it starts on station 0: where the slave is
        self.released, self.signal_until = False, -1.0  # signal and release

    # -- goals ----------------------------------------------------------------------------
    def station_phase(self, k: int) -> float:
        """Station k's polar angle: ``goals`` evenly spaced from the start phase."""
        return self.start_phase + 2.0 * math.pi * k / self.options["goals"]

    def _draw_goal(self, t: float, phase: float) -> None:
        """A new goal among the stations but the one it is at (or last left), reached
        the shorter way round from ``phase`` (the unwrapped intended phase)."""
        o = self.options
        others = [k for k in range(o["goals"]) if k != self.station]
        self.goal = others[int(self.rng.integers(len(others)))]
        gap = (self.station_phase(self.goal) - phase) % (2.0 * math.pi)  # [0, 2 pi)
        if abs(gap - math.pi) < 1e-9:  # the opposite station: either way
            sense = 1.0 if self.rng.random() < 0.5 else -1.0
        else:
            sense = 1.0 if gap < math.pi else -1.0
        self.direction = sense
        self.goal_phase = phase + (gap if sense > 0 else gap - 2.0 * math.pi)
        self.events.append((t, f"goal {self.goal}"))
        if o["goal_release"] > 0:  # a new trip: it signals first
            self.released, self.signal_until = False, t + o["goal_release"]

    def _perceive(self, view: OperatorView):
        """The view ``delay`` late (and frozen during a lapse)."""
        o = self.options
        self.memory.append(view)
        stale = int(round(o["delay"] / view.dt))
        while len(self.memory) > stale + 1:
            self.memory.popleft()
        seen = self.memory[0]
        if o["lapse_rate"] > 0:
            if view.t < self.lapse_until:
                return self.frozen
            if self.rng.random() < 1.0 - math.exp(-o["lapse_rate"] * view.dt):
                self.lapse_until = view.t + self.rng.uniform(*o["lapse_time"])
                self.frozen = seen
                self.events.append((view.t, "lapse"))
        return seen

    def _change_intent(self, t: float, dt: float) -> None:
        o = self.options
        if (
            o["goals"]
            and o["goal_change"] > 0
            and self.goal_phase is not None
            and self.phase is not None
        ):
            if self.rng.random() < 1.0 - math.exp(-o["goal_change"] * dt):  # a change of mind
                self.station = self.goal  # never back to the one it was after
                self._draw_goal(t, self.phase)
        if o["change_rate"] <= 0 or self.rng.random() >= 1.0 - math.exp(-o["change_rate"] * dt):
            return
        kind = ("reversal", "pause", "detour")[int(self.rng.integers(3))]
        self.events.append((t, kind))
        if kind == "reversal":
            self.direction = -self.direction
        elif kind == "pause":
            self.pause_until = t + self.rng.uniform(*o["pause_time"])
        else:
            self.detour_offset = o["detour"] * (1.0 if self.rng.random() < 0.5 else -1.0)
            self.detour_until = t + self.rng.uniform(*o["detour_time"])

    def _advance_intent(self, seen: OperatorView, t: float, dt: float) -> None:
        """Move the intended point along the contour at the preferred pace, unless
        paused or too far ahead of the (perceived) slave."""
        contour = self.task.vector
        xs = seen.xs if seen.xs is not None else seen.xm
        center = contour[0:2]
        slave_phase = math.atan2(xs[1] - center[1], xs[0] - center[0])
        if self.phase is None:
            self.phase = slave_phase
            if self.options["goals"]:  # the stations from where it starts, station 0
                self.start_phase = slave_phase
                self._draw_goal(t, self.phase)
        ahead = point_on(contour, self.phase)
        behind = point_on(contour, slave_phase)
        gap = float(np.hypot(*(ahead - behind)))
        goals = self.options["goals"]
        if goals and t >= self.pause_until and self.goal_phase is None:  # it dwelt: on
            self._draw_goal(t, self.phase)
        self.carried = 0.0
        if goals and self.goal_phase is not None and t >= self.pause_until:
            # going to a goal, it accepts being carried: where the slave (as it predicts
            # it over its delay from the seen velocity) is ahead of the intended point
            # on the way and short of the goal, the point is there and the hand goes
            # along at the slave's speed
            v = seen.xs_dot if seen.xs_dot is not None else seen.xm_dot
            p = xs + v * self.options["delay"]
            predicted = math.atan2(p[1] - center[1], p[0] - center[0])
            ahead_by = (predicted - self.phase + math.pi) % (2.0 * math.pi) - math.pi
            short = (self.goal_phase - (self.phase + ahead_by)) * self.direction
            speed = float(np.hypot(*v))
            radius = max(float(np.hypot(*(p - center))), 1e-9)
            ahead_by += self.direction * speed * self.options["lag"] / radius  # past its lag
            if ahead_by * self.direction > 0 and short > 0:
                self.phase += min(ahead_by * self.direction, short) * self.direction
                ahead, gap = point_on(contour, self.phase), 0.0
                self.carried = speed
        if self.options["goal_release"] > 0 and self._release(seen, t, gap):
            return  # let go: the intended point moves only with the slave
        if t < self.pause_until or gap > self.options["max_lead"]:
            return
        step = 1e-3
        speed = float(np.hypot(*(point_on(contour, self.phase + step) - ahead))) / step
        self.phase += self.direction * self.pace * dt / max(speed, 1e-9)
        if goals and (self.phase - self.goal_phase) * self.direction >= 0.0:
            self._arrive(t)

    def _arrive(self, t: float) -> None:
        """At the goal: it dwells there for a ``goal_dwell`` draw, then draws the next."""
        self.phase, self.station = self.goal_phase, self.goal
        self.goal_phase = None
        self.pause_until = t + self.rng.uniform(*self.options["goal_dwell"])
        self.events.append((t, f"at {self.goal}"))

    def _release(self, seen: OperatorView, t: float, gap: float) -> bool:
        """Signal and release: whether the human has let go this step. Let go, it has
        arrived where the slave stops (below 0.2 of its pace) within
        ``release_tolerance`` of the goal, and dwells there still letting go; it takes
        over again (another signal) where the slave is ``release_tolerance`` from its
        intended point, or stops anywhere else on a trip."""
        o = self.options
        v = seen.xs_dot if seen.xs_dot is not None else seen.xm_dot
        stalled = self.goal_phase is not None and float(np.hypot(*v)) < 0.2 * self.pace
        if self.released and stalled:
            xs = seen.xs if seen.xs is not None else seen.xm
            goal = point_on(self.task.vector, self.goal_phase)
            if float(np.hypot(*(xs - goal))) <= o["release_tolerance"]:
                self._arrive(t)  # carried there
                return True
        if self.released and (gap > o["release_tolerance"] or stalled):
            self.released, self.signal_until = False, t + o["goal_release"]
            self.events.append((t, "takes over"))
        elif not self.released and t >= self.signal_until and gap <= o["release_tolerance"]:
            self.released = True
            self.events.append((t, "lets go"))
        return self.released

    def _intended_aim(self, seen: OperatorView, t: float) -> tuple[np.ndarray, np.ndarray]:
        """(aim on the master side [m], its velocity [m/s]): the intended point, the
        visual correction of the perceived slave's path error, drift and detour."""
        o, task = self.options, self.task
        xs = seen.xs if seen.xs is not None else seen.xm
        point = point_on(task.vector, self.phase)
        _, tangent, _ = contour_features(task.vector, point, self.direction)
        outward = np.array([tangent[1], -tangent[0]]) * self.direction
        distance = contour_features(task.vector, xs, self.direction)[0]
        aim = point - o["correction"] * distance * outward + self.drift_state
        if t < self.detour_until:
            aim = aim + self.detour_offset * outward
        speed = max(self.pace, getattr(self, "carried", 0.0))  # carried: the slave's speed
        velocity = np.zeros(2) if t < self.pause_until else speed * tangent
        return aim + (seen.xm - xs), velocity  # the hand aims the master where the slave should go

    def hand_vector(self, view: OperatorView) -> np.ndarray:
        o, dt = self.options, view.dt
        self._change_intent(view.t, dt)
        # the aim's slow drift (Ornstein-Uhlenbeck, stationary deviation o["drift"])
        decay = math.exp(-dt / o["drift_time"])
        self.drift_state = self.drift_state * decay + o["drift"] * math.sqrt(
            1 - decay * decay
        ) * self.rng.normal(size=2)
        seen = self._perceive(view)
        self._advance_intent(seen, view.t, dt)
        aim, velocity = self._intended_aim(seen, view.t)
        if self.aim is None:
            self.aim, self.aim_velocity = aim, velocity
        alpha = 1.0 - math.exp(-dt / o["lag"])
        self.aim = self.aim + alpha * (aim - self.aim)
        self.aim_velocity = self.aim_velocity + alpha * (velocity - self.aim_velocity)
        strength = 1.0
        if o["fatigue_time"] > 0:
            floor = o["fatigue_floor"]
            strength = floor + (1.0 - floor) * math.exp(-view.t / o["fatigue_time"])
        if self.released:  # it lets the assist carry it
            strength = strength * o["release_gain"]
        stiffness, damping = o["stiffness"] * strength, o["damping"] * strength
        command = stiffness * (self.aim - view.xm) + damping * (self.aim_velocity - view.xm_dot)
        noise = o["motor_noise"] * float(np.linalg.norm(command)) * self.rng.normal(size=2)
        self.tremor_phase = self.tremor_phase + self.rng.normal(size=2) * 0.3 * math.sqrt(dt)
        vector = np.zeros(HAND_SIZE)
        vector[0:2] = noise
        amplitude = o["tremor"]
        u1, u2 = self.tremor_axes
        p1, p2 = self.tremor_phase
        vector[2:4] = amplitude * (u1 * math.cos(p1) + u2 * math.cos(p2)) / math.sqrt(2)
        vector[4:6] = amplitude * (u1 * math.sin(p1) + u2 * math.sin(p2)) / math.sqrt(2)
        vector[6] = 2.0 * math.pi * self.frequency
        vector[H_STIFFNESS], vector[H_DAMPING] = stiffness, damping
        vector[H_AIM : H_AIM + 2] = self.aim
        vector[H_AIM_VELOCITY : H_AIM_VELOCITY + 2] = self.aim_velocity
        vector[H_LIMIT] = o["max_force"] * strength
        return vector
