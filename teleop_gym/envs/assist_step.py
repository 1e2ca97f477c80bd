"""The assistant's step in one compiled call.

Where the agent assists a scripted human (:class:`~teleop_gym.envs.roles.AssistantRole`
with a :class:`~teleop_gym.operators.human.HumanOperator`: no pilot, no moving target
shown) in a static world, with no channel or at the master site of one
(AssistedIntentDelay, :mod:`teleop_gym.envs.site_step`), a step is one kernel,
:func:`_assist_step` bound to the controller's loop, as
:mod:`teleop_gym.envs.operator_step` binds it:

1. the levers move toward the action at their rate limits and reach the controller's
   parameters (``AssistantRole.apply``, ``Controller.set_field_gains``,
   ``set_target_force``);
2. the human's step (its kernel, ``human_step_pointers``) on what it sees in the last
   row, and its hand on the master (``operator_hand``, ``hold_hand``);
3. the ticks, then the task's step (:func:`teleop_gym.envs.task.step_into`);
4. the reward terms in ``AssistantRole.terms``'s order (:data:`ASSIST_TERMS`), their
   weighted sum from 0.0 in that order, and the human's intent for the next step
   (``EpisodeTask.set_intent``);
5. the observation but its two hand entries: numpy's ``tanh`` is not the compiled
   one (numpy's own vector loops round some values the other way), so the role's
   ``tanh`` of the observed hand is taken in Python from the hand the call returns.

The goal role (:class:`~teleop_gym.envs.goal.GoalRole`, AssistedGoal) takes the same
call with its part in it (``goal_weights`` not empty): the progress toward the human's
goal in force (``GoalRole.goal_progress`` over ``AssistedIntentEnv.goal_arc``, from the
human's state after its step), the reward's sum over :data:`GOAL_TERMS` and the two
station entries (``GoalRole.station_entries``); the slave's position is kept as the
role's ``previous_xs`` for the next step.

Each part is the arithmetic of the Python step (the same kernels, the same operations
in the same order; Python's ``min`` and ``max`` as :func:`_min`, :func:`_max`), so an
episode has the same bits either way (tests/test_compiled_step.py,
tests/test_versions.py). The ends, the failure term, the safety net and the full info
stay in :meth:`TeleopEnv._finish_step`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import prange

from teleop_gym.controllers.base import Controller
from teleop_gym.controllers.layout import P_FIELD, P_GAMMA, P_TARGET_FORCE
from teleop_gym.controllers.umif import UMIFController
from teleop_gym.core.jit import kernel, parallel_kernel
from teleop_gym.core.rng import POINTERS, generator_pointers
from teleop_gym.envs.operator_step import (
    LOOP_DT,
    LOOP_HAND,
    LOOP_LOG,
    finishes_in_python,
    keep_ticks,
    observation_entry,
)
from teleop_gym.envs.roles import PAIRWISE_BLOCK, AssistantRole, _mean_square
from teleop_gym.envs.site_step import (
    S_REMOTE,
    V_DELAY_ENTRY,
    MasterSiteArrays,
    keep_progress,
    master_site_observation,
    master_site_view,
    own_step,
)
from teleop_gym.envs.task import (
    C_DT,
    C_TASK_DIRECTION,
    C_TASK_PACE,
    FORCE_SCALE,
    K_DIRECTION,
    K_PACE,
    K_PACE_STEP,
    R_CONTOUR_ERROR,
    R_COORDINATION,
    R_GAIN,
    R_OBSERVATION,
    R_SPEED,
    R_TANGENT,
    TASK_OBSERVATION_SIZE,
    EpisodeTask,
    step_into,
)
from teleop_gym.model.loop import bind, derived_loop
from teleop_gym.model.plant import H_LIMIT
from teleop_gym.model.velocity_field import C_O, DIRECTION, FIELD_SIZE, K_O, velocity_field_xy
from teleop_gym.operators.human import HumanOperator, event_text
from teleop_gym.operators.human_kernel import (
    O_GOALS,
    S_DIRECTION,
    S_GOAL,
    S_GOAL_PHASE,
    S_PACE,
    S_PAUSE_UNTIL,
    S_START_PHASE,
    S_STATION,
    human_step_pointers,
    station_phase,
)

# the reward terms of an assistant's step, in AssistantRole.terms's order
ASSIST_TERMS = (
    "progress",
    "alive",
    "speed",
    "contour_error",
    "coordination",
    "failure",
    "human_effort",
    "disagreement",
    "lever_rate",
    "field_jolt",
)
# the goal role's (GoalRole.terms): its progress, then the assistant's terms it keeps
GOAL_TERMS = (
    "goal_progress",
    "contour_error",
    "coordination",
    "human_effort",
    "lever_rate",
    "field_jolt",
    "failure",
)
# where GOAL_TERMS[1:] sit in ASSIST_TERMS (the kernel's terms array)
GOAL_TERM_INDEX = tuple(ASSIST_TERMS.index(k) for k in GOAL_TERMS[1:])
PROGRESS_BOUND = 2.0  # GoalRole's goal_progress per step is clipped to +-2 (twice the task pace)
# the goal role's values of a step (AssistStep.goal_values): the task pace's arc per
# step, the task's direction, the contour's centre and first half-axis (task.vector),
# station 0's phase (GoalRole.start_phase)
G_STEP, G_DIRECTION, G_CX, G_CY, G_RADIUS, G_START_PHASE = range(6)
GOAL_VALUES_SIZE = 6
# the task's methods the call stands for (a task class may change the rest: the goal
# task's failure and weights)
TASK_METHODS = ("step", "terms", "set_intent", "add_return", "observation")
OBS_HAND = TASK_OBSERVATION_SIZE  # the role's entries: tanh of the observed hand, then
OBS_LEVERS = OBS_HAND + 2  # the levers
# the role's constants (AssistStep.constants)
(
    A_GAIN_STEP,
    A_FORCE_STEP,
    A_MAX_CORRECTION,
    A_HAND_LIMIT,
    A_HAND_LIMIT_SQUARED,
    A_K_O,
    A_C_O,
    A_FIELD_DIRECTION,
) = range(8)
ROLE_CONSTANTS_SIZE = 8  # the task's direction, pace and dt: its own constants
# the log columns it reads (AssistStep.columns): the human's view (8: xm, xm', xs, xs'),
# the hand force, the slave's velocity, the target, the observed hand (2, and 2 more
# added where the controller estimates it, or -1)
# and the slave's position (2)
C_VIEW, C_HAND, C_SLAVE_VELOCITY, C_TARGET, C_OBSERVED, C_OBSERVED_ADDED = 0, 8, 9, 10, 11, 13
C_SLAVE = 15
ROLE_COLUMNS_SIZE = 17  # the observed hand's x and y columns (and the added pair's) each
# what it returns besides the observation (AssistStep.outputs): ... the goal role's
# progress term, the observed hand over FORCE_SCALE (the argument of the role's tanh)
O_CHANGE_SQUARE, O_HAND_HELD, O_HAND_FORCE, O_OBSERVED_HAND, O_EVENTS = 0, 1, 2, 4, 6
O_GOAL_PROGRESS, O_SCALED_HAND = 7, 8
OUTPUTS_SIZE = 10


@kernel(inline=True)
def _min(a, b):
    """Python's ``min(a, b)``: ``b`` only where it is smaller (a NaN first stays)."""
    return b if b < a else a


