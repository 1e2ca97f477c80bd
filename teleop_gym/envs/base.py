"""What every environment is: a simulator, a task and the agent's role.

``TeleopEnv`` composes, as panda-gym composes a robot and a task:

- the **simulator** (:class:`teleop_gym.simulation.sim.Simulation`, from the same
  :func:`teleop_gym.simulation.build.build_resolved` the reproductions use);
- the **task** (:class:`teleop_gym.envs.task.EpisodeTask`: contour features,
  progress, shared reward terms, termination, metrics);
- the **role** (:mod:`teleop_gym.envs.roles`: action space, how an action reaches
  the plant, the role's observations and reward terms).

No physics lives here.  The configuration is the simulation schema of
:func:`teleop_gym.simulation.build.default_config` plus the task and role keys below.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path

import gymnasium as gym
import numpy as np

from teleop_gym.core.config import ConfigError, load_yaml, merge, require, upgrade
from teleop_gym.envs.assist_step import AssistStep
from teleop_gym.envs.operator_step import CompiledOperatorStep
from teleop_gym.envs.roles import Role
from teleop_gym.envs.task import R_OBSERVATION, EpisodeTask, result_features
from teleop_gym.model.contours import contour_point
from teleop_gym.model.loop import STATUS_OK
from teleop_gym.simulation.build import (
    build_operator,
    build_resolved,
    check_config,
    contour_start_joints,
)
from teleop_gym.simulation.build import (
    default_config as simulation_config,
)


def base_config() -> dict:
    """The simulation schema with the environments' defaults, and the task keys."""
    config = simulation_config()
    config = merge(
        config,
        {
            "initial": {"placement": "contour"},
            "target_system": {"start": "aligned"},
            "velocity_field": {"gamma": 0.0},
            "gains": {"umif": {"target_input": "estimated_forces"}},
            "operator": {"type": "none"},
            "world": {"type": "free"},
            "episode_length": 30.0,  # [s]: more than a lap of the paper circle at the pace
        },
    )
    config["target_system"]["damping"] = None  # null: the controller's default
    config["max_hand_force"] = 10.0  # [N]
    config["termination"] = {"max_contact_force": 50.0, "max_contour_error": 0.5}  # [N], [m]
    # reset(seed=...) draws the start: a phase within +-start_phase of contour.start_phase
    # (pi: anywhere) and a normal offset within +-offset
    config["randomize"] = {"enabled": True, "start_phase": np.pi, "offset": 0.02}  # [rad], [m]
    # full: every documented info entry each step; lean: what Gymnasium, stable-baselines3
    # and the suite's wrappers read (the termination reason and, at the episode's end,
    # its metrics); observations, rewards and ends are the same (docs/configuration.md)
    config["info_level"] = "full"
    return config


INFO_LEVELS = ("full", "lean")


REAL_KINDS = "fiu"  # numpy dtype kinds of real numbers: float, signed and unsigned int


def checked_actions(action, shape: tuple, copy: bool = False) -> np.ndarray:
    """``action`` as float64 of exactly ``shape`` (a new array with ``copy``), or a
    ``ValueError`` that names the shape and type received and those expected (no
    reshaping: a (2, 1) action for a (2,) space is a mistake, not a vector; strings,
    booleans and complex numbers are refused)."""
    try:
        a = np.asarray(action)
    except ValueError:  # a ragged list: numpy's "inhomogeneous shape"
        raise ValueError(
            f"action {action!r} is ragged; expected shape {shape} of real numbers in [-1, 1]"
        ) from None
    if a.shape != shape or a.dtype.kind not in REAL_KINDS:
        got = f"shape {a.shape} and dtype {a.dtype}"
        raise ValueError(f"action has {got}; expected shape {shape} of real numbers in [-1, 1]")
    return a.astype(np.float64, copy=copy)


PROBE_SECONDS = 0.1  # [s] the start run at construction (:func:`probe_start`)
PROBE_FAILURES = ("runaway", "non_finite")  # stops that no episode of the config gets past


