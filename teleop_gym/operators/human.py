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

from teleop_gym.core.rng import POINTERS, generator_pointers
from teleop_gym.model.contours import polar_point
from teleop_gym.model.plant import HAND_SIZE
from teleop_gym.operators.base import Operator, OperatorView, register_operator
from teleop_gym.operators.human_kernel import (
    EVENTS_PER_STEP,
    S_AIM,
    S_DETOUR_UNTIL,
    S_DIRECTION,
    S_DRIFT,
    S_FREQUENCY,
    S_GOAL,
    S_GOAL_PHASE,
    S_HAS_AIM,
    S_LAPSE_UNTIL,
    S_MEMORY_COUNT,
    S_MEMORY_HEAD,
    S_PACE,
    S_PAUSE_UNTIL,
    S_PHASE,
    S_RELEASED,
    S_SIGNAL_UNTIL,
    S_START_PHASE,
    S_STATION,
    S_TREMOR_AXES,
    S_TREMOR_PHASE,
    STATE_SIZE,
    event_text,
    human_step,
    human_step_pointers,
    pack_options,
    station_phase,
)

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
    # the population's behaviours (docs/operators.md, "Population"; each off by default)
    "reversal_goal": 0,  # 1: a reversal on a trip turns to the nearest station the other way
    "signal_delay": 0.0,  # [s] a late signaller holds still this long before each signal
    "signal_pulse": 0.0,  # [s] the signal in pulses of this length with rests between (0: one)
    "takeover_gain": 1.0,  # its arm's gains and force limit times this while it takes over
    # a new goal reaches the hand this late [s]: it holds still for a reaction time first
    # (0: at once, as every current id's human; docs/human.md)
    "goal_reaction": 0.0,
    # the arm's stiffness ellipse (docs/human.md): the ratio of its axes (1: isotropic,
    # as every current id's human) and its major axis' direction [deg] from the
    # master's +x, for a person across the device whose shoulder lies along +y
    # (Mussa-Ivaldi, Hogan and Bizzi 1985: the major axis points at the shoulder); its
    # size, the square root of the determinant, stays ``stiffness``
    "stiffness_ratio": 1.0,
    "stiffness_angle": 90.0,  # [deg]
    # a trip's pace (goals mode): 0 at the preferred pace (every current id's human);
    # T > 0 [s] approaches the goal by iterative corrections, covering 1 - exp(-dt/T)
    # of what is left each step, so that its reaches follow Fitts' law (docs/human.md)
    "goal_approach": 0.0,  # [s]
    # the width [m] of the target the human is shown (with goal_approach; 0: it aims at
    # the station, a point, as every current id's human): it aims within it, its
    # endpoints scattered with an SD of a 4.133th of it, and ends a trip once within
    # half of it (docs/human.md)
    "goal_width": 0.0,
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
        need(o["reversal_goal"] in (0, 1), "reversal_goal", "0 or 1")
        need(0 <= o["signal_delay"] <= 5, "signal_delay", "in [0, 5] [s]")
        need(0 <= o["signal_pulse"] <= 5, "signal_pulse", "in [0, 5] [s] (0: one push)")
        need(1 <= o["takeover_gain"] <= 5, "takeover_gain", "in [1, 5]")
        need(0 <= o["goal_reaction"] <= 1, "goal_reaction", "in [0, 1] [s] (0: at once)")
        need(1 <= o["stiffness_ratio"] <= 10, "stiffness_ratio", "in [1, 10] (1: isotropic)")
        need(-180 <= o["stiffness_angle"] <= 180, "stiffness_angle", "in [-180, 180] [deg]")
        need(0 <= o["goal_approach"] <= 5, "goal_approach", "in [0, 5] [s] (0: the pace)")
        need(0 <= o["goal_width"] <= 1, "goal_width", "in [0, 1] [m] (0: a point)")
        need(
            o["goal_width"] == 0 or o["goal_approach"] > 0,
            "goal_width",
            "0 unless goal_approach > 0 (it shapes the iterative corrections)",
        )
        for key in INTERVAL_KEYS:
            low, high = o[key]
            need(0 <= low <= high, key, "[low, high] with 0 <= low <= high")

    # -- the episode --------------------------------------------------------------------
    def reset(self, rng: np.random.Generator, task) -> None:
        super().reset(rng, task)
        o = self.options
        self.task = task
        self._contour = np.ascontiguousarray(task.vector, dtype=np.float64)
        self._options = pack_options(o)
        state = np.zeros(STATE_SIZE)
        reverse = rng.random() < o["reverse_start"]
        state[S_DIRECTION] = float(task.direction) * (-1.0 if reverse else 1.0)
        pace = float(task.pace) * o["pace_factor"]  # x 1.0 is exact: the default's bits
        state[S_PACE] = pace * (1.0 + rng.uniform(-1, 1) * o["pace_spread"])
        state[S_FREQUENCY] = rng.uniform(*o["tremor_band"])  # [Hz]
        state[S_TREMOR_PHASE : S_TREMOR_PHASE + 2] = rng.uniform(0, 2 * np.pi, 2)
        axes = rng.normal(size=(2, 2))
        state[S_TREMOR_AXES : S_TREMOR_AXES + 4] = (
            axes / np.linalg.norm(axes, axis=1, keepdims=True)
        ).ravel()
        state[S_DRIFT : S_DRIFT + 2] = rng.normal(size=2) * o["drift"]
        state[[S_PHASE, S_GOAL_PHASE, S_START_PHASE]] = np.nan  # not yet
        state[[S_PAUSE_UNTIL, S_DETOUR_UNTIL, S_LAPSE_UNTIL, S_SIGNAL_UNTIL]] = -1.0
        state[S_GOAL] = -1.0  # none yet; it starts on station 0, where the slave is
        self.state = state
        self._memory = None  # the ring of perceived views, sized at the first step
        self._dt = None
        self._view = np.empty(8)
        self._events = np.zeros((EVENTS_PER_STEP, 3))
        self._pointers = None  # the generator's pointers (core/rng.py), at the first step
        self.events: list[tuple[float, str]] = []  # (t, kind) of every intent change
        self._shown: deque = deque()  # (t, contour) of a moving target (show_contour)

    def __getstate__(self):
        # a copy (pickle, deepcopy) has a generator of its own: never the pointers into
        # this one's (they are taken again at its next step)
        state = self.__dict__.copy()
        state["_pointers"] = None
        return state

    # -- what others read (the role, the oracle, the goal task, tests) -----------------
    direction = property(lambda self: float(self.state[S_DIRECTION]))
    pace = property(lambda self: float(self.state[S_PACE]))
    pause_until = property(lambda self: float(self.state[S_PAUSE_UNTIL]))
    released = property(lambda self: bool(self.state[S_RELEASED]))
    phase = property(lambda self: _maybe(self.state[S_PHASE]))  # None before the first step
    goal_phase = property(lambda self: _maybe(self.state[S_GOAL_PHASE]))  # None: dwelling
    start_phase = property(lambda self: _maybe(self.state[S_START_PHASE]))
    station = property(lambda self: int(self.state[S_STATION]))

    @property
    def goal(self) -> int | None:
        """The station it is after (goals mode); None before the first."""
        goal = int(self.state[S_GOAL])
        return None if goal < 0 else goal

    @property
    def aim(self) -> np.ndarray | None:
        return self.state[S_AIM : S_AIM + 2].copy() if self.state[S_HAS_AIM] else None

    def station_phase(self, k: int) -> float:
        """Station k's polar angle: ``goals`` evenly spaced from the start phase (the
        kernel's own formula)."""
        return float(station_phase(self.state, self._options, k))

    def show_contour(self, vector, t: float) -> None:
        """A moving target: from time ``t`` [s] on, the display shows the contour
        ``vector`` (the task's contour vector). The human acts on what it saw its
        perception delay (``delay``) ago, as it sees the slave; the task's own contour,
        which never moves in an id, is what it sees until the first one shown is that
        old (docs/human.md, "Tracking")."""
        vector = np.ascontiguousarray(vector, dtype=np.float64)
        if vector.shape != self._contour.shape:
            raise ValueError(
                f"show_contour: a contour vector of shape {vector.shape}; "
                f"expected the task's {self._contour.shape}"
            )
        self._shown.append((float(t), vector.copy()))

    def _seen_contour(self, t: float) -> None:
        """The newest contour shown at least the perception delay before ``t``."""
        seen_at = t - self.options["delay"] + 1e-12
        shown = self._shown
        while len(shown) > 1 and shown[1][0] <= seen_at:
            shown.popleft()
        if shown[0][0] <= seen_at:
            self._contour = shown[0][1]

    # -- a step -------------------------------------------------------------------------
    def _ring(self, dt: float) -> np.ndarray:
        """The ring of perceived views for this period: ``delay / dt`` steps back."""
        if dt != self._dt:
            capacity = int(round(self.options["delay"] / dt)) + 1
            ring = np.zeros((capacity, 8))
            count = 0
            if self._memory is not None:  # a new period: keep the newest views
                old, n = self._memory, int(self.state[S_MEMORY_COUNT])
                head = int(self.state[S_MEMORY_HEAD])
                newest = [old[(head + i) % old.shape[0]] for i in range(n)][-capacity:]
                ring[: len(newest)] = newest
                count = len(newest)
            self.state[S_MEMORY_COUNT], self.state[S_MEMORY_HEAD] = count, 0
            self._memory, self._dt = ring, dt
        return self._memory

    def hand_vector(self, view: OperatorView) -> np.ndarray:
        row = self._view
        row[0:2], row[2:4] = view.xm, view.xm_dot
        row[4:6] = view.xs if view.xs is not None else view.xm
        row[6:8] = view.xs_dot if view.xs_dot is not None else view.xm_dot
        return self._step(float(view.t), float(view.dt))

    def hand_vector_from(self, row: np.ndarray, columns: np.ndarray, t: float, dt: float):
        """:meth:`hand_vector` of what it sees in a log ``row``: ``columns`` the row's
        ``xm, xm', xs, xs'`` (x, y each), as :meth:`Simulation.operator_view` reads them
        with no channel (the vector environment's batched assist step)."""
        self._view[:] = row[columns]
        return self._step(t, dt)

    def _step(self, t: float, dt: float) -> np.ndarray:
        """The kernel's step on the view in ``self._view``; the hand vector."""
        row = self._view
        if self._shown:  # a moving target, seen late
            self._seen_contour(t)
        if self._pointers is None:  # self.rng keeps the generator they point into alive
            self._pointers = generator_pointers(self.rng) if POINTERS else self.rng
        vector = np.zeros(HAND_SIZE)
        count = (human_step_pointers if POINTERS else human_step)(
            self.state,
            self._options,
            self._pointers,
            self._contour,
            t,
            dt,
            row,
            self._ring(dt),
            self._events,
            vector,
        )
        for when, kind, station in self._events[:count]:
            self.events.append((float(when), event_text(int(kind), int(station))))
        return vector


def _maybe(value) -> float | None:
    return None if math.isnan(value) else float(value)
