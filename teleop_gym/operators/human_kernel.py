"""The scripted human's agent-rate step as one compiled kernel (docs/operators.md).

:class:`teleop_gym.operators.human.HumanOperator` holds its options and the episode's
draws; each agent step it calls :func:`human_step`, which advances the whole of the
human of that module's docstring: the perception delay (a ring of the last views),
lapses, changes of intent, goals with signal and release, the intended point, the
aim's drift, lag, fatigue, motor noise and tremor, and writes the plant's hand
vector. It draws from the episode's own ``numpy.random.Generator`` (numba shares
its state and draws the same numbers by the same algorithms), in the order the
Python human drew them, so seeded episodes keep their bits; ``tests/human_reference.py``
keeps that Python human, and a test holds the two equal bit for bit.

The state is one float64 vector (indices ``S_*``; None is NaN, a flag 0 or 1), the
options another (``O_*``, :func:`pack_options`), the perceived views a ring
``memory`` of rows ``[xm, xm', xs, xs']``. An intent change is reported as a row
``(t, kind, station)`` of ``events`` (kinds in :data:`EVENT_KINDS`).
"""

from __future__ import annotations

import math

import numpy as np

from teleop_gym.core.jit import kernel
from teleop_gym.core.rng import generator_from
from teleop_gym.model.contours import contour_features, polar_point
from teleop_gym.model.plant import (
    H_AIM,
    H_AIM_VELOCITY,
    H_ANISOTROPY,
    H_DAMPING,
    H_LIMIT,
    H_STIFFNESS,
)

# -- the state vector -----------------------------------------------------------------
S_DIRECTION = 0  # the intended direction (+1 along the contour's positive sense)
S_PACE = 1  # [m/s]
S_FREQUENCY = 2  # [Hz] the tremor's
S_TREMOR_PHASE = 3  # 2 entries
S_TREMOR_AXES = 5  # 4 entries: the two unit axes, row by row
S_DRIFT = 9  # 2 entries [m]
S_PHASE = 11  # the intended point's polar angle (NaN: not yet)
S_HAS_AIM = 12
S_AIM = 13  # 2 entries [m]
S_AIM_VELOCITY = 15  # 2 entries [m/s]
S_PAUSE_UNTIL = 17  # [s]
S_DETOUR_UNTIL = 18
S_LAPSE_UNTIL = 19
S_DETOUR_OFFSET = 20  # [m]
S_FROZEN = 21  # 8 entries: the view frozen by a lapse
S_GOAL = 29  # the station it is after (-1: none yet)
S_GOAL_PHASE = 30  # its unwrapped phase (NaN: dwelling)
S_STATION = 31  # the station it is at or last left
S_START_PHASE = 32  # station 0's phase (NaN: not yet)
S_RELEASED = 33
S_SIGNAL_UNTIL = 34  # [s]
S_CARRIED = 35  # [m/s]
S_MEMORY_COUNT = 36  # views in the ring
S_MEMORY_HEAD = 37  # the ring's oldest row
S_TAKING_OVER = 38  # 1 from a "takes over" until it lets go again or draws a goal
S_ENDPOINT_ERROR = 39  # [m] along the way: where this trip's aim falls from its goal
STATE_SIZE = 40