def changed_keys(config: dict, defaults: dict, prefix: str = "") -> list[str]:
    """The dotted keys whose numbers differ from ``defaults`` (for an error's hint)."""
    out = []
    for key, value in config.items():
        name = f"{prefix}{key}"
        base = defaults.get(key) if isinstance(defaults, dict) else None
        if isinstance(value, dict):
            out += changed_keys(value, base if isinstance(base, dict) else {}, f"{name}.")
        elif isinstance(value, (int, float)) and not isinstance(value, bool) and value != base:
            out.append(f"{name} = {value:g}")
        elif isinstance(value, list) and value != base:
            out.append(f"{name} = {value!r}")
    return out


def probe_start(config: dict, sim, defaults: dict) -> None:
    """Run ``sim`` (a fresh one, built for this) from the config's start for
    PROBE_SECONDS twice, with no hand force and with ``max_hand_force`` along the
    contour; a ``runaway`` or ``non_finite`` stop there is a config that no episode
    gets past: ConfigError with the keys changed from the defaults. The analytic
    ranges (:func:`teleop_gym.simulation.build.check_sampled_loop`) come first; this
    catches what they cannot say (a hand force or target mass the loop cannot hold)."""
    ticks = max(1, int(round(PROBE_SECONDS / config["dt_control"])))
    sim.operator = None  # the probe holds the hand itself
    for scale in (0.0, 1.0):
        sim.reset()
        tangent = sim.task.features(sim.master_position())[1]
        force = scale * config["max_hand_force"] * tangent
        sim.set_hand_force(force)
        sim.advance(ticks)
        if sim.reason in PROBE_FAILURES:
            hand = f"F_H = {scale * config['max_hand_force']:g} N along the contour"
            keys = changed_keys(config, defaults) or ["none"]
            raise ConfigError(
                f"this config cannot run: from its start, with {hand}, the loop stops with "
                f"{sim.reason!r} after {sim.t:.3g} s; keys changed from the defaults: "
                f"{', '.join(keys)} (the ranges that run: docs/configuration.md)"
            )


