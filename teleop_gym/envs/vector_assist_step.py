"""The native vector env's assist step in one compiled call (docs/architecture.md).

Where every copy of :class:`teleop_gym.envs.vector.TeleopVectorEnv` would take the
single environment's compiled assistant step (:class:`~teleop_gym.envs.assist_step.AssistStep`:
a scripted human with no pilot and no moving target shown, a static world, no channel)
and the info is the lean one, a step is one parallel kernel over the copies,
:func:`teleop_gym.envs.assist_step._assist_batch`, on the copies' arrays stacked across
steps (the simulations', the tasks', the roles', the humans' and their logs; each
object's array is a view of its row, :class:`teleop_gym.simulation.sim.Stacked`). Each
row of the kernel is the single environment's call; each copy then finishes its step
as the single environment does (:meth:`AssistStep.finish`). So the copies equal N
single environments under the same seeds, bit for bit (tests/test_vector.py).

Why: the batched step of :mod:`teleop_gym.envs.vector_assist` ran each copy's human,
intent and bookkeeping in Python between three compiled calls; at N = 16 that Python
was more than half of a step (docs/reports/).

A step in which a copy resets, a copy's simulation has stopped, a pilot or a moving
target is there, or the full info is asked for takes that batched step instead (the
same bits).
"""

from __future__ import annotations

import numpy as np
from gymnasium.vector import AutoresetMode

from teleop_gym.core.rng import generator_pointers
from teleop_gym.envs.assist_step import (
    O_CHANGE_SQUARE,
    O_EVENTS,
    O_HAND_FORCE,
    O_HAND_HELD,
    O_OBSERVED_HAND,
    OBS_HAND,
    OBS_LEVERS,
    OUTPUTS_SIZE,
    AssistStep,
    assist_batch,
)
from teleop_gym.envs.site_step import V_DELAY_ENTRY
from teleop_gym.envs.task import (
    FORCE_SCALE,
    M_RETURN,
    R_CONTACT,
    R_DISTANCE,
    R_PHASE,
    R_TANGENT,
)
from teleop_gym.envs.vector_info import stack_infos
from teleop_gym.operators.human import HumanOperator, event_text
from teleop_gym.simulation.sim import STATUS_OK, Stacked

# the humans' arrays the kernel reads and writes (HumanOperator._step's), stacked
HUMAN_ARRAYS = ("state", "_options", "_pointers", "_view", "_events")
VIEW_WIDTH = 8  # a perceived view: xm, xm', xs, xs' (HumanOperator._ring's rows)


def compiled_copies(envs) -> bool:
    """Whether every copy takes the single environment's compiled assistant step with
    the lean info (what :func:`step_compiled` does for all at once); the copies have one
    config (:func:`teleop_gym.envs.vector_assist.assist_copies`)."""
    first = envs[0]
    return first.lean_info and all(
        e._compiled and isinstance(e._compiled_form, AssistStep) for e in envs
    )


