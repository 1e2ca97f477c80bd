"""The native vector environment: N copies of one id, their ticks in one compiled call.

``gym.make_vec("TeleopGym/ContourFollowing-v2", num_envs=64,
vectorization_mode="vector_entry_point", config={...})`` gives a
:class:`TeleopVectorEnv`. Each step hands every copy its action (the levers reach
the plants), then advances all N simulations in one compiled call whose copies run
on every core (:func:`teleop_gym.simulation.sim.advance_batch`; the pymunk scenes, which react
every tick, are advanced one by one), then finishes each copy's step (task, reward,
observation). For operator copies (the ContourFollowing ids) in the field worlds
the whole step is batched: hand forces, ticks, the task's step (one parallel
compiled call), rewards, observations and the stacked info over all copies at once
(a step in which a copy ends or resets goes copy by copy). The simulations' and
tasks' arrays live in stacked arrays across steps (:class:`teleop_gym.simulation.sim.Stacked`).
Every copy runs exactly the single environment's arithmetic, so
the results equal N single environments under the same seeds, bit for bit (a test
checks it). Autoreset is Gymnasium 1.x's default, next-step: the step after a copy's
episode ends resets it and returns its first observation, reward 0, and neither
terminated nor truncated. ``autoreset_mode=AutoresetMode.SAME_STEP`` resets it in the
step that ends it instead (its last observation and info in ``info["final_obs"]`` and
``info["final_info"]``), which is what stable-baselines3 expects
(:class:`teleop_gym.learning.sb3vec.VectorEnvForSB3`).
"""

from __future__ import annotations

from copy import deepcopy

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from teleop_gym.envs.base import checked_actions
from teleop_gym.envs.task import (
    M_RETURN,
    R_CONTOUR_ERROR,
    R_COORDINATION,
    R_GAIN,
    R_OBSERVATION,
    R_SPEED,
    EpisodeTask,
)
from teleop_gym.envs.vector_assist import (
    AssistBatch,
    add_step_info,
    advance_copies,
    assist_copies,
    info_head,
    keep_step,
    masked,
    step_assistants,
)
from teleop_gym.envs.vector_info import stack_infos, unstack_infos  # noqa: F401 (re-exported)
from teleop_gym.envs.vector_step import (
    CompiledBatch,
    compiled_copies,
    step_assistants_compiled,
    step_operators_compiled,
)


def _operator_copies(envs) -> bool:
    """Whether every copy is an operator on the current task with one config (what
    the batched operator step computes for all copies at once)."""
    from teleop_gym.envs.base import TeleopEnv
    from teleop_gym.envs.roles import OperatorRole

    first = envs[0]
    return all(
        type(e.role) is OperatorRole
        and type(e.episode_task) is EpisodeTask
        and type(e)._end_step is TeleopEnv._end_step
        and type(e)._observation_from is TeleopEnv._observation_from  # not a site's view
        and not e.humans
        and e.render_mode is None
        and e.config == first.config
        for e in envs
    )


