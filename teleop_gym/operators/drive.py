"""An operator as the agent of ContourFollowing: an SB3-style ``predict`` policy.

``OperatorPolicy(env, "human", preset="expert").predict(obs)`` returns the action
``F_H / max_hand_force`` that the operator would apply now: its hand vector
evaluated at the master's current state (a held force, as the environment's action
is). Use it as a scripted baseline beside learned policies.
"""

from __future__ import annotations

import numpy as np

from teleop_gym.model.plant import (
    H_AIM,
    H_AIM_VELOCITY,
    H_ANISOTROPY,
    H_DAMPING,
    H_LIMIT,
    H_STIFFNESS,
    hand_force,
)
from teleop_gym.operators.base import Operator, make_operator


def held_force(vector: np.ndarray, t: float, xm: np.ndarray, xm_dot: np.ndarray) -> np.ndarray:
    """The hand vector's force [N] at time t and the master's state, limited."""
    force = hand_force(vector, t)
    force += vector[H_STIFFNESS] * (vector[H_AIM : H_AIM + 2] - xm)
    force += vector[H_DAMPING] * (vector[H_AIM_VELOCITY : H_AIM_VELOCITY + 2] - xm_dot)
    a0, a1 = vector[H_ANISOTROPY], vector[H_ANISOTROPY + 1]
    if a0 != 0.0 or a1 != 0.0:  # the stiffness ellipse's traceless part (model.plant)
        e0, e1 = vector[H_AIM] - xm[0], vector[H_AIM + 1] - xm[1]
        force += np.array([a0 * e0 + a1 * e1, a1 * e0 - a0 * e1])
    limit = vector[H_LIMIT]
    norm = float(np.linalg.norm(force))
    if limit > 0 and norm > limit:
        force *= limit / norm
    return force


class OperatorPolicy:
    """Drives ``env`` (a ContourFollowing id) with an operator; ``seed`` seeds its draws.

    :param env: a ContourFollowing environment
    :param operator: an operator's registered name or an operator
    :param seed: the seed of the operator's draws
    :param options: the named operator's options
    """

    def __init__(self, env, operator: str | Operator = "human", seed: int = 0, **options):
        self.env = env.unwrapped
        self.operator = (
            make_operator(operator, **options) if isinstance(operator, str) else operator
        )
        self.rng = np.random.default_rng(seed)
        self._episode = None

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        env = self.env
        if self._episode != env.episodes or env.steps == 0:
            self.operator.reset(self.rng, env.task)  # a new episode
            self._episode = env.episodes
        sim = env.sim
        view = sim.operator_view()
        if self.operator.needs_observation:
            view.observation = env.task_observation(env.last_row)
        vector = self.operator.hand_vector(view)
        force = held_force(vector, sim.t, sim.master_position(), sim.master_velocity())
        action = np.clip(force / env.config["max_hand_force"], -1.0, 1.0)
        return action.astype(np.float32), state