# -- the options vector ---------------------------------------------------------------
OPTION_KEYS = (
    "delay",
    "lag",
    "stiffness",
    "damping",
    "max_force",
    "max_lead",
    "correction",
    "tremor",
    "motor_noise",
    "drift",
    "drift_time",
    "change_rate",
    "pause_time",
    "detour",
    "detour_time",
    "fatigue_time",
    "fatigue_floor",
    "lapse_rate",
    "lapse_time",
    "goals",
    "goal_dwell",
    "goal_change",
    "goal_release",
    "release_gain",
    "release_tolerance",
    "reversal_goal",
    "signal_delay",
    "signal_pulse",
    "takeover_gain",
    "goal_reaction",
    "stiffness_ratio",
    "stiffness_angle",
    "goal_approach",
    "goal_width",
)
(
    O_DELAY,
    O_LAG,
    O_STIFFNESS,
    O_DAMPING,
    O_MAX_FORCE,
    O_MAX_LEAD,
    O_CORRECTION,
    O_TREMOR,
    O_MOTOR_NOISE,
    O_DRIFT,
    O_DRIFT_TIME,
    O_CHANGE_RATE,
    O_PAUSE_LOW,
    O_PAUSE_HIGH,
    O_DETOUR,
    O_DETOUR_LOW,
    O_DETOUR_HIGH,
    O_FATIGUE_TIME,
    O_FATIGUE_FLOOR,
    O_LAPSE_RATE,
    O_LAPSE_LOW,
    O_LAPSE_HIGH,
    O_GOALS,
    O_DWELL_LOW,
    O_DWELL_HIGH,
    O_GOAL_CHANGE,
    O_GOAL_RELEASE,
    O_RELEASE_GAIN,
    O_RELEASE_TOLERANCE,
    O_REVERSAL_GOAL,
    O_SIGNAL_DELAY,
    O_SIGNAL_PULSE,
    O_TAKEOVER_GAIN,
    O_GOAL_REACTION,
    O_STIFFNESS_RATIO,
    O_STIFFNESS_ANGLE,
    O_GOAL_APPROACH,
    O_GOAL_WIDTH,
) = range(38)
OPTIONS_SIZE = 38
ARRIVED = 1e-3  # [m] a trip that approaches its goal (goal_approach) is there this close
# a goal of width W (goal_width) spans this many SD of the aim's scatter: 96 % of the
# endpoints within it, so that ISO 9241-9's effective width is the target's own
ENDPOINT_SPREAD = 4.133

EVENT_KINDS = ("goal", "at", "lapse", "reversal", "pause", "detour", "takes over", "lets go")
E_GOAL, E_AT, E_LAPSE, E_REVERSAL, E_PAUSE, E_DETOUR, E_TAKES_OVER, E_LETS_GO = range(8)
EVENTS_PER_STEP = 8  # rows of the events buffer: a step reports at most 5


def pack_options(o: dict) -> np.ndarray:
    """The human's options (``HUMAN_DEFAULTS``' keys) as the kernel's vector."""
    values = []
    for key in OPTION_KEYS:
        value = o[key]
        values.extend(value if isinstance(value, (list, tuple)) else [value])
    out = np.array(values, dtype=np.float64)
    assert out.shape == (OPTIONS_SIZE,)
    return out


def event_text(kind: int, station: int) -> str:
    """An events row as the human's ``events`` list spells it."""
    name = EVENT_KINDS[kind]
    return f"{name} {station}" if kind in (E_GOAL, E_AT) else name


@kernel(inline=True)
def _event(events, count, t, kind, station):
    events[count, 0] = t
    events[count, 1] = kind
    events[count, 2] = station
    return count + 1


@kernel(inline=True)
def station_phase(state, o, k):
    """Station k's polar angle: ``goals`` evenly spaced from the start phase."""
    return state[S_START_PHASE] + 2.0 * math.pi * k / int(o[O_GOALS])


