"""ContourFollowingDelay and AssistedIntentDelay: the agent at the master site, the slave
across a delayed channel (docs/model.md section 10, docs/delay.md)."""

from __future__ import annotations

import copy

import numpy as np

from teleop_gym.channel.network import CHANNEL_DEFAULTS, MAX_DELAY
from teleop_gym.core.config import require
from teleop_gym.envs.assist import AssistedIntentEnv
from teleop_gym.envs.contour import ContourFollowingEnv
from teleop_gym.envs.task import K_NOMINAL

DELAY_RANGE = [0.0, 0.2]  # [s] one way, drawn per episode
DELAY_DOC = """

    ## Across the channel
    The master and the slave are two sites over a channel (docs/model.md section 10)
    whose one-way delay is drawn per episode, uniformly in ``delay_range`` (default
    0 to 0.2 s; ``info["delay"]``), with the rest of ``channel`` as configured
    (default: no jitter or loss, no passivity tool); ``channel.delay`` itself is
    refused (for a fixed delay ``d``, set ``delay_range: [d, d]``). The agent works at the master
    site, as the operator's hand or a copilot beside it, so it sees the slave late:
    every slave entry of the observation (its distance, tangent, phase, velocity,
    the coordination error, F_E, the lead over the pace) is what the master site
    holds, the packet sent ``delay`` ago; the master's own entries, the time and the
    role's entries are now. The last entry is the episode's delay over the range's
    upper end. The scripted human also sees the slave late. Reward and ends are the
    same as the id without the delay, scored on the slave itself.
"""


class MasterSite:
    """A mixin: the channel's delay drawn per episode, the observation as the master
    site knows it (see ``DELAY_DOC``)."""

    @classmethod
    def default_config(cls) -> dict:
        config = super().default_config()
        config["delay_range"] = list(DELAY_RANGE)
        return config

    @staticmethod
    def _check_delay(config: dict) -> None:
        """The delay is the id's to draw: ``delay_range`` is checked here, before it
        sizes the channel, and an explicit ``channel.delay`` is refused."""
        r = config["delay_range"]
        require(
            len(r) == 2 and 0.0 <= r[0] <= r[1] <= MAX_DELAY,
            "delay_range",
            r,
            f"[low, high] with 0 <= low <= high <= {MAX_DELAY} [s]",
        )
        jitter = config["channel"]["jitter"]
        require(
            r[1] + jitter <= MAX_DELAY,
            "delay_range",
            r,
            f"a high end + channel.jitter ({jitter:g} s) <= {MAX_DELAY} s",
        )
        delay = config["channel"]["delay"]
        require(
            delay == CHANNEL_DEFAULTS["delay"],
            "channel.delay",
            delay,
            "it unset: a delay id draws its delay per episode from delay_range (for a "
            "fixed delay d, set delay_range: [d, d])",
        )

    def _configure(self, config: dict) -> None:
        self._check_delay(config)
        config = copy.deepcopy(config)
        config["channel"]["delay"] = config["delay_range"][1]  # sizes the channel's ring
        config["channel"]["two_sites"] = True
        super()._configure(config)
        self.delay = config["delay_range"][1]
        self._new_progress(0)

    def observation_names(self) -> list[str]:
        return [*super().observation_names(), "delay"]

    def _new_progress(self, size: int) -> None:
        """An empty store of the slave's progress for ``size`` steps: the tick of each
        step's last row (-1: the start) and the progress then, in arrays that the
        compiled step (envs/assist_step.py) appends to; ``_nominal_count`` entries kept."""
        self._nominal_ticks = np.zeros(size, dtype=np.int64)
        self._nominals = np.zeros(size)
        self._nominal_count = np.zeros(1, dtype=np.int64)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        self._new_progress(0)  # the reset's first observation: now
        _, info = super().reset(seed=seed, options=options)
        low, high = self.config["delay_range"]
        # from a generator spawned off the episode's: the episode's own draws (the start,
        # the human) are the id's without the delay
        draw = float(self.np_random.spawn(1)[0].uniform()) if high > low else 0.0
        self.delay = low + (high - low) * draw
        self.sim.set_channel_delay(self.delay)
        # the slave's progress by the tick of each step's last row (-1: the start)
        self._new_progress(self.max_steps + 2)
        self._nominal_ticks[0] = -1
        self._nominals[0] = float(self.episode_task.state[K_NOMINAL])
        self._nominal_count[0] = 1
        info["delay"] = self.delay
        return self._observation(self.last_row, self.last_features), info

    def keep_progress(self) -> None:
        """Keep the slave's progress after this step (the task's step has run), for the
        lead as the master site knows it (:meth:`_observation_from`); the vector env's
        batched step calls it for each copy, as this env's own step does."""
        count = int(self._nominal_count[0])
        self._nominal_ticks[count] = self.sim.ticks - 1
        self._nominals[count] = float(self.episode_task.state[K_NOMINAL])
        self._nominal_count[0] = count + 1

    def forget_progress(self) -> None:
        """Undo :meth:`keep_progress` (a batched step that falls back to copy by copy)."""
        self._nominal_count[0] -= 1

    def delay_entry(self) -> float:
        """The observation's last entry: the episode's delay over the range's upper end."""
        return self.delay / max(self.config["delay_range"][1], 1e-9)

    def _end_step_after_task(self, a, done, result):
        self.keep_progress()
        return super()._end_step_after_task(a, done, result)

    def _observation_from(self, task_part: np.ndarray, row) -> np.ndarray:
        sim, task = self.sim, self.episode_task
        view, sent = sim.master_site_view(row)
        state = task.state
        nominal = state[K_NOMINAL]
        count = int(self._nominal_count[0])
        if count:  # the lead as of the packet: the progress and pace then
            ticks = self._nominal_ticks[:count]
            k = max(0, int(np.searchsorted(ticks, sent, side="right")) - 1)  # bisect_right
            late = sim.ticks - 1 - sent  # ticks since the packet (0 without a delay)
            state[K_NOMINAL] = float(self._nominals[k]) + self.task.pace * late * sim.dt
        try:  # (the task's observation finds the slave's features in the view itself)
            task_part = task.observation(view, None, sim.t)
        finally:
            state[K_NOMINAL] = nominal
        parts = [task_part, *self.role.observation(self, view), [self.delay_entry()]]
        observation = np.concatenate(parts, dtype=np.float64)
        np.minimum(observation, 1.0, out=observation)  # clip to [-1, 1] (NaN stays NaN)
        np.maximum(observation, -1.0, out=observation)
        return observation.astype(np.float32)


MasterSite.master_site = MasterSite  # what the compiled step looks for (envs/assist_step.py)


class ContourFollowingDelayEnv(MasterSite, ContourFollowingEnv):
    __doc__ = (ContourFollowingEnv.__doc__ or "").split("\n\n    ## Version history")[0] + (
        DELAY_DOC
        + """
    ## Version history
    - v0: first release.
    """
    )


class AssistedIntentDelayEnv(MasterSite, AssistedIntentEnv):
    __doc__ = (AssistedIntentEnv.__doc__ or "").split("\n\n    ## Version history")[0] + (
        DELAY_DOC
        + """
    ## Version history
    - v2: AssistedIntent-v3's field (an ellipse squared by products).
    - v1: AssistedIntent-v2's sub-steps and human (two RK4 sub-steps a tick, the
      elongated arm).
    - v0: first release.
    """
    )
