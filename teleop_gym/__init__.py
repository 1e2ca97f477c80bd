"""teleop_gym: Gymnasium environments for haptic and teleoperation research.

``import teleop_gym`` registers the environments (idempotently) under the
``TeleopGym/`` namespace; :data:`ENV_IDS` lists them.  Heavy libraries (torch,
stable-baselines3, pygame, matplotlib) are imported only where they are used.
"""

from __future__ import annotations

import functools

from teleop_gym.core.config import deep_merge as _over

__version__ = "0.2.0"

_CONTOUR = "teleop_gym.envs:ContourFollowingEnv"
_ASSIST = "teleop_gym.envs:AssistedContourEnv"
_INTENT = "teleop_gym.envs:AssistedIntentEnv"
_CONTOUR_DELAY = "teleop_gym.envs.remote:ContourFollowingDelayEnv"
_INTENT_DELAY = "teleop_gym.envs.remote:AssistedIntentDelayEnv"
_GOAL = "teleop_gym.envs.goal:AssistedGoalEnv"
_CONTOUR_V1 = "teleop_gym.envs.legacy.v1:LegacyContourFollowingEnv"
_ASSIST_V1 = "teleop_gym.envs.legacy.v1:LegacyAssistedContourEnv"

_FIXED_START = {"randomize": {"enabled": False}}
_PAPER = {
    "controller": "mif",
    "velocity_field": {"gamma": 1.0},
    "world": {"type": "paper_spring"},
    "target_system": {"mass": 1.0, "damping": 0.0, "stiffness": 0.0},
    **_FIXED_START,
}
_GROOVE = {"world": {"type": "groove"}, "randomize": {"offset": 0.005}}  # inside the clearance
_FIXTURE = {"velocity_field": {"gamma": 1.0, "tangential": 0.0}}  # pulls onto the path only
# a heavy, viscous remote (B_T = 40 N s/m): the pace alone costs the human 10 N
_HEAVY = {"target_system": {"damping": 40.0}}
# signal and release (docs/operators.md): the goals human pushes toward its goal for
# 0.5 s, then lets go altogether, taking over 0.15 m off its intended point
_SIGNAL_AND_RELEASE = {
    "operator": {"human": {"goal_release": 0.5, "release_gain": 0.0, "release_tolerance": 0.15}}
}
# v2: the human drawn per episode from a population (configs/populations/goals.yaml;
# the held-out one by default), a reversal on a trip a turn to a station the other way
_POPULATION = {
    "human_presets": [],
    "operator": {
        "population": "heldout",
        "human": {**_SIGNAL_AND_RELEASE["operator"]["human"], "reversal_goal": 1},
    },
}

# v3: the populations' version 2 (configs/populations/goals-v2.yaml), whose humans carry
# the fixes of docs/human.md, with ranges aligned to what people do
_PEOPLE = {"operator": {"population_version": 2}}

# the ids whose velocity field is on, from their next versions: the target system in
# two RK4 sub-steps a tick (0.5 ms) instead of ten, within 1e-6 m of the converged
# integration over 30 s of each id's recorded inputs (docs/model.md 3a)
_CHEAP_TARGET = {"target_system": {"max_substep": 5e-4}}
# and a scripted human whose arm's stiffness is an ellipse of 3 to 1, its major axis
# toward a shoulder across the device, as people's are (docs/human.md, "The fixes")
_ELONGATED_ARM = {"operator": {"human": {"stiffness_ratio": 3.0}}}
# from the versions after those: the field squares an ellipse's |d / a| by a product,
# not C's pow (the same field a few ulp of f apart, an evaluation 70 -> 22 ns;
# docs/model.md 3a)
_PRODUCTS = {"velocity_field": {"square": "product"}}
_FAST_FIELD = _over(_CHEAP_TARGET, _PRODUCTS)


