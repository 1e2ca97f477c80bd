"""The operator's step in one compiled call.

Where the agent is the operator (:class:`~teleop_gym.envs.roles.OperatorRole`) in a
static world or a pymunk scene with no channel, or in a static world at the master
site of one (ContourFollowingDelay, :mod:`teleop_gym.envs.site_step`), a step's
arithmetic is one kernel,
:func:`_operator_step` bound to the controller's loop (as the native vector env's
batch binds it, :func:`teleop_gym.model.loop.derived_loop`):

1. the hand force ``max_hand_force * a`` on the master (``OperatorRole.apply``);
2. the ticks (the controller's loop, :func:`teleop_gym.model.loop._loop`, or in a
   scene its compiled scene loop, :func:`teleop_gym.world.chipmunk.scene_loop`);
3. the task's step (:func:`teleop_gym.envs.task.step_into`);
4. the reward terms in ``OperatorRole.terms``'s order (:data:`OPERATOR_TERMS`) and
   their weighted sum, added in that order from 0.0 as Python's ``sum`` adds them;
5. the observation: the task's 15 entries and the action, clipped to [-1, 1] and
   cast to float32, as :meth:`TeleopEnv._observation_from` does.

Each part is the arithmetic of the step told in Python (the same kernels, the same
operations in the same order), so an episode has the same bits either way
(tests/test_versions.py hashes every id's seeded episode). The step's ends, the
failure term, the safety net and the full info stay in Python
(:meth:`TeleopEnv._finish_step`); a step that needs one of them takes that path
with the terms this call wrote.

Why: the Python around the compiled calls was more than half of such a step (the
action's hand write, the loop's and the task's argument lists, the terms' dict, the
reward's sum, the observation's concatenation and clip); docs/reports/ has the
figures.
"""

from __future__ import annotations

import numpy as np
from numba import prange

from teleop_gym.core.jit import kernel, parallel_kernel
from teleop_gym.envs.roles import OperatorRole
from teleop_gym.envs.site_step import (
    S_REMOTE,
    V_DELAY_ENTRY,
    MasterSiteArrays,
    keep_progress,
    master_site_observation,
    own_step,
)
from teleop_gym.envs.task import (
    R_CONTOUR_ERROR,
    R_COORDINATION,
    R_GAIN,
    R_OBSERVATION,
    R_SPEED,
    TASK_OBSERVATION_SIZE,
    EpisodeTask,
    result_features,
    step_into,
)
from teleop_gym.model.loop import bind, derived_loop

# the reward terms of an operator's step, in OperatorRole.terms's order
OPERATOR_TERMS = (
    "progress",
    "speed",
    "contour_error",
    "effort",
    "alive",
    "coordination",
    "failure",
)
# where the loop's arguments (Simulation._loop_arguments) hold dt, the hand, the log
LOOP_DT, LOOP_HAND, LOOP_LOG = 6, 8, 15


