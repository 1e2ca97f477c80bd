"""The agent's role in the loop: what its action is, how it reaches the plant, what
it sees beyond the task, and the reward terms of its own.

- :class:`OperatorRole`: the agent is the operator; its action is the hand force.
- :class:`AssistantRole`: the agent is an assistant to a scripted operator (shared
  autonomy); its action blends the velocity field and adds a force to the target
  system's input, the two levers an assistant has over an admittance teleoperator.
"""

from __future__ import annotations

import numpy as np

from teleop_gym.plant import H_LIMIT, hand_force

FORCE_SCALE = 10.0  # [N] observation scale of forces


class Role:
    """Base class of the agent's roles (the environment passes itself to each call)."""

    action_size = 2

    def __init__(self, config: dict):
        self.config = config

    def reset(self, env) -> None:
        pass

    def apply(self, action: np.ndarray, env) -> None:
        raise NotImplementedError

    def observation_names(self) -> list[str]:
        return ["action_x", "action_y"]

    def observation(self, env, row) -> list:
        return [env.previous_action]

    def terms(self, env, action, task_terms: dict) -> dict:
        """The reward terms in the documented order (the reward sums in it)."""
        raise NotImplementedError

    def info(self) -> dict:
        return {}


class OperatorRole(Role):
    """The agent's action ``a`` in [-1, 1]^2 is the hand force ``max_hand_force * a``."""

    def apply(self, action, env) -> None:
        env.sim.set_hand_force(self.config["max_hand_force"] * action)

    def terms(self, env, action, task_terms) -> dict:
        terms = dict(task_terms)
        return {
            "progress": terms.pop("progress"),
            "contour_error": terms.pop("contour_error"),
            "effort": -0.5 * float(action @ action),
            **terms,
        }


class AssistantRole(Role):
    """The operator of ``config["operator"]`` holds the master; the agent's action is
    ``(gamma lever, target force)``."""

    action_size = 3

    def reset(self, env) -> None:
        # the simulator reset the operator with the episode's generator
        self.gamma = float(self.config["velocity_field"]["gamma"])
        self.target_force = np.zeros(2)
        self.hand_force = np.zeros(2)

    def apply(self, action, env) -> None:
        sim = env.sim
        self.gamma = 0.5 * (float(action[0]) + 1.0)
        self.target_force = self.config["max_correction_force"] * action[1:3]
        sim.set_gamma(self.gamma)
        sim.set_target_force(self.target_force)
        operator = sim.operator
        limit = self.config["max_hand_force"]
        if operator.static:  # an open-loop force acts continuously, as in a reproduction
            vector = operator.hand_vector(None)
            sim.set_hand(vector)
            self.hand_force = hand_force(vector, sim.t)
            return
        view = sim.operator_view()
        if operator.needs_observation:  # a policy trained on the task's observation
            view.observation = env.task_observation(env.last_row)
        vector = operator.hand_vector(view)
        if np.any(vector[2:]):  # a tremor or an arm's impedance: it acts within the step
            vector[H_LIMIT] = min(vector[H_LIMIT], limit) if vector[H_LIMIT] > 0 else limit
            sim.set_hand(vector)
            self.hand_force = None  # the effort is read from the step's ticks
            return
        force = vector[0:2]  # a force held over the step
        norm = float(np.linalg.norm(force))
        if norm > limit:
            force = force * (limit / norm)
        sim.set_hand_force(force)
        self.hand_force = force

    def observation_names(self) -> list[str]:
        return ["FH_x", "FH_y", "action_gamma", "action_u_x", "action_u_y"]

    def observation(self, env, row) -> list:
        hand, _ = env.sim.observed_forces(row)
        return [hand / FORCE_SCALE, env.previous_action]

    def terms(self, env, action, task_terms) -> dict:
        limit = self.config["max_hand_force"]
        if self.hand_force is not None:
            effort = (float(np.linalg.norm(self.hand_force)) / limit) ** 2
        else:  # the mean over the step's ticks of the hand force the plant received
            rows = env.step_rows
            hand = rows[:, env.sim.signal_index("FH")] if len(rows) else np.zeros((1, 2))
            effort = float(np.mean(np.sum(hand**2, axis=1))) / limit**2
        correction = self.target_force / self.config["max_correction_force"]
        return {
            **task_terms,
            "human_effort": -effort,
            "assist_effort": -0.5 * (self.gamma**2 + float(correction @ correction)),
        }

    def info(self) -> dict:
        return {"gamma": self.gamma, "target_force": self.target_force.copy()}