# id -> (entry point, preset merged under the user's config): the current versions
ENVIRONMENTS: dict[str, tuple[str, dict]] = {
    # the agent is the operator: no assist, free space
    "TeleopGym/ContourFollowing-v2": (_CONTOUR, {}),
    # the operator with a virtual fixture: the velocity field's pull onto the contour
    # (its drive along it off: the agent supplies the progress)
    "TeleopGym/ContourFollowingAssisted-v4": (_CONTOUR, _over(_FIXTURE, _FAST_FIELD)),
    # the paper's setting of [TMDB] appendix I: MIF, spring field (185), the full
    # assist, target M_T = 1 kg, B_T = K_T = 0, the paper's start
    "TeleopGym/ContourFollowingPaper-v3": (_CONTOUR, _over(_PAPER, _FAST_FIELD)),
    # physical guidance: a pymunk groove along the contour, no assist
    "TeleopGym/ContourFollowingGroove-v2": (_CONTOUR, _GROOVE),
    # the agent is the assist; a scripted human (a preset per episode) holds the master
    "TeleopGym/AssistedContour-v4": (_ASSIST, _over(_FAST_FIELD, _ELONGATED_ARM)),
    # the assist must infer the human's hidden direction and pace, on a heavy device:
    # the human cannot keep the pace alone, a drive the wrong way fights it
    "TeleopGym/AssistedIntent-v3": (_INTENT, _over(_HEAVY, _FAST_FIELD, _ELONGATED_ARM)),
    # the agent at the master site, the slave across a channel whose one-way delay is
    # drawn per episode in [0, 0.2] s: it sees the slave late (docs/delay.md)
    "TeleopGym/ContourFollowingDelay-v0": (_CONTOUR_DELAY, {}),
    "TeleopGym/AssistedIntentDelay-v2": (
        _INTENT_DELAY,
        _over(_HEAVY, _FAST_FIELD, _ELONGATED_ARM),
    ),
    # the benchmark on humans it never trained with: a population per episode, the
    # held-out one by default, `operator.population: train` for training; v3: the
    # populations' version 2 (its humans aligned with people) and the field's ids'
    # target (two sub-steps a tick, an ellipse squared by products)
    "TeleopGym/AssistedGoal-v3": (_GOAL, _over(_POPULATION, _PEOPLE, _FAST_FIELD)),
}
# earlier versions, registered unchanged: the first release (v0, a fixed start) and
# v1 (the start drawn from the seed), both with the first release's task,
# AssistedIntent-v0 (the current task on the light device), AssistedGoal-v0 and -v1,
# and the field's ids before their target's two sub-steps and the elongated arm
LEGACY_ENVIRONMENTS: dict[str, tuple[str, dict]] = {
    # the field's ids with the target's two sub-steps and the elongated arm, before the
    # field's products (their field squares by C's pow)
    "TeleopGym/ContourFollowingAssisted-v3": (_CONTOUR, _over(_FIXTURE, _CHEAP_TARGET)),
    "TeleopGym/ContourFollowingPaper-v2": (_CONTOUR, _over(_PAPER, _CHEAP_TARGET)),
    "TeleopGym/AssistedContour-v3": (_ASSIST, _over(_CHEAP_TARGET, _ELONGATED_ARM)),
    "TeleopGym/AssistedIntent-v2": (_INTENT, _over(_HEAVY, _CHEAP_TARGET, _ELONGATED_ARM)),
    "TeleopGym/AssistedIntentDelay-v1": (
        _INTENT_DELAY,
        _over(_HEAVY, _CHEAP_TARGET, _ELONGATED_ARM),
    ),
    "TeleopGym/ContourFollowingAssisted-v2": (_CONTOUR, _FIXTURE),
    "TeleopGym/ContourFollowingPaper-v1": (_CONTOUR, _PAPER),
    "TeleopGym/AssistedContour-v2": (_ASSIST, {}),
    # the shipped assist policy's task
    "TeleopGym/AssistedIntent-v1": (_INTENT, _HEAVY),
    "TeleopGym/AssistedIntentDelay-v0": (_INTENT_DELAY, _HEAVY),
    "TeleopGym/ContourFollowing-v0": (_CONTOUR_V1, _FIXED_START),
    "TeleopGym/ContourFollowingAssisted-v0": (
        _CONTOUR_V1,
        {"velocity_field": {"gamma": 1.0}, **_FIXED_START},
    ),
    "TeleopGym/ContourFollowingGroove-v0": (
        _CONTOUR_V1,
        {"world": {"type": "groove"}, **_FIXED_START},
    ),
    "TeleopGym/AssistedContour-v0": (_ASSIST_V1, _FIXED_START),
    "TeleopGym/ContourFollowingPaper-v0": (_CONTOUR_V1, _PAPER),
    "TeleopGym/ContourFollowing-v1": (_CONTOUR_V1, {}),
    "TeleopGym/ContourFollowingAssisted-v1": (_CONTOUR_V1, {"velocity_field": {"gamma": 1.0}}),
    "TeleopGym/ContourFollowingGroove-v1": (_CONTOUR_V1, _GROOVE),
    "TeleopGym/AssistedContour-v1": (_ASSIST_V1, {}),
    # the current task on the light device (the MIF default target damping)
    "TeleopGym/AssistedIntent-v0": (_INTENT, {}),
    # the goal task with a human that steers all the way (its motion shows the goal)
    "TeleopGym/AssistedGoal-v0": (_GOAL, {}),
    # which station is the human after? one scripted human (a preset per episode) that
    # signals for 0.5 s and then lets go (v2 draws its humans from a population)
    "TeleopGym/AssistedGoal-v1": (_GOAL, _SIGNAL_AND_RELEASE),
    # the assist benchmark of the shipped learned assist and its leaderboard: the
    # populations' version 1, the target in ten sub-steps a tick
    "TeleopGym/AssistedGoal-v2": (_GOAL, _POPULATION),
}
ENV_IDS: tuple[str, ...] = tuple(ENVIRONMENTS)  # the current versions
LEGACY_ENV_IDS: tuple[str, ...] = tuple(LEGACY_ENVIRONMENTS)
# The current ids (and v1) end their episodes themselves at config["episode_length"]
# (with a termination_reason); a registered TimeLimit could only disagree with it,
# since Gymnasium hides the limit from the environment. The first release had one.
LEGACY_MAX_EPISODE_STEPS = 1000  # 20 s at the default 20 ms agent period
_TIME_LIMITED = (  # the first release's own ids (not the later ids' first versions)
    "TeleopGym/ContourFollowing-v0",
    "TeleopGym/ContourFollowingAssisted-v0",
    "TeleopGym/ContourFollowingGroove-v0",
    "TeleopGym/AssistedContour-v0",
)


