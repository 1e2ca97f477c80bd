"""The native vector environment as a stable-baselines3 ``VecEnv`` (imports SB3).

    from teleop_gym.learning.sb3vec import make_sb3_vec_env
    venv = make_sb3_vec_env("TeleopGym/ContourFollowing-v2", 16, config={}, seed=0)
    PPO("MlpPolicy", venv).learn(100_000)

SB3 resets an environment in the step that ends its episode and hands the last
observation over in ``info["terminal_observation"]``: the adapter runs
:class:`~teleop_gym.envs.vector.TeleopVectorEnv` with same-step autoreset and
translates its ``final_obs`` / ``final_info``. ``teleop-gym train`` uses it with
``vec_env: native``.
"""

from __future__ import annotations

import numpy as np
from gymnasium.vector import AutoresetMode
from stable_baselines3.common.vec_env import VecEnv

from teleop_gym.envs.vector import TeleopVectorEnv, unstack_infos


class VectorEnvForSB3(VecEnv):
    """A :class:`TeleopVectorEnv` (same-step autoreset) behind SB3's ``VecEnv`` API."""

    def __init__(self, vector: TeleopVectorEnv):
        if vector.autoreset_mode != AutoresetMode.SAME_STEP:
            raise ValueError("VectorEnvForSB3 needs a TeleopVectorEnv with same-step autoreset")
        self.vector = vector
        super().__init__(
            vector.num_envs, vector.single_observation_space, vector.single_action_space
        )
        self._actions = None

    def reset(self):
        observations, infos = self.vector.reset_each(self._seeds, None)
        self.reset_infos = infos
        self._reset_seeds()
        self._reset_options()
        return observations

    def step_async(self, actions) -> None:
        self._actions = np.asarray(actions)

    def step_wait(self):
        # the vector step (batched for operator ids), its info per environment
        observations, rewards, terminated, truncated, info = self.vector.step(self._actions)
        infos = unstack_infos(info, self.num_envs)
        out = []
        for i, info in enumerate(infos):
            if "final_obs" in info:  # ended this step and reset: SB3's names for the end
                ended = dict(info.pop("final_info"))
                ended["terminal_observation"] = info.pop("final_obs")
                ended["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
                self.reset_infos[i] = info
                info = ended
            else:
                info = dict(info, **{"TimeLimit.truncated": False})
            out.append(info)
        return observations, rewards.astype(np.float32), terminated | truncated, out

    def close(self) -> None:
        self.vector.close()

    def get_attr(self, attr_name, indices=None):
        return [getattr(self.vector.envs[i], attr_name) for i in self._get_indices(indices)]

    def set_attr(self, attr_name, value, indices=None) -> None:
        for i in self._get_indices(indices):
            setattr(self.vector.envs[i], attr_name, value)

    def env_method(self, method_name, *method_args, indices=None, **method_kwargs):
        return [
            getattr(self.vector.envs[i], method_name)(*method_args, **method_kwargs)
            for i in self._get_indices(indices)
        ]

    def env_is_wrapped(self, wrapper_class, indices=None):
        return [False for _ in self._get_indices(indices)]


def make_sb3_vec_env(env_id: str, num_envs: int, config: dict | None = None, seed: int = 0):
    """``num_envs`` copies of ``env_id`` stepped together, as an SB3 ``VecEnv``, with
    episode statistics (``VecMonitor``); environment i resets first with seed + i."""
    from stable_baselines3.common.vec_env import VecMonitor

    vector = TeleopVectorEnv(
        env_id, num_envs, autoreset_mode=AutoresetMode.SAME_STEP, config=config or {}
    )
    venv = VectorEnvForSB3(vector)
    venv.seed(seed)
    return VecMonitor(venv)
