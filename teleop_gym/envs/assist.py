"""AssistedContour and AssistedIntent: the agent is the assist (shared autonomy)."""

from __future__ import annotations

import math

from teleop_gym.envs.base import TeleopEnv, base_config
from teleop_gym.envs.roles import AssistantRole
from teleop_gym.operators.base import intent_holder

HUMAN_PRESETS = ["expert", "novice", "fatigued"]  # the default training set


class AssistedContourEnv(TeleopEnv):
    """A scripted human holds the master and traces the contour; the agent assists.

    The human (``operator.type: human``, docs/operators.md) has an intent of its own: a
    preferred pace (the task pace within its preset's spread), reaction delay, lag,
    tremor, noise, lapses and intent changes. Each episode draws its preset from
    ``human_presets`` (default expert, novice, fatigued) with the seed. The agent sees
    what an assist on the device sees: both devices' states relative to the task, the
    forces the controller measures or estimates, the contour, and its own levers. It
    does not see the human's intent.

    ## Action space
    ``Box(-1, 1, (4,), float32)``, four levers, each rate-limited (``assist_rates``:
    gains 2 per second, force 25 N/s):

    | index | lever | mapping |
    |---|---|---|
    | 0 | the velocity field's pull onto the contour (docs/model.md 3a) | normal gain ``(a0 + 1) / 2`` in [0, 1] |
    | 1 | the field's drive along the contour | tangential gain ``a1`` in [-1, 1], + along the task's direction |
    | 2-3 | an additive force on the target system's input | ``max_correction_force * a[2:4]`` [N] (5 N) |

    The levers start at zero (no assist) and move at most their rate per second
    toward the action, so a switch reaches the target system as a ramp.

    ## Observation space
    ``Box(-1, 1, (21,), float32)``: indices 0-14 as ContourFollowing-v2 (the lead over
    the *task's* pace: the human's own is hidden), then

    | index | component | scale |
    |---|---|---|
    | 15-16 | F_H as the controller knows it (measured; UMIF: estimated) | tanh(F / 10 N) |
    | 17-20 | the levers in force: normal, tangential, target force / max_correction_force | 1 |

    ## Reward
    The task is the human's: ``progress`` and ``speed`` along the human's direction at
    its pace (docs/envs/rewards.md), ``contour_error``, ``coordination`` and
    ``failure`` as ContourFollowing-v2 (weights 0.5, 5, 2, 0.2, 1), ``alive`` (1 a
    step, weighted by the sum of the cost weights, 9.35), plus

    - ``human_effort``: ``-min(mean |F_H|^2 / max_hand_force^2, 1)`` over the step's ticks (weight 0.5);
    - ``disagreement``: ``-min(|xs' - v_intent| / pace, 2) / 2``, v_intent the human's
      intended velocity (its pace along its direction, zero while it pauses; weight 0.5);
    - ``lever_rate``: ``-mean((lever change / its rate limit)^2)`` (weight 0.05);
    - ``field_jolt``: ``-min(|change of gamma phi(xi_d)| / (0.1 pace), 1)``, the step
      the field's levers put into the target system's velocity (weight 0.1).

    ## Episode end and info
    As ContourFollowing-v2; ``info`` also carries ``levers`` and ``gamma``
    (1 while a field lever is on).

    ## Version history
    - v4: the field squares an ellipse's ``|d / a|`` by a product, not C's pow
      (``velocity_field.square: product``; the same field a few ulp apart, docs/model.md 3a).
    - v3: the target system in two RK4 sub-steps a tick (0.5 ms, ten before); the
      human's arm an ellipse of stiffness 3 to 1 (``operator.human.stiffness_ratio``).
    - v2: the human operator with a preset drawn per episode; the field's two parts
      as separate levers and rate limits on every lever (v1's gamma stepped into the
      target system: 5 -> 205 N m at a 3.5 mm offset); the assist no longer knows more
      than a device does; the reward counts the human's effort and intent; the
      redesigned task of ContourFollowing-v2.
    - v1: the start drawn from the seed (still registered).
    - v0: first release (a fixed start), still registered.

    The full page: docs/envs/.
    """

    role_class = AssistantRole

    def hidden_intent(self) -> dict:
        """The human's intent now, **privileged**: never in the observation, read by the
        oracle baseline (:class:`teleop_gym.learning.evaluation.OracleAssist`) to put a
        100 on the normalised scale (docs/scoring.md). ``direction`` is +1 along the
        task's direction, -1 against it; ``pace`` [m/s]; ``pausing`` whether the human
        holds still now; ``task_pace`` the task's [m/s] (the field's drive at lever 1)."""
        direction, pace = self.role.intent(self)
        holder = intent_holder(self.sim.operator)
        pausing = self.sim.t < getattr(holder, "pause_until", -1.0)
        xs = self.last_row[self.slave_columns]  # the slave now
        lead = 0.0  # [m] the human's intended point ahead of the slave, along the task
        if getattr(holder, "phase", None) is not None:
            from teleop_gym.operators.human import point_on

            tangent = self.last_features[1]
            lead = float((point_on(self.task.vector, holder.phase) - xs) @ tangent)
        out = {
            "direction": float(direction) * float(self.task.direction),
            "pace": float(pace),
            "pausing": bool(pausing),
            "lead": lead,
            "task_pace": float(self.task.pace),
        }
        arc = self.goal_arc(xs)
        if arc is not None:  # goals mode: the goal station's arc from the slave
            out["goal"] = holder.station if holder.goal_phase is None else holder.goal
            out["goal_arc"] = arc
            out["target_arc"] = self._target_arc(holder, xs, arc)
        return out

    def _target_arc(self, holder, xs, arc: float) -> float:
        """The arc [m] from ``xs`` to where the human acts to take the slave now: its goal,
        except on a trip that an odd number of reversals has turned away from its goal
        without drawing a new one (a human without ``reversal_goal``, as v1's): it then
        heads for its own intended point, and arrives at its goal only from there."""
        if holder.goal_phase is None or holder.phase is None:
            return arc
        turned = False
        for _, kind in reversed(holder.events):  # the reversals since the trip's goal
            if kind.startswith("goal "):
                break
            turned ^= kind == "reversal"
        if not turned:
            return arc
        center = self.task.vector[0:2]
        here = math.atan2(xs[1] - center[1], xs[0] - center[0])
        gap = (holder.phase - here + math.pi) % (2.0 * math.pi) - math.pi
        return gap * float(self.task.vector[2]) * float(self.task.direction)

    def goal_arc(self, xs) -> float | None:
        """Goals mode (a human with ``goals``): the arc [m] from ``xs`` to the human's goal
        station in force (the one it holds at while it dwells), along the task's
        direction; None without goals or before the human's first step. Privileged,
        as :meth:`hidden_intent`."""
        holder = intent_holder(self.sim.operator)
        if not getattr(holder, "options", {}).get("goals") or holder.start_phase is None:
            return None
        goal = holder.station if holder.goal_phase is None else holder.goal
        center = self.task.vector[0:2]
        here = math.atan2(xs[1] - center[1], xs[0] - center[0])
        gap = (holder.station_phase(goal) - here + math.pi) % (2.0 * math.pi) - math.pi
        if abs(gap) > 0.9 * math.pi and holder.goal_phase is not None:  # the far side
            gap = abs(gap) * holder.direction
        return gap * float(self.task.vector[2]) * float(self.task.direction)

    @classmethod
    def default_config(cls) -> dict:
        config = base_config()
        config["velocity_field"]["gamma"] = 1.0  # the field's parts are the levers
        config["max_correction_force"] = 5.0  # [N]
        config["assist_rates"] = {"gain": 2.0, "force": 25.0}  # [1/s], [N/s]
        config["operator"]["type"] = "human"
        config["human_presets"] = list(HUMAN_PRESETS)
        config["reward"] = {
            "progress": 0.5,
            "alive": None,  # null: the sum of the cost weights (9.35)
            "speed": 5.0,
            "contour_error": 2.0,
            "coordination": 0.2,
            "failure": 1.0,
            "human_effort": 0.5,
            "disagreement": 0.5,
            "lever_rate": 0.05,
            "field_jolt": 0.1,
            "contour_error_scale": 0.5,  # [m] the termination distance
            "coordination_scale": 0.005,  # [m]
        }
        return config


