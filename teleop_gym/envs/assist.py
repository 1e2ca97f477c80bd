"""AssistedContour: the agent is the assist (shared autonomy)."""

from __future__ import annotations

from teleop_gym.envs.base import TeleopEnv, base_config
from teleop_gym.envs.roles import AssistantRole


class AssistedContourEnv(TeleopEnv):
    """A scripted human operator holds the master; the agent shapes the assistance.

    The operator (``operator.type``: ``pursuit``, a human model with reaction delay,
    neuromuscular lag, tremor and a force limit; or the paper's open-loop force)
    supplies F_H every step. The agent blends the velocity-field assist of [TMDB]
    and adds a correction to the target system's input, the two levers a
    shared-autonomy scheme has over an admittance-type teleoperator.

    ## Action space
    ``Box(-1, 1, (3,), float32)``:

    | index | lever | mapping |
    |---|---|---|
    | 0 | assist gain gamma on the velocity field (docs/model.md 3b) | ``gamma = (a0 + 1) / 2`` in [0, 1] |
    | 1-2 | additive force on the target system's input | ``max_correction_force * a[1:3]`` [N] (5 N) |

    NaN or infinite actions raise ``ValueError``; actions outside the box are
    clipped and counted.

    ## Observation space
    ``Box(-inf, inf, (25,), float32)``: indices 0-19 as in ContourFollowing-v1, then

    | index | component | unit | scale |
    |---|---|---|---|
    | 20-21 | the operator's F_H as the controller knows it: measured (MIF, SP-SD+), estimated ``Fhat_1:2 + Fhat_3:4`` (UMIF) | N | 10 N |
    | 22-24 | previous action | 1 | 1 |

    ## Reward
    ``progress``, ``contour_error``, ``coordination`` and ``failure`` as in
    ContourFollowing-v1 (weights 1, 1, 0.1, 20), plus ``human_effort``:
    ``-(|F_H| / max_hand_force)^2`` (weight 0.2: the operator should not have to
    fight the assist) and ``assist_effort``: ``-(gamma^2 + |u / max_correction_force|^2) / 2``
    (weight 0.05: help no more than needed).

    ## Episode end and info
    As ContourFollowing-v1; ``info`` also carries ``gamma`` and ``target_force``.

    ## Version history
    - v1: ``reset(seed=...)`` draws the start (a phase anywhere on the contour, a
      normal offset within 2 cm); no registered TimeLimit (the episode ends at
      ``episode_length``); a step after any end raises until ``reset``.
    - v0: first release (a fixed start), still registered.

    The full page: docs/envs/.
    """

    role_class = AssistantRole

    @classmethod
    def default_config(cls) -> dict:
        config = base_config()
        config["max_correction_force"] = 5.0  # [N]
        config["operator"]["type"] = "pursuit"
        config["reward"] = {
            "progress": 1.0,
            "contour_error": 1.0,
            "coordination": 0.1,
            "failure": 20.0,
            "human_effort": 0.2,
            "assist_effort": 0.05,
            "contour_error_scale": 0.05,
            "coordination_scale": 0.01,
        }
        return config