@kernel(inline=True)
def _draw_goal(state, o, rng, t, phase, events, count):
    """A new goal among the stations but the one it is at (or last left), reached the
    shorter way round from ``phase`` (the unwrapped intended phase)."""
    goals = int(o[O_GOALS])
    station = int(state[S_STATION])
    pick = rng.integers(0, goals - 1)  # among the others, in station order
    goal = pick if pick < station else pick + 1
    state[S_GOAL] = goal
    gap = (station_phase(state, o, goal) - phase) % (2.0 * math.pi)  # [0, 2 pi)
    if abs(gap - math.pi) < 1e-9:  # the opposite station: either way
        sense = 1.0 if rng.random() < 0.5 else -1.0
    else:
        sense = 1.0 if gap < math.pi else -1.0
    state[S_DIRECTION] = sense
    state[S_GOAL_PHASE] = phase + (gap if sense > 0 else gap - 2.0 * math.pi)
    count = _event(events, count, t, E_GOAL, goal)
    state[S_TAKING_OVER] = 0.0
    if o[O_GOAL_APPROACH] > 0 and o[O_GOAL_WIDTH] > 0:  # shown a target of that width,
        # it aims within it, as people do: the trip's endpoint scatters about the goal
        state[S_ENDPOINT_ERROR] = rng.normal(0.0, o[O_GOAL_WIDTH] / ENDPOINT_SPREAD)
    if o[O_GOAL_RELEASE] > 0:  # a new trip: it signals first
        state[S_RELEASED] = 0.0
        state[S_SIGNAL_UNTIL] = t + o[O_GOAL_RELEASE]
        if o[O_SIGNAL_DELAY] > 0:  # a late signaller: it holds still first
            state[S_PAUSE_UNTIL] = max(state[S_PAUSE_UNTIL], t + o[O_SIGNAL_DELAY])
            state[S_SIGNAL_UNTIL] = state[S_SIGNAL_UNTIL] + o[O_SIGNAL_DELAY]
    if o[O_GOAL_REACTION] > 0:  # the new goal reaches the hand a reaction time late:
        # before anything else it does on the trip (a late signaller's hold included),
        # so that its signal keeps its length
        late = o[O_SIGNAL_DELAY] if o[O_GOAL_RELEASE] > 0 else 0.0
        state[S_PAUSE_UNTIL] = max(state[S_PAUSE_UNTIL], t + o[O_GOAL_REACTION] + late)
        if o[O_GOAL_RELEASE] > 0:
            state[S_SIGNAL_UNTIL] = state[S_SIGNAL_UNTIL] + o[O_GOAL_REACTION]
    return count


@kernel(inline=True)
def _reverse_to_station(state, o, t, events, count):
    """A reversal on a trip (``reversal_goal``): the new goal is the nearest station the
    other way from the intended point, and the trip a new one (it signals again)."""
    goals = int(o[O_GOALS])
    sense = -state[S_DIRECTION]
    spacing = 2.0 * math.pi / goals
    u = (state[S_PHASE] - state[S_START_PHASE]) / spacing  # unwrapped, in stations
    k = math.floor(u) + 1.0 if sense > 0 else math.ceil(u) - 1.0
    goal = int(k) % goals
    state[S_DIRECTION] = sense
    state[S_GOAL] = goal
    state[S_GOAL_PHASE] = state[S_START_PHASE] + k * spacing
    state[S_TAKING_OVER] = 0.0
    count = _event(events, count, t, E_GOAL, goal)
    if o[O_GOAL_RELEASE] > 0:
        state[S_RELEASED] = 0.0
        state[S_SIGNAL_UNTIL] = t + o[O_GOAL_RELEASE]
    return count


@kernel(inline=True)
def _arrive(state, o, rng, t, events, count):
    """At the goal: it dwells there for a ``goal_dwell`` draw, then draws the next."""
    state[S_PHASE] = state[S_GOAL_PHASE]
    state[S_STATION] = state[S_GOAL]
    state[S_GOAL_PHASE] = np.nan
    state[S_PAUSE_UNTIL] = t + rng.uniform(o[O_DWELL_LOW], o[O_DWELL_HIGH])
    return _event(events, count, t, E_AT, state[S_GOAL])