def _make_vector_env(env_id: str, num_envs: int = 1, **kwargs):
    """``gym.make_vec(env_id, n, vectorization_mode="vector_entry_point")``: the native
    vector environment (imported only then)."""
    from teleop_gym.envs.vector import TeleopVectorEnv

    return TeleopVectorEnv(env_id, num_envs, **kwargs)


# the field's ids before their target's two sub-steps: retired with the native vector
# env they had as current ids (a training config of a shipped policy names one)
_RETIRED_WITH_VECTOR = (
    "TeleopGym/ContourFollowingAssisted-v2",
    "TeleopGym/ContourFollowingPaper-v1",
    "TeleopGym/AssistedContour-v2",
    "TeleopGym/AssistedIntent-v1",
    "TeleopGym/AssistedIntentDelay-v0",
    "TeleopGym/AssistedGoal-v2",
    # and before the field's products
    "TeleopGym/ContourFollowingAssisted-v3",
    "TeleopGym/ContourFollowingPaper-v2",
    "TeleopGym/AssistedContour-v3",
    "TeleopGym/AssistedIntent-v2",
    "TeleopGym/AssistedIntentDelay-v1",
)


def _vectorised(env_id: str) -> bool:
    """Has ``env_id`` the native vector env: every current id, and the retired ones above."""
    return env_id in ENVIRONMENTS or env_id in _RETIRED_WITH_VECTOR


