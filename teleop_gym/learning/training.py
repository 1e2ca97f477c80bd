"""Training of stable-baselines3 policies: ``teleop-gym train CONFIG`` (docs/training.md).

A training file (``configs/train/*.yaml``) names the algorithm (PPO or SAC), the
environment id and its config (for the assist ids, ``human_presets``), the
timesteps, the seeds, the hyperparameters and the parallel environments (over
``cells``, rollout env i in cell i mod n). A PPO or SAC run may start from a trained
model (``init``), PPO's first updates fitting its value function alone
(``value_warmup``): fine-tuning (docs/training.md). Each seed trains into
``OUT/seed_<s>/``:

- ``checkpoint.zip`` and ``checkpoint.json`` every ``checkpoint_every`` steps, each
  written to a temporary file and renamed (a kill never leaves a half-written one);
  ``--resume`` continues from them (the rollout in flight when killed is lost);
- ``evaluations.jsonl``: every ``eval.every`` steps, the deterministic policy's
  mean return and metrics over ``eval.episodes`` seeded episodes (one line each);
- ``model.zip`` (the final policy) and ``card.json`` (config, seed, steps, wall time).

Torch and SB3 are imported here only, never by ``import teleop_gym``; torch runs on
``threads`` (default 1) threads: on 2 cores it collapses when anything else uses one.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

from teleop_gym.core.config import ConfigError, load_json, load_yaml, merge
from teleop_gym.learning.artifacts import (  # noqa: F401 (public here too)
    append_line,
    save_model_atomically,
    whole_model_zip,
    write_atomically,
    write_json_atomically,
)
from teleop_gym.learning.models import load_card, load_model, make_env  # noqa: F401 (public here)

# DAgger: AssistedGoal imitation (learning/imitation.py); BC: behaviour cloning from a
# Minari dataset (learning/cloning.py)
ALGORITHMS = ("PPO", "SAC", "DAgger", "BC")

TRAIN_DEFAULTS = {
    "algorithm": "PPO",
    "env": {"id": "TeleopGym/ContourFollowing-v2", "config": {}},
    "timesteps": 200_000,
    "seeds": [0],
    "n_envs": 1,  # environments stepped per rollout
    "vec_env": "dummy",  # dummy: in this process; subproc: one process each; native: one batch
    "normalize_reward": False,  # SB3's VecNormalize on the reward only (the policy never sees it)
    "policy": "MlpPolicy",
    "wrapper": "none",  # goal_belief / goal_direct: AssistedGoal's belief; residual / own levers
    "hyperparameters": {},  # passed to the SB3 constructor (policy_kwargs included)
    "eval": {"every": 20_000, "episodes": 5, "seed": 100_000},
    "checkpoint_every": 20_000,
    "tensorboard": False,
    "threads": 1,
    "ensemble": False,  # DAgger station students: also the seeds as one (<out>/ensemble)
    "arbitration": None,  # the ensemble's hand-over to the follower: {low, high} or null
    # PPO/SAC from a trained policy: a model.zip, or seed: model.zip (docs/training.md,
    # "Fine-tuning"); value_warmup: PPO's first steps train only the value function
    "init": None,
    "value_warmup": 0,
    "cells": None,  # name: config over env.config; rollout env i runs cell i mod n
    "description": "",
}


MAX_N_ENVS = 512  # environments a run may step at once (more only fills the memory)
REQUIRED = ("env", "timesteps")  # a training file names what it trains and for how long


def load_training_config(path: str | Path) -> dict:
    """A training file merged over :data:`TRAIN_DEFAULTS` (an unknown key is an error;
    ``env`` with its ``id`` and ``timesteps`` must be given)."""
    data = load_yaml(path) or {}
    missing = [k for k in REQUIRED if k not in data]
    if not missing and not (isinstance(data["env"], dict) and "id" in data["env"]):
        missing = ["env.id"]
    if missing:
        raise ConfigError(
            f"{path}: a training file names {' and '.join(missing)} (see configs/train/); "
            "nothing is trained from defaults alone"
        )
    # free-form parts, checked by SB3 and by the environment: taken as given
    free = {"seeds": data.pop("seeds", [0]), "hyperparameters": data.pop("hyperparameters", {})}
    free["arbitration"] = data.pop("arbitration", None)  # checked by check_arbitration
    free["init"] = data.pop("init", None)  # checked by check_init
    free["cells"] = data.pop("cells", None)  # each cell's config: made by check_hyperparameters
    env = data.get("env")
    env_config = env.pop("config", {}) if isinstance(env, dict) else {}
    config = merge(TRAIN_DEFAULTS, data, str(path))
    config.update(free)
    config["env"]["config"] = env_config or {}
    check_training_config(config, str(path))
    return config


def check_training_config(c: dict, where: str = "training config") -> None:
    def need(ok, key, allowed):
        if not ok:
            value = c
            for part in key.split("."):
                value = value[part]
            raise ConfigError(f"{where}: {key} = {value!r}: expected {allowed}")

    need(c["algorithm"] in ALGORITHMS, "algorithm", f"one of {list(ALGORITHMS)}")
    need(isinstance(c["timesteps"], int) and c["timesteps"] > 0, "timesteps", "an integer > 0")
    need(
        isinstance(c["seeds"], list)
        and c["seeds"]
        and all(isinstance(s, int) and not isinstance(s, bool) and s >= 0 for s in c["seeds"]),
        "seeds",
        "a non-empty list of integers >= 0",
    )
    need(len(set(c["seeds"])) == len(c["seeds"]), "seeds", "each seed once")
    need(isinstance(c["hyperparameters"], dict), "hyperparameters", "a mapping")
    need(isinstance(c["env"]["config"], dict), "env.config", "a mapping")
    need(
        isinstance(c["n_envs"], int) and 1 <= c["n_envs"] <= MAX_N_ENVS,
        "n_envs",
        f"an integer in [1, {MAX_N_ENVS}]",
    )
    need(c["vec_env"] in ("dummy", "subproc", "native"), "vec_env", "dummy, subproc or native")
    need(isinstance(c["normalize_reward"], bool), "normalize_reward", "true or false")
    need(isinstance(c["threads"], int) and c["threads"] >= 1, "threads", "an integer >= 1")
    need(isinstance(c["ensemble"], bool), "ensemble", "true or false")
    need(
        not c["ensemble"]
        or (
            len(c["seeds"]) >= 2
            and (
                c["algorithm"] == "DAgger"
                or (c["algorithm"] == "PPO" and c["wrapper"] == "goal_station_choice")
            )
        ),
        "ensemble",
        "false, or true for station students over 2 or more seeds (DAgger, or PPO with "
        "wrapper goal_station_choice)",
    )
    from teleop_gym.learning.goal_belief import WRAPPERS, check_arbitration

    check_arbitration(c["arbitration"], f"{where}: arbitration")
    need(
        c["arbitration"] is None or c["ensemble"],
        "arbitration",
        "null, or a hand-over range with ensemble: true (the ensemble's card carries it)",
    )

    need(c["wrapper"] in WRAPPERS, "wrapper", f"one of {list(WRAPPERS)}")
    need(
        c["wrapper"] == "none" or c["vec_env"] != "native",
        "vec_env",
        "dummy or subproc with a wrapper (the native vector env steps the plain env)",
    )
    for key in ("checkpoint_every",):
        need(isinstance(c[key], int) and c[key] > 0, key, "an integer > 0")
    need(_whole(c["value_warmup"], 0), "value_warmup", "a whole number of steps >= 0")
    need(
        c["value_warmup"] == 0 or (c["algorithm"] == "PPO" and c["init"] is not None),
        "value_warmup",
        "0, or steps > 0 for PPO with init (the value function of a policy trained before)",
    )
    need(
        c["init"] is None or c["algorithm"] in ("PPO", "SAC"),
        "init",
        "null for DAgger and BC (they train from scratch)",
    )
    check_init(c, where)
    need(
        c["cells"] is None
        or (
            isinstance(c["cells"], dict)
            and c["cells"]
            and all(isinstance(v, dict) or v is None for v in c["cells"].values())
        ),
        "cells",
        "null, or a mapping of name: config (merged over env.config)",
    )
    need(
        c["cells"] is None or (c["algorithm"] in ("PPO", "SAC") and c["vec_env"] != "native"),
        "cells",
        "null for DAgger and BC (their cells are hyperparameters) and for vec_env native",
    )
    need(isinstance(c["eval"]["every"], int) and c["eval"]["every"] > 0, "eval.every", "> 0")
    need(
        isinstance(c["eval"]["episodes"], int) and c["eval"]["episodes"] >= 1,
        "eval.episodes",
        "an integer >= 1",
    )
    import teleop_gym

    known = teleop_gym.ENV_IDS + teleop_gym.LEGACY_ENV_IDS
    need(c["env"]["id"] in known, "env.id", f"one of {list(known)}")


def init_path(c: dict, seed: int) -> Path | None:
    """The model.zip that ``seed`` starts from (``init``: one path, or seed: path), or
    None (a fresh policy)."""
    init = c["init"]
    if init is None:
        return None
    if isinstance(init, dict):
        if seed not in init:
            raise ConfigError(f"init has no model for seed {seed}; it names seeds {sorted(init)}")
        init = init[seed]
    return Path(init)


def check_init(c: dict, where: str = "training config") -> None:
    """``init``: null, a model.zip, or a mapping of seed: model.zip for every seed; each
    file a whole stable-baselines3 zip (checked before anything is trained)."""
    init = c["init"]
    if init is None:
        return
    if isinstance(init, dict):
        bad = [k for k in init if isinstance(k, bool) or not isinstance(k, int)]
        if bad or not init:
            raise ConfigError(
                f"{where}: init = {init!r}: expected a model.zip or a mapping of seed: model.zip"
            )
        missing = [s for s in c["seeds"] if s not in init]
        if missing:
            raise ConfigError(f"{where}: init names no model for seed(s) {missing}")
    elif not isinstance(init, str):
        raise ConfigError(f"{where}: init = {init!r}: expected a model.zip or seed: model.zip")
    if "policy_kwargs" in c["hyperparameters"]:
        raise ConfigError(
            f"{where}: hyperparameters.policy_kwargs with init: the network is the init "
            "model's; leave policy_kwargs out"
        )
    for seed in c["seeds"]:
        path = init_path(c, seed)
        if not path.is_file() or not whole_model_zip(path):
            raise ConfigError(
                f"{where}: init {str(path)!r} (seed {seed}) is not a whole "
                "stable-baselines3 model.zip"
            )


# constructor arguments that train() sets itself (not hyperparameters of the file)
_SET_BY_TRAIN = frozenset(
    "self policy env seed device verbose tensorboard_log _init_setup_model".split()
)


def check_hyperparameters(c: dict, where: str = "training config") -> None:
    """Every key of ``hyperparameters`` is an argument of the algorithm's constructor
    (a misspelling names the closest ones), checked before anything is written; for
    DAgger, its own options and cells (:func:`.imitation.check_dagger_config`)."""
    import difflib
    import inspect

    if c["algorithm"] == "DAgger":
        from teleop_gym.learning.imitation import check_dagger_config

        check_dagger_config(c)
        return
    if c["algorithm"] == "BC":
        from teleop_gym.learning.cloning import bc_options

        bc_options(c)
        if c["wrapper"] != "none" or c["vec_env"] == "native" or c["ensemble"]:
            raise ConfigError(
                f"{where}: algorithm BC clones the plain env's observation and action: "
                "leave wrapper, vec_env and ensemble out"
            )
        return

    from stable_baselines3 import PPO, SAC

    # each cell's config made once, before any file (env.config alone: made by train())
    for name, cell in rollout_cells(c) if c["cells"] else ():
        try:
            make_env(c["env"]["id"], cell).close()
        except ConfigError as error:
            raise ConfigError(f"{where}: cells.{name}: {error}") from None
    algorithm = {"PPO": PPO, "SAC": SAC}[c["algorithm"]]
    allowed = sorted(
        name
        for name in inspect.signature(algorithm.__init__).parameters
        if name not in _SET_BY_TRAIN
    )
    for key in c["hyperparameters"]:
        if key not in allowed:
            close = difflib.get_close_matches(key, allowed, n=3)
            hint = f"did you mean {' or '.join(close)}? " if close else ""
            raise ConfigError(
                f"{where}: hyperparameters.{key} is not a {c['algorithm']} argument; "
                f"{hint}allowed: {allowed}"
            )
    for key, value in c["hyperparameters"].items():
        rule = HYPERPARAMETER_RULES.get(key)
        if rule is not None and not rule[0](value):
            raise ConfigError(f"{where}: hyperparameters.{key} = {value!r}: expected {rule[1]}")
    kwargs = c["hyperparameters"].get("policy_kwargs")
    arch = kwargs.get("net_arch") if isinstance(kwargs, dict) else None
    if arch is not None:
        layers = list(arch.values()) if isinstance(arch, dict) else [arch]
        if not all(
            isinstance(layer, list) and all(_whole(n, 1) for n in layer) for layer in layers
        ):
            raise ConfigError(
                f"{where}: hyperparameters.policy_kwargs.net_arch = {arch!r}: expected a list "
                "of layer widths >= 1 (or pi/vf/qf lists of them)"
            )


def _number(value, low=-math.inf, high=math.inf, open_low=False) -> bool:
    return (
        isinstance(value, (int, float))
        and not isinstance(value, bool)
        and math.isfinite(value)
        and (low < value if open_low else low <= value)
        and value <= high
    )


def _whole(value, low: int) -> bool:
    return isinstance(value, int) and not isinstance(value, bool) and value >= low


# the values SB3 takes without a check and fails on late (or trains on silently): each
# key's test and what it allows
HYPERPARAMETER_RULES = {
    "learning_rate": (lambda v: _number(v, 0.0, 1.0, open_low=True), "a number in (0, 1]"),
    "gamma": (lambda v: _number(v, 0.0, 1.0), "a discount in [0, 1]"),
    "gae_lambda": (lambda v: _number(v, 0.0, 1.0), "a number in [0, 1]"),
    "tau": (lambda v: _number(v, 0.0, 1.0, open_low=True), "a number in (0, 1]"),
    "n_steps": (lambda v: _whole(v, 2), "a whole number >= 2"),
    "batch_size": (lambda v: _whole(v, 2), "a whole number >= 2"),
    "n_epochs": (lambda v: _whole(v, 1), "a whole number >= 1"),
    "buffer_size": (lambda v: _whole(v, 1), "a whole number >= 1"),
    "learning_starts": (lambda v: _whole(v, 0), "a whole number >= 0"),
    "clip_range": (lambda v: _number(v, 0.0, open_low=True), "a number > 0"),
    "ent_coef": (lambda v: _number(v, 0.0) or (isinstance(v, str) and v.startswith("auto")),
                 "a number >= 0 (or auto for SAC)"),
    "vf_coef": (lambda v: _number(v, 0.0), "a number >= 0"),
    "max_grad_norm": (lambda v: _number(v, 0.0, open_low=True), "a number > 0"),
}  # fmt: skip


# -- training -----------------------------------------------------------------------------
def _callbacks(run_dir: Path, c: dict, seed: int, total: int, wall_before: float):
    from stable_baselines3.common.callbacks import BaseCallback

    from teleop_gym.learning.evaluation import evaluate_policy

    class Progress(BaseCallback):
        """Checkpoints, periodic evaluation and a progress line with the time left."""

        def _on_training_start(self):
            from teleop_gym.core.progress import Progress

            self.t0 = time.perf_counter()
            self.steps0 = n = self.model.num_timesteps
            # SB3 stops on a whole rollout: PPO collects n_steps x n_envs at a time
            rollout = int(getattr(self.model, "n_steps", 1)) * int(self.model.n_envs)
            end = n + -(-(total - n) // rollout) * rollout
            self.line = Progress(f"seed {seed}", total, " steps", end=end, start=n)
            self.next_checkpoint = _next(self.model.num_timesteps, c["checkpoint_every"])
            self.next_eval = _next(self.model.num_timesteps, c["eval"]["every"])
            self.last_eval = ""  # the last evaluation, on the progress line

        def _on_step(self) -> bool:
            n = self.model.num_timesteps
            rate = (n - self.steps0) / max(time.perf_counter() - self.t0, 1e-9)
            note = f"{rate:,.0f} steps/s" + (f", {self.last_eval}" if self.last_eval else "")
            self.line.update(n, note)
            if n >= self.next_eval:
                self.next_eval = _next(n, c["eval"]["every"])
                self._evaluate(n)
            if n >= self.next_checkpoint:
                self.next_checkpoint = _next(n, c["checkpoint_every"])
                self._checkpoint(n)
            return True

        def _on_training_end(self):
            self.line.close()

        def _evaluate(self, n):
            from teleop_gym.learning.goal_belief import wrap_env

            env = wrap_env(make_env(c["env"]["id"], c["env"]["config"]), c["wrapper"])
            try:
                result = evaluate_policy(
                    self.model,
                    c["env"]["id"],
                    c["env"]["config"],
                    c["eval"]["episodes"],
                    c["eval"]["seed"],
                    env=env,
                )
            finally:
                env.close()
            row = {"timesteps": n, "wall_time_s": wall_before + time.perf_counter() - self.t0}
            row.update(result["summary"])
            append_line(run_dir / "evaluations.jsonl", row)
            summary = result["summary"]
            if summary.get("normalised") is not None:
                self.last_eval = f"eval {summary['normalised']:.1f} normalised"
            else:
                self.last_eval = f"eval return {summary['return']:.1f}"

        def _checkpoint(self, n):
            save_model_atomically(self.model, run_dir / "checkpoint.zip")
            venv = self.model.get_env()
            if hasattr(venv, "ret_rms"):  # the reward normalizer's running statistics
                write_atomically(run_dir / "reward_normalizer.pkl", venv.save)
            wall = wall_before + time.perf_counter() - self.t0
            write_json_atomically(
                run_dir / "checkpoint.json",
                {"timesteps": n, "wall_time_s": wall, "seed": seed},
            )

    return Progress()


def rollout_config(config: dict) -> dict:
    """The environments' config for the rollouts: the lean info (SB3 reads none of the
    full one's entries; docs/configuration.md), unless the file sets ``info_level``.
    The periodic evaluation and the card keep the file's own config."""
    return {"info_level": "lean", **config["env"]["config"]}


