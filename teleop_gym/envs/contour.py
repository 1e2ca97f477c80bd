"""ContourFollowing: the agent is the operator."""

from __future__ import annotations

from teleop_gym.envs.base import TeleopEnv, base_config
from teleop_gym.envs.roles import OperatorRole


class ContourFollowingEnv(TeleopEnv):
    """The agent's hand force on the master makes the slave trace a contour.

    The sampled-data teleoperator (controller at ``dt_control`` = 1 ms, RK4 plant)
    runs ``dt_agent / dt_control`` ticks per step with the agent's force held.  The
    slave must trace the task contour (default: the paper circle, r = 1 m about the
    base, counter-clockwise like its velocity field) at ``contour.pace`` in the
    chosen world.  The target system starts aligned with the master and the slave
    on the master (docs/model.md 5a), so no controller starts with a transient.

    ## Action space
    ``Box(-1, 1, (2,), float32)``: the hand force ``F_H = max_hand_force * a`` [N]
    (default 10 N) on the master, in the base frame. A NaN or infinite action raises
    ``ValueError``; an action outside the box is clipped and counted
    (``info["clipped_actions"]``).

    ## Observation space
    ``Box(-inf, inf, (22,), float32)``:

    | index | component | unit | scale |
    |---|---|---|---|
    | 0-1 | master end-effector position xm | m | 1 m |
    | 2-3 | master velocity xm' | m/s | 1 m/s |
    | 4-5 | slave end-effector position xs | m | 1 m |
    | 6-7 | slave velocity xs' | m/s | 1 m/s |
    | 8-9 | target system position xi_d (master part) | m | 1 m |
    | 10-11 | target system velocity xi_d' | m/s | 1 m/s |
    | 12 | slave's signed distance to the contour (+ outside) | m | reward.contour_error_scale (0.05 m) |
    | 13-14 | unit tangent of the contour at the slave, along the task direction | 1 | 1 |
    | 15-16 | cos, sin of the slave's polar angle about the contour centre | 1 | 1 |
    | 17 | progress along the contour since reset | laps | 1 |
    | 18-19 | F_E as the controller knows it: measured (MIF, SP-SD+), the observer's estimate -Fhat_3:4 (UMIF) | N | 10 N |
    | 20-21 | previous action | 1 | 1 |

    ## Reward
    ``sum_k reward[k] * term_k`` with the terms in ``info["reward_terms"]``:

    - ``progress``: arc length gained along the task direction over the step, over
      ``pace * dt_agent``, clipped to [-1, 1] (weight 1);
    - ``contour_error``: ``-|d| / contour_error_scale``, d the slave's distance (weight 1);
    - ``effort``: ``-|a|^2 / 2`` (weight 0.05);
    - ``coordination``: ``-max |e12| / coordination_scale`` over the step's ticks (weight 0.1);
    - ``failure``: -1 on a terminating failure (weight 20).

    ## Episode end
    Terminated, with ``info["termination_reason"]``: ``workspace_boundary`` (an arm
    near its singularity), ``non_finite``, ``runaway``, ``target_unreachable``
    (SP-SD+), ``contact_force_limit`` (|F_E| above ``termination.max_contact_force``,
    50 N), ``left_contour`` (distance above ``termination.max_contour_error``,
    0.5 m). Truncated at ``episode_length`` (20 s, 1000 steps), reason ``time_limit``;
    the environment owns its time limit (no TimeLimit wrapper in the registration).

    ## Info
    ``t``, ``metrics`` (arc length, laps, contour error max and RMS, tracking and
    coordination error max, passivity integral and its minimum, peak joint torques,
    peak contact force, score), ``F_H``, ``F_E``, ``controller_signals`` (UMIF ``Fhat_1..4``, SP-SD+ ``limited``), ``world`` (pymunk
    scenes: proxy, contact force, penetration), ``reward_terms``, ``reward_weights``.

    ## Version history
    - v1: ``reset(seed=...)`` draws the start (a phase anywhere on the contour, a
      normal offset within 2 cm); no registered TimeLimit (the episode ends at
      ``episode_length``); a step after any end raises until ``reset``.
    - v0: first release (a fixed start), still registered.

    The full page: docs/envs/.
    """

    role_class = OperatorRole

    @classmethod
    def default_config(cls) -> dict:
        config = base_config()
        config["reward"] = {
            "progress": 1.0,
            "contour_error": 1.0,
            "effort": 0.05,
            "coordination": 0.1,
            "failure": 20.0,
            "contour_error_scale": 0.05,
            "coordination_scale": 0.01,
        }
        return config
