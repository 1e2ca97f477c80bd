"""What both environments share: configuration, the build, the step, the metrics.

The environment is a thin adapter over :class:`teleop_gym.sim.Simulation` (DESIGN):
each ``step`` runs ``dt_agent / dt_control`` ticks of the sampled-data loop with the
agent's input held, in the chosen world, then reads the observation, the reward
terms and the ends from the ticks' log.  No physics lives here.
"""

from __future__ import annotations

import math
from pathlib import Path

import gymnasium as gym
import numpy as np

from teleop_gym.arms import inverse_kinematics
from teleop_gym.build import build_simulation
from teleop_gym.config import ConfigError, load_yaml, merge, require
from teleop_gym.contours import make_contour
from teleop_gym.controllers import CONTROLLERS
from teleop_gym.controllers.layout import P_GAMMA, P_TARGET_FORCE
from teleop_gym.envs.task import ContourTask
from teleop_gym.sim import COLUMN, LOG_WIDTH, STATUS_OK
from teleop_gym.world import WORLD_TYPES, advance_with_world, make_world, scene_names

TARGET_DAMPING = {"mif": 10.0, "umif": 2.0, "spsd": 10.0}  # [N s/m], see module world docs
FORCE_SCALE = 10.0  # [N] observation scale of forces
POSITION_SCALE = 1.0  # [m]
VELOCITY_SCALE = 1.0  # [m/s]


def _columns(*names):
    return [COLUMN[n] for n in names]


XM, XM_DOT = _columns("xm_x", "xm_y"), _columns("xm_dot_x", "xm_dot_y")
XS, XS_DOT = _columns("xs_x", "xs_y"), _columns("xs_dot_x", "xs_dot_y")
XID, XID_DOT = _columns("xid_x", "xid_y"), _columns("xid_dot_x", "xid_dot_y")
E11, E12 = _columns("e11_x", "e11_y"), _columns("e12_x", "e12_y")
FH, FE = _columns("FH_x", "FH_y"), _columns("FE_x", "FE_y")
FHAT = _columns("Fhat_1", "Fhat_2", "Fhat_3", "Fhat_4")
TAU_M, TAU_S = _columns("tau_m1", "tau_m2"), _columns("tau_s1", "tau_s2")


def base_config() -> dict:
    """The options both environments share, with their defaults."""
    return {
        "controller": "mif",  # mif | umif | spsd
        "dt_control": 1e-3,  # [s] control period (the tick)
        "dt_agent": 0.02,  # [s] agent period, an integer number of ticks
        "episode_length": 20.0,  # [s]
        "max_hand_force": 10.0,  # [N]
        "contour": {
            "shape": "circle",  # circle | ellipse | superellipse
            "center": [0.0, 0.0],  # [m]
            "radius": 1.0,  # [m] (circle; default half-axis of the others)
            "a": None,  # [m] half-axis along x (ellipse, superellipse)
            "b": None,  # [m] half-axis along y
            "exponent": 4.0,  # superellipse exponent (>= 2)
            "direction": 1.0,  # +1 counter-clockwise, -1 clockwise
            "pace": 0.25,  # [m/s] target speed along the contour (the field's c_o)
            "start_phase": math.pi / 2,  # [rad] polar angle of the start point
        },
        "assist": {"gamma": 0.0, "k_o": 3.0, "eps": 0.005, "mu": 20.0},
        "world": {
            "type": "free",  # free | paper_spring | groove | wall | obstacles | puck
            "stiffness": 0.3,  # [N/m] paper_spring
            "damping": 0.18,  # [N s/m] paper_spring
            "coupling": {"stiffness": None, "damping": None},  # pymunk scenes; null: scene's
        },
        "target": {"mass": 1.0, "damping": None, "stiffness": 0.0},  # damping null: per controller
        "gains": {name: dict(cls.default_gains) for name, cls in CONTROLLERS.items()}
        | {"umif": {**CONTROLLERS["umif"].default_gains, "target_input": "estimated_forces"}},
        "termination": {"max_contact_force": 50.0, "max_contour_error": 0.5},  # [N], [m]
        "randomize": {"enabled": False, "start_phase": math.pi, "offset": 0.02},  # [rad], [m]
    }