@kernel(inline=True)
def _change_intent(state, o, rng, t, dt, events, count):
    if o[O_GOALS] > 0 and o[O_GOAL_CHANGE] > 0:
        if not np.isnan(state[S_GOAL_PHASE]) and not np.isnan(state[S_PHASE]):
            if rng.random() < 1.0 - math.exp(-o[O_GOAL_CHANGE] * dt):  # a change of mind
                state[S_STATION] = state[S_GOAL]  # never back to the one it was after
                count = _draw_goal(state, o, rng, t, state[S_PHASE], events, count)
    if o[O_CHANGE_RATE] <= 0 or rng.random() >= 1.0 - math.exp(-o[O_CHANGE_RATE] * dt):
        return count
    kind = rng.integers(0, 3)
    if kind == 0:
        count = _event(events, count, t, E_REVERSAL, -1)
        on_trip = not np.isnan(state[S_GOAL_PHASE]) and not np.isnan(state[S_PHASE])
        if o[O_GOALS] > 0 and o[O_REVERSAL_GOAL] > 0 and on_trip:
            count = _reverse_to_station(state, o, t, events, count)
        else:
            state[S_DIRECTION] = -state[S_DIRECTION]
    elif kind == 1:
        count = _event(events, count, t, E_PAUSE, -1)
        state[S_PAUSE_UNTIL] = t + rng.uniform(o[O_PAUSE_LOW], o[O_PAUSE_HIGH])
    else:
        count = _event(events, count, t, E_DETOUR, -1)
        state[S_DETOUR_OFFSET] = o[O_DETOUR] * (1.0 if rng.random() < 0.5 else -1.0)
        state[S_DETOUR_UNTIL] = t + rng.uniform(o[O_DETOUR_LOW], o[O_DETOUR_HIGH])
    return count


@kernel(inline=True)
def _perceive(state, o, rng, t, dt, view, memory, seen, events, count):
    """The view ``delay`` late (and frozen during a lapse), into ``seen``."""
    capacity = memory.shape[0]
    n = int(state[S_MEMORY_COUNT])
    head = int(state[S_MEMORY_HEAD])
    if n < capacity:  # append
        row = (head + n) % capacity
        n += 1
    else:  # append and drop the oldest
        row = head
        head = (head + 1) % capacity
    memory[row, :] = view
    state[S_MEMORY_COUNT] = n
    state[S_MEMORY_HEAD] = head
    seen[:] = memory[head]
    if o[O_LAPSE_RATE] > 0:
        if t < state[S_LAPSE_UNTIL]:
            seen[:] = state[S_FROZEN : S_FROZEN + 8]
            return count
        if rng.random() < 1.0 - math.exp(-o[O_LAPSE_RATE] * dt):
            state[S_LAPSE_UNTIL] = t + rng.uniform(o[O_LAPSE_LOW], o[O_LAPSE_HIGH])
            state[S_FROZEN : S_FROZEN + 8] = seen
            count = _event(events, count, t, E_LAPSE, -1)
    return count


@kernel(inline=True)
def _release(state, o, rng, contour, seen, t, gap, events, count):
    """Signal and release: (whether the human has let go this step, events); see
    ``ReferenceHuman._release`` in tests/human_reference.py."""
    speed = np.hypot(seen[6], seen[7])
    stalled = not np.isnan(state[S_GOAL_PHASE]) and speed < 0.2 * state[S_PACE]
    if state[S_RELEASED] > 0 and stalled:
        goal = polar_point(contour, state[S_GOAL_PHASE])
        if np.hypot(seen[4] - goal[0], seen[5] - goal[1]) <= o[O_RELEASE_TOLERANCE]:
            count = _arrive(state, o, rng, t, events, count)  # carried there
            return True, count
    if state[S_RELEASED] > 0 and (gap > o[O_RELEASE_TOLERANCE] or stalled):
        state[S_RELEASED] = 0.0
        state[S_SIGNAL_UNTIL] = t + o[O_GOAL_RELEASE]
        state[S_TAKING_OVER] = 1.0
        count = _event(events, count, t, E_TAKES_OVER, -1)
    elif state[S_RELEASED] == 0 and t >= state[S_SIGNAL_UNTIL] and gap <= o[O_RELEASE_TOLERANCE]:
        state[S_RELEASED] = 1.0
        state[S_TAKING_OVER] = 0.0
        count = _event(events, count, t, E_LETS_GO, -1)
    return state[S_RELEASED] > 0, count


