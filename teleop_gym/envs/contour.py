"""ContourFollowing: the agent is the operator."""

from __future__ import annotations

from teleop_gym.envs.base import TeleopEnv, base_config
from teleop_gym.envs.roles import OperatorRole


class ContourFollowingEnv(TeleopEnv):
    """The agent's hand force on the master makes the slave trace a contour at a pace.

    The sampled-data teleoperator (controller at ``dt_control`` = 1 ms, RK4 plant)
    runs ``dt_agent / dt_control`` ticks per step with the agent's force held.  The
    slave must trace the task contour (default: the paper circle, r = 1 m about the
    base, counter-clockwise) at ``contour.pace`` (0.25 m/s) in the chosen world.
    ``reset(seed=...)`` draws the start (a phase anywhere on the contour, a normal
    offset within 2 cm); the target system starts aligned with the master.

    ## Action space
    ``Box(-1, 1, (2,), float32)``: the hand force ``F_H = max_hand_force * a`` [N]
    (default 10 N) on the master, in the base frame.  A NaN or infinite action, or one of another shape or not of real
    numbers, raises ``ValueError`` (naming what it got and expected); an action outside the box is clipped and counted
    (``info["clipped_actions"]``).

    ## Observation space
    ``Box(-1, 1, (17,), float32)``, every entry squashed (tanh) or bounded:

    | index | component | scale |
    |---|---|---|
    | 0 | slave's signed distance to the contour (+ outside) | tanh(d / 0.05 m) |
    | 1-2 | unit tangent of the contour at the slave, along the task direction | 1 |
    | 3-4 | cos, sin of the slave's polar angle about the contour centre | 1 |
    | 5-6 | slave velocity along the tangent and the outward normal | tanh(v / (2 pace)) |
    | 7-8 | coordination error xs - xm | tanh(e / 0.01 m) |
    | 9-10 | tracking error xi_d - xm (the target system ahead of the master) | tanh(e / 0.01 m) |
    | 11-12 | F_E as the controller knows it: measured (MIF, SP-SD+), estimated (UMIF) | tanh(F / 10 N) |
    | 13 | lead over the pace: (arc along the task direction - pace t) | tanh(lead / (pace 1 s)) |
    | 14 | time left of the episode | 1 - t / episode_length |
    | 15-16 | previous action | 1 |

    ## Reward
    ``sum_k reward[k] * term_k``, the terms in ``info["reward_terms"]``, every cost
    term in [-1, 0] (docs/envs/rewards.md):

    - ``progress``: the change over the step of the potential ``Phi(s) = clip(s, -G, G)
      / (pace dt_agent)``, s the arc along the task direction, G the arc of the pace
      over the episode (1 per step at the pace; weight 0.5);
    - ``speed``: ``-min(((v - pace) / pace)^2, 1)``, v the step's arc over dt_agent
      (weight 5: with progress, the best speed is 1 + 0.5 / (2 * 5) = 1.05 times the pace);
    - ``contour_error``: ``-sqrt(min(|d| / 0.5 m, 1))``, d the slave's distance at the
      end of the step (weight 2: 0.14 a step at 2.5 mm, 2 at the termination distance);
    - ``effort``: ``-|a|^2 / 2`` (weight 0.1);
    - ``coordination``: ``-min(max |xs - xm| / 0.005 m, 1)`` over the step's ticks (weight 0.2);
    - ``alive``: 1 a step, weighted by the sum of the cost weights (5 + 2 + 0.1 + 0.2 =
      7.3), so that no step's reward is negative but by going backwards;
    - ``failure`` (a terminating failure): ``-(Phi(G) - Phi(s))``, the progress still to
      earn; with the ``alive`` of every step left forfeited, pushing out of the task is
      worse than any way of staying in it.

    ## Episode end
    Terminated, with ``info["termination_reason"]``: ``workspace_boundary``,
    ``non_finite``, ``runaway``, ``target_unreachable`` (SP-SD+),
    ``contact_force_limit`` (|F_E| > 50 N), ``left_contour`` (|d| > 0.5 m).
    Truncated at ``episode_length`` (30 s, 1500 steps: 1.19 laps of the paper circle at
    the pace), reason ``time_limit``; no TimeLimit wrapper in the registration.

    ## Info
    ``t``, ``metrics`` (arc length, laps, contour error max and RMS, tracking and
    coordination error max, passivity integral and its minimum, peak joint torques,
    peak contact force, return = the reward summed so far; the benchmark score is docs/scoring.md's), ``F_H``, ``F_E``,
    ``controller_signals``, ``world`` (pymunk scenes), ``reward_terms``,
    ``reward_weights``.

    ## Version history
    - ContourFollowingAssisted-v4, ContourFollowingPaper-v3: the field squares an
      ellipse's ``|d / a|`` by a product, not C's pow (``velocity_field.square:
      product``; the same field a few ulp apart, docs/model.md 3a).
    - ContourFollowingAssisted-v3, ContourFollowingPaper-v2: the target system in two
      RK4 sub-steps a tick (``target_system.max_substep`` 0.5 ms, ten before), within
      1e-6 m of the converged integration over 30 s of recorded inputs.
    - v2: the redesigned task: potential-based progress and a speed term about the
      pace, a failure that never pays, 30 s episodes, bounded observations of
      differences (no duplicated positions, no unbounded counter), every cost term in
      [-1, 0].  ContourFollowingAssisted-v2's field only pulls onto the contour (a
      virtual fixture; v1's full field solved the task with the zero action);
      ContourFollowingPaper-v1 is this task in the paper's setting (v0: the first's).
    - v1: the start drawn from the seed; no registered TimeLimit (still registered).
    - v0: first release (a fixed start), still registered.

    The full page: docs/envs/.
    """

    role_class = OperatorRole

    @classmethod
    def default_config(cls) -> dict:
        config = base_config()
        config["reward"] = {
            "progress": 0.5,
            "alive": None,  # null: the sum of the cost weights (7.3)
            "speed": 5.0,
            "contour_error": 2.0,
            "effort": 0.1,
            "coordination": 0.2,
            "failure": 1.0,
            "contour_error_scale": 0.5,  # [m] the termination distance
            "coordination_scale": 0.005,  # [m]
        }
        return config
