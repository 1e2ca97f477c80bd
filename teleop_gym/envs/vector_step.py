"""The native vector env's step in one compiled call (docs/architecture.md).

Where every copy of :class:`teleop_gym.envs.vector.TeleopVectorEnv` would take the
single environment's compiled step and the info is the lean one, a step is one
parallel kernel over the copies, on their arrays stacked across steps (each object's
array a view of its row, :class:`teleop_gym.simulation.sim.Stacked`):

- **assist copies** (:class:`~teleop_gym.envs.assist_step.AssistStep`: a scripted
  human with no pilot and no moving target shown, a static world) take
  :func:`teleop_gym.envs.assist_step._assist_batch` on the simulations', tasks',
  roles', humans' and logs' arrays (:func:`step_assistants_compiled`);
- **operator copies** in a static world
  (:class:`~teleop_gym.envs.operator_step.CompiledOperatorStep`) take
  :func:`teleop_gym.envs.operator_step._operator_batch` (:func:`step_operators_compiled`).

Either at the master site over a channel too (the delay ids,
:mod:`teleop_gym.envs.site_step`). Each row of a kernel is the single environment's
call; the copies are then finished together, element by element, where no copy's
episode ends and every value is finite, else each as the single environment finishes
it (the forms' ``finish``). So the copies equal N single environments under the same
seeds, bit for bit (tests/test_vector.py).

Why: the batched steps of :mod:`teleop_gym.envs.vector_assist` and
:meth:`TeleopVectorEnv._step_operators` ran each copy's human, intent and bookkeeping
in Python between their compiled calls; at N = 16 that Python was more than half of
an assist step (docs/reports/2026-12-24-vector-compiled.md).

A step in which a copy resets, a copy's simulation has stopped, a pilot or a moving
target is there, or the full info is asked for takes those batched steps instead (the
same bits); ``TeleopVectorEnv.compiled_step = False`` takes them always.
"""

from __future__ import annotations

from operator import attrgetter, is_

import numpy as np
from gymnasium.vector import AutoresetMode

from teleop_gym.core.rng import generator_pointers
from teleop_gym.envs.assist_step import (
    O_CHANGE_SQUARE,
    O_EVENTS,
    O_HAND_FORCE,
    O_HAND_HELD,
    O_SCALED_HAND,
    OBS_HAND,
    OBS_LEVERS,
    OUTPUTS_SIZE,
    AssistStep,
    assist_batch,
)
from teleop_gym.envs.operator_step import CompiledOperatorStep, operator_batch
from teleop_gym.envs.site_step import V_DELAY_ENTRY
from teleop_gym.envs.task import M_RETURN
from teleop_gym.envs.vector_assist import failing_copies, keep_step
from teleop_gym.envs.vector_info import stack_infos
from teleop_gym.operators.human import HumanOperator, event_text
from teleop_gym.simulation.sim import STATUS_OK, Stacked

# the humans' arrays the kernel reads and writes (HumanOperator._step's), stacked
HUMAN_ARRAYS = ("state", "_options", "_pointers", "_view", "_events")
VIEW_WIDTH = 8  # a perceived view: xm, xm', xs, xs' (HumanOperator._ring's rows)


def compiled_copies(envs) -> str | None:
    """Which compiled step every copy takes with the lean info, the same for all:
    ``"assist"`` (:func:`step_assistants_compiled`), ``"operator"`` in a static world
    (:func:`step_operators_compiled`), or None; the copies have one config and no
    window."""
    first = envs[0]
    if not first.lean_info or first.render_mode is not None:
        return None
    if not all(e._compiled and e.config == first.config for e in envs):
        return None
    forms = {type(e._compiled_form) for e in envs}
    if forms == {AssistStep}:
        return "assist"
    if forms == {CompiledOperatorStep} and not first._compiled_form.scene:
        return "operator"
    return None