@kernel(inline=True)
def _advance_intent(state, o, rng, contour, seen, t, dt, events, count):
    """Move the intended point along the contour at the preferred pace (or, on a trip
    with ``goal_approach``, by a share of what is left), unless paused or too far
    ahead of the (perceived) slave."""
    xs0, xs1 = seen[4], seen[5]
    c0, c1 = contour[0], contour[1]
    slave_phase = math.atan2(xs1 - c1, xs0 - c0)
    goals = o[O_GOALS] > 0
    if np.isnan(state[S_PHASE]):
        state[S_PHASE] = slave_phase
        if goals:  # the stations from where it starts, station 0
            state[S_START_PHASE] = slave_phase
            count = _draw_goal(state, o, rng, t, state[S_PHASE], events, count)
    ahead = polar_point(contour, state[S_PHASE])
    behind = polar_point(contour, slave_phase)
    gap = np.hypot(ahead[0] - behind[0], ahead[1] - behind[1])
    if goals and t >= state[S_PAUSE_UNTIL] and np.isnan(state[S_GOAL_PHASE]):  # it dwelt
        count = _draw_goal(state, o, rng, t, state[S_PHASE], events, count)
    state[S_CARRIED] = 0.0
    direction = state[S_DIRECTION]
    if goals and not np.isnan(state[S_GOAL_PHASE]) and t >= state[S_PAUSE_UNTIL]:
        # carried: where the slave (predicted over its delay) is ahead of the intended
        # point on the way and short of the goal, the point is there
        p0 = xs0 + seen[6] * o[O_DELAY]
        p1 = xs1 + seen[7] * o[O_DELAY]
        predicted = math.atan2(p1 - c1, p0 - c0)
        ahead_by = (predicted - state[S_PHASE] + math.pi) % (2.0 * math.pi) - math.pi
        short = (state[S_GOAL_PHASE] - (state[S_PHASE] + ahead_by)) * direction
        speed = np.hypot(seen[6], seen[7])
        radius = max(np.hypot(p0 - c0, p1 - c1), 1e-9)
        ahead_by += direction * speed * o[O_LAG] / radius  # past its lag
        if ahead_by * direction > 0 and short > 0:
            state[S_PHASE] += min(ahead_by * direction, short) * direction
            ahead = polar_point(contour, state[S_PHASE])
            gap = 0.0
            state[S_CARRIED] = speed
    if o[O_GOAL_RELEASE] > 0:
        released, count = _release(state, o, rng, contour, seen, t, gap, events, count)
        if released:
            return count  # let go: the intended point moves only with the slave
    if t < state[S_PAUSE_UNTIL] or gap > o[O_MAX_LEAD]:
        return count
    step = 1e-3
    further = polar_point(contour, state[S_PHASE] + step)
    speed = np.hypot(further[0] - ahead[0], further[1] - ahead[1]) / step
    if goals and o[O_GOAL_APPROACH] > 0 and not np.isnan(state[S_GOAL_PHASE]):
        # iterative corrections (Crossman and Goodeve 1963): each moment it covers a
        # share of what is left, so the time to come within W / 2 of the goal is
        # T ln(2 D / W), Fitts' law with b = T ln 2. Shown a width (goal_width), it
        # aims at its endpoint and is done once within half the width of it: a last
        # correction puts the intended point there, where it dwells
        aim = state[S_GOAL_PHASE] + state[S_DIRECTION] * state[S_ENDPOINT_ERROR] / max(speed, 1e-9)
        left = (aim - state[S_PHASE]) * state[S_DIRECTION]
        if left * speed > max(ARRIVED, 0.5 * o[O_GOAL_WIDTH]):
            share = 1.0 - math.exp(-dt / o[O_GOAL_APPROACH])
            state[S_PHASE] += state[S_DIRECTION] * left * share
            return count
        count = _arrive(state, o, rng, t, events, count)
        state[S_PHASE] = aim  # at its endpoint (the goal itself without a width)
        return count
    else:
        state[S_PHASE] += state[S_DIRECTION] * state[S_PACE] * dt / max(speed, 1e-9)
    if goals and (state[S_PHASE] - state[S_GOAL_PHASE]) * state[S_DIRECTION] >= 0.0:
        count = _arrive(state, o, rng, t, events, count)
    return count