class AssistedIntentEnv(AssistedContourEnv):
    """AssistedContour where the assist must infer what the human means to do.

    Each episode the human's direction round the contour (either, with equal
    probability) and its pace (the task pace within +-40 %) are drawn and hidden; the
    observation is AssistedContour-v2's, so the assist can only infer the intent
    from the hand force and the motion. A drive along the contour in the wrong
    direction fights the human; the right one, at the right pace, carries it.

    Spaces, reward and ends as AssistedContour-v2 (the task is the human's).
    Defaults: ``operator.human.reverse_start`` 0.5, ``operator.human.pace_spread`` 0.4.

    ## Version history
    - v3: the field squares an ellipse's ``|d / a|`` by a product, not C's pow
      (``velocity_field.square: product``; the same field a few ulp apart, docs/model.md 3a).
    - v2: the target system in two RK4 sub-steps a tick (0.5 ms, ten before); the
      human's arm an ellipse of stiffness 3 to 1 (``operator.human.stiffness_ratio``).
    - v1: a heavy device, target damping ``target_system.damping`` 40 N s/m (v0: the
      MIF default): the pace alone takes 10 N, more than a novice or a tired human
      holds, so the human alone lags and tires, and a drive along the contour the
      wrong way fights it. On v0 the human did the task alone and no assist had much
      to add (the full field, the zero action and a scripted assist were within
      0.3 % of each other).
    - v0: first release (still registered).

    The full page: docs/envs/.
    """

    @classmethod
    def default_config(cls) -> dict:
        config = super().default_config()
        config["operator"]["human"]["reverse_start"] = 0.5
        config["operator"]["human"]["pace_spread"] = 0.4
        return config