def rollout_cells(config: dict) -> list[tuple[str, dict]]:
    """The rollouts' configs, (name, config): each of ``cells`` merged over
    :func:`rollout_config`, or that alone; rollout env i runs cell i mod n."""
    from teleop_gym.learning.imitation import cell_configs

    base = rollout_config(config)
    if not config.get("cells"):
        return [("env", base)]
    return cell_configs(base, config["cells"])


def _value_warmup(steps: int):
    """A callback that freezes the actor (the policy network and its head) while fewer
    than ``steps`` steps are done, so that the first updates of a policy trained before
    fit only its value function: a fresh critic's advantages would otherwise move a
    good actor at random (the warm-up of fine-tuning from imitation, e.g. Nair et al.
    2020, Uchendu et al. 2023)."""
    from stable_baselines3.common.callbacks import BaseCallback

    class ValueWarmup(BaseCallback):
        def _actor(self):
            policy = self.model.policy
            return [*policy.mlp_extractor.policy_net.parameters(), *policy.action_net.parameters()]

        def _set(self):
            frozen = self.model.num_timesteps < steps
            for p in self._actor():
                p.requires_grad_(not frozen)

        def _on_training_start(self):
            self._set()

        def _on_rollout_end(self):  # before the update on the rollout just collected
            self._set()

        def _on_step(self) -> bool:
            return True

    return ValueWarmup()