class TeleopEnv(gym.Env):
    """Base of the contour environments; subclasses choose the role and its defaults."""

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 50}
    role_class: type[Role] = Role
    task_class = EpisodeTask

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
        path), then keyword ``overrides`` are deep-merged over ``default_config()``.

        :param config: the id's config over its defaults (docs/configuration.md)
        :param render_mode: ``human`` (a window), ``rgb_array`` or None
        :param preset: a registered id's settings, merged first
        :param overrides: keys merged last, as ``config``'s
        """
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode = {render_mode!r}; allowed: {self.metadata['render_modes']} or None"
            )
        if isinstance(config, (str, Path)):
            config = load_yaml(config)
        merged = merge(self.default_config(), upgrade(preset), "preset")
        merged = merge(merged, upgrade(config), "config")
        self.render_mode = render_mode
        self._renderer = None
        self._ended = None  # why the episode ended, or None; "no reset yet" before the first
        self._configure(merge(merged, upgrade(overrides), "config"))
        self._ended = "no reset yet"
        self.episodes = 0  # resets so far

    # -- configuration ------------------------------------------------------------------
    def _check(self, c: dict) -> None:
        check_config(c)
        level = c["info_level"]
        require(level in INFO_LEVELS, "info_level", level, f"one of {list(INFO_LEVELS)}")
        require(c["max_hand_force"] > 0, "max_hand_force", c["max_hand_force"], "> 0 [N]")
        require(
            c["episode_length"] >= c["dt_agent"],
            "episode_length",
            c["episode_length"],
            f">= dt_agent = {c['dt_agent']:g} s (at least one step)",
        )
        for key, value in c["termination"].items():
            require(value > 0, f"termination.{key}", value, "> 0")
        for key, value in c["reward"].items():
            if key.endswith("_scale"):
                require(value > 0, f"reward.{key}", value, "> 0 (a scale divides the term)")
        if "human_presets" in c:
            from teleop_gym.core.resources import config_names

            presets = c["human_presets"]
            known = config_names("operators")
            require(
                isinstance(presets, list) and all(p in known for p in presets),
                "human_presets",
                presets,
                f"a list of presets of configs/operators/: {known} (empty: operator.human as given)",
            )
            require(
                not presets or c["operator"]["type"] == "human",
                "human_presets",
                presets,
                f"[] unless operator.type is 'human' (it is {c['operator']['type']!r})",
            )
        for key, unit in (("gain", "1/s"), ("force", "N/s")):  # the assist's lever rates
            if "assist_rates" in c:
                value = c["assist_rates"][key]
                require(value > 0, f"assist_rates.{key}", value, f"> 0 [{unit}] (a lever's rate)")
        if "max_correction_force" in c:
            require(
                c["max_correction_force"] > 0,
                "max_correction_force",
                c["max_correction_force"],
                "> 0 [N]",
            )

    @staticmethod
    def _check_starts(config: dict, sim) -> None:
        """Every start that reset may draw is inside the workspace and inside the
        termination limits, and some are clear of the scene: checked once, for all
        seeds (reset draws among the clear ones)."""
        r, limit = config["randomize"], config["termination"]["max_contour_error"]
        require(
            0 <= r["offset"] < 0.5 * limit,
            "randomize.offset",
            r["offset"],
            f">= 0 and < termination.max_contour_error / 2 = {0.5 * limit:g} [m]",
        )
        require(
            0 <= r["start_phase"] <= np.pi,
            "randomize.start_phase",
            r["start_phase"],
            "in [0, pi] [rad]",
        )
        phase0 = config["contour"]["start_phase"]
        starts = [(phase0, 0.0)]
        if r["enabled"]:
            phases = phase0 + np.linspace(-r["start_phase"], r["start_phase"], 73)
            starts = [(p, o) for p in phases for o in (-r["offset"], 0.0, r["offset"])]
        overlaps = getattr(sim.world, "overlaps", None)
        free = 0
        for phase, offset in starts:
            where = (
                f"the start at phase {phase:.3g} rad, offset {offset:+.3g} m (randomize)"
                if r["enabled"]
                else "the start"
            )
            try:
                contour_start_joints(
                    sim.arm_master, sim.task.contour, phase, offset, sim.singularity_margin
                )
            except ConfigError as error:
                raise ConfigError(f"{where}: {error}") from None
            point = contour_point(sim.task.contour, phase, offset)[0]
            free += overlaps is None or not overlaps(point)
        if free == 0:
            raise ConfigError(
                f"every start puts the proxy inside the shapes of world {sim.world.name!r}: "
                "change contour.start_phase, or lower randomize.offset"
            )

    def _drawn_human(self):
        """The human of this episode, drawn from ``operator.population``: its type in
        ``human_preset``, its drawn options in ``human_draw``; the config's
        ``operator.human`` under them, its pilot around it."""
        from teleop_gym.operators import make_operator, wrap_pilot
        from teleop_gym.operators.population import draw_human

        self.human_preset, self.human_draw = draw_human(self.population, self.np_random)
        operator = self.config["operator"]
        options = {**operator["human"], **self.human_draw}
        try:
            return wrap_pilot(make_operator("human", **options), operator["pilot"])
        except (TypeError, ValueError) as error:
            raise ConfigError(f"operator.population {self.population.name!r}: {error}") from None

    def _configure(self, config: dict) -> None:
        """Check the whole config and build everything from it, then take it: a
        config that fails leaves the environment as it was."""
        self._check(config)
        sim = build_resolved(config, warn=False)
        self._check_starts(config, sim)
        probe_start(config, build_resolved(config, warn=False), self.default_config())
        task = self.task_class(sim, config)
        role = self.role_class(config)
        humans = {}  # one operator per preset, drawn per episode at reset
        for name in config.get("human_presets") or ():
            humans[name] = build_operator(
                merge(config, {"operator": {"human": {"preset": name}}}, "human_presets")
            )
        population = config["operator"].get("population")
        if population is not None:  # a human drawn per episode (docs/operators.md)
            from teleop_gym.operators.population import load_population, population_file

            version = config["operator"].get("population_version", 1)
            population = load_population(population, population_file(version))
        ticks_per_step = int(round(config["dt_agent"] / config["dt_control"]))
        self.population = population
        self.config, self.sim, self.episode_task, self.role = config, sim, task, role
        self.lean_info = config["info_level"] == "lean"
        self.humans = humans
        self.reward_weights = dict(config["reward"])
        if hasattr(task, "resolve_weights"):
            self.reward_weights = task.resolve_weights(config["reward"])
        self.human_preset = config["operator"].get("human", {}).get("preset") if humans else None
        self.human_draw: dict | None = None  # the episode's drawn options (a population)
        self.ticks_per_step = ticks_per_step
        self.max_steps = int(round(config["episode_length"] / config["dt_agent"]))
        self.metadata = {**self.metadata, "render_fps": int(round(1.0 / config["dt_agent"]))}
        self._log = sim.new_log(ticks_per_step)
        self.action_size = role.action_size
        self.action_space = gym.spaces.Box(-1.0, 1.0, (role.action_size,), np.float32)
        size = len(self.observation_names())
        low, high = self.observation_bounds
        self.observation_space = gym.spaces.Box(low, high, (size,), np.float32)
        self.hand_columns = sim.signal_index("FH")
        self._fh, self._fe = sim.column["FH_x"], sim.column["FE_x"]  # (x, y) adjacent columns
        self.slave_columns = sim.signal_index("xs")
        self.slave_velocity_columns = sim.signal_index("xs_dot")
        self.target_columns = sim.signal_index("xid")
        # what Simulation.operator_view reads of a row with no channel: xm, xm', xs, xs'
        self._human_view_columns = np.array(
            [c for k in ("xm", "xm_dot", "xs", "xs_dot") for c in sim.signal_index(k)]
        )
        # the step as one compiled call, where this environment's step has one
        self._compiled_form = CompiledOperatorStep.of(self, TeleopEnv) or AssistStep.of(
            self, TeleopEnv
        )
        self._compiled = self._compiled_form is not None

    @property
    def compiled_step(self) -> bool:
        """Whether a step is one compiled call: an operator's in a static world or a
        pymunk scene (:mod:`teleop_gym.envs.operator_step`), or an assistant's of a
        scripted human in a static world (:mod:`teleop_gym.envs.assist_step`), with no
        channel or at the master site of one (the delay ids,
        :mod:`teleop_gym.envs.site_step`). Set it False to step in Python (the same
        bits), for example to wrap
        ``Simulation.advance_into``; a reset with a config chooses again."""
        return self._compiled

    @compiled_step.setter
    def compiled_step(self, value: bool) -> None:
        if value and self._compiled_form is None:
            raise ValueError(
                "compiled_step = True: this environment's step has no compiled form (an "
                "operator's in a static world or a pymunk scene, or an assistant's of a "
                "scripted human in a static world, with no channel or at the master site "
                "of one)"
            )
        self._compiled = bool(value)

    @property
    def world(self):
        return self.sim.world

    @property
    def task(self):
        """The contour, its direction and pace (:class:`teleop_gym.model.contour_task.ContourTask`)."""
        return self.sim.task

    @property
    def last_row(self) -> np.ndarray:
        """The log row of the last tick (or of the start)."""
        return self.sim.last_row

    # -- the episode ----------------------------------------------------------------------
    def _start_joints(self) -> np.ndarray:
        """The start: fixed, or drawn from the seed among the starts clear of the scene."""
        c = self.config
        phase = c["contour"]["start_phase"]
        offset = 0.0
        overlaps = getattr(self.world, "overlaps", None)
        if c["randomize"]["enabled"]:
            for _ in range(1000):
                phase = c["contour"]["start_phase"]
                phase += self.np_random.uniform(-1, 1) * c["randomize"]["start_phase"]
                offset = self.np_random.uniform(-1, 1) * c["randomize"]["offset"]
                if overlaps is None or not overlaps(
                    contour_point(self.task.contour, phase, offset)[0]
                ):
                    break
            else:
                raise ConfigError(f"no start clear of world {self.world.name!r} in 1000 draws")
        return contour_start_joints(
            self.sim.arm_master, self.task.contour, phase, offset, self.sim.singularity_margin
        )

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        if options:  # first, so that a config that fails changes nothing, the seed neither
            if not isinstance(options, Mapping):
                raise ValueError(
                    f"reset options {options!r}: expected a mapping such as "
                    "{'config': {...}}, got a " + type(options).__name__
                )
            unknown = sorted(map(str, set(options) - {"config"}))
            if unknown:
                raise ValueError(f"unknown reset option(s) {unknown}; allowed: ['config']")
            self._configure(merge(self.config, upgrade(options["config"]), "config"))
        super().reset(seed=seed)
        self.episodes += 1
        sim = self.sim
        sim.set_gamma(self.config["velocity_field"]["gamma"])
        sim.set_target_force(np.zeros(2))
        sim.set_hand_force(np.zeros(2))
        if self.humans:  # this episode's human
            names = list(self.humans)
            self.human_preset = names[int(self.np_random.integers(len(names)))]
            sim.operator = self.humans[self.human_preset]
        elif self.population is not None:  # this episode's human, drawn from the population
            sim.operator = self._drawn_human()
        self.role.reset(self)  # its levers in force before the target system starts
        sim.reset(self._start_joints(), rng=self.np_random)
        self.role.start(self)
        self.episode_task.reset(*self.role.intent(self))
        self.steps = 0
        self.previous_action = np.zeros(self.action_size)
        self.clipped_actions = 0
        self._ended = None
        self.last_features = self.episode_task.features(self.last_row)
        observation = self._observation(self.last_row, self.last_features)
        if self.render_mode == "human":
            self.render()
        return observation, self._info({})

    def _check_action(self, action) -> np.ndarray:
        """``action`` as a new float64 array, clipped to [-1, 1] (counted in
        ``clipped_actions``); a ``ValueError`` for a wrong shape or type, or a value
        that is not finite."""
        a = checked_actions(action, (self.action_size,), copy=True)  # not the caller's
        values = a.tolist()
        for x in values:  # a few floats: Python's own comparisons beat numpy's calls
            if not -1.0 <= x <= 1.0:  # out of range, or NaN
                return self._clipped_action(values)
        return a

    def _clipped_action(self, values: list) -> np.ndarray:
        """:meth:`_check_action` where a value is outside [-1, 1] or not a number."""
        if not all(math.isfinite(x) for x in values):
            raise ValueError(f"action {values} is not finite; expected values in [-1, 1]")
        self.clipped_actions += 1
        return np.array([min(max(x, -1.0), 1.0) for x in values])

    def step(self, action):
        if self._compiled and self.sim.status == STATUS_OK:
            out = self._compiled_form(self, action)  # None: not this step (below)
            if out is not None:
                return out
        a = self._begin_step(action)
        done = self.sim.advance_into(self.ticks_per_step, self._log)  # the loop runs its ticks
        return self._end_step(a, done)

    def _refuse_ended(self) -> None:
        if self._ended is not None:
            raise RuntimeError(
                f"step() after the episode ended ({self._ended}): call reset() first"
            )

    def _begin_step(self, action) -> np.ndarray:
        """The first part of a step: the checked action's levers reach the plant."""
        self._refuse_ended()
        a = self._check_action(action)
        self.role.apply(a, self)  # the agent's lever reaches the plant
        return a

    def _end_step(self, a: np.ndarray, done: int):
        """The rest of a step, after the simulator ran ``done`` ticks into ``_log``:
        the task's arithmetic in one compiled call (:meth:`EpisodeTask.step`), then the
        role's terms, the reward, the ends and the info."""
        result = self.episode_task.step(self._log[:done], self.last_row, self.sim.t)
        return self._end_step_after_task(a, done, result)

    def _end_step_after_task(self, a: np.ndarray, done: int, result: np.ndarray):
        """:meth:`_end_step` after the task's compiled step wrote ``result`` (the
        vector environment runs that step for all copies at once)."""
        rows = self.step_rows = self._log[:done]
        task = self.episode_task
        self.last_features = result_features(result)
        distance = self.last_features[0]
        self.steps += 1
        reason = task.termination(rows, distance)
        terminated = reason is not None
        truncated = not terminated and self.steps >= self.max_steps
        terms = self.role.terms(self, a, task.terms(result, terminated))
        return self._finish_step(a, done, terms, reason, terminated, truncated, result)

    def _finish_step(self, a, done, terms, reason, terminated, truncated, result=None):
        """The reward from the terms, the observation, the ends and the info."""
        task, weights = self.episode_task, self.reward_weights
        if terminated and hasattr(task, "failure"):
            terms["failure"] = task.failure(terms, weights, self.steps)
        reward = float(sum(weights[k] * v for k, v in terms.items()))
        if self.role.intent_may_change and hasattr(task, "set_intent"):  # a human's mind
            task.set_intent(*self.role.intent(self))
        task.add_return(reward)
        self.previous_action = a
        lean = self.lean_info
        extra = (
            {}
            if lean
            else {
                "reward_terms": terms,
                "reward_weights": {k: weights[k] for k in terms},
                "ticks": done,
            }
        )
        if result is None:
            observation = self._observation(self.last_row, self.last_features)
        else:  # the task's part is in the step's result already
            observation = self._observation_from(result[R_OBSERVATION:], self.last_row)
        # a NaN or infinity reaches the float64 sum (float32 entries cannot overflow it)
        if not (math.isfinite(observation.sum(dtype=np.float64)) and math.isfinite(reward)):
            # a safety net behind the simulator's own checks: never hand out NaN
            terminated, truncated, reason = True, False, "non_finite"
            observation = np.nan_to_num(observation, nan=0.0, posinf=1e6, neginf=-1e6)
            if not np.isfinite(reward):
                reward = -float(weights["failure"])
        if terminated or truncated:
            extra["termination_reason"] = reason if terminated else "time_limit"
            self._ended = extra["termination_reason"]
        if self.render_mode == "human":
            self.render()
        info = self._lean_info(extra) if lean else self._info(extra)
        return observation, reward, terminated, truncated, info

    def _lean_info(self, extra: dict) -> dict:
        """``info_level: lean``: nothing during the episode; at its end the termination
        reason and the episode's metrics (as the full info has them)."""
        if "termination_reason" in extra:
            extra["metrics"] = self.episode_task.metrics_view(self.steps)
        return extra

    @property
    def metrics(self) -> dict:
        return self.episode_task.metrics

    def _info(self, extra: dict) -> dict:
        sim, row = self.sim, self.last_row
        info = {
            "t": sim.t,
            "metrics": self.episode_task.metrics_view(self.steps),
            "clipped_actions": self.clipped_actions,
            "F_H": row[self._fh : self._fh + 2].copy(),
            "F_E": row[self._fe : self._fe + 2].copy(),
        }
        signals = sim.controller.log_signals
        if signals:
            info["controller_signals"] = {name: float(row[sim.column[name]]) for name in signals}
        if not self.world.static:
            info["world"] = self.world.info()
        if self.humans or self.population is not None:
            info["human_preset"] = self.human_preset  # with a population: the type
        if sim.channel is not None:  # the episode's packets and energies (docs/scoring.md)
            info["channel"] = sim.channel_metrics()
        info.update(self.role.info())
        info.update(extra)
        return info

    # -- observation ------------------------------------------------------------------
    observation_bounds = (-1.0, 1.0)  # every entry is squashed or clipped into [-1, 1]

    def observation_names(self) -> list[str]:
        return list(self.task_class.observation_names) + self.role.observation_names()

    def task_observation(self, row, features=None) -> np.ndarray:
        """The observation's task part (docs/envs/) at a log row."""
        if features is None:
            features = self.episode_task.features(row)
        return self.episode_task.observation(row, features, self.sim.t).astype(np.float32)

    def _observation(self, row, features=None) -> np.ndarray:
        """The observation at a log row; ``features`` are the slave's contour features."""
        if features is None:
            features = self.episode_task.features(row)
        return self._observation_from(self.episode_task.observation(row, features, self.sim.t), row)

    def _observation_from(self, task_part: np.ndarray, row) -> np.ndarray:
        """The observation from its task part and the role's at a log row."""
        parts = [task_part, *self.role.observation(self, row)]
        observation = np.concatenate(parts, dtype=np.float64)
        np.minimum(observation, 1.0, out=observation)  # clip to [-1, 1] (NaN stays NaN)
        np.maximum(observation, -1.0, out=observation)
        return observation.astype(np.float32)

    # -- rendering ------------------------------------------------------------------------
    def render(self):
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode= to make")
            return None
        if self._renderer is None:
            from teleop_gym.envs.render import Renderer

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