class Rings:
    """The humans' rings of perceived views (their lengths differ with the perception
    delay) in one padded array, each human's ring a view of its row's first entries."""

    def __init__(self):
        self.views: list = []

    def __getstate__(self):  # the views are a copy's own after a pickle
        return {}

    def __setstate__(self, state):
        self.__init__()

    def bind(self, humans, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """The padded array and each ring's length (rebuilt where a human made a new
        ring: a reset, or a new period)."""
        rings = [h._ring(dt) for h in humans]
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


class CompiledAssistBatch:
    """What the vector env keeps across its compiled assist steps: the humans', the
    logs' and the roles' stacks, and the kernel's work arrays."""

    def __init__(self):
        self.humans = Stacked(HUMAN_ARRAYS)
        self.logs = Stacked(("_log",))
        self.progress = Stacked(("_nominal_ticks", "_nominals", "_nominal_count"))  # sites'

        self.rings = Rings()
        self.work: dict = {}

    def __getstate__(self):  # the stacks are views: a copy builds its own
        return {}

    def __setstate__(self, state):
        self.__init__()

    def arrays(self, n: int, form: AssistStep) -> dict:
        """The kernel's work arrays for ``n`` copies (made once)."""
        work = self.work
        if work.get("n") != n:
            work.clear()
            work.update(
                n=n,
                levers=np.empty((n, 4)),
                change=np.empty((n, 4)),
                field=np.empty((n, 2)),
                hand_vectors=np.zeros((n, len(form.hand_vector))),
                terms=np.zeros((n, len(form.terms))),
                outputs=np.zeros((n, OUTPUTS_SIZE)),
                done=np.zeros(n, dtype=np.int64),
                status=np.zeros(n, dtype=np.int64),
                rewards=np.zeros(n),
                finite=np.zeros(n, dtype=np.bool_),
                views=np.empty((n, len(form.site.view))),
                site_results=np.zeros((n, len(form.site.result))),
            )
        return work


def step_compiled(venv, actions: np.ndarray):
    """:meth:`TeleopVectorEnv.step` for copies that :func:`compiled_copies` passed, in
    one compiled call; ``actions`` float64, checked (shape, type, finite). Returns
    None, before touching anything, where a copy resets in this step, has ended or
    stopped, or has a human the kernel does not step."""
    envs, n = venv.envs, venv.num_envs
    sims = [e.sim for e in envs]
    humans = [s.operator for s in sims]
    if (
        venv._autoreset.any()
        or any(e._ended is not None for e in envs)
        or any(s.status != STATUS_OK for s in sims)
        or any(type(h) is not HumanOperator or h._shown for h in humans)
    ):
        return None
    first = envs[0]
    form = first._compiled_form
    batch = venv._compiled_assist
    clipped = actions.clip(-1.0, 1.0)
    was_clipped = (clipped != actions).any(axis=1)
    for env, sim, human in zip(envs, sims, humans, strict=True):
        if human._pointers is None:  # as HumanOperator._step takes them
            human._pointers = generator_pointers(human.rng)
        sim.force_law[:] = env.world.force_law()
    human_dt = first.sim.operator_period
    stack = venv._batch_state.bind(sims)
    task = venv._task_state.bind([e.episode_task for e in envs])
    roles = venv._assist_batch.roles.bind([e.role for e in envs])
    people = batch.humans.bind(humans)
    memory, sizes = batch.rings.bind(humans, human_dt)
    logs = batch.logs.bind(envs)["_log"]
    work = batch.arrays(n, form)
    observations = np.empty((n, *first.observation_space.shape), np.float32)
    clocks = np.array([s.t for s in sims])
    ticks = np.array([s.ticks for s in sims], dtype=np.int64)
    kernel = assist_batch(first.sim.loop)
    kernel(
        stack["params"],
        stack["cstate"],
        first.sim._arm_vectors[0],
        first.sim._arm_vectors[1],
        stack["y"],
        clocks,
        first.sim.dt,
        first.sim.substeps,
        stack["hand"],
        stack["force_law"],
        first.sim.force_scaling,
        first.sim.singularity_margin,
        first.sim.max_joint_speed,
        stack["passivity"],
        first.ticks_per_step,
        logs,
        stack["_meas"],
        stack["_out"],
        ticks,
        np.stack([s.last_row for s in sims]),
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


def _finish_together(venv, clipped, was_clipped, observations, work, logs):
    """:meth:`AssistStep.finish` for every copy at once, element by element, where no
    copy's episode ends and every value is finite (the common step); else None, before
    anything is changed (each copy then finishes its own step, :func:`_finish`)."""
    envs, n = venv.envs, venv.num_envs
    first = envs[0]
    form = first._compiled_form
    done, status, outputs, terms = work["done"], work["status"], work["outputs"], work["terms"]
    task = venv._task_state.stack
    result = task["result"]
    steps = np.array([e.steps for e in envs]) + 1
    limits = first.config["termination"]
    distance, contact = result[:, R_DISTANCE], result[:, R_CONTACT]
    # the observed hand's tanh: numpy's over all rows is its tanh of each row (its loop
    # takes each element alike; tests/test_vector.py compares the bits)
    hand = np.tanh(outputs[:, O_OBSERVED_HAND : O_OBSERVED_HAND + 2] / FORCE_SCALE)
    if (  # an end (EpisodeTask.termination, the time limit) or a value not finite
        (status != STATUS_OK).any()
        or (steps >= first.max_steps).any()
        or not (np.isfinite(contact) & np.isfinite(distance)).all()
        or (contact > limits["max_contact_force"]).any()
        or (np.abs(distance) > limits["max_contour_error"]).any()
        or not work["finite"].all()
        or np.isnan(hand).any()
    ):
        return None
    lasts = logs[np.arange(n), done - 1]  # every copy ticked: its new last row
    rewards = work["rewards"].copy()
    goals = None
    if form.goal:  # GoalRole's part, copy by copy (it reads the human's stations)
        goals = [form.goal_part(e, lasts[i], terms[i]) for i, e in enumerate(envs)]
        entries = np.array([g[2] for g in goals])
        rewards[:] = [g[1] for g in goals]
        if not (np.isfinite(rewards).all() and not np.isnan(entries).any()):
            return None
        observations[:, OBS_LEVERS + 4 :] = entries  # in [-1, 1]: the kernel clipped the rest
    observations[:, OBS_HAND:OBS_LEVERS] = hand
    # what keep_ticks and finish keep of each copy's step (numpy's rows and values taken
    # as Python's once: an element read from numpy costs more than the rest of the loop)
    events = outputs[:, O_EVENTS].tolist()
    change = outputs[:, O_CHANGE_SQUARE].tolist()
    held = (outputs[:, O_HAND_HELD] != 0.0).tolist()
    hands = list(outputs[:, O_HAND_FORCE : O_HAND_FORCE + 2].copy())
    distances, phases = result[:, R_DISTANCE].tolist(), result[:, R_PHASE].tolist()
    tangents = list(result[:, R_TANGENT : R_TANGENT + 2].copy())  # result_features's
    rows = zip(
        done.tolist(), steps.tolist(), was_clipped.tolist(), list(lasts), list(clipped), strict=True
    )
    for i, (env, (count, step, was, last, action)) in enumerate(zip(envs, rows, strict=True)):
        sim, role = env.sim, env.role
        if events[i]:
            human = sim.operator
            for when, kind, station in human._events[: int(events[i])]:
                human.events.append((float(when), event_text(int(kind), int(station))))
        role._change_square = change[i]
        role.hand_force = hands[i] if held[i] else None
        sim._finish_run(count, STATUS_OK)
        sim.last_row = last
        env.step_rows = env._log[:count]
        env.last_features = (distances[i], tangents[i], phases[i])
        env.steps = step
        env.clipped_actions += int(was)
        env.previous_action = action
        if goals is not None:
            role.previous_xs = goals[i][3].copy()
    task["metric_vector"][:, M_RETURN] += rewards  # EpisodeTask.add_return
    falses = np.zeros(n, dtype=bool)
    return observations, rewards, falses, falses.copy(), stack_infos([{}] * n, n)


def _finish(venv, clipped, was_clipped, observations, work):
    """Each copy's step finished as the single environment finishes it
    (:meth:`AssistStep.finish`), then the autoreset as :meth:`TeleopVectorEnv.step_each`
    does it."""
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
        observation, reward, term, trunc, info = env._compiled_form.finish(
            env,
            clipped[i],
            done[i],
            status[i],
            rewards[i],
            finite[i],
            observations[i],
            outputs[i],
            terms[i],
        )
        out_rewards[i], terminated[i], truncated[i] = reward, term, trunc
        out_observations[i], infos[i] = venv._same_step_reset(env, term or trunc, observation, info)
    if venv.autoreset_mode == AutoresetMode.NEXT_STEP:
        venv._autoreset = terminated | truncated
    return np.stack(out_observations), out_rewards, terminated, truncated, stack_infos(infos, n)
