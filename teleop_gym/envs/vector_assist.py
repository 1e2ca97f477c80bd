"""The vector environment's batched step for the assist ids (docs/architecture.md).

The assist copies of :class:`teleop_gym.envs.vector.TeleopVectorEnv` (AssistedContour,
AssistedIntent, AssistedGoal) step as one: the levers over all copies at once, each
copy's scripted human through its compiled step (:mod:`teleop_gym.operators.human_kernel`,
one call a copy with no Python view), the ticks in one compiled call on every core,
the task's step in one compiled call, then the role's terms, the reward, the
observation and the stacked info over all copies at once.

Every copy runs exactly the single environment's arithmetic, element by element:
the rate limits, the field's gains, the hand's effort over the ticks in numpy's
summation order (:func:`teleop_gym.envs.roles.mean_square`), the field's jolt, the
human's intended velocity, the reward summed in the terms' order. So the copies
equal N single environments, bit for bit (tests/test_vector.py, with every preset
and pilot, through episode ends and both autoresets). A step in which a copy ends
(a failure or the time limit) or resets goes copy by copy; a pilot (any wrapper of
the human) is asked for its hand through its own ``hand_vector``.
"""

from __future__ import annotations

import numpy as np

from teleop_gym.envs.assist_step import GOAL_TERMS
from teleop_gym.envs.roles import (
    AssistantRole,
    mean_square_rows,
    operator_hand,
)
from teleop_gym.envs.task import (
    FORCE_SCALE,
    K_DIRECTION,
    K_PACE,
    K_PACE_STEP,
    M_RETURN,
    R_CONTACT,
    R_CONTOUR_ERROR,
    R_COORDINATION,
    R_DISTANCE,
    R_GAIN,
    R_OBSERVATION,
    R_PHASE,
    R_SPEED,
    R_TANGENT,
    EpisodeTask,
    metrics_view,
    step_batch,
)
from teleop_gym.envs.vector_info import stack_infos
from teleop_gym.simulation.sim import Stacked, advance_batch

ROLE_ARRAYS = ("levers", "change", "field")  # each role's, stacked across steps


def assist_copies(envs) -> bool:
    """Whether every copy is an assist (the levers of AssistedContour) on the contour
    or the goal task with one config and no rendering, either all without a channel or
    all at the master site of one (AssistedIntentDelay): what :func:`step_assistants`
    computes for all copies at once."""
    from teleop_gym.envs.base import TeleopEnv
    from teleop_gym.envs.goal import AssistedGoalEnv, GoalRole, GoalTask
    from teleop_gym.envs.remote import MasterSite

    first = envs[0]
    remote = isinstance(first, MasterSite)
    pairs = {
        (AssistantRole, EpisodeTask, TeleopEnv._info),
        (GoalRole, GoalTask, AssistedGoalEnv._info),
    }
    site = MasterSite if remote else TeleopEnv  # whose end of a step and observation
    return all(
        (type(e.role), type(e.episode_task), type(e)._info) in pairs
        and type(e)._check_action is TeleopEnv._check_action
        and type(e)._begin_step is TeleopEnv._begin_step
        and type(e)._end_step is TeleopEnv._end_step
        and type(e)._end_step_after_task is site._end_step_after_task
        and type(e)._finish_step is TeleopEnv._finish_step
        and type(e)._observation_from is site._observation_from
        and isinstance(e, MasterSite) == remote
        and e.render_mode is None
        and (e.sim.channel is not None) == remote
        and e.world.static
        and e.config == first.config
        for e in envs
    )


class AssistBatch:
    """The stacked role arrays of one vector environment's assist copies (kept across
    steps, rebuilt when the copies change)."""

    def __init__(self):
        self.roles = Stacked(ROLE_ARRAYS)

    def __getstate__(self):  # the stacks are views: a copy builds its own
        return {}

    def __setstate__(self, state):
        self.__init__()