@kernel(inline=True)
def _max(a, b):
    """Python's ``max(a, b)``."""
    return b if b > a else a


@kernel(inline=True)
def _goal_arc(human_state, human_options, goal_values, x, y):
    """``AssistedIntentEnv.goal_arc`` at the slave position (x, y) [m], the goal in force
    read from the human's state; the caller has checked that it is not None (goals on,
    a start phase)."""
    dwelling = np.isnan(human_state[S_GOAL_PHASE])
    goal = int(human_state[S_STATION]) if dwelling else int(human_state[S_GOAL])
    here = math.atan2(y - goal_values[G_CY], x - goal_values[G_CX])
    gap = (station_phase(human_state, human_options, goal) - here + math.pi) % (
        2.0 * math.pi
    ) - math.pi
    if abs(gap) > 0.9 * math.pi and not dwelling:  # the far side
        gap = abs(gap) * human_state[S_DIRECTION]
    return gap * goal_values[G_RADIUS] * goal_values[G_DIRECTION]


def _assist_step(
    ticks_arguments,
    ticks,
    t,
    last_row,
    action,
    role_constants,
    role_columns,
    levers,
    levers_out,
    change_out,
    field,
    field_out,
    human_state,
    human_options,
    human_pointers,
    human_contour,
    human_dt,
    human_view,
    human_memory,
    human_events,
    hand_vector,
    contour,
    columns,
    constants,
    state,
    metrics,
    result,
    weights,
    terms,
    observation,
    outputs,
    site_columns,
    site_values,
    nominal_ticks,
    nominal_values,
    nominal_count,
    view,
    site_result,
    goal_weights,
    goal_values,
    previous_xs,
):
    """One assistant step (see the module docstring); returns (ticks done, the loop's
    status, the reward, whether the reward and the observation's compiled entries are
    finite).

    At the master site over a channel (``site_columns[S_REMOTE]``) the human sees the
    slave late and the observation is what that site knows (MasterSite's
    ``master_site_view``, ``keep_progress``, ``_observation_from``): ``view`` and
    ``site_result`` are work arrays, the slave's progress by tick is appended to
    ``nominal_ticks``, ``nominal_values`` (``nominal_count`` kept).

    ``ticks_arguments`` are the bound loop's (:meth:`Simulation._loop_arguments`),
    ``ticks`` and ``t`` the simulation's tick count and time before the step,
    ``last_row`` its last row; ``levers`` and ``field`` the role's before the step
    (``levers_out``, ``change_out``, ``field_out`` written); the human's arrays as its
    ``_step`` passes them (``hand_vector`` written); the task's arrays as
    :meth:`EpisodeTask.step` passes them; ``weights`` in :data:`ASSIST_TERMS` order;
    ``terms``, ``observation`` (float32, its hand entries left) and ``outputs``
    (``O_`` layout) written.

    The goal role's part where ``goal_weights`` (in :data:`GOAL_TERMS` order) is not
    empty: ``goal_values`` in the ``G_`` layout, ``previous_xs`` the role's (the slave's
    position a step ago, written with the new one)."""
    params = ticks_arguments[0]
    # -- 1. the levers (AssistantRole.apply, _apply_levers) ---------------------------
    force = role_constants[A_MAX_CORRECTION]
    gain_step, force_step = role_constants[A_GAIN_STEP], role_constants[A_FORCE_STEP]
    change_square = 0.0  # roles._numpy_sum of the squares, then / 4
    for j in range(4):
        if j == 0:
            command = 0.5 * (action[0] + 1.0)
        elif j == 1:
            command = action[1]
        else:
            command = force * action[j]
        step = gain_step if j < 2 else force_step
        before = levers[j]
        lever = before + _min(_max(command - before, -step), step)
        change = _min(_max((lever - before) / step, -1.0), 1.0)
        levers_out[j], change_out[j] = lever, change
        change_square += change * change
    outputs[O_CHANGE_SQUARE] = change_square / 4.0
    normal, tangential = levers_out[0], levers_out[1]
    params[P_FIELD + K_O] = role_constants[A_K_O] * normal
    params[P_FIELD + C_O] = role_constants[A_C_O] * abs(tangential)
    params[P_FIELD + DIRECTION] = role_constants[A_FIELD_DIRECTION] * (
        -1.0 if tangential < 0 else 1.0
    )
    params[P_GAMMA] = 1.0 if (normal != 0.0 or tangential != 0.0) else 0.0
    params[P_TARGET_FORCE], params[P_TARGET_FORCE + 1] = levers_out[2], levers_out[3]
    # -- 2. the human's step and its hand (operator_hand, hold_hand) -------------------
    remote = site_columns[S_REMOTE] != 0
    seen = last_row  # at the master site: the slave as the held packet has it
    if remote and ticks > 0:
        master_site_view(last_row, ticks_arguments[1], site_columns, view)
        seen = view
    for i in range(8):
        human_view[i] = seen[role_columns[C_VIEW + i]]
    for i in range(hand_vector.shape[0]):
        hand_vector[i] = 0.0
    outputs[O_EVENTS] = human_step_pointers(
        human_state,
        human_options,
        human_pointers,
        human_contour,
        t,
        human_dt,
        human_view,
        human_memory,
        human_events,
        hand_vector,
    )
    hand = ticks_arguments[LOOP_HAND]
    limit = role_constants[A_HAND_LIMIT]
    within = False  # an impedance or a tremor acts within the step
    for i in range(2, hand_vector.shape[0]):
        within = within or hand_vector[i] != 0.0
    if within:
        hand_vector[H_LIMIT] = (
            _min(hand_vector[H_LIMIT], limit) if hand_vector[H_LIMIT] > 0 else limit
        )
        for i in range(hand.shape[0]):
            hand[i] = hand_vector[i]
        outputs[O_HAND_HELD] = 0.0
    else:  # a force held over the step
        fx, fy = hand_vector[0], hand_vector[1]
        norm = np.sqrt(fx * fx + fy * fy)
        if norm > limit:
            fx, fy = fx * (limit / norm), fy * (limit / norm)
        for i in range(hand.shape[0]):
            hand[i] = 0.0
        hand[0], hand[1] = fx, fy
        outputs[O_HAND_HELD] = 1.0
        outputs[O_HAND_FORCE], outputs[O_HAND_FORCE + 1] = fx, fy
    # -- 3. the ticks and the task's step ---------------------------------------------
    done, status = loop(*ticks_arguments)  # noqa: F821 (bound by make_assist_step)
    log = ticks_arguments[LOOP_LOG]
    t_after = (ticks + done) * ticks_arguments[LOOP_DT]
    last = log[done - 1] if done > 0 else last_row
    step_into(log[:done], last, contour, columns, constants, state, metrics, t_after, result)
    if remote:  # MasterSite.keep_progress
        keep_progress(ticks + done, state, nominal_ticks, nominal_values, nominal_count)
    # -- 4. the terms (AssistantRole.terms, assist_costs), the reward, the intent ------
    if outputs[O_HAND_HELD] != 0.0:
        hx, hy = outputs[O_HAND_FORCE], outputs[O_HAND_FORCE + 1]
        effort = (hx * hx + hy * hy) / role_constants[A_HAND_LIMIT_SQUARED]
    else:  # the mean over the step's ticks of the hand force the plant received
        effort = (
            _mean_square(log[:done], role_columns[C_HAND]) / role_constants[A_HAND_LIMIT_SQUARED]
        )
    target = role_columns[C_TARGET]
    gamma = params[P_GAMMA]
    field_out[0] = field_out[1] = 0.0
    if gamma != 0.0:
        vx, vy = velocity_field_xy(
            params[P_FIELD : P_FIELD + FIELD_SIZE], last[target], last[target + 1]
        )
        field_out[0], field_out[1] = gamma * vx, gamma * vy
    dx, dy = field_out[0] - field[0], field_out[1] - field[1]
    jolt = np.sqrt(dx * dx + dy * dy) / (0.1 * constants[C_TASK_PACE])
    direction, pace = human_state[S_DIRECTION], human_state[S_PACE]
    x = y = 0.0  # the human means the slave to stand still while it pauses
    if not t_after < human_state[S_PAUSE_UNTIL]:
        scale = pace * direction * constants[C_TASK_DIRECTION]
        x, y = scale * result[R_TANGENT], scale * result[R_TANGENT + 1]
    velocity = role_columns[C_SLAVE_VELOCITY]
    dx, dy = last[velocity] - x, last[velocity + 1] - y
    miss = np.sqrt(dx * dx + dy * dy) / pace
    terms[0] = result[R_GAIN]
    terms[1] = 1.0  # alive
    terms[2] = result[R_SPEED]
    terms[3] = result[R_CONTOUR_ERROR]
    terms[4] = result[R_COORDINATION]
    terms[5] = 0.0  # failure: set by the task where the step terminates
    terms[6] = -_min(effort, 1.0)
    terms[7] = -_min(miss, 2.0) / 2.0
    terms[8] = -outputs[O_CHANGE_SQUARE]
    terms[9] = -_min(jolt, 1.0)
    goal = goal_weights.shape[0] > 0
    reward = 0.0  # Python's sum of the weighted terms: from 0.0, in order
    if goal:  # GoalRole.terms (goal_progress) and _finish_step's sum of its terms
        xs0, xs1 = last[role_columns[C_SLAVE]], last[role_columns[C_SLAVE + 1]]
        progress = 0.0
        if human_options[O_GOALS] > 0 and not np.isnan(human_state[S_START_PHASE]):
            before = _goal_arc(human_state, human_options, goal_values, previous_xs[0],
                               previous_xs[1])  # fmt: skip
            now = _goal_arc(human_state, human_options, goal_values, xs0, xs1)
            progress = (abs(before) - abs(now)) / goal_values[G_STEP]
        progress = _min(_max(progress, -PROGRESS_BOUND), PROGRESS_BOUND)
        outputs[O_GOAL_PROGRESS] = progress
        previous_xs[0], previous_xs[1] = xs0, xs1
        reward += goal_weights[0] * progress
        for k in range(len(GOAL_TERM_INDEX)):
            reward += goal_weights[k + 1] * terms[GOAL_TERM_INDEX[k]]
    else:
        for k in range(terms.shape[0]):
            reward += weights[k] * terms[k]
    state[K_DIRECTION], state[K_PACE] = direction, pace  # EpisodeTask.set_intent
    state[K_PACE_STEP] = state[K_PACE] * constants[C_DT]
    # -- 5. the observation (its hand entries in Python) -------------------------------
    for i in range(2):
        observed = last[role_columns[C_OBSERVED + i]]
        added = role_columns[C_OBSERVED_ADDED + i]
        outputs[O_OBSERVED_HAND + i] = observed if added < 0 else observed + last[added]
        # numpy's division and this one round alike (IEEE), so the tanh in Python
        # sees the bits of the role's ``tanh(hand / FORCE_SCALE)``; its tanh is NaN
        # exactly where this is
        outputs[O_SCALED_HAND + i] = outputs[O_OBSERVED_HAND + i] / FORCE_SCALE
    finite = np.isfinite(reward) and not (
        np.isnan(outputs[O_SCALED_HAND]) or np.isnan(outputs[O_SCALED_HAND + 1])
    )
    task_part = result
    if remote:  # the task's entries at the master site (MasterSite._observation_from)
        master_site_observation(
            last,
            ticks + done,
            t_after,
            ticks_arguments[1],
            ticks_arguments[LOOP_DT],
            contour,
            columns,
            constants,
            state,
            site_columns,
            site_values,
            nominal_ticks,
            nominal_values,
            nominal_count[0],
            view,
            site_result,
        )
        task_part = site_result
    scales = (1.0, 1.0, force, force)
    entries = OBS_LEVERS + 5 if remote else OBS_LEVERS + 4
    if goal:  # GoalRole.station_entries: cos, sin of the slave's phase from station 0
        # (numpy's cast to float32 of values in [-1, 1] or NaN: no clip)
        phase = (
            math.atan2(xs1 - goal_values[G_CY], xs0 - goal_values[G_CX])
            - goal_values[G_START_PHASE]
        )
        c, s = math.cos(phase), math.sin(phase)
        observation[OBS_LEVERS + 4], observation[OBS_LEVERS + 5] = np.float32(c), np.float32(s)
        finite = finite and not (np.isnan(c) or np.isnan(s))
    for i in range(entries):
        if OBS_HAND <= i < OBS_LEVERS:
            continue
        if i < TASK_OBSERVATION_SIZE:
            value = task_part[R_OBSERVATION + i]
        elif i < OBS_LEVERS + 4:
            value = levers_out[i - OBS_LEVERS] / scales[i - OBS_LEVERS]
        else:  # the master site's last entry: the episode's delay
            value = site_values[V_DELAY_ENTRY]
        finite = observation_entry(observation, i, value) and finite
    return done, status, reward, finite