@kernel
def human_step(state, o, rng, contour, t, dt, view, memory, events, vector):
    """:func:`human_step_body` with the episode's Generator (NUMBA_DISABLE_JIT, tests)."""
    return human_step_body(state, o, rng, contour, t, dt, view, memory, events, vector)


@kernel
def human_step_pointers(state, o, pointers, contour, t, dt, view, memory, events, vector):
    """:func:`human_step_body` with the Generator rebuilt from its pointers
    (:func:`teleop_gym.core.rng.generator_from`): no unboxing per call."""
    rng = generator_from(pointers)
    return human_step_body(state, o, rng, contour, t, dt, view, memory, events, vector)


@kernel(inline=True)
def human_step_body(state, o, rng, contour, t, dt, view, memory, events, vector):
    """One agent step of the scripted human: ``view`` = ``[xm, xm', xs, xs']`` now (the
    slave's entries the master's where nothing is seen of it); writes the hand vector
    (zeroed by the caller) and returns how many rows of ``events`` it filled."""
    count = _change_intent(state, o, rng, t, dt, events, 0)
    # the aim's slow drift (Ornstein-Uhlenbeck, stationary deviation o[O_DRIFT])
    decay = math.exp(-dt / o[O_DRIFT_TIME])
    scale = o[O_DRIFT] * math.sqrt(1 - decay * decay)
    noise = rng.normal(0.0, 1.0, 2)
    state[S_DRIFT] = state[S_DRIFT] * decay + scale * noise[0]
    state[S_DRIFT + 1] = state[S_DRIFT + 1] * decay + scale * noise[1]
    seen = np.empty(8)
    count = _perceive(state, o, rng, t, dt, view, memory, seen, events, count)
    count = _advance_intent(state, o, rng, contour, seen, t, dt, events, count)
    # the intended aim: the point, the visual correction of the perceived slave's path
    # error, drift and detour; the hand aims the master where the slave should go
    direction = state[S_DIRECTION]
    point = polar_point(contour, state[S_PHASE])
    _, tangent, _ = contour_features(contour, point, direction)
    out0, out1 = tangent[1] * direction, -tangent[0] * direction  # outward
    distance = contour_features(contour, seen[4:6], direction)[0]
    corrected = o[O_CORRECTION] * distance
    aim0 = point[0] - corrected * out0 + state[S_DRIFT]
    aim1 = point[1] - corrected * out1 + state[S_DRIFT + 1]
    if t < state[S_DETOUR_UNTIL]:
        aim0 = aim0 + state[S_DETOUR_OFFSET] * out0
        aim1 = aim1 + state[S_DETOUR_OFFSET] * out1
    speed = max(state[S_PACE], state[S_CARRIED])  # carried: the slave's speed
    if t < state[S_PAUSE_UNTIL]:
        v0, v1 = 0.0, 0.0
    else:
        v0, v1 = speed * tangent[0], speed * tangent[1]
    aim0 = aim0 + (seen[0] - seen[4])
    aim1 = aim1 + (seen[1] - seen[5])
    if state[S_HAS_AIM] == 0:
        state[S_HAS_AIM] = 1.0
        state[S_AIM], state[S_AIM + 1] = aim0, aim1
        state[S_AIM_VELOCITY], state[S_AIM_VELOCITY + 1] = v0, v1
    alpha = 1.0 - math.exp(-dt / o[O_LAG])
    state[S_AIM] = state[S_AIM] + alpha * (aim0 - state[S_AIM])
    state[S_AIM + 1] = state[S_AIM + 1] + alpha * (aim1 - state[S_AIM + 1])
    state[S_AIM_VELOCITY] = state[S_AIM_VELOCITY] + alpha * (v0 - state[S_AIM_VELOCITY])
    state[S_AIM_VELOCITY + 1] = state[S_AIM_VELOCITY + 1] + alpha * (v1 - state[S_AIM_VELOCITY + 1])
    strength = 1.0
    if o[O_FATIGUE_TIME] > 0:
        floor = o[O_FATIGUE_FLOOR]
        strength = floor + (1.0 - floor) * math.exp(-t / o[O_FATIGUE_TIME])
    if state[S_RELEASED] > 0:  # it lets the assist carry it
        strength = strength * o[O_RELEASE_GAIN]
    elif o[O_SIGNAL_PULSE] > 0 and t < state[S_SIGNAL_UNTIL]:  # a signal in pulses
        elapsed = t - (state[S_SIGNAL_UNTIL] - o[O_GOAL_RELEASE])
        if elapsed >= 0 and int(math.floor(elapsed / o[O_SIGNAL_PULSE])) % 2 == 1:
            strength = strength * o[O_RELEASE_GAIN]  # the rest between two pulses
    if state[S_TAKING_OVER] > 0:  # it takes over: as hard as it fights
        strength = strength * o[O_TAKEOVER_GAIN]
    stiffness, damping = o[O_STIFFNESS] * strength, o[O_DAMPING] * strength
    command0 = stiffness * (state[S_AIM] - view[0]) + damping * (state[S_AIM_VELOCITY] - view[2])
    command1 = stiffness * (state[S_AIM + 1] - view[1]) + damping * (
        state[S_AIM_VELOCITY + 1] - view[3]
    )
    size = o[O_MOTOR_NOISE] * math.sqrt(command0 * command0 + command1 * command1)
    noise = rng.normal(0.0, 1.0, 2)
    vector[0], vector[1] = size * noise[0], size * noise[1]
    wander = rng.normal(0.0, 1.0, 2)
    root = math.sqrt(dt)
    state[S_TREMOR_PHASE] = state[S_TREMOR_PHASE] + wander[0] * 0.3 * root
    state[S_TREMOR_PHASE + 1] = state[S_TREMOR_PHASE + 1] + wander[1] * 0.3 * root
    amplitude = o[O_TREMOR]
    p1, p2 = state[S_TREMOR_PHASE], state[S_TREMOR_PHASE + 1]
    u = state[S_TREMOR_AXES : S_TREMOR_AXES + 4]  # u1 = u[0:2], u2 = u[2:4]
    c1, c2, s1, s2 = math.cos(p1), math.cos(p2), math.sin(p1), math.sin(p2)
    for i in range(2):
        vector[2 + i] = amplitude * (u[i] * c1 + u[2 + i] * c2) / math.sqrt(2)
        vector[4 + i] = amplitude * (u[i] * s1 + u[2 + i] * s2) / math.sqrt(2)
    vector[6] = 2.0 * math.pi * state[S_FREQUENCY]
    vector[H_STIFFNESS], vector[H_DAMPING] = stiffness, damping
    vector[H_ANISOTROPY], vector[H_ANISOTROPY + 1] = 0.0, 0.0
    if o[O_STIFFNESS_RATIO] != 1.0:  # an elongated ellipse of the same size (sqrt det)
        root = math.sqrt(o[O_STIFFNESS_RATIO])
        half = 0.5 * stiffness * (root - 1.0 / root)
        twice = 2.0 * math.radians(o[O_STIFFNESS_ANGLE])
        vector[H_STIFFNESS] = 0.5 * stiffness * (root + 1.0 / root)
        vector[H_ANISOTROPY], vector[H_ANISOTROPY + 1] = (
            half * math.cos(twice),
            half * math.sin(twice),
        )
    vector[H_AIM], vector[H_AIM + 1] = state[S_AIM], state[S_AIM + 1]
    vector[H_AIM_VELOCITY] = state[S_AIM_VELOCITY]
    vector[H_AIM_VELOCITY + 1] = state[S_AIM_VELOCITY + 1]
    vector[H_LIMIT] = o[O_MAX_FORCE] * strength
    return count
