"""The native vector environment: N copies of one id, their ticks in one compiled call.

``gym.make_vec("TeleopGym/ContourFollowing-v2", num_envs=64,
vectorization_mode="vector_entry_point", config={...})`` gives a
:class:`TeleopVectorEnv`. Each step hands every copy its action (the levers reach
the plants), then advances all N simulations in one compiled call whose copies run
on every core (:func:`teleop_gym.sim.advance_batch`; the pymunk scenes, which react
every tick, are advanced one by one), then finishes each copy's step (task, reward,
observation). Every copy runs exactly the single environment's arithmetic, so
the results equal N single environments under the same seeds, bit for bit (a test
checks it). Autoreset is Gymnasium 1.x's default, next-step: the step after a copy's
episode ends resets it and returns its first observation, reward 0, and neither
terminated nor truncated. ``autoreset_mode=AutoresetMode.SAME_STEP`` resets it in the
step that ends it instead (its last observation and info in ``info["final_obs"]`` and
``info["final_info"]``), which is what stable-baselines3 expects
(:class:`teleop_gym.sb3vec.VectorEnvForSB3`).
"""

from __future__ import annotations

from copy import deepcopy

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space


def stack_infos(infos: list[dict], n: int) -> dict:
    """The vector info of ``n`` environments' infos, as Gymnasium's
    ``VectorEnv._add_info`` builds it one environment at a time (every key paired with
    its ``_key`` mask; an array's type from the first environment that has the key),
    built once per key instead of once per key and environment."""
    keys = infos[0].keys() if infos else ()
    if len(infos) == n and all(info.keys() == keys for info in infos):
        return _stack_alike(infos, n)
    out: dict = {}
    for key in dict.fromkeys(k for info in infos for k in info):
        have = [i for i, info in enumerate(infos) if key in info]
        first = infos[have[0]][key]
        if isinstance(first, dict) and key != "final_obs":
            array = stack_infos([info.get(key, {}) for info in infos], n)
        else:
            if key != "final_obs" and (
                type(first) in (int, float, bool) or issubclass(type(first), np.number)
            ):
                array = np.zeros(n, dtype=type(first))
            elif key != "final_obs" and isinstance(first, np.ndarray):
                array = np.zeros((n, *first.shape), dtype=first.dtype)
            else:
                array = np.full(n, fill_value=None, dtype=object)
            for i in have:
                array[i] = infos[i][key]
        mask = np.zeros(n, dtype=np.bool_)
        mask[have] = True
        out[key], out[f"_{key}"] = array, mask
    return out


def _stack_alike(infos: list[dict], n: int) -> dict:
    """:func:`stack_infos` where every environment's info has the same keys (a step
    where no copy's episode ended): one list per key, every mask all true."""
    out: dict = {}
    every = np.ones(n, dtype=np.bool_)
    for key, first in infos[0].items():
        values = [info[key] for info in infos]
        if isinstance(first, dict) and key != "final_obs":
            array = stack_infos(values, n)
        elif key != "final_obs" and (
            type(first) in (int, float, bool) or issubclass(type(first), np.number)
        ):
            array = np.array(values, dtype=type(first))
        elif key != "final_obs" and isinstance(first, np.ndarray):
            array = np.zeros((n, *first.shape), dtype=first.dtype)
            for i, value in enumerate(values):
                array[i] = value
        else:
            array = np.full(n, fill_value=None, dtype=object)
            for i, value in enumerate(values):
                array[i] = value
        out[key], out[f"_{key}"] = array, every.copy()
    return out


class TeleopVectorEnv(VectorEnv):
    """``num_envs`` copies of ``env_id``; ``config``, ``preset`` and ``render_mode``
    as for ``gym.make``."""

    def __init__(
        self,
        env_id: str,
        num_envs: int,
        autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP,
        **kwargs,
    ):
        from teleop_gym.sim import BatchState, batchable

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

    def step(self, actions):
        observations, rewards, terminated, truncated, infos = self.step_each(actions)
        return observations, rewards, terminated, truncated, stack_infos(infos, self.num_envs)

    def reset_each(self, seeds, options=None) -> tuple[np.ndarray, list[dict]]:
        """:meth:`reset` with one seed (or None) per environment; the infos as a list."""
        observations, infos = [], []
        for env, s in zip(self.envs, seeds, strict=True):
            observation, info = env.reset(seed=s, options=options)
            observations.append(observation)
            infos.append(info)
        self._autoreset[:] = False
        if options:  # a config in the options may have changed a controller or a world
            from teleop_gym.sim import batchable

            self._batched = batchable([e.sim for e in self.envs])
        return np.stack(observations), infos

    def step_each(self, actions):
        """:meth:`step` with the infos as a list of each environment's dict."""
        from teleop_gym.sim import advance_batch

        actions = np.asarray(actions)
        if actions.shape[0] != self.num_envs:
            raise ValueError(
                f"actions have shape {actions.shape}; expected ({self.num_envs}, "
                f"{self.single_action_space.shape[0]})"
            )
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
                if (term or trunc) and self.autoreset_mode == AutoresetMode.SAME_STEP:
                    final = {"final_obs": observation, "final_info": info}
                    observation, info = env.reset()
                    info = {**final, **info}
                observations[i], infos[i] = observation, info
        if self.autoreset_mode == AutoresetMode.NEXT_STEP:
            self._autoreset = terminated | truncated
        return np.stack(observations), rewards, terminated, truncated, infos

    def render(self):
        return tuple(env.render() for env in self.envs)

    def close_extras(self, **kwargs):
        for env in self.envs:
            env.close()