def register_envs() -> None:
    """Register every id of :data:`ENV_IDS` and :data:`LEGACY_ENV_IDS` with Gymnasium;
    calling it again is a no-op."""
    import gymnasium as gym

    for env_id, (entry_point, preset) in {**ENVIRONMENTS, **LEGACY_ENVIRONMENTS}.items():
        if env_id in gym.registry:
            continue
        gym.register(
            id=env_id,
            entry_point=entry_point,
            max_episode_steps=LEGACY_MAX_EPISODE_STEPS if env_id in _TIME_LIMITED else None,
            kwargs={"preset": preset},
            vector_entry_point=(  # a partial, not a closure: a spec must pickle
                functools.partial(_make_vector_env, env_id) if _vectorised(env_id) else None
            ),
        )


register_envs()


# -- the modules of the flat layout before 0.2, for one release --------------------------
# (docs/architecture.md: the package in rooms); importing an old path warns once and
# hands over the module at its new path (the same object).
MOVED_MODULES = {
    "teleop_gym._jit": "teleop_gym.core.jit",
    "teleop_gym.config": "teleop_gym.core.config",
    "teleop_gym.resources": "teleop_gym.core.resources",
    "teleop_gym.progress": "teleop_gym.core.progress",
    "teleop_gym.arms": "teleop_gym.model.arms",
    "teleop_gym.linalg": "teleop_gym.model.linalg",
    "teleop_gym.plant": "teleop_gym.model.plant",
    "teleop_gym.contours": "teleop_gym.model.contours",
    "teleop_gym.velocity_field": "teleop_gym.model.velocity_field",
    "teleop_gym.target": "teleop_gym.model.target",
    "teleop_gym.loop": "teleop_gym.model.loop",
    "teleop_gym.analysis": "teleop_gym.model.analysis",
    "teleop_gym.task": "teleop_gym.model.contour_task",
    "teleop_gym.sim": "teleop_gym.simulation.sim",
    "teleop_gym.build": "teleop_gym.simulation.build",
    "teleop_gym.render": "teleop_gym.envs.render",
    "teleop_gym.training": "teleop_gym.learning.training",
    "teleop_gym.evaluation": "teleop_gym.learning.evaluation",
    "teleop_gym.sb3vec": "teleop_gym.learning.sb3vec",
    "teleop_gym.reproduce": "teleop_gym.papers.reproduce",
    "teleop_gym.tracking": "teleop_gym.papers.tracking",
    "teleop_gym.plots": "teleop_gym.papers.figures",
    "teleop_gym.suites": "teleop_gym.benchmark.suites",
    "teleop_gym.bench": "teleop_gym.benchmark.runner",
    "teleop_gym.benchreport": "teleop_gym.benchmark.report",
    "teleop_gym.perf": "teleop_gym.benchmark.perf",
    "teleop_gym.timings": "teleop_gym.benchmark.perf",
    "teleop_gym.cli": "teleop_gym.app.cli",
    "teleop_gym.play": "teleop_gym.app.play",
    "teleop_gym.warmup": "teleop_gym.app.warmup",
}


class _MovedModules:
    """A meta-path finder and loader for :data:`MOVED_MODULES`."""

    @staticmethod
    def find_spec(name, path=None, target=None):
        if name not in MOVED_MODULES:
            return None
        import importlib.util

        return importlib.util.spec_from_loader(name, _MovedModules)

    @staticmethod
    def moved(name: str) -> str:
        """The new path of ``name``, with the warning that it moved."""
        import warnings

        new = MOVED_MODULES[name]
        warnings.warn(
            f"{name} moved to {new} in teleop_gym 0.2; the old path goes in the next release",
            DeprecationWarning,
            stacklevel=3,
        )
        return new

    @staticmethod
    def create_module(spec):
        import importlib

        return importlib.import_module(_MovedModules.moved(spec.name))

    @staticmethod
    def exec_module(module):
        pass  # the module at the new path is already executed

    @staticmethod
    def get_code(name):
        """The new module's code, for ``python -m OLD.PATH`` (runpy runs it as __main__)."""
        import importlib.util

        new = _MovedModules.moved(name)
        return importlib.util.find_spec(new).loader.get_code(new)


def _install_moved_modules() -> None:
    import sys

    if not any(finder is _MovedModules for finder in sys.meta_path):
        sys.meta_path.append(_MovedModules)


_install_moved_modules()