def make_assist_step(loop, name: str, cache: bool = True):
    """:func:`_assist_step` compiled with a controller's ``loop`` bound."""
    return kernel(bind(_assist_step, name, loop=loop), cache=cache)


def _assist_batch(
    params,
    cstate,
    arm_master,
    arm_slave,
    y,
    clocks,
    dt,
    substeps,
    hand,
    force_law,
    force_scaling,
    singularity_margin,
    max_joint_speed,
    passivity,
    count,
    logs,
    meas,
    out,
    ticks,
    last_rows,
    actions,
    role_constants,
    role_columns,
    levers,
    levers_out,
    change_out,
    field,
    field_out,
    human_state,
    human_options,
    human_pointers,
    human_dt,
    human_view,
    human_memory,
    memory_size,
    human_events,
    hand_vectors,
    contour,
    columns,
    constants,
    state,
    metrics,
    result,
    weights,
    terms,
    observations,
    outputs,
    site_columns,
    site_values,
    nominal_ticks,
    nominal_values,
    nominal_count,
    views,
    site_results,
    goal_weights,
    goal_values,
    previous_xs,
    done,
    status,
    rewards,
    finite,
):
    """:func:`_assist_step` for every copy i of the native vector env (row i of each
    stacked array; the human's ring of views ``human_memory[i, :memory_size[i]]``), the
    copies on as many threads as there are cores; (ticks done, status, reward, finite)
    into ``done[i]``, ``status[i]``, ``rewards[i]``, ``finite[i]``. Each row is exactly
    the single environment's call, so the copies equal single environments."""
    for i in prange(y.shape[0]):
        ticks_arguments = (
            params[i],
            cstate[i],
            arm_master,
            arm_slave,
            y[i],
            clocks[i],
            dt,
            substeps,
            hand[i],
            force_law[i],
            force_scaling,
            singularity_margin,
            max_joint_speed,
            passivity[i],
            count,
            logs[i],
            meas[i],
            out[i],
        )
        d, s, r, f = step(  # noqa: F821 (bound by make_assist_batch)
            ticks_arguments,
            ticks[i],
            clocks[i],
            last_rows[i],
            actions[i],
            role_constants,
            role_columns,
            levers[i],
            levers_out[i],
            change_out[i],
            field[i],
            field_out[i],
            human_state[i],
            human_options[i],
            human_pointers[i],
            contour,
            human_dt,
            human_view[i],
            human_memory[i, : memory_size[i]],
            human_events[i],
            hand_vectors[i],
            contour,
            columns,
            constants[i],
            state[i],
            metrics[i],
            result[i],
            weights,
            terms[i],
            observations[i],
            outputs[i],
            site_columns,
            site_values[i],
            nominal_ticks[i],
            nominal_values[i],
            nominal_count[i],
            views[i],
            site_results[i],
            goal_weights,
            goal_values[i],
            previous_xs[i],
        )
        done[i], status[i], rewards[i], finite[i] = d, s, r, f