def _operator_step(
    ticks_arguments,
    ticks,
    last_row,
    action,
    max_hand_force,
    contour,
    columns,
    constants,
    state,
    metrics,
    result,
    weights,
    terms,
    observation,
    site_columns,
    site_values,
    nominal_ticks,
    nominal_values,
    nominal_count,
    view,
    site_result,
):
    """One operator step (see the module docstring); returns (ticks done, the loop's
    status, the reward, whether the observation and the reward are finite).

    At the master site over a channel (``site_columns[S_REMOTE]``,
    :mod:`teleop_gym.envs.site_step`) the slave's progress is kept and the task's
    entries and the last one (the delay) are what that site knows.

    ``ticks_arguments`` are the bound ``loop``'s arguments as the simulation passes
    them (:meth:`Simulation._run`, or :meth:`Simulation._run_scene` for a scene's
    loop); ``ticks`` the simulation's tick count before the step and ``last_row`` its
    last row (the task reads it where no tick ran); ``action`` the checked action
    (float64); the task's arrays as :meth:`EpisodeTask.step` passes them; ``weights``
    the reward weights in :data:`OPERATOR_TERMS` order; ``terms`` and ``observation``
    (float32) are written."""
    hand = ticks_arguments[LOOP_HAND]  # Simulation.set_hand_force(max_hand_force * a)
    for i in range(hand.shape[0]):
        hand[i] = 0.0
    hand[0] = max_hand_force * action[0]
    hand[1] = max_hand_force * action[1]
    done, status = loop(*ticks_arguments)  # noqa: F821 (bound by make_operator_step)
    t = (ticks + done) * ticks_arguments[LOOP_DT]  # Simulation._finish_run's clock
    log = ticks_arguments[LOOP_LOG]
    last = log[done - 1] if done > 0 else last_row
    step_into(log[:done], last, contour, columns, constants, state, metrics, t, result)
    remote = site_columns[S_REMOTE] != 0
    if remote:  # MasterSite.keep_progress
        keep_progress(ticks + done, state, nominal_ticks, nominal_values, nominal_count)
    effort = 0.0  # roles.squared_norm: the products summed in index order
    for i in range(action.shape[0]):
        effort += action[i] * action[i]
    terms[0] = result[R_GAIN]
    terms[1] = result[R_SPEED]
    terms[2] = result[R_CONTOUR_ERROR]
    terms[3] = -0.5 * effort
    terms[4] = 1.0  # alive
    terms[5] = result[R_COORDINATION]
    terms[6] = 0.0  # failure: set by the task where the step terminates
    reward = 0.0  # Python's sum of the weighted terms: from 0.0, in order
    for k in range(terms.shape[0]):
        reward += weights[k] * terms[k]
    finite = np.isfinite(reward)
    task_part = result
    if remote:  # the task's entries at the master site (MasterSite._observation_from)
        master_site_observation(
            last,
            ticks + done,
            t,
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
    for i in range(observation.shape[0]):
        if i < TASK_OBSERVATION_SIZE:
            x = task_part[R_OBSERVATION + i]
        elif i < TASK_OBSERVATION_SIZE + action.shape[0]:
            x = action[i - TASK_OBSERVATION_SIZE]
        else:  # the master site's last entry: the episode's delay
            x = site_values[V_DELAY_ENTRY]
        finite = observation_entry(observation, i, x) and finite
    return done, status, reward, finite


@kernel(inline=True)
def observation_entry(observation, i, value) -> bool:
    """``observation[i]``: ``value`` clipped to [-1, 1] and cast to float32, as
    :meth:`TeleopEnv._observation_from` clips (``np.minimum``, ``np.maximum``: a NaN
    stays NaN); whether it is not NaN."""
    if value > 1.0:
        value = 1.0
    elif value < -1.0:
        value = -1.0
    observation[i] = np.float32(value)
    return not np.isnan(value)


def make_operator_step(loop, name: str, cache: bool = True):
    """:func:`_operator_step` compiled with a controller's ``loop`` bound."""
    return kernel(bind(_operator_step, name, loop=loop), cache=cache)


def make_operator_scene_step(loop, name: str, cache: bool = True):
    """:func:`_operator_step` compiled with the scene loop of a controller's ``loop``
    bound (:func:`teleop_gym.world.chipmunk.scene_loop`)."""
    from teleop_gym.world.chipmunk import scene_loop

    return kernel(bind(_operator_step, name, loop=scene_loop(loop)), cache=cache)


def operator_step(loop, scene: bool = False):
    """The operator step compiled for ``loop``, in a static world or (``scene``) in a
    pymunk scene (once per process)."""
    if scene:
        return derived_loop(loop, "_operator_scene_step", make_operator_scene_step)
    return derived_loop(loop, "_operator_step", make_operator_step)


def _operator_batch(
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
    max_hand_force,
    contour,
    columns,
    constants,
    state,
    metrics,
    result,
    weights,
    terms,
    observations,
    site_columns,
    site_values,
    nominal_ticks,
    nominal_values,
    nominal_count,
    views,
    site_results,
    done,
    status,
    rewards,
    finite,
):
    """:func:`_operator_step` for every copy i of the native vector env in a static
    world (row i of each stacked array), the copies on as many threads as there are
    cores; (ticks done, status, reward, finite) into ``done[i]``, ``status[i]``,
    ``rewards[i]``, ``finite[i]``. Each row is exactly the single environment's call."""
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
        d, s, r, f = step(  # noqa: F821 (bound by make_operator_batch)
            ticks_arguments,
            ticks[i],
            last_rows[i],
            actions[i],
            max_hand_force,
            contour,
            columns,
            constants[i],
            state[i],
            metrics[i],
            result[i],
            weights,
            terms[i],
            observations[i],
            site_columns,
            site_values[i],
            nominal_ticks[i],
            nominal_values[i],
            nominal_count[i],
            views[i],
            site_results[i],
        )
        done[i], status[i], rewards[i], finite[i] = d, s, r, f


def make_operator_batch(loop, name: str, cache: bool = True):
    """:func:`_operator_batch` compiled with the operator's step for a controller's
    ``loop`` bound (the native vector env's)."""
    step = derived_loop(loop, "_operator_step", make_operator_step)
    return parallel_kernel(bind(_operator_batch, name, step=step), cache=cache)


def operator_batch(loop):
    """The batched operator step compiled for ``loop`` (once per process)."""
    return derived_loop(loop, "_operator_batch", make_operator_batch)


class CompiledOperatorStep:
    """An environment's step as one compiled call (see the module docstring): the
    kernel for its controller and world, and its reward weights in
    :data:`OPERATOR_TERMS` order."""

    def __init__(self, env, scene: bool):
        self.scene = scene  # a pymunk scene's compiled loop, not a static force law
        self.kernel = self._kernel(env)
        self.site = MasterSiteArrays(env)  # at the master site over a channel, or empty
        self.weights = np.array([env.reward_weights[k] for k in OPERATOR_TERMS])
        self.terms = np.zeros(len(OPERATOR_TERMS))

    @classmethod
    def of(cls, env, base) -> CompiledOperatorStep | None:
        """The compiled step of ``env`` (an instance of ``base``, TeleopEnv) where its
        agent is the operator of ``base``'s own step, in a static world or a pymunk
        scene with no channel, or in a static world at the master site of one; else
        None (it steps in Python)."""
        world = env.world
        if not (
            own_step(env, base)  # at the master site over a channel too (no scene there)
            and type(env.role) is OperatorRole
            and type(env.episode_task) is EpisodeTask
            and (world.static or (hasattr(world, "compiled") and env.sim.channel is None))
            and set(OPERATOR_TERMS) <= set(env.reward_weights)
        ):
            return None
        return cls(env, scene=not world.static)

    def _kernel(self, env):
        return operator_step(env.sim.loop, self.scene)

    # a copy (pickle, deepcopy) takes its kernel again in its own process, from the
    # cache, at its first step (a pickled kernel of a bound source would compile anew)
    def __getstate__(self):
        return {**self.__dict__, "kernel": None}

    def __call__(self, env, action):
        """``env.step(action)`` in one compiled call: the same arithmetic, so the same
        bits; None, before anything is touched, where a scene ticks in Python. A step
        that ends the episode, has a value that is not finite, a full info or a window
        to draw finishes in :meth:`TeleopEnv._finish_step` with the terms the call
        wrote."""
        scene = env.world.compiled() if self.scene else None  # (state, addresses)
        if self.scene and scene is None:
            return None
        env._refuse_ended()
        a = env._check_action(action)
        sim, task, log, count = env.sim, env.episode_task, env._log, env.ticks_per_step
        if scene is None:  # Simulation.advance_into's static world
            sim.force_law[:] = env.world.force_law()
            ticks = sim._loop_arguments(sim.t, count, log)
        else:  # and its scene (Simulation._run_scene)
            history = env.world.history_rows(count)
            ticks = (*sim._loop_arguments(sim.ticks, count, log), *scene, history)
        observation = np.empty(env.observation_space.shape, np.float32)
        kernel = self.kernel = self.kernel or self._kernel(env)
        done, status, reward, finite = kernel(
            ticks,
            sim.ticks,
            sim.last_row,
            a,
            float(env.config["max_hand_force"]),
            task.vector,
            task.columns,
            task.constants,
            task.state,
            task.metric_vector,
            task.result,
            self.weights,
            self.terms,
            observation,
            *self.site.arguments(env),
        )
        if scene is not None:
            env.world.ticked(done)
        return self.finish(env, a, done, status, reward, finite, observation, self.terms)

    def finish(self, env, a, done, status, reward, finite, observation, terms):
        """The rest of a step after its compiled call (the single environment's and the
        native vector env's, :mod:`teleop_gym.envs.vector_step`): the ticks kept, and
        the ends in :meth:`TeleopEnv._finish_step` where the step needs it; returns the
        step's five values."""
        task, done = env.episode_task, int(done)
        reason, terminated, truncated = keep_ticks(env, done, int(status))
        if finishes_in_python(env, terminated, truncated, bool(finite)):
            named = dict(zip(OPERATOR_TERMS, terms.tolist(), strict=True))
            return env._finish_step(a, done, named, reason, terminated, truncated, task.result)
        reward = float(reward)
        task.add_return(reward)
        env.previous_action = a
        return observation, reward, False, False, {}


def keep_ticks(env, done: int, status: int) -> tuple[str | None, bool, bool]:
    """What a compiled step keeps of its ``done`` ticks, as the Python step does
    (``Simulation.advance_into``, ``TeleopEnv._end_step_after_task``): the simulation's
    clock and last row, the step's rows, features and count; returns its ends
    (reason, terminated, truncated)."""
    sim, log, task = env.sim, env._log, env.episode_task
    sim._finish_run(done, status)
    if done:
        sim.last_row = log[done - 1].copy()
    rows = env.step_rows = log[:done]
    env.last_features = result_features(task.result)
    env.steps += 1
    reason = task.termination(rows, env.last_features[0])
    terminated = reason is not None
    return reason, terminated, not terminated and env.steps >= env.max_steps


def finishes_in_python(env, terminated: bool, truncated: bool, finite: bool) -> bool:
    """Whether a compiled step ends in :meth:`TeleopEnv._finish_step`: the episode ends,
    a value is not finite, the info is the full one or a window draws the step."""
    return terminated or truncated or not finite or not env.lean_info or env.render_mode == "human"
