"""The agent's role in the loop: what its action is, how it reaches the plant, what
it sees beyond the task, the intent the task is scored on, and its own reward terms.

- :class:`OperatorRole`: the agent is the operator; its action is the hand force.
- :class:`AssistantRole`: the agent assists a scripted human (shared autonomy); its
  levers are the velocity field's two parts (the pull onto the contour and the drive
  along it) and a force on the target system's input, each rate-limited.

Every role term lies in [-1, 0] (docs/envs/rewards.md).
"""

from __future__ import annotations

import math

import numpy as np

from teleop_gym.core.jit import kernel
from teleop_gym.envs.task import FORCE_SCALE
from teleop_gym.model.plant import H_LIMIT, hand_force
from teleop_gym.operators.base import intent_holder
from teleop_gym.operators.human import HumanOperator


def _numpy_sum(values: list) -> float:
    """The sum of a few floats as numpy sums an array of them (fewer than 8: in order,
    from 0.0), so that a Python sum keeps the bits of ``np.sum`` / ``np.mean``."""
    assert len(values) < 8
    total = 0.0
    for x in values:
        total += x
    return total


PAIRWISE_BLOCK = 128  # numpy sums up to this many entries in one block of 8 accumulators


def mean_square(rows: np.ndarray, first: int) -> float:
    """The mean over ``rows`` of ``x^2 + y^2``, (x, y) the columns ``first``, ``first + 1``:
    ``np.mean(np.einsum("ij,ij->i", h, h))`` of those columns, bit for bit; over no
    rows, 0."""
    if len(rows) > PAIRWISE_BLOCK:  # numpy's recursive halves: numpy itself
        hand = rows[:, first : first + 2]
        return float(np.mean(np.einsum("ij,ij->i", hand, hand)))
    return float(_mean_square(rows, first))


def mean_square_rows(rows: np.ndarray, done: np.ndarray, first: int) -> np.ndarray:
    """:func:`mean_square` of ``rows[i, :done[i]]`` for every i (the vector
    environment's copies), each as the single environment computes it."""
    if rows.shape[1] > PAIRWISE_BLOCK:
        return np.array([mean_square(r[:d], first) for r, d in zip(rows, done, strict=True)])
    out = np.empty(len(rows))
    _mean_square_rows(rows, done, first, out)
    return out


@kernel
def _mean_square_rows(rows, done, first, out):
    for i in range(rows.shape[0]):
        out[i] = _mean_square(rows[i, : done[i]], first)


@kernel
def _mean_square(rows, first):
    """:func:`mean_square` for at most PAIRWISE_BLOCK rows, in numpy's order: fewer than
    8 in order from 0.0, else 8 accumulators, combined pairwise, then the rest."""
    n = rows.shape[0]
    if n == 0:
        return 0.0
    squares = np.empty(n)
    for i in range(n):
        x, y = rows[i, first], rows[i, first + 1]
        squares[i] = x * x + y * y
    if n < 8:
        total = 0.0
        for i in range(n):
            total += squares[i]
        return total / n
    r = squares[0:8].copy()
    i = 8
    while i < n - (n % 8):
        for j in range(8):
            r[j] += squares[i + j]
        i += 8
    total = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]))
    while i < n:
        total += squares[i]
        i += 1
    return total / n


def squared_norm(a) -> float:
    """a . a summed in index order as Python floats (the vector environment's batched
    step sums the same products in the same order, so both give the same bits)."""
    total = 0.0
    for x in a.tolist():
        total += x * x
    return total


class Role:
    """Base class of the agent's roles (the environment passes itself to each call)."""

    action_size = 2
    intent_may_change = False  # whether intent() may change within an episode

    def __init__(self, config: dict):
        self.config = config

    def reset(self, env) -> None:
        """Before the simulator's reset: the role's levers as the episode starts."""

    def start(self, env) -> None:
        """After the simulator's reset (the operator drawn, the arms placed)."""

    def intent(self, env) -> tuple[float, float]:
        """(direction, pace) the task is scored on: the task's own."""
        return float(env.task.direction), float(env.task.pace)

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
            "speed": terms.pop("speed"),
            "contour_error": terms.pop("contour_error"),
            "effort": -0.5 * squared_norm(action),
            **terms,
        }