def make_assist_batch(loop, name: str, cache: bool = True):
    """:func:`_assist_batch` compiled with the assistant's step for a controller's
    ``loop`` bound (the native vector env's)."""
    step = derived_loop(loop, "_assist_step", make_assist_step)
    return parallel_kernel(bind(_assist_batch, name, step=step), cache=cache)


def assist_batch(loop):
    """The batched assistant step compiled for ``loop`` (once per process)."""
    return derived_loop(loop, "_assist_batch", make_assist_batch)


class AssistStep:
    """An assistant environment's step as one compiled call (see the module
    docstring): the kernel for its controller, the role's constants and columns, and
    the reward weights in :data:`ASSIST_TERMS` order."""

    def __init__(self, env, goal: bool = False):
        sim, config, role = env.sim, env.config, env.role
        self.kernel = self._kernel(env)
        # the goal role's reward is summed in Python, its progress there (goal_arc)
        self.goal = goal
        weights = env.reward_weights
        self.weights = np.array([0.0 if goal else weights[k] for k in ASSIST_TERMS])
        self.terms = np.zeros(len(ASSIST_TERMS))
        # the goal role's reward weights in GOAL_TERMS order (empty: no goal role), its
        # values of a step (G_ layout) and the role's previous_xs where it has none
        self.goal_weights = np.array([float(weights[k]) for k in GOAL_TERMS] if goal else [])
        self.goal_values = np.zeros(GOAL_VALUES_SIZE)
        self.no_previous_xs = np.zeros(2)
        self.hand_vector = np.zeros(len(sim.hand))  # the human's, before hold_hand's
        self.outputs = np.zeros(OUTPUTS_SIZE)
        limit = float(config["max_hand_force"])
        field = sim.controller.field_assist.field
        c = np.zeros(ROLE_CONSTANTS_SIZE)
        c[A_GAIN_STEP], c[A_FORCE_STEP] = role.gain_step, role.force_step
        c[A_MAX_CORRECTION] = config["max_correction_force"]
        c[A_HAND_LIMIT], c[A_HAND_LIMIT_SQUARED] = limit, limit**2
        c[A_K_O], c[A_C_O], c[A_FIELD_DIRECTION] = field.k_o, field.c_o, field.direction
        self.constants = c
        column = sim.column
        columns = np.full(ROLE_COLUMNS_SIZE, -1, dtype=np.int64)
        columns[C_VIEW : C_VIEW + 8] = env._human_view_columns
        columns[C_HAND] = env.hand_columns[0]
        columns[C_SLAVE_VELOCITY] = env.slave_velocity_columns[0]
        columns[C_TARGET] = env.target_columns[0]
        columns[C_SLAVE : C_SLAVE + 2] = env.slave_columns
        if type(sim.controller).observed_forces is UMIFController.observed_forces:
            # UMIF's estimate, Fhat_1:2 + Fhat_3:4 (UMIFController.observed_forces)
            observed = [column[f"Fhat_{i}"] for i in (1, 2, 3, 4)]
        else:
            observed = [column["FH_x"], column["FH_y"], -1, -1]
        columns[C_OBSERVED : C_OBSERVED + 4] = observed
        self.columns = columns
        self.site = MasterSiteArrays(env)  # at the master site over a channel, or empty

    @classmethod
    def of(cls, env, base) -> AssistStep | None:
        """The compiled step of ``env`` (an instance of ``base``, TeleopEnv) where it
        assists a scripted human in ``base``'s own step, in a static world (with no
        channel, or at the master site of one) and a controller whose levers, field
        and observed hand are the ones
        written here; else None (it steps in Python)."""
        controller = type(env.sim.controller)
        observed = (Controller.observed_forces, UMIFController.observed_forces)
        role, task = type(env.role), type(env.episode_task)
        # the goal role (envs/goal.py) declares its own; a subclass of a role, its own
        goal = role.__dict__.get("compiled_assist_step") == "goal"
        terms = GOAL_TERMS if goal else ASSIST_TERMS
        # the master site over a channel (envs/remote.py) declares itself, with its two
        # methods of a step; no goal role there
        site = getattr(type(env), "master_site", None)
        if not (
            POINTERS
            and own_step(env, base)
            and (role is AssistantRole or (goal and site is None))
            and all(getattr(task, name) is getattr(EpisodeTask, name) for name in TASK_METHODS)
            and env.world.static
            and env.ticks_per_step <= PAIRWISE_BLOCK
            and controller.set_field_gains is Controller.set_field_gains
            and controller.set_target_force is Controller.set_target_force
            and controller.field_velocity is Controller.field_velocity
            and controller.observed_forces in observed
            and set(terms) <= set(env.reward_weights)
        ):
            return None
        return cls(env, goal=goal)

    @staticmethod
    def _kernel(env):
        return derived_loop(env.sim.loop, "_assist_step", make_assist_step)

    def fill_goal_values(self, env, values: np.ndarray) -> np.ndarray:
        """``values`` (the ``G_`` layout) for ``env``'s step now: what GoalRole.goal_progress
        and station_entries read of the task and the role (zeros without a goal role)."""
        if self.goal:
            task = env.task
            vector = task.vector
            values[G_STEP] = task.pace * env.config["dt_agent"]
            values[G_DIRECTION] = float(task.direction)
            values[G_CX], values[G_CY], values[G_RADIUS] = vector[0], vector[1], vector[2]
            values[G_START_PHASE] = env.role.start_phase
        return values

    # a copy (pickle, deepcopy) takes its kernel again in its own process, from the
    # cache, at its first step (a pickled kernel of a bound source would compile anew)
    def __getstate__(self):
        return {**self.__dict__, "kernel": None}

    def __call__(self, env, action):
        """``env.step(action)`` in one compiled call (see :class:`AssistStep`); None,
        before anything is touched, where the human is not one the kernel steps (a
        pilot, or a moving target shown)."""
        sim = env.sim
        human = sim.operator
        if type(human) is not HumanOperator or human._shown:
            return None
        env._refuse_ended()
        a = env._check_action(action)
        task, role, log = env.episode_task, env.role, env._log
        if human._pointers is None:  # as HumanOperator._step takes them
            human._pointers = generator_pointers(human.rng)
        human_dt = sim.operator_period
        sim.force_law[:] = env.world.force_law()
        observation = np.empty(env.observation_space.shape, np.float32)
        levers, change, field = np.empty(4), np.empty(4), np.empty(2)  # the role's, new
        hand_vector, outputs = self.hand_vector, self.outputs  # written by the call
        kernel = self.kernel = self.kernel or self._kernel(env)
        done, status, reward, finite = kernel(
            sim._loop_arguments(sim.t, env.ticks_per_step, log),
            sim.ticks,
            sim.t,
            sim.last_row,
            a,
            self.constants,
            self.columns,
            role.levers,
            levers,
            change,
            role.field,
            field,
            human.state,
            human._options,
            human._pointers,
            human._contour,
            human_dt,
            human._view,
            human._ring(human_dt),
            human._events,
            hand_vector,
            task.vector,
            task.columns,
            task.constants,
            task.state,
            task.metric_vector,
            task.result,
            self.weights,
            self.terms,
            observation,
            outputs,
            *self.site.arguments(env),
            self.goal_weights,
            self.fill_goal_values(env, self.goal_values),
            role.previous_xs if self.goal else self.no_previous_xs,
        )
        role.levers, role.change, role.field = levers, change, field
        return self.finish(env, a, done, status, reward, finite, observation, outputs, self.terms)

    def finish(self, env, a, done, status, reward, finite, observation, outputs, terms):
        """The rest of a step after its compiled call (the single environment's and the
        native vector env's, :func:`teleop_gym.envs.vector_step.step_assistants_compiled`):
        the human's events, the role's hand, the ticks kept, the hand's ``tanh``
        entries, and the ends in :meth:`TeleopEnv._finish_step` where the step needs it
        (with the goal role's terms by name). ``outputs``, ``terms`` and ``observation``
        are what the call wrote for this environment; returns the step's five values."""
        task, role, human = env.episode_task, env.role, env.sim.operator
        done = int(done)
        events = int(outputs[O_EVENTS])
        if events:  # (most steps have none)
            for when, kind, station in human._events[:events]:
                human.events.append((float(when), event_text(int(kind), int(station))))
        role._change_square = float(outputs[O_CHANGE_SQUARE])
        role.hand_force = (
            outputs[O_HAND_FORCE : O_HAND_FORCE + 2].copy() if outputs[O_HAND_HELD] else None
        )
        reason, terminated, truncated = keep_ticks(env, done, int(status))
        # in [-1, 1] or NaN (the call's finite says which): the clip keeps it
        observation[OBS_HAND:OBS_LEVERS] = np.tanh(outputs[O_SCALED_HAND : O_SCALED_HAND + 2])
        finite = bool(finite)
        if finishes_in_python(env, terminated, truncated, finite):
            named = dict(zip(ASSIST_TERMS, terms.tolist(), strict=True))
            if self.goal:  # GoalRole.terms's, by name
                named = {
                    "goal_progress": float(outputs[O_GOAL_PROGRESS]),
                    **{k: named[k] for k in GOAL_TERMS[1:]},
                }
            return env._finish_step(a, done, named, reason, terminated, truncated, task.result)
        reward = float(reward)
        task.add_return(reward)
        env.previous_action = a
        return observation, reward, False, False, {}