def advance_copies(venv):
    """Every copy's ticks in one compiled call, then its task's step in another (the
    batched steps' shared middle). Returns (ticks done, last rows, times, the tasks'
    results, each copy's step count after this step, which copies fail)."""
    envs = venv.envs
    first = envs[0]
    sims = [e.sim for e in envs]
    done = np.array(
        advance_batch(sims, first.ticks_per_step, [e._log for e in envs], venv._batch_state),
        dtype=np.int64,
    )
    task = venv._task_state.bind([e.episode_task for e in envs])
    lasts = np.stack([s.last_row for s in sims])
    times = np.array([s.t for s in sims])
    step_batch(
        venv._batch_state.rows,
        done,
        lasts,
        first.episode_task.vector,
        first.episode_task.columns,
        task["constants"],
        task["state"],
        task["metric_vector"],
        times,
        task["result"],
    )
    result = task["result"]
    count = np.array([e.steps for e in envs]) + 1
    limits = first.config["termination"]
    failing = failing_copies(np.array([s.status for s in sims]), result, limits)
    return done, lasts, times, result, count, failing


def failing_copies(status: np.ndarray, result: np.ndarray, limits: dict) -> np.ndarray:
    """EpisodeTask.termination for every copy, element by element: which copies'
    simulations stopped (``status``), or whose contact force or distance in the task's
    ``result`` is not finite or beyond the ``termination`` limits."""
    distance, contact = result[:, R_DISTANCE], result[:, R_CONTACT]
    return (
        (status != 0)
        | ~(np.isfinite(contact) & np.isfinite(distance))
        | (contact > limits["max_contact_force"])
        | (np.abs(distance) > limits["max_contour_error"])
    )


def keep_step(envs, clipped, was_clipped, done, count, result) -> None:
    """What each copy's own step keeps of it (TeleopEnv._end_step_after_task and
    _finish_step): its clipped count, rows, steps, features (result_features's) and
    action. numpy's values are taken as Python's once: an element read from numpy
    costs more than the rest of the loop."""
    distances, phases = result[:, R_DISTANCE].tolist(), result[:, R_PHASE].tolist()
    tangents = list(result[:, R_TANGENT : R_TANGENT + 2].copy())
    rows = zip(envs, done.tolist(), list(count), was_clipped.tolist(), list(clipped), strict=True)
    for i, (env, ticks, steps, was, action) in enumerate(rows):
        env.clipped_actions += int(was)
        env.step_rows = env._log[:ticks]
        env.steps = int(steps)
        env.last_features = (distances[i], tangents[i], phases[i])
        env.previous_action = action