class TeleopEnv(gym.Env):
    """Base of the contour environments; subclasses define the agent's role."""

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 50}
    action_size = 2

    @classmethod
    def default_config(cls) -> dict:
        return base_config()

    def __init__(
        self,
        config: dict | str | Path | None = None,
        render_mode: str | None = None,
        preset: dict | None = None,
        **overrides,
    ):
        """``preset`` (a registered id's settings), then ``config`` (a dict or a YAML
        path), then keyword ``overrides`` are deep-merged over ``default_config()``."""
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode = {render_mode!r}; allowed: {self.metadata['render_modes']} or None"
            )
        if isinstance(config, (str, Path)):
            config = load_yaml(config)
        merged = merge(merge(self.default_config(), preset, "preset"), config, "config")
        self.render_mode = render_mode
        self._renderer = None
        self._configure(merge(merged, overrides, "config"))

    # -- configuration ------------------------------------------------------------------
    def _check(self, c: dict) -> None:
        require(
            c["controller"] in CONTROLLERS,
            "controller",
            c["controller"],
            f"one of {sorted(CONTROLLERS)}",
        )
        for key in ("dt_control", "dt_agent", "episode_length", "max_hand_force"):
            require(c[key] > 0, key, c[key], "> 0")
        ticks = c["dt_agent"] / c["dt_control"]
        require(
            abs(ticks - round(ticks)) < 1e-9 and round(ticks) >= 1,
            "dt_agent",
            c["dt_agent"],
            f"an integer multiple of dt_control = {c['dt_control']}",
        )
        require(c["contour"]["pace"] > 0, "contour.pace", c["contour"]["pace"], "> 0 [m/s]")
        require(
            c["contour"]["direction"] in (1.0, -1.0),
            "contour.direction",
            c["contour"]["direction"],
            "+1 or -1",
        )
        worlds = list(WORLD_TYPES) + scene_names()
        require(c["world"]["type"] in worlds, "world.type", c["world"]["type"], f"one of {worlds}")
        for key, value in c["termination"].items():
            require(value > 0, f"termination.{key}", value, "> 0")
        for key, value in c["reward"].items():
            if key.endswith("_scale"):
                require(value > 0, f"reward.{key}", value, "> 0 (a scale divides the term)")
        if "max_correction_force" in c:
            require(
                c["max_correction_force"] > 0,
                "max_correction_force",
                c["max_correction_force"],
                "> 0 [N]",
            )

    def _configure(self, config: dict) -> None:
        self._check(config)
        self.config = config
        c = config
        ct = c["contour"]
        try:
            contour = make_contour(
                ct["shape"], ct["center"], ct["radius"], ct["a"], ct["b"], ct["exponent"]
            )
        except ValueError as error:
            raise ConfigError(f"contour: {error}") from None
        self.task = ContourTask(contour, ct["direction"], ct["pace"])
        self.ticks_per_step = int(round(c["dt_agent"] / c["dt_control"]))
        self.max_steps = int(round(c["episode_length"] / c["dt_agent"]))
        self.metadata = {**self.metadata, "render_fps": int(round(1.0 / c["dt_agent"]))}
        damping = c["target"]["damping"]
        if damping is None:
            damping = TARGET_DAMPING[c["controller"]]
        self.sim = build_simulation(
            {
                "controller": c["controller"],
                "dt_control": c["dt_control"],
                "duration": c["episode_length"],
                "target": {
                    "mass": c["target"]["mass"],
                    "damping": float(damping),
                    "stiffness": c["target"]["stiffness"],
                    "start": "aligned",
                },
                "assist": {
                    "gamma": c["assist"]["gamma"],
                    "k_o": c["assist"]["k_o"],
                    "eps": c["assist"]["eps"],
                    "c_o": ct["pace"],
                    "mu": c["assist"]["mu"],
                    "direction": ct["direction"],
                    "contour": {
                        k: ct[k] for k in ("shape", "center", "radius", "a", "b", "exponent")
                    },
                },
                "gains": {c["controller"]: c["gains"][c["controller"]]},
                "operator": {"type": "none"},
                "world": {"type": "free"},
            },
            warn=False,
        )
        w = c["world"]
        options = {}
        if w["type"] == "paper_spring":
            options = {"stiffness": w["stiffness"], "damping": w["damping"]}
        elif w["type"] in scene_names():
            coupling = {k: float(v) for k, v in w["coupling"].items() if v is not None}
            options = (
                {"coupling": coupling, "dt": c["dt_control"]}
                if coupling
                else {"dt": c["dt_control"]}
            )
        self.world = make_world(w["type"], contour=contour, **options)
        self._log = np.zeros((self.ticks_per_step, LOG_WIDTH))
        self.action_space = gym.spaces.Box(-1.0, 1.0, (self.action_size,), np.float32)
        size = len(self.observation_names())
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (size,), np.float32)

    # -- the episode ----------------------------------------------------------------------
    def _start_joints(self) -> np.ndarray:
        c = self.config
        phase = c["contour"]["start_phase"]
        offset = 0.0
        if c["randomize"]["enabled"]:
            phase += self.np_random.uniform(-1, 1) * c["randomize"]["start_phase"]
            offset = self.np_random.uniform(-1, 1) * c["randomize"]["offset"]
        from teleop_gym.world.pymunk_scene import contour_point

        start, _ = contour_point(self.task.contour, phase, offset)
        q, ok = inverse_kinematics(self.sim.arm_master.vector, start, 1.0)
        if not ok or abs(math.sin(q[1])) < 2 * self.sim.singularity_margin:
            raise ConfigError(
                f"contour start point {start.tolist()} is outside the arms' "
                f"workspace (reach {self.sim.arm_master.reach} m)"
            )
        return np.array([q[0], q[1], 0.0, 0.0, q[0], q[1], 0.0, 0.0])

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if options:
            unknown = sorted(set(options) - {"config"})
            if unknown:
                raise ValueError(f"unknown reset option(s) {unknown}; allowed: ['config']")
            self._configure(merge(self.config, options["config"], "config"))
        self.sim.params[P_GAMMA] = self.config["assist"]["gamma"]
        self.sim.params[P_TARGET_FORCE : P_TARGET_FORCE + 2] = 0.0
        self.sim.hand[:] = 0.0
        self.sim.reset(self._start_joints())
        self.world.reset(self.np_random, start=self.sim.slave_position())
        self._reset_role()
        self.steps = 0
        self.previous_action = np.zeros(self.action_size)
        self.clipped_actions = 0
        self.position = self.sim.slave_position()
        self.metrics = {
            "arc_length_m": 0.0,
            "progress_laps": 0.0,
            "contour_error_max_m": 0.0,
            "contour_error_sq_sum": 0.0,
            "tracking_error_max_m": 0.0,
            "coordination_error_max_m": 0.0,
            "passivity": 0.0,
            "passivity_min": 0.0,
            "peak_tau_master_Nm": np.zeros(2),
            "peak_tau_slave_Nm": np.zeros(2),
            "peak_contact_force_N": 0.0,
            "score": 0.0,
        }
        self._last = self._initial_row()
        self._perimeter = self.task.perimeter()
        observation = self._observation(self._last)
        if self.render_mode == "human":
            self.render()
        return observation, self._info({})

    def _initial_row(self) -> np.ndarray:
        row = np.zeros(LOG_WIDTH)
        row[XM], row[XS] = self.sim.master_position(), self.sim.slave_position()
        row[XID] = self.sim.cstate[0:2]
        row[FE] = self.world.force(row[XS], np.zeros(2))  # the arms start at rest
        return row

    def _check_action(self, action) -> np.ndarray:
        a = np.asarray(action, dtype=np.float64).reshape(-1)
        if a.shape != (self.action_size,):
            raise ValueError(
                f"action has shape {np.shape(action)}; expected ({self.action_size},) in [-1, 1]"
            )
        if not np.all(np.isfinite(a)):
            raise ValueError(f"action {a.tolist()} is not finite; expected values in [-1, 1]")
        clipped = np.clip(a, -1.0, 1.0)
        if np.any(clipped != a):
            self.clipped_actions += 1
        return clipped

    def step(self, action):
        if self.sim.status != STATUS_OK:
            raise RuntimeError("step() after the episode ended: call reset()")
        a = self._check_action(action)
        self._apply_action(a)
        done = advance_with_world(self.sim, self.world, self.ticks_per_step, self._log)
        rows = self._log[:done]
        if done:
            self._last = rows[-1].copy()
        features = self.task.features(self._last[XS])
        distance = features[0]
        self._update_metrics(rows, distance)
        new_position = self._last[XS].copy()
        arc = self.task.arc_progress(self.position, new_position)
        self.position = new_position
        self.metrics["arc_length_m"] += arc
        self.metrics["progress_laps"] = self.metrics["arc_length_m"] / self._perimeter
        self.steps += 1
        reason = self._termination(rows, distance)
        terminated = reason is not None
        truncated = not terminated and self.steps >= self.max_steps
        terms = self._reward_terms(a, arc, distance, rows, terminated)
        weights = self.config["reward"]
        reward = float(sum(weights[k] * v for k, v in terms.items()))
        self.metrics["score"] += reward
        self.previous_action = a
        extra = {
            "reward_terms": terms,
            "reward_weights": {k: weights[k] for k in terms},
            "ticks": done,
        }
        if terminated or truncated:
            extra["termination_reason"] = reason if terminated else "time_limit"
        observation = self._observation(self._last, features)
        if self.render_mode == "human":
            self.render()
        return observation, reward, terminated, truncated, self._info(extra)

    def _termination(self, rows, distance) -> str | None:
        if self.sim.status != STATUS_OK:
            return self.sim.reason
        limits = self.config["termination"]
        if len(rows) and np.linalg.norm(rows[:, FE], axis=1).max() > limits["max_contact_force"]:
            return "contact_force_limit"
        if abs(distance) > limits["max_contour_error"]:
            return "left_contour"
        return None

    def _update_metrics(self, rows, distance: float) -> None:
        m = self.metrics
        m["contour_error_max_m"] = max(m["contour_error_max_m"], abs(distance))
        m["contour_error_sq_sum"] += distance**2
        if not len(rows):
            return
        m["tracking_error_max_m"] = max(
            m["tracking_error_max_m"], float(np.linalg.norm(rows[:, E11], axis=1).max())
        )
        m["coordination_error_max_m"] = max(
            m["coordination_error_max_m"], float(np.linalg.norm(rows[:, E12], axis=1).max())
        )
        m["passivity"] = float(rows[-1, COLUMN["P"]])
        m["passivity_min"] = min(m["passivity_min"], float(rows[:, COLUMN["P"]].min()))
        m["peak_tau_master_Nm"] = np.maximum(m["peak_tau_master_Nm"], np.abs(rows[:, TAU_M]).max(0))
        m["peak_tau_slave_Nm"] = np.maximum(m["peak_tau_slave_Nm"], np.abs(rows[:, TAU_S]).max(0))
        m["peak_contact_force_N"] = max(
            m["peak_contact_force_N"], float(np.linalg.norm(rows[:, FE], axis=1).max())
        )

    def _info(self, extra: dict) -> dict:
        m = dict(self.metrics)
        m["contour_error_rms_m"] = math.sqrt(m.pop("contour_error_sq_sum") / max(self.steps, 1))
        info = {
            "t": self.sim.t,
            "metrics": m,
            "clipped_actions": self.clipped_actions,
            "F_H": self._last[FH].copy(),
            "F_E": self._last[FE].copy(),
        }
        if self.config["controller"] == "umif":
            info["Fhat"] = self._last[FHAT].copy()
        if not self.world.static:
            info["world"] = self.world.info()
        info.update(extra)
        return info

    # -- observation ------------------------------------------------------------------
    def observation_names(self) -> list[str]:
        return [
            "xm_x",
            "xm_y",
            "xm_dot_x",
            "xm_dot_y",
            "xs_x",
            "xs_y",
            "xs_dot_x",
            "xs_dot_y",
            "xid_x",
            "xid_y",
            "xid_dot_x",
            "xid_dot_y",
            "contour_distance",
            "tangent_x",
            "tangent_y",
            "phase_cos",
            "phase_sin",
            "progress",
            "FE_x",
            "FE_y",
        ]

    def _environment_force_seen(self, row) -> np.ndarray:
        """F_E as the controller knows it: measured (MIF, SP-SD+) or estimated (UMIF)."""
        if self.config["controller"] == "umif":
            return -row[FHAT[2:4]]
        return row[FE]

    def _base_observation(self, row, features) -> list:
        distance, tangent, phase = features
        return [
            row[XM] / POSITION_SCALE,
            row[XM_DOT] / VELOCITY_SCALE,
            row[XS] / POSITION_SCALE,
            row[XS_DOT] / VELOCITY_SCALE,
            row[XID] / POSITION_SCALE,
            row[XID_DOT] / VELOCITY_SCALE,
            [distance / self.config["reward"]["contour_error_scale"]],
            tangent,
            [math.cos(phase), math.sin(phase)],
            [self.metrics["progress_laps"]],
            self._environment_force_seen(row) / FORCE_SCALE,
        ]

    def _observation(self, row, features=None) -> np.ndarray:
        """The observation at a log row; ``features`` are the slave's contour features."""
        if features is None:
            features = self.task.features(row[XS])
        parts = self._base_observation(row, features) + self._role_observation(row)
        return np.concatenate([np.asarray(p, dtype=np.float64) for p in parts]).astype(np.float32)

    # -- rendering ------------------------------------------------------------------------
    def render(self):
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode= to make")
            return None
        if self._renderer is None:
            from teleop_gym.render import Renderer

            self._renderer = Renderer(self.render_mode, self.metadata["render_fps"])
        return self._renderer.draw(self)

    def close(self):
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    def __getstate__(self):
        state = self.__dict__.copy()
        state["_renderer"] = None
        return state

    # -- the role (subclasses) --------------------------------------------------------------
    def _reset_role(self) -> None:
        pass

    def _apply_action(self, action: np.ndarray) -> None:
        raise NotImplementedError

    def _role_observation(self, row) -> list:
        return [self.previous_action]

    def _reward_terms(self, action, arc, distance, rows, terminated) -> dict:
        raise NotImplementedError

    def _task_terms(self, arc, distance, rows, terminated) -> dict:
        """The terms every role shares: progress at the pace, contour error,
        coordination error over the step's ticks, failure."""
        r = self.config["reward"]
        pace_step = self.task.pace * self.config["dt_agent"]
        coordination = float(np.linalg.norm(rows[:, E12], axis=1).max()) if len(rows) else 0.0
        return {
            "progress": float(np.clip(arc / pace_step, -1.0, 1.0)),
            "contour_error": -abs(distance) / r["contour_error_scale"],
            "coordination": -coordination / r["coordination_scale"],
            "failure": -1.0 if terminated else 0.0,
        }