def operator_hand(env, limit: float):
    """The scripted operator's hand for this step, set on the plant; returns the force
    held over the step [N], or None where it acts within the step (a tremor, an arm's
    impedance: the effort is then read from the step's ticks)."""
    sim = env.sim
    operator = sim.operator
    if operator.static:  # an open-loop force acts continuously, as in a reproduction
        vector = operator.hand_vector(None)
        sim.set_hand(vector)
        return hand_force(vector, sim.t)
    if type(operator) is HumanOperator:  # no view object needed
        # at the master site over a channel: the row as that site knows it, the slave late
        row = sim.last_row if sim.channel is None else sim.master_site_view(sim.last_row)[0]
        vector = operator.hand_vector_from(row, env._human_view_columns, sim.t, sim.operator_period)
        return hold_hand(sim, vector, limit)
    view = sim.operator_view()
    if operator.needs_observation:  # a policy trained on the task's observation
        view.observation = env.task_observation(env.last_row)
    return hold_hand(sim, operator.hand_vector(view), limit)


def hold_hand(sim, vector: np.ndarray, limit: float):
    """An operator's hand vector set on the plant, its force within ``limit``
    (:func:`operator_hand`'s return)."""
    if vector[2:].any():  # a tremor or an arm's impedance: it acts within the step
        vector[H_LIMIT] = min(vector[H_LIMIT], limit) if vector[H_LIMIT] > 0 else limit
        sim.set_hand(vector)
        return None
    force = vector[0:2]  # a force held over the step
    norm = float(np.linalg.norm(force))
    if norm > limit:
        force = force * (limit / norm)
    sim.set_hand_force(force)
    return force


def _limited(current: float, command: float, step: float) -> float:
    return current + min(max(command - current, -step), step)