class TeleopVectorEnv(VectorEnv):
    """``num_envs`` copies of ``env_id``; ``config``, ``preset`` and ``render_mode``
    as for ``gym.make``.

    :param env_id: a teleop_gym id
    :param num_envs: the number of copies
    :param autoreset_mode: Gymnasium's autoreset mode (``next_step`` by default)
    :param kwargs: each copy's ``config``, ``preset`` and ``render_mode``
    """

    def __init__(
        self,
        env_id: str,
        num_envs: int,
        autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP,
        **kwargs,
    ):
        from teleop_gym.simulation.sim import BatchState, Stacked, batchable

        try:
            self.autoreset_mode = AutoresetMode(autoreset_mode)
        except ValueError:
            raise ValueError(
                f"autoreset_mode = {autoreset_mode!r}; allowed: NextStep, SameStep"
            ) from None
        if self.autoreset_mode == AutoresetMode.DISABLED:
            raise ValueError(
                "autoreset_mode = Disabled is not supported; allowed: NextStep, SameStep"
            )

        if isinstance(num_envs, bool) or not isinstance(num_envs, int) or num_envs < 1:
            raise ValueError(f"num_envs = {num_envs!r}: expected a whole number >= 1")
        kwargs.pop("max_episode_steps", None)  # the environments end their own episodes
        spec = gym.spec(env_id)
        creator = gym.envs.registration.load_env_creator(spec.entry_point)
        kwargs = {**deepcopy(spec.kwargs), **kwargs}  # the id's preset, as gym.make gives it
        self.envs = [creator(**deepcopy(kwargs)) for _ in range(num_envs)]
        first = self.envs[0]
        self.num_envs = num_envs
        self.single_action_space = first.action_space
        self.single_observation_space = first.observation_space
        self.action_space = batch_space(first.action_space, num_envs)
        self.observation_space = batch_space(first.observation_space, num_envs)
        self.metadata = {**first.metadata, "autoreset_mode": self.autoreset_mode}
        self.render_mode = first.render_mode
        self.spec = spec
        self._autoreset = np.zeros(num_envs, dtype=bool)
        self._batched = batchable([e.sim for e in self.envs])
        self._batch_state = BatchState()  # the copies' loop state, stacked across steps
        self._task_state = Stacked(("state", "metric_vector", "result", "constants"))
        self._fast_key, self._fast = None, False
        self._assist_key, self._assist_fast = None, False
        self._assist_batch = AssistBatch()  # the assist copies' role arrays, stacked
        self._compiled_key, self._compiled = None, None
        self._compiled_batch = CompiledBatch()  # the compiled steps' stacks (vector_step)
        # whether the copies step in one compiled call where they can (vector_step);
        # False: the batched steps (the same bits)
        self.compiled_step = True

    @property
    def batched(self) -> bool:
        """Whether the simulations advance in one compiled call (static worlds)."""
        return self._batched

    def reset(self, *, seed=None, options=None):
        if seed is None or isinstance(seed, (int, np.integer)):
            seeds = [None if seed is None else int(seed) + i for i in range(self.num_envs)]
        else:
            seeds = list(seed)
            if len(seeds) != self.num_envs:
                raise ValueError(f"{len(seeds)} seeds for {self.num_envs} environments")
        observations, infos = self.reset_each(seeds, options)
        return observations, stack_infos(infos, self.num_envs)

    def _checked(self, actions) -> np.ndarray:
        """Every copy's action checked (shape, real type, finite) before any copy moves
        or resets: a step that raises changes nothing."""
        actions = checked_actions(actions, (self.num_envs, self.single_action_space.shape[0]))
        bad = np.flatnonzero(~np.isfinite(actions).all(axis=1))
        if len(bad):
            raise ValueError(
                f"actions of copies {bad.tolist()} are not finite; expected values in [-1, 1]"
            )
        return actions

    def step(self, actions):
        actions = self._checked(actions)
        compiled = self._compiled_kind() if self.compiled_step else None
        if compiled == "operator":  # one compiled call over the copies (vector_step)
            fast = step_operators_compiled(self, actions)  # None: not this step
            if fast is not None:
                return fast
        if self._operators_batched():
            fast = self._step_operators(actions)
            if fast is not None:
                return fast
        elif self._assists_batched():
            fast = None
            if compiled == "assist":
                fast = step_assistants_compiled(self, actions)  # None: not this step
            if fast is None:
                fast = step_assistants(self, actions)
            if fast is not None:
                return fast
        observations, rewards, terminated, truncated, infos = self._step_each(actions)
        return observations, rewards, terminated, truncated, stack_infos(infos, self.num_envs)

    # -- the batched operator step -------------------------------------------------------
    def _operators_batched(self) -> bool:
        """Whether a step can run batched end to end (:meth:`_step_operators`): static
        worlds in one compiled call, the operator role (the hand force is the action),
        the current task, no scripted humans, no rendering, one config."""
        key = tuple(id(e.sim) for e in self.envs)
        if self._fast_key != key:
            self._fast_key, self._fast = key, self._batched and _operator_copies(self.envs)
        return self._fast

    def _assists_batched(self) -> bool:
        """Whether a step can run batched end to end for assist copies
        (:func:`teleop_gym.envs.vector_assist.step_assistants`)."""
        key = tuple(id(e.sim) for e in self.envs)
        if self._assist_key != key:
            self._assist_key = key
            self._assist_fast = self._batched and assist_copies(self.envs)
        return self._assist_fast

    def _compiled_kind(self) -> str | None:
        """Which of the copies' steps can be one compiled call, ``"assist"`` or
        ``"operator"`` (:func:`teleop_gym.envs.vector_step.compiled_copies`), or None."""
        key = tuple(id(e.sim) for e in self.envs)
        if self._compiled_key != key:
            kind = compiled_copies(self.envs) if self._batched else None
            self._compiled_key, self._compiled = key, kind
        return self._compiled

    def _step_operators(self, actions):
        """:meth:`step` for operator copies with every copy's task, reward, observation
        and info computed over all copies at once (the same arithmetic as each copy's
        ``_end_step``, element by element: the results are those of N single
        environments, bit for bit). ``actions``: float64, checked by :meth:`step`
        (shape, type, finite). Returns None, before touching anything, where a copy
        resets in this step (:meth:`step_each` then does the step); where a copy's
        episode ends in it, each copy finishes its own step (:meth:`_finish_each`)."""
        envs, n = self.envs, self.num_envs
        first = envs[0]
        a = actions
        if self._autoreset.any() or any(e._ended is not None for e in envs):
            return None
        clipped = a.clip(-1.0, 1.0)
        was_clipped = (clipped != a).any(axis=1)
        sims = [e.sim for e in envs]
        stack = self._batch_state.bind(sims)
        hand = stack["hand"]  # OperatorRole.apply: F_H = max_hand_force * a, held
        hand[:] = 0.0
        hand[:, 0:2] = first.config["max_hand_force"] * clipped
        done, lasts, times, result, steps, failing = advance_copies(self)
        task = self._task_state.stack
        truncated = ~failing & (steps >= first.max_steps)
        weights = first.reward_weights
        effort = np.zeros(n)
        for j in range(clipped.shape[1]):  # roles.squared_norm, element by element
            effort = effort + clipped[:, j] * clipped[:, j]
        terms = {  # OperatorRole.terms's order
            "progress": result[:, R_GAIN].copy(),
            "speed": result[:, R_SPEED].copy(),
            "contour_error": result[:, R_CONTOUR_ERROR].copy(),
            "effort": -0.5 * effort,
            "alive": np.ones(n),
            "coordination": result[:, R_COORDINATION].copy(),
            "failure": np.zeros(n),
        }
        reward = np.zeros(n)
        for key, value in terms.items():
            reward = reward + weights[key] * value
        observations = np.concatenate([result[:, R_OBSERVATION:], clipped], axis=1)
        observations = observations.clip(-1.0, 1.0).astype(np.float32)
        if (
            failing.any()
            or (truncated.any() and self.autoreset_mode == AutoresetMode.SAME_STEP)
            or not (np.isfinite(observations).all() and np.isfinite(reward).all())
        ):  # a copy ends (or needs the safety net): each copy finishes its own step
            return self._finish_each(clipped, was_clipped, done)
        task["metric_vector"][:, M_RETURN] += reward
        keep_step(envs, clipped, was_clipped, done, steps, result)
        for i in np.flatnonzero(truncated):
            envs[i]._ended = "time_limit"
        info = self._stacked_info(lasts, times, terms, weights, done, truncated)
        if self.autoreset_mode == AutoresetMode.NEXT_STEP:
            self._autoreset = truncated.copy()
        return observations, reward, np.zeros(n, dtype=bool), truncated, info

    def _finish_each(self, clipped, was_clipped, done):
        """The rest of a batched step copy by copy, where a copy's episode ends in it:
        each copy's own ``_end_step`` after its task's step (which already ran for
        every copy), then the autoreset as :meth:`step_each` does it."""
        n = self.num_envs
        observations, infos = [None] * n, [{}] * n
        rewards = np.zeros(n, dtype=np.float64)
        terminated = np.zeros(n, dtype=bool)
        truncated = np.zeros(n, dtype=bool)
        for i, env in enumerate(self.envs):
            env.clipped_actions += int(was_clipped[i])
            step = env._end_step_after_task(clipped[i], int(done[i]), env.episode_task.result)
            observation, rewards[i], terminated[i], truncated[i], info = step
            ended = bool(terminated[i] or truncated[i])
            observations[i], infos[i] = self._same_step_reset(env, ended, observation, info)
        if self.autoreset_mode == AutoresetMode.NEXT_STEP:
            self._autoreset = terminated | truncated
        return np.stack(observations), rewards, terminated, truncated, stack_infos(infos, n)

    def _stacked_info(self, lasts, times, terms, weights, done, truncated) -> dict:
        """The vector info :func:`stack_infos` builds from the copies' ``_info`` dicts,
        from the stacked arrays (every key in every copy: masks all true)."""
        n = self.num_envs
        if self.envs[0].lean_info:  # what the copies' own lean infos stack to
            cut = [{"termination_reason": "time_limit"} if t else {} for t in truncated]
            return stack_infos([e._lean_info(c) for e, c in zip(self.envs, cut, strict=True)], n)
        info = info_head(self, lasts, times)
        add_step_info(info, terms, weights, done)
        if truncated.any():
            reasons = np.full(n, fill_value=None, dtype=object)
            reasons[truncated] = "time_limit"
            info["termination_reason"] = reasons
            out = masked(info, n)
            out["_termination_reason"] = truncated.copy()
            return out
        return masked(info, n)

    def reset_each(self, seeds, options=None) -> tuple[np.ndarray, list[dict]]:
        """:meth:`reset` with one seed (or None) per environment; the infos as a list."""
        observations, infos = [], []
        for env, s in zip(self.envs, seeds, strict=True):
            observation, info = env.reset(seed=s, options=options)
            observations.append(observation)
            infos.append(info)
        self._autoreset[:] = False
        if options:  # a config in the options may have changed a controller or a world
            from teleop_gym.simulation.sim import batchable

            self._batched = batchable([e.sim for e in self.envs])
            self._fast_key = None  # and whether the operator step can be batched
            self._assist_key = None
            self._compiled_key = None
        return np.stack(observations), infos

    def step_each(self, actions):
        """:meth:`step` with the infos as a list of each environment's dict."""
        return self._step_each(self._checked(actions))

    def _step_each(self, actions):
        """:meth:`step_each` for actions that :meth:`_checked` passed."""
        from teleop_gym.simulation.sim import advance_batch

        n = self.num_envs
        observations = [None] * n
        rewards = np.zeros(n, dtype=np.float64)
        terminated = np.zeros(n, dtype=bool)
        truncated = np.zeros(n, dtype=bool)
        infos: list[dict] = [{}] * n
        stepping, checked = [], {}
        for i, env in enumerate(self.envs):
            if self._autoreset[i]:  # next-step autoreset: this step starts a new episode
                observations[i], infos[i] = env.reset()
            else:
                checked[i] = env._begin_step(actions[i])
                stepping.append(i)
        if stepping:
            envs = [self.envs[i] for i in stepping]
            if self._batched:  # every copy's stacks, the ones resetting this step idle
                active = [False] * n
                for i in stepping:
                    active[i] = True
                done_all = advance_batch(
                    [e.sim for e in self.envs],
                    self.envs[0].ticks_per_step,
                    [e._log for e in self.envs],
                    self._batch_state,
                    active,
                )
                done = [done_all[i] for i in stepping]
            else:
                done = [e.sim.advance(e.ticks_per_step, e._log) for e in envs]
            for i, env, ticks in zip(stepping, envs, done, strict=True):
                observation, reward, term, trunc, info = env._end_step(checked[i], ticks)
                rewards[i], terminated[i], truncated[i] = reward, term, trunc
                observations[i], infos[i] = self._same_step_reset(
                    env, term or trunc, observation, info
                )
        if self.autoreset_mode == AutoresetMode.NEXT_STEP:
            self._autoreset = terminated | truncated
        return np.stack(observations), rewards, terminated, truncated, infos

    def _same_step_reset(self, env, ended: bool, observation, info):
        """A copy whose episode ended, under same-step autoreset: reset now, its last
        observation and info in ``final_obs`` and ``final_info``."""
        if ended and self.autoreset_mode == AutoresetMode.SAME_STEP:
            final = {"final_obs": observation, "final_info": info}
            observation, info = env.reset()
            info = {**final, **info}
        return observation, info

    def render(self):
        return tuple(env.render() for env in self.envs)

    def close_extras(self, **kwargs):
        for env in self.envs:
            env.close()