def step_assistants(venv, actions: np.ndarray):
    """:meth:`TeleopVectorEnv.step` for assist copies (:func:`assist_copies`);
    ``actions`` float64, checked (shape, type, finite). Returns None, before touching
    anything, where a copy resets in this step; where a copy's episode ends in it,
    each copy finishes its own step (:meth:`TeleopVectorEnv._finish_each`)."""
    envs, n = venv.envs, venv.num_envs
    if venv._autoreset.any() or any(e._ended is not None for e in envs):
        return None
    first = envs[0]
    config, role0 = first.config, first.role
    sims = [e.sim for e in envs]
    clipped = actions.clip(-1.0, 1.0)
    was_clipped = (clipped != actions).any(axis=1)
    batch = venv._assist_batch
    roles = batch.roles.bind([e.role for e in envs])
    stack = venv._batch_state.bind(sims)

    # -- AssistantRole.apply, element by element ---------------------------------------
    force = config["max_correction_force"]
    limit = config["max_hand_force"]
    command = np.empty((n, 4))
    command[:, 0] = 0.5 * (clipped[:, 0] + 1.0)
    command[:, 1] = clipped[:, 1]
    command[:, 2:4] = force * clipped[:, 2:4]
    steps = np.array([role0.gain_step, role0.gain_step, role0.force_step, role0.force_step])
    before = roles["levers"]
    levers = before + np.minimum(np.maximum(command - before, -steps), steps)
    change = np.minimum(np.maximum((levers - before) / steps, -1.0), 1.0)
    square = change * change
    change_square = (((0.0 + square[:, 0]) + square[:, 1]) + square[:, 2]) + square[:, 3]
    change_square = change_square / 4.0
    before[:] = levers
    roles["change"][:] = change
    controller = first.sim.controller
    controller.set_field_gains_rows(stack["params"], levers[:, 0], levers[:, 1])
    controller.set_target_force_rows(stack["params"], levers[:, 2:4])
    for i, env in enumerate(envs):  # each human's compiled step (a pilot: its own)
        env.role._change_square = float(change_square[i])
        env.role.hand_force = operator_hand(env, limit)

    # -- the ticks and the task's step ------------------------------------------------
    done, lasts, times, result, count, failing = advance_copies(venv)
    task = venv._task_state.stack
    if failing.any() or (count >= first.max_steps).any():  # a copy ends: copy by copy
        return venv._finish_each(clipped, was_clipped, done)

    # -- the role's terms (AssistantRole.assist_costs, .terms; GoalRole.terms) --------
    goal = type(role0) is not AssistantRole
    hands = np.array([e.role.hand_force is None for e in envs])
    effort = np.empty(n)
    rows, column = venv._batch_state.rows, first.hand_columns[0]
    if hands.all():  # the mean over the step's ticks of the hand force received
        effort[:] = mean_square_rows(rows, done, column)
    elif hands.any():
        effort[hands] = mean_square_rows(rows[hands], done[hands], column)
    for i in np.flatnonzero(~hands):
        hx, hy = envs[i].role.hand_force.tolist()
        effort[i] = hx * hx + hy * hy
    effort = effort / limit**2
    target = first.target_columns[0]
    field = controller.field_velocity_rows(stack["params"], lasts[:, target : target + 2])
    jolt_x = field[:, 0] - roles["field"][:, 0]
    jolt_y = field[:, 1] - roles["field"][:, 1]
    jolt = np.sqrt(jolt_x * jolt_x + jolt_y * jolt_y) / (0.1 * first.task.pace)
    intents = [e.role.intent(e) for e in envs]
    costs = {
        "human_effort": -np.minimum(effort, 1.0),
        "lever_rate": -change_square,
        "field_jolt": -np.minimum(jolt, 1.0),
    }
    if goal:
        progress = np.array(
            [e.role.goal_progress(e, e.role.previous_xs, e.last_row[e.slave_columns]) for e in envs]
        )
        terms = {
            "goal_progress": progress,
            "contour_error": result[:, R_CONTOUR_ERROR].copy(),
            "coordination": result[:, R_COORDINATION].copy(),
            **costs,
            "failure": np.zeros(n),
        }
        terms = {k: terms[k] for k in GOAL_TERMS}
    else:
        terms = {
            "progress": result[:, R_GAIN].copy(),
            "alive": np.ones(n),
            "speed": result[:, R_SPEED].copy(),
            "contour_error": result[:, R_CONTOUR_ERROR].copy(),
            "coordination": result[:, R_COORDINATION].copy(),
            "failure": np.zeros(n),
            "human_effort": costs["human_effort"],
            "disagreement": _disagreement(envs, intents, result, lasts, times),
            "lever_rate": costs["lever_rate"],
            "field_jolt": costs["field_jolt"],
        }
    weights = first.reward_weights
    reward = np.zeros(n)
    for key, value in terms.items():
        reward = reward + weights[key] * value

    # -- the observation ---------------------------------------------------------------
    remote = first.sim.channel is not None
    if remote:  # at the master site (MasterSite): what it knows of the slave, copy by copy
        for env in envs:  # as its _end_step_after_task does
            env.keep_progress()
        observations = np.stack(
            [e._observation_from(result[i, R_OBSERVATION:], lasts[i]) for i, e in enumerate(envs)]
        )
    else:
        hand = controller.observed_hand_rows(lasts, first.sim.column) / FORCE_SCALE
        scale = np.array([1.0, 1.0, force, force])
        parts = [result[:, R_OBSERVATION:], np.stack([np.tanh(h) for h in hand]), levers / scale]
        if goal:
            entries = [e.role.station_entries(e, row) for e, row in zip(envs, lasts, strict=True)]
            parts.append(np.array(entries))
        observations = np.concatenate(parts, axis=1)
        np.minimum(observations, 1.0, out=observations)
        np.maximum(observations, -1.0, out=observations)
        observations = observations.astype(np.float32)
    if not (np.isfinite(observations).all() and np.isfinite(reward).all()):
        if remote:  # each copy's own end of the step keeps its progress again
            for env in envs:
                env.forget_progress()
        return venv._finish_each(clipped, was_clipped, done)  # the safety net, copy by copy

    # -- every copy's state as its own step leaves it --------------------------------
    roles["field"][:] = field
    task["metric_vector"][:, M_RETURN] += reward
    state = task["state"]
    state[:, K_DIRECTION] = [d for d, _ in intents]
    state[:, K_PACE] = [p for _, p in intents]
    state[:, K_PACE_STEP] = state[:, K_PACE] * first.episode_task.dt
    keep_step(envs, clipped, was_clipped, done, count, result)
    for i, env in enumerate(envs if goal else ()):
        env.role.previous_xs = lasts[i, env.slave_columns]
    info = _stacked_info(venv, lasts, times, terms, weights, done, levers)
    return observations, reward, np.zeros(n, dtype=bool), np.zeros(n, dtype=bool), info