class AssistantRole(Role):
    """The operator of ``config["operator"]`` (a human with a preset drawn per episode
    from ``human_presets``) holds the master; the agent's action is
    ``(normal gain, tangential gain, target force x, y)``, each lever rate-limited."""

    action_size = 4
    intent_may_change = True  # a scripted human may reverse or change its pace

    def __init__(self, config: dict):
        super().__init__(config)
        rates = config["assist_rates"]
        self.gain_step = rates["gain"] * config["dt_agent"]  # per step
        self.force_step = rates["force"] * config["dt_agent"]  # [N] per step

    def reset(self, env) -> None:
        self.levers = np.zeros(4)  # normal, tangential, u_x, u_y [N]: no assist at the start
        self.change = np.zeros(4)
        self._change_square = 0.0
        self.hand_force = np.zeros(2)
        self._apply_levers(env)

    def start(self, env) -> None:
        self.field = env.sim.field_velocity(env.sim.target_position())
        operator = env.sim.operator  # intent_holder(operator), kept while the operator stays
        self._holder_of, self._intent_holder = operator, intent_holder(operator)

    def _holder(self, env):
        operator = env.sim.operator
        if operator is not self._holder_of:
            self._holder_of, self._intent_holder = operator, intent_holder(operator)
        return self._intent_holder

    def intent(self, env) -> tuple[float, float]:
        """The human's own (direction, pace), inside any pilot
        (:func:`teleop_gym.operators.base.intent_holder`); without one: the task's."""
        holder = self._holder(env)
        if holder is None:
            return super().intent(env)
        return float(holder.direction), float(holder.pace)

    def _intended(self, env, tangent) -> tuple[float, float, float]:
        """(pace, and the intended velocity's x and y): along the contour at its pace in
        its direction, or stand still while it pauses (floats: the bits of numpy's
        elementwise products)."""
        direction, pace = self.intent(env)
        if env.sim.t < getattr(self._holder(env), "pause_until", -1.0):
            return pace, 0.0, 0.0
        scale = pace * direction * float(env.task.direction)
        return pace, scale * float(tangent[0]), scale * float(tangent[1])

    def intended_velocity(self, env, tangent) -> np.ndarray:
        """What the human means the slave to do now: along the contour at its pace in
        its direction, or stand still while it pauses."""
        _, x, y = self._intended(env, tangent)
        return np.array([x, y])

    def _apply_levers(self, env) -> None:
        sim = env.sim
        sim.set_field_gains(self.levers[0], self.levers[1])  # + along the task's direction
        sim.set_target_force(self.levers[2:4])

    def apply(self, action, env) -> None:
        command = (
            0.5 * (float(action[0]) + 1.0),
            float(action[1]),
            self.config["max_correction_force"] * float(action[2]),
            self.config["max_correction_force"] * float(action[3]),
        )
        steps = (self.gain_step, self.gain_step, self.force_step, self.force_step)
        before = self.levers.tolist()
        levers = [_limited(c, m, s) for c, m, s in zip(before, command, steps, strict=True)]
        # each in [-1, 1]: a full move, (before + s - before) / s, may round past 1
        change = [
            min(max((n - b) / s, -1.0), 1.0) for n, b, s in zip(levers, before, steps, strict=True)
        ]
        self.levers, self.change = np.array(levers), np.array(change)
        self._change_square = _numpy_sum([c * c for c in change]) / 4.0  # np.mean(change**2)
        self._apply_levers(env)
        self.hand_force = operator_hand(env, self.config["max_hand_force"])

    def observation_names(self) -> list[str]:
        return ["FH_x", "FH_y", "lever_normal", "lever_tangential", "lever_u_x", "lever_u_y"]

    def observation(self, env, row) -> list:
        hand, _ = env.sim.observed_forces(row)
        levers = self.levers / np.array([1.0, 1.0, *[self.config["max_correction_force"]] * 2])
        return [np.tanh(hand / FORCE_SCALE), levers]

    def terms(self, env, action, task_terms) -> dict:
        # disagreement: the slave's motion against what the human means it to do
        distance, tangent, _ = env.last_features
        pace, x, y = self._intended(env, tangent)
        column = env.slave_velocity_columns[0]  # x, then y
        dx, dy = env.last_row[column] - x, env.last_row[column + 1] - y
        miss = math.sqrt(dx * dx + dy * dy) / pace  # = np.linalg.norm, bit for bit
        effort, rate, jolt = self.assist_costs(env)
        return {
            **task_terms,
            "human_effort": effort,
            "disagreement": -min(miss, 2.0) / 2.0,
            "lever_rate": rate,
            "field_jolt": jolt,
        }

    def assist_costs(self, env) -> tuple[float, float, float]:
        """(human_effort, lever_rate, field_jolt) of the step, each in [-1, 0]; once a
        step (it keeps the field's velocity for the next step's jolt)."""
        limit = self.config["max_hand_force"]
        rows = env.step_rows
        if self.hand_force is not None:
            hx, hy = self.hand_force.tolist()
            effort = (hx * hx + hy * hy) / limit**2
        else:  # the mean over the step's ticks of the hand force the plant received
            effort = mean_square(rows, env.hand_columns[0]) / limit**2
        # the levers' transient: the change of the field's velocity at the target
        first = env.target_columns[0]
        field = env.sim.field_velocity(env.last_row[first : first + 2])
        dx, dy = (field - self.field).tolist()
        jolt = math.sqrt(dx * dx + dy * dy) / (0.1 * env.task.pace)
        self.field = field
        return -min(effort, 1.0), -self._change_square, -min(jolt, 1.0)

    def info(self) -> dict:
        return {
            "levers": {
                "normal": float(self.levers[0]),
                "tangential": float(self.levers[1]),
                "target_force": self.levers[2:4].copy(),
            },
            "gamma": float(self.levers[0] != 0.0 or self.levers[1] != 0.0),
        }
