"""AssistedContour: the agent is the assist (shared autonomy)."""

from __future__ import annotations

import copy

import numpy as np

from teleop_gym.config import ConfigError
from teleop_gym.controllers.layout import P_GAMMA, P_TARGET_FORCE
from teleop_gym.envs.base import FE, FH, FHAT, FORCE_SCALE, XM, XM_DOT, TeleopEnv, base_config
from teleop_gym.operators import OperatorView, make_operator

OPERATOR_DEFAULTS = {
    "type": "pursuit",  # pursuit (scripted human) | paper ((-sin t, -cos t))
    "pursuit": {
        "stiffness": 40.0,
        "damping": 10.0,
        "lookahead": 0.2,
        "delay": 0.1,
        "lag": 0.08,
        "tremor": 0.2,
        "max_force": 10.0,
    },
    "paper": {"amplitude": 1.0, "omega": 1.0},
}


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
    | 0 | assist gain gamma on the velocity field (SPEC 3b) | ``gamma = (a0 + 1) / 2`` in [0, 1] |
    | 1-2 | additive force on the target system's input | ``max_correction_force * a[1:3]`` [N] (5 N) |

    NaN or infinite actions raise ``ValueError``; actions outside the box are
    clipped and counted.

    ## Observation space
    ``Box(-inf, inf, (25,), float32)``: indices 0-19 as in ContourFollowing-v0, then

    | index | component | unit | scale |
    |---|---|---|---|
    | 20-21 | the operator's F_H as the controller knows it: measured (MIF, SP-SD+), estimated ``Fhat_1:2 + Fhat_3:4`` (UMIF) | N | 10 N |
    | 22-24 | previous action | 1 | 1 |

    ## Reward
    ``progress``, ``contour_error``, ``coordination`` and ``failure`` as in
    ContourFollowing-v0 (weights 1, 1, 0.1, 20), plus ``human_effort``:
    ``-(|F_H| / max_hand_force)^2`` (weight 0.2: the operator should not have to
    fight the assist) and ``assist_effort``: ``-(gamma^2 + |u / max_correction_force|^2) / 2``
    (weight 0.05: help no more than needed).

    ## Episode end and info
    As ContourFollowing-v0; ``info`` also carries ``gamma`` and ``target_force``.

    ## Version history
    - v0: first release.
    """

    action_size = 3

    @classmethod
    def default_config(cls) -> dict:
        config = base_config()
        config["max_correction_force"] = 5.0  # [N]
        config["operator"] = copy.deepcopy(OPERATOR_DEFAULTS)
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

    def _configure(self, config: dict) -> None:
        super()._configure(config)
        kind = config["operator"]["type"]
        if kind not in ("pursuit", "paper"):
            raise ConfigError(
                f"config key 'operator.type' = {kind!r} is not allowed: expected "
                "'pursuit' or 'paper'"
            )
        self.operator = make_operator(kind, **config["operator"][kind])

    def observation_names(self) -> list[str]:
        return super().observation_names() + [
            "FH_x",
            "FH_y",
            "action_gamma",
            "action_u_x",
            "action_u_y",
        ]

    def _reset_role(self) -> None:
        self.operator.reset(self.np_random, self.task)
        self.gamma = float(self.config["assist"]["gamma"])
        self.target_force = np.zeros(2)

    def _apply_action(self, action) -> None:
        self.gamma = 0.5 * (float(action[0]) + 1.0)
        self.target_force = self.config["max_correction_force"] * action[1:3]
        self.sim.params[P_GAMMA] = self.gamma
        self.sim.params[P_TARGET_FORCE : P_TARGET_FORCE + 2] = self.target_force
        row = self._last
        view = OperatorView(
            t=self.sim.t,
            dt=self.config["dt_agent"],
            xm=row[XM].copy(),
            xm_dot=row[XM_DOT].copy(),
            felt_force=row[FE].copy(),
            task=self.task,
        )
        force = self.operator.force(view)
        limit = self.config["max_hand_force"]
        norm = float(np.linalg.norm(force))
        if norm > limit:
            force = force * (limit / norm)
        self.sim.hand[0:2] = force
        self.hand_force = force

    def _role_observation(self, row) -> list:
        if self.config["controller"] == "umif":
            hand = row[FHAT[0:2]] + row[FHAT[2:4]]
        else:
            hand = row[FH]
        return [hand / FORCE_SCALE, self.previous_action]

    def _reward_terms(self, action, arc, distance, rows, terminated) -> dict:
        human = float(np.linalg.norm(self.hand_force)) / self.config["max_hand_force"]
        correction = self.target_force / self.config["max_correction_force"]
        return {
            **self._task_terms(arc, distance, rows, terminated),
            "human_effort": -(human**2),
            "assist_effort": -0.5 * (self.gamma**2 + float(correction @ correction)),
        }

    def _info(self, extra: dict) -> dict:
        info = super()._info(extra)
        info["gamma"] = getattr(self, "gamma", self.config["assist"]["gamma"])
        info["target_force"] = getattr(self, "target_force", np.zeros(2)).copy()
        return info