class Rings:
    """The humans' rings of perceived views (their lengths differ with the perception
    delay) in one padded array, each human's ring a view of its row's first entries."""

    def __init__(self):
        self.views: list = []
        self.dt = None

    def __getstate__(self):  # the views are a copy's own after a pickle
        return {}

    def __setstate__(self, state):
        self.__init__()

    def bind(self, humans, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """The padded array and each ring's length (rebuilt where a human made a new
        ring: a reset, or a new period)."""
        if (  # the common call: every human's ring still its view, the same period
            dt == self.dt
            and len(humans) == len(self.views)
            and all(map(is_, map(attrgetter("_memory"), humans), self.views))
        ):
            return self.memory, self.sizes
        rings = [h._ring(dt) for h in humans]
        self.dt = dt
        if len(rings) != len(self.views) or any(
            r is not v for r, v in zip(rings, self.views, strict=True)
        ):
            sizes = np.array([r.shape[0] for r in rings], dtype=np.int64)
            memory = np.zeros((len(rings), int(sizes.max()), VIEW_WIDTH))
            self.views = []
            for i, (human, ring) in enumerate(zip(humans, rings, strict=True)):
                memory[i, : ring.shape[0]] = ring
                human._memory = memory[i, : ring.shape[0]]
                self.views.append(human._memory)
            self.memory, self.sizes = memory, sizes
        return self.memory, self.sizes


class CompiledBatch:
    """What the vector env keeps across its compiled steps: the humans', the logs' and
    the master sites' stacks, the last rows, and the kernels' work arrays."""

    def __init__(self):
        self.humans = Stacked(HUMAN_ARRAYS)
        self.logs = Stacked(("_log",))
        self.progress = Stacked(("_nominal_ticks", "_nominals", "_nominal_count"))  # sites'
        self.goals = Stacked(("previous_xs",))  # the goal roles' (GoalRole)
        self.rings = Rings()
        self.work: dict = {}
        self.lasts, self.last_views = None, []

    def __getstate__(self):  # the stacks are views: a copy builds its own
        return {}

    def __setstate__(self, state):
        self.__init__()

    def last_rows(self, sims) -> np.ndarray:
        """The simulations' last rows stacked: the array the last compiled step left
        them views of, where none was rebound since (a reset, a step in Python)."""
        rows = [s.last_row for s in sims]
        if len(rows) == len(self.last_views) and all(map(is_, rows, self.last_views)):
            return self.lasts
        return np.stack(rows)

    def keep_last_rows(self, lasts: np.ndarray) -> list:
        """``lasts`` as the simulations' last rows from now on (their views)."""
        self.lasts, self.last_views = lasts, list(lasts)
        return self.last_views

    def arrays(self, n: int, form) -> dict:
        """The kernel's work arrays for ``n`` copies of ``form`` (made once)."""
        work = self.work
        if work.get("n") != n or work.get("form") is not type(form):
            work.clear()
            work.update(
                n=n,
                form=type(form),
                levers=np.empty((n, 4)),
                change=np.empty((n, 4)),
                field=np.empty((n, 2)),
                hand_vectors=np.zeros((n, len(getattr(form, "hand_vector", ())))),
                terms=np.zeros((n, len(form.terms))),
                outputs=np.zeros((n, OUTPUTS_SIZE)),
                done=np.zeros(n, dtype=np.int64),
                status=np.zeros(n, dtype=np.int64),
                rewards=np.zeros(n),
                finite=np.zeros(n, dtype=np.bool_),
                views=np.empty((n, len(form.site.view))),
                site_results=np.zeros((n, len(form.site.result))),
                goal_values=np.zeros((n, len(getattr(form, "goal_values", ())))),
                no_previous_xs=np.zeros((n, 2)),
            )
        return work


def step_assistants_compiled(venv, actions: np.ndarray):
    """:meth:`TeleopVectorEnv.step` for assist copies (:func:`compiled_copies`) in one
    compiled call; ``actions`` float64, checked (shape, type, finite). Returns None,
    before touching anything, where a copy resets in this step, has ended or stopped,
    or has a human the kernel does not step."""
    envs = venv.envs
    if venv._autoreset.any():
        return None
    sims, humans = [], []
    for env in envs:
        sim = env.sim
        human = sim.operator
        if (
            env._ended is not None
            or sim.status != STATUS_OK
            or type(human) is not HumanOperator
            or human._shown
        ):
            return None
        sims.append(sim)
        humans.append(human)
    for human in humans:
        if human._pointers is None:  # as HumanOperator._step takes them
            human._pointers = generator_pointers(human.rng)
    first, form, batch, clipped, was_clipped, stack, task, logs, work, observations = _prepare(
        venv, actions, sims
    )
    human_dt = first.sim.operator_period
    roles = venv._assist_batch.roles.bind([e.role for e in envs])
    people = batch.humans.bind(humans)
    memory, sizes = batch.rings.bind(humans, human_dt)
    kernel = assist_batch(first.sim.loop)
    kernel(
        *_loop_stacks(first, stack, sims, logs),
        np.array([s.ticks for s in sims], dtype=np.int64),
        batch.last_rows(sims),
        clipped,
        form.constants,
        form.columns,
        roles["levers"],
        work["levers"],
        work["change"],
        roles["field"],
        work["field"],
        people["state"],
        people["_options"],
        people["_pointers"],
        human_dt,
        people["_view"],
        memory,
        sizes,
        people["_events"],
        work["hand_vectors"],
        first.episode_task.vector,
        first.episode_task.columns,
        task["constants"],
        task["state"],
        task["metric_vector"],
        task["result"],
        form.weights,
        work["terms"],
        observations,
        work["outputs"],
        form.site.columns,
        *_site_arrays(batch, envs, form, work),
        *_goal_arrays(batch, envs, form, work),
        work["done"],
        work["status"],
        work["rewards"],
        work["finite"],
    )
    roles["levers"][:] = work["levers"]  # the role's arrays as the single step leaves them
    roles["change"][:] = work["change"]
    roles["field"][:] = work["field"]
    together = _finish_together(venv, clipped, was_clipped, observations, work, logs)
    if together is not None:
        return together
    return _finish(venv, clipped, was_clipped, observations, work)


def step_operators_compiled(venv, actions: np.ndarray):
    """:meth:`TeleopVectorEnv.step` for operator copies in a static world
    (:func:`compiled_copies`) in one compiled call; ``actions`` float64, checked.
    Returns None, before touching anything, where a copy resets in this step, has
    ended or stopped."""
    envs = venv.envs
    if venv._autoreset.any() or any(
        e._ended is not None or e.sim.status != STATUS_OK for e in envs
    ):
        return None
    sims = [e.sim for e in envs]
    first, form, batch, clipped, was_clipped, stack, task, logs, work, observations = _prepare(
        venv, actions, sims
    )
    kernel = operator_batch(first.sim.loop)
    kernel(
        *_loop_stacks(first, stack, sims, logs),
        np.array([s.ticks for s in sims], dtype=np.int64),
        batch.last_rows(sims),
        clipped,
        float(first.config["max_hand_force"]),
        first.episode_task.vector,
        first.episode_task.columns,
        task["constants"],
        task["state"],
        task["metric_vector"],
        task["result"],
        form.weights,
        work["terms"],
        observations,
        form.site.columns,
        *_site_arrays(batch, envs, form, work),
        work["done"],
        work["status"],
        work["rewards"],
        work["finite"],
    )
    together = _finish_together(venv, clipped, was_clipped, observations, work, logs)
    if together is not None:
        return together
    return _finish(venv, clipped, was_clipped, observations, work)


def _prepare(venv, actions, sims) -> tuple:
    """What both compiled steps begin with: the first copy, its form, the batch, the
    clipped actions (and which were), the simulations', tasks' and logs' stacks (each
    simulation's force law written as it ticks), the work arrays, the observations'."""
    envs, n = venv.envs, venv.num_envs
    first = envs[0]
    form, batch = first._compiled_form, venv._compiled_batch
    clipped = actions.clip(-1.0, 1.0)
    was_clipped = (clipped != actions).any(axis=1)
    stack = venv._batch_state.bind(sims)
    stack["force_law"][:] = [e.world.force_law() for e in envs]
    task = venv._task_state.bind([e.episode_task for e in envs])
    logs = batch.logs.bind(envs)["_log"]
    work = batch.arrays(n, form)
    observations = np.empty((n, *first.observation_space.shape), np.float32)
    return first, form, batch, clipped, was_clipped, stack, task, logs, work, observations


def _loop_stacks(first, stack, sims, logs) -> tuple:
    """The loop's arguments over the copies (:meth:`Simulation._loop_arguments`, each
    array stacked; the clocks at each copy's time)."""
    sim = first.sim
    return (
        stack["params"],
        stack["cstate"],
        sim._arm_vectors[0],
        sim._arm_vectors[1],
        stack["y"],
        np.array([s.t for s in sims]),
        sim.dt,
        sim.substeps,
        stack["hand"],
        stack["force_law"],
        sim.force_scaling,
        sim.singularity_margin,
        sim.max_joint_speed,
        stack["passivity"],
        first.ticks_per_step,
        logs,
        stack["_meas"],
        stack["_out"],
    )


def _site_arrays(batch, envs, form, work) -> tuple:
    """The master sites' arrays of every copy (:class:`AssistStep`'s ``site_values``,
    the progress stores stacked, the work arrays); empty stores without a channel."""
    n = len(envs)
    if form.site.remote:
        progress = batch.progress.bind(envs)
        values = np.empty((n, len(form.site.values)))
        values[:] = form.site.values
        values[:, V_DELAY_ENTRY] = [e.delay_entry() for e in envs]
        stores = (progress["_nominal_ticks"], progress["_nominals"], progress["_nominal_count"])
    else:
        values = np.zeros((n, len(form.site.values)))
        stores = (np.zeros((n, 1), np.int64), np.zeros((n, 1)), np.zeros((n, 1), np.int64))
    return values, *stores, work["views"], work["site_results"]


def _goal_arrays(batch, envs, form, work) -> tuple:
    """The goal roles' arrays of every copy (:class:`AssistStep`'s ``goal_weights``, the
    values of the step, the roles' ``previous_xs`` stacked); empty weights without one."""
    values = work["goal_values"]
    if not form.goal:
        return form.goal_weights, values, work["no_previous_xs"]
    for env, row in zip(envs, values, strict=True):
        form.fill_goal_values(env, row)
    previous = batch.goals.bind([e.role for e in envs])["previous_xs"]
    return form.goal_weights, values, previous


def _finish_together(venv, clipped, was_clipped, observations, work, logs):
    """The forms' ``finish`` for every copy at once, element by element, where no
    copy's episode ends and every value is finite (the common step); else None, before
    anything is changed (each copy then finishes its own step, :func:`_finish`)."""
    envs, n = venv.envs, venv.num_envs
    first = envs[0]
    form = first._compiled_form
    assist = type(form) is AssistStep  # the role's hand and levers, the human's events
    done, status, outputs = work["done"], work["status"], work["outputs"]
    task = venv._task_state.stack
    result = task["result"]
    steps = [e.steps + 1 for e in envs]
    # no end (EpisodeTask.termination) and every value finite
    going = ~failing_copies(status, result, first.config["termination"]) & work["finite"]
    if assist:  # the observed hand's tanh: numpy's over all rows is its tanh of each row
        # (its loop takes each element alike; tests/test_vector.py compares the bits); the
        # kernel wrote hand / FORCE_SCALE, and its finite is false where that is NaN
        hand = np.tanh(outputs[:, O_SCALED_HAND : O_SCALED_HAND + 2])
    if max(steps) >= first.max_steps or not going.all():  # or a time limit
        return None
    lasts = logs[np.arange(n), done - 1]  # every copy ticked: its new last row
    rewards = work["rewards"].copy()
    if assist:
        observations[:, OBS_HAND:OBS_LEVERS] = hand
        _keep_assistants(envs, outputs)
    # what keep_ticks and finish keep of each copy's step: the simulation's clock and
    # last row (Simulation._finish_run), then the env's (keep_step)
    last_views = venv._compiled_batch.keep_last_rows(lasts)
    for env, count, last in zip(envs, done.tolist(), last_views, strict=True):
        sim = env.sim
        ticks = sim.ticks + count
        sim.ticks, sim.t, sim.status = ticks, ticks * sim.dt, STATUS_OK
        sim.last_row = last
    keep_step(envs, clipped, was_clipped, done, steps, result)
    task["metric_vector"][:, M_RETURN] += rewards  # EpisodeTask.add_return
    falses = np.zeros(n, dtype=bool)
    return observations, rewards, falses, falses.copy(), {}  # the lean infos stack to {}


def _keep_assistants(envs, outputs) -> None:
    """What AssistStep.finish keeps of each assist copy's step: the human's events,
    the role's lever change and its held hand."""
    events = outputs[:, O_EVENTS].tolist()
    change = outputs[:, O_CHANGE_SQUARE].tolist()
    held = (outputs[:, O_HAND_HELD] != 0.0).tolist()
    hands = list(outputs[:, O_HAND_FORCE : O_HAND_FORCE + 2].copy())
    for i, env in enumerate(envs):
        if events[i]:
            human = env.sim.operator
            for when, kind, station in human._events[: int(events[i])]:
                human.events.append((float(when), event_text(int(kind), int(station))))
        role = env.role
        role._change_square = change[i]
        role.hand_force = hands[i] if held[i] else None


def _finish(venv, clipped, was_clipped, observations, work):
    """Each copy's step finished as the single environment finishes it (its form's
    ``finish``), then the autoreset as :meth:`TeleopVectorEnv.step_each` does it."""
    n = venv.num_envs
    done, status, rewards, finite = work["done"], work["status"], work["rewards"], work["finite"]
    outputs, terms = work["outputs"], work["terms"]
    out_observations = [None] * n
    out_rewards = np.zeros(n)
    terminated = np.zeros(n, dtype=bool)
    truncated = np.zeros(n, dtype=bool)
    infos: list[dict] = [{}] * n
    for i, env in enumerate(venv.envs):
        env.clipped_actions += int(was_clipped[i])
        form = env._compiled_form
        head = (env, clipped[i], done[i], status[i], rewards[i], finite[i], observations[i])
        if type(form) is AssistStep:
            observation, reward, term, trunc, info = form.finish(*head, outputs[i], terms[i])
        else:
            observation, reward, term, trunc, info = form.finish(*head, terms[i])
        out_rewards[i], terminated[i], truncated[i] = reward, term, trunc
        out_observations[i], infos[i] = venv._same_step_reset(env, term or trunc, observation, info)
    if venv.autoreset_mode == AutoresetMode.NEXT_STEP:
        venv._autoreset = terminated | truncated
    return np.stack(out_observations), out_rewards, terminated, truncated, stack_infos(infos, n)