def _next(n: int, every: int) -> int:
    return (n // every + 1) * every


def train(
    config: dict,
    out: str | Path,
    resume: bool = False,
    log=print,
    jobs: int = 1,
    backend: str = "local",
    address: str | None = None,
    force: bool = False,
) -> list[Path]:
    """Train every seed of ``config`` into ``out/seed_<s>``; returns the model paths.
    One process at a time trains into a folder (a second is refused while the first
    runs: :class:`teleop_gym.core.lock.FolderLock`). ``jobs`` > 1 trains that many
    seeds at once in fresh processes; ``backend="ray"`` trains each seed as a Ray task
    (on the cluster at ``address``, or a local instance). Each seed resumes on its own."""
    from teleop_gym.core.lock import FolderLock

    check_hyperparameters(config)
    make_env(config["env"]["id"], config["env"]["config"]).close()  # a bad key: before any file
    if backend not in ("local", "ray"):
        raise ConfigError(f"backend {backend!r}; allowed: ['local', 'ray']")
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise ConfigError(f"jobs = {jobs!r}: expected a whole number >= 1")
    seeds = list(config["seeds"])
    if not resume and not force:  # a finished run is never overwritten by accident
        done = [s for s in seeds if finished_run(Path(out) / f"seed_{s}")]
        if done:
            raise ConfigError(
                f"{out}: seed(s) {done} finished before (model.zip and card.json): --resume "
                "keeps them (and trains the rest), --force trains them again"
            )
    if force and resume:
        raise ConfigError("--force and --resume: choose one (train again, or go on)")
    with FolderLock(out, "train"):
        if config["algorithm"] == "BC":  # its dataset, once for every seed
            from teleop_gym.learning.cloning import prepare_dataset

            prepare_dataset(config, out, log)
        paths = _train_seeds(config, out, resume, log, jobs, backend, address, seeds)
        if config["ensemble"]:
            from teleop_gym.learning.ensemble import ensemble_runs

            path = ensemble_runs(
                [p.parent for p in paths], Path(out) / "ensemble", config["arbitration"]
            )
            log(f"seeds {seeds} as one: {path} (the mean of their logits)")
        return paths


def _train_seeds(config, out, resume, log, jobs, backend, address, seeds) -> list[Path]:
    if backend == "ray":
        return _train_ray(config, out, resume, seeds, address, log)
    if jobs == 1 or len(seeds) == 1:
        return [train_seed(config, out, s, resume, log) for s in seeds]
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    context = multiprocessing.get_context("spawn")  # torch in a forked child can hang
    with ProcessPoolExecutor(min(jobs, len(seeds)), mp_context=context) as pool:
        futures = [pool.submit(train_seed, config, out, s, resume, None) for s in seeds]
        paths = [Path(f.result()) for f in futures]
    for seed, path in zip(seeds, paths, strict=True):
        log(f"seed {seed}: {path}")
    return paths


def finished_run(run_dir: Path) -> bool:
    """Whether a seed's folder holds a finished run: its model and card."""
    return (run_dir / "model.zip").is_file() and (run_dir / "card.json").is_file()


def _train_ray(config, out, resume, seeds, address, log) -> list[Path]:
    try:
        import ray
    except ImportError:
        raise ConfigError("--backend ray needs ray (pip install -e '.[ray]')") from None
    if not ray.is_initialized():
        ray.init(address=address, include_dashboard=False, log_to_driver=False)
    task = ray.remote(num_cpus=config["threads"])(train_seed)
    paths = ray.get([task.remote(config, str(out), s, resume, None) for s in seeds])
    for seed, path in zip(seeds, paths, strict=True):
        log(f"seed {seed}: {path}")
    return [Path(p) for p in paths]


def train_seed(config: dict, out: str | Path, seed: int, resume: bool, log=print) -> Path:
    """Train one seed into ``out/seed_<seed>`` (or resume it); the final model's path.
    ``log`` None: quiet (a worker process)."""
    log = log or (lambda *_: None)
    import torch
    from stable_baselines3 import PPO, SAC

    torch.set_num_threads(config["threads"])
    out = Path(out)
    run_dir = out / f"seed_{seed}"
    made = not run_dir.exists()
    run_dir.mkdir(parents=True, exist_ok=True)
    try:
        if config["algorithm"] == "DAgger":
            from teleop_gym.learning.imitation import train_dagger_seed

            return train_dagger_seed(config, run_dir, seed, resume, log)
        if config["algorithm"] == "BC":
            from teleop_gym.learning.cloning import train_bc_seed

            return train_bc_seed(config, run_dir, seed, resume, log)
        algorithm = {"PPO": PPO, "SAC": SAC}[config["algorithm"]]
        return _train_seed(config, run_dir, seed, resume, log, algorithm)
    except BaseException:
        if made and not any(run_dir.iterdir()):  # a run that failed before writing a file
            run_dir.rmdir()
        raise


def _train_seed(config: dict, run_dir: Path, seed: int, resume: bool, log, algorithm) -> Path:
    """:func:`train_seed` once its folder exists."""
    from stable_baselines3.common.monitor import Monitor
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecNormalize

    c_threads = config["threads"]
    final = run_dir / "model.zip"
    if resume and final.exists() and (run_dir / "card.json").exists():
        if whole_model_zip(final):
            log(f"seed {seed}: done before ({final}), skipped")
            return final
        log(f"seed {seed}: {final} is damaged (not a whole zip): trained again from its checkpoint")

    checkpoint = run_dir / "checkpoint.zip"
    if resume and checkpoint.exists():  # both files whole before any environment is made
        marker = load_json(run_dir / "checkpoint.json", "checkpoint record")
        if not whole_model_zip(checkpoint):
            raise ConfigError(
                f"checkpoint {str(checkpoint)!r} is not a whole stable-baselines3 zip; move "
                "it aside to train this seed from the start"
            )

    cells = rollout_cells(config)

    def factory(rank, seed=seed):
        def make():
            from teleop_gym.learning.goal_belief import wrap_env

            plain = make_env(config["env"]["id"], cells[rank % len(cells)][1])
            env = Monitor(wrap_env(plain, config["wrapper"]))
            env.reset(seed=seed * 1000 + rank)
            return env

        return make

    if config["vec_env"] == "native":  # the native vector env (docs/training.md)
        from teleop_gym.learning.sb3vec import make_sb3_vec_env

        venv = make_sb3_vec_env(
            config["env"]["id"], config["n_envs"], rollout_config(config), seed * 1000
        )
    else:
        kind = SubprocVecEnv if config["vec_env"] == "subproc" else DummyVecEnv
        venv = kind([factory(i) for i in range(config["n_envs"])])
    stats = run_dir / "reward_normalizer.pkl"
    if config["normalize_reward"]:
        gamma = config["hyperparameters"].get("gamma", 0.99)
        if resume and stats.exists():
            venv = VecNormalize.load(str(stats), venv)
        else:
            venv = VecNormalize(venv, norm_obs=False, norm_reward=True, gamma=gamma)
    venv.seed(seed)
    tensorboard = None
    if config["tensorboard"]:
        try:
            import tensorboard as _  # noqa: F401
        except ImportError:
            raise ConfigError(
                "tensorboard: true needs the tensorboard package (pip install -e '.[tensorboard]')"
            ) from None
        tensorboard = str(run_dir / "tensorboard")
    wall_before = 0.0
    init = init_path(config, seed)
    if resume and checkpoint.exists():
        model = algorithm.load(checkpoint, env=venv, device="cpu")
        wall_before = float(marker.get("wall_time_s", 0.0))
        log(f"seed {seed}: resuming at {model.num_timesteps:,} steps")
    elif init is not None:  # fine-tuning: the init's network and weights, the file's settings
        model = algorithm.load(
            init,
            env=venv,
            device="cpu",
            seed=seed,
            verbose=0,
            tensorboard_log=tensorboard,
            **config["hyperparameters"],
        )
        model.num_timesteps = 0  # the init's own steps are its card's
    else:
        model = algorithm(
            config["policy"],
            venv,
            seed=seed,
            verbose=0,
            device="cpu",
            tensorboard_log=tensorboard,
            **config["hyperparameters"],
        )
    if not (resume and checkpoint.exists()):  # a run from its start: no stale curve
        for stale in ("evaluations.jsonl",):
            if (run_dir / stale).exists():
                (run_dir / stale).unlink()
    remaining = config["timesteps"] - model.num_timesteps
    started = time.perf_counter()
    if remaining > 0:
        callbacks = [_callbacks(run_dir, config, seed, config["timesteps"], wall_before)]
        if config["value_warmup"]:
            callbacks.append(_value_warmup(config["value_warmup"]))
        model.learn(
            total_timesteps=remaining,
            reset_num_timesteps=False,
            callback=callbacks if len(callbacks) > 1 else callbacks[0],
        )
    wall = wall_before + time.perf_counter() - started
    save_model_atomically(model, final)
    write_json_atomically(
        run_dir / "card.json",
        {
            "algorithm": config["algorithm"],
            "env_id": config["env"]["id"],
            "env_config": config["env"]["config"],
            "seed": seed,
            "timesteps": int(model.num_timesteps),
            "wall_time_s": round(wall, 1),
            "threads": c_threads,
            "n_envs": config["n_envs"],
            "wrapper": config["wrapper"],
            "hyperparameters": config["hyperparameters"],
            **({} if init is None else {"init": str(init), "init_card": load_card(init) or None}),
            **({"value_warmup": config["value_warmup"]} if config["value_warmup"] else {}),
            **({"cells": config["cells"]} if config["cells"] else {}),
            "teleop_gym": __import__("teleop_gym").__version__,
        },
    )
    log(f"seed {seed}: {model.num_timesteps:,} steps in {wall / 60:.1f} min -> {final}")
    venv.close()
    return final
