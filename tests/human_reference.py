"""The scripted human as it was written in Python before its step was compiled
(teleop_gym/operators/human_kernel.py): the reference that the compiled human is held
to, bit for bit, in tests/test_assist_kernels.py. Not registered; not used by the package.
"""

from __future__ import annotations

import math
from collections import deque

import numpy as np

from teleop_gym.model.contours import contour_features
from teleop_gym.model.plant import (
    H_AIM,
    H_AIM_VELOCITY,
    H_ANISOTROPY,
    H_DAMPING,
    H_LIMIT,
    H_STIFFNESS,
    HAND_SIZE,
)
from teleop_gym.operators.base import Operator, OperatorView
from teleop_gym.operators.human import HumanOperator, point_on
from teleop_gym.operators.human_kernel import ENDPOINT_SPREAD


class ReferenceHuman(Operator):
    """The scripted human of the module docstring; options in :data:`HUMAN_DEFAULTS`.

    With ``preset``, the preset's values replace the defaults, and an option given
    here with a value other than its default replaces the preset's.
    """

    name = "reference human"

    def __init__(self, preset: str | None = None, **options):
        checked = HumanOperator(preset, **options)  # the same options, checked alike
        self.preset, self.options = checked.preset, checked.options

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
        self.taking_over = False  # from a "takes over" until it lets go or draws a goal
        self.endpoint_error = 0.0  # [m] where the trip's aim falls from its goal (goal_width)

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
        self.taking_over = False
        if o["goal_approach"] > 0 and o["goal_width"] > 0:  # it aims within the width
            self.endpoint_error = self.rng.normal(0.0, o["goal_width"] / ENDPOINT_SPREAD)
        if o["goal_release"] > 0:  # a new trip: it signals first
            self.released, self.signal_until = False, t + o["goal_release"]
            if o["signal_delay"] > 0:  # late: it holds still, then signals
                self.pause_until = max(self.pause_until, t + o["signal_delay"])
                self.signal_until += o["signal_delay"]
        if o["goal_reaction"] > 0:  # the goal reaches the hand a reaction time late,
            # before a late signaller's hold, so that the signal keeps its length
            late = o["signal_delay"] if o["goal_release"] > 0 else 0.0
            self.pause_until = max(self.pause_until, t + o["goal_reaction"] + late)
            if o["goal_release"] > 0:
                self.signal_until += o["goal_reaction"]

    def _reverse_to_station(self, t: float) -> None:
        """A reversal on a trip: to the nearest station the other way, a new trip."""
        o = self.options
        sense = -self.direction
        spacing = 2.0 * math.pi / o["goals"]
        u = (self.phase - self.start_phase) / spacing
        k = math.floor(u) + 1 if sense > 0 else math.ceil(u) - 1
        self.direction, self.goal = sense, k % o["goals"]
        self.goal_phase = self.start_phase + float(k) * spacing
        self.taking_over = False
        self.events.append((t, f"goal {self.goal}"))
        if o["goal_release"] > 0:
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
            on_trip = self.goal_phase is not None and self.phase is not None
            if o["goals"] and o["reversal_goal"] and on_trip:
                self._reverse_to_station(t)
            else:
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
        if goals and self.options["goal_approach"] > 0 and self.goal_phase is not None:
            # iterative corrections toward its aim, done within half the width of it
            aim = self.goal_phase + self.direction * self.endpoint_error / max(speed, 1e-9)
            left = (aim - self.phase) * self.direction
            if left * speed > max(1e-3, 0.5 * self.options["goal_width"]):
                share = 1.0 - math.exp(-dt / self.options["goal_approach"])
                self.phase += self.direction * left * share
                return
            self._arrive(t)
            self.phase = aim  # it dwells at its endpoint
            return
        else:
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
            self.taking_over = True
            self.events.append((t, "takes over"))
        elif not self.released and t >= self.signal_until and gap <= o["release_tolerance"]:
            self.released, self.taking_over = True, False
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
        elif o["signal_pulse"] > 0 and view.t < self.signal_until:  # pulses
            elapsed = view.t - (self.signal_until - o["goal_release"])
            if elapsed >= 0 and int(math.floor(elapsed / o["signal_pulse"])) % 2 == 1:
                strength = strength * o["release_gain"]
        if self.taking_over:
            strength = strength * o["takeover_gain"]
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
        if o["stiffness_ratio"] != 1.0:  # the ellipse: K = k_h I + [[a0, a1], [a1, -a0]]
            root = math.sqrt(o["stiffness_ratio"])
            half = 0.5 * stiffness * (root - 1.0 / root)
            twice = 2.0 * math.radians(o["stiffness_angle"])
            vector[H_STIFFNESS] = 0.5 * stiffness * (root + 1.0 / root)
            vector[H_ANISOTROPY : H_ANISOTROPY + 2] = half * math.cos(twice), half * math.sin(twice)
        vector[H_AIM : H_AIM + 2] = self.aim
        vector[H_AIM_VELOCITY : H_AIM_VELOCITY + 2] = self.aim_velocity
        vector[H_LIMIT] = o["max_force"] * strength
        return vector