def _disagreement(envs, intents, result, lasts, times) -> np.ndarray:
    """AssistantRole.terms's disagreement for every copy: the slave's velocity against
    the human's intended one (:meth:`AssistantRole._intended`), element by element."""
    n = len(envs)
    pace = np.array([p for _, p in intents])
    scale, pausing = np.empty(n), np.zeros(n, dtype=bool)
    for i, env in enumerate(envs):
        direction, p = intents[i]
        pausing[i] = times[i] < getattr(env.role._holder(env), "pause_until", -1.0)
        scale[i] = p * direction * float(env.task.direction)
    tangent = result[:, R_TANGENT : R_TANGENT + 2]
    x = np.where(pausing, 0.0, scale * tangent[:, 0])  # stand still while it pauses
    y = np.where(pausing, 0.0, scale * tangent[:, 1])
    column = envs[0].slave_velocity_columns[0]
    dx, dy = lasts[:, column] - x, lasts[:, column + 1] - y
    miss = np.sqrt(dx * dx + dy * dy) / pace
    return -np.minimum(miss, 2.0) / 2.0


def masked(values: dict, n: int) -> dict:
    """``values`` with Gymnasium's ``_key`` masks, every copy having every key."""
    out = {}
    for key, value in values.items():
        out[key], out[f"_{key}"] = value, np.ones(n, dtype=np.bool_)
    return out


def info_head(venv, lasts: np.ndarray, times: np.ndarray) -> dict:
    """The first keys of :meth:`TeleopEnv._info` stacked over the copies (``t``,
    ``metrics``, ``clipped_actions``, ``F_H``, ``F_E``, ``controller_signals``)."""
    envs, n = venv.envs, venv.num_envs
    first = envs[0]
    steps = np.array([e.steps for e in envs])
    fh, fe = first._fh, first._fe
    info = {
        "t": times,
        "metrics": masked(metrics_view(venv._task_state.stack["metric_vector"], steps), n),
        "clipped_actions": np.array([e.clipped_actions for e in envs]),
        "F_H": lasts[:, fh : fh + 2].copy(),
        "F_E": lasts[:, fe : fe + 2].copy(),
    }
    signals = first.sim.controller.log_signals
    if signals:
        column = first.sim.column
        signal = {name: lasts[:, column[name]].copy() for name in signals}
        info["controller_signals"] = masked(signal, n)
    return info


def add_step_info(info: dict, terms: dict, weights: dict, done: np.ndarray) -> None:
    """The step's keys of :meth:`TeleopEnv._finish_step`'s info, stacked: the reward
    terms, their weights and the ticks done."""
    n = len(done)
    info["reward_terms"] = masked(terms, n)
    weight = {k: np.full(n, weights[k], dtype=type(weights[k])) for k in terms}
    info["reward_weights"] = masked(weight, n)
    info["ticks"] = done.copy()


def _stacked_info(venv, lasts, times, terms, weights, done, levers) -> dict:
    """The vector info that :func:`teleop_gym.envs.vector_info.stack_infos` builds from the
    copies' ``_info`` dicts (no copy ends in this step: every key in every copy)."""
    envs, n = venv.envs, venv.num_envs
    first = envs[0]
    if first.lean_info:  # no copy ends in this step: its lean info is empty
        return {}
    info = info_head(venv, lasts, times)
    if first.humans or first.population is not None:  # with a population: the types
        presets = np.full(n, fill_value=None, dtype=object)
        presets[:] = [e.human_preset for e in envs]
        info["human_preset"] = presets
    if first.sim.channel is not None:  # the episode's packets and energies so far
        info["channel"] = stack_infos([e.sim.channel_metrics() for e in envs], n)
    info["levers"] = masked(
        {
            "normal": levers[:, 0].copy(),
            "tangential": levers[:, 1].copy(),
            "target_force": levers[:, 2:4].copy(),
        },
        n,
    )
    info["gamma"] = ((levers[:, 0] != 0.0) | (levers[:, 1] != 0.0)).astype(np.float64)
    add_step_info(info, terms, weights, done)
    if type(first.role) is not AssistantRole:  # AssistedGoalEnv._info
        info["goals_reached"] = np.array([e.goals_reached() for e in envs])
    return masked(info, n)
