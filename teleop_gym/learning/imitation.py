"""DAgger for AssistedGoal as a ``teleop-gym train`` algorithm (``algorithm: DAgger``;
docs/training.md, "Imitation").

Dataset aggregation (Ross, Gordon and Bagnell 2011) with a privileged teacher
("learning by cheating", Chen et al. 2020): each round collects episodes with the
student acting (round 0: goal inference, or the goal blend for a station chooser),
labels every visited state with the teacher's action, and refits the student on
all the data so far. The ``imitation`` library pins gymnasium 0.29 and
stable-baselines3 2.2, so this is the suite's own.

A training file's ``hyperparameters`` (defaults in :data:`DAGGER_DEFAULTS`):

- ``action``: ``station`` (the student chooses which station to drive to: wrapper
  ``goal_station_choice``, cross entropy on the station the teacher drives to, inputs
  the belief and the station memory) or ``levers`` (the four levers, wrapper
  ``goal_direct``, mean squared error, inputs the belief);
- ``teacher``: ``oracle`` (``oracle_assist``, the cell's variant) or
  ``station:WAIT[:hand|:impulse][:signal][:IMPULSE]`` (``station_oracle``: the goal
  only at the stations; ``signal``: nor the trip's way before the hand shows it;
  ``IMPULSE``: the leaky impulse's threshold [N s], 0.4 unless given); or a mapping of
  seed: teacher, each seed taught by its own (an ensemble's members of several rules);
- ``episodes_per_round``, ``epochs``, ``batch_size``, ``learning_rate``, ``hidden``
  (the MLP's hidden widths), ``cells`` (name: config merged over ``env.config``; each
  round's episodes are spread over them, episode k in cell k mod n).

``timesteps`` is the budget of collected steps: the rounds are
``ceil(timesteps / (episodes_per_round x the id's steps per episode))``. Each round
ends with a checkpoint (the data, the student's weights, the round) written
atomically, so ``--resume`` goes on from the last whole round, and an evaluation line
(``eval.episodes`` per cell, seeds from ``eval.seed``) in ``evaluations.jsonl``. The
final ``model.zip`` is a stable-baselines3 PPO zip whose policy carries the student
(its mean network, or its logits), so ``evaluate``, ``bench`` and the leaderboard
load it with its card.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np

from teleop_gym.core.config import ConfigError, deep_merge

DAGGER_DEFAULTS = {
    "action": "station",
    "teacher": "station:0.6:hand",
    "episodes_per_round": 100,
    "epochs": 15,
    "batch_size": 512,
    "learning_rate": 1e-3,
    "hidden": [256, 256],
    "cells": {"mif": {}},
    "collect_seed": 200_000,  # the collection's seeds: 200,000 + 10,000 seed + 1,000 round
}
HAND_RULES = {"": 0, "hand": 1, "impulse": 2}


def fit_options(config: dict, defaults: dict, algorithm: str, whole: tuple) -> dict:
    """A student's training hyperparameters over ``defaults``, checked by name: no
    unknown key, the ``whole`` keys whole numbers >= 1, ``learning_rate`` in (0, 1) and
    ``hidden`` a list of widths in [1, 4096] (DAgger's and behaviour cloning's)."""
    h = dict(config["hyperparameters"])
    unknown = sorted(set(h) - set(defaults))
    if unknown:
        raise ConfigError(
            f"hyperparameters: unknown {algorithm} key(s) {unknown}; allowed: {sorted(defaults)}"
        )
    o = {**defaults, **h}
    for key in whole:
        value = o[key]
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            raise ConfigError(f"hyperparameters.{key} = {value!r}: expected a whole number >= 1")
    rate = o["learning_rate"]
    if isinstance(rate, bool) or not isinstance(rate, (int, float)) or not 0 < rate < 1:
        raise ConfigError(f"hyperparameters.learning_rate = {rate!r}: expected in (0, 1)")
    hidden = o["hidden"]
    if not (
        isinstance(hidden, list)
        and hidden
        and all(isinstance(w, int) and not isinstance(w, bool) and 1 <= w <= 4096 for w in hidden)
    ):
        raise ConfigError(f"hyperparameters.hidden = {hidden!r}: expected widths in [1, 4096]")
    return o


def dagger_options(config: dict) -> dict:
    """The DAgger hyperparameters of a training config, checked by name."""
    whole = ("episodes_per_round", "epochs", "batch_size")
    o = fit_options(config, DAGGER_DEFAULTS, "DAgger", whole)
    if o["action"] not in ("station", "levers"):
        raise ConfigError(f"hyperparameters.action = {o['action']!r}: expected station or levers")
    teachers = o["teacher"] if isinstance(o["teacher"], dict) else {None: o["teacher"]}
    if not teachers:
        raise ConfigError(
            "hyperparameters.teacher: an empty mapping; give a teacher, or seed: teacher"
        )
    for seed, text in teachers.items():
        if seed is not None and (isinstance(seed, bool) or not isinstance(seed, int)):
            raise ConfigError(
                f"hyperparameters.teacher: key {seed!r}; expected a seed (a whole number)"
            )
        teacher_spec(text)
    if not isinstance(o["cells"], dict) or not o["cells"]:
        raise ConfigError("hyperparameters.cells: expected a mapping of name: config")
    return o


def seed_options(o: dict, seed: int) -> dict:
    """``o`` with the teacher of ``seed``: ``teacher`` itself, or from a mapping of
    seed: teacher (the members of one ensemble taught by different rules)."""
    teacher = o["teacher"]
    if isinstance(teacher, dict):
        if seed not in teacher:
            raise ConfigError(
                f"hyperparameters.teacher has no teacher for seed {seed}; "
                f"it names seeds {sorted(teacher)}"
            )
        teacher = teacher[seed]
    return {**o, "teacher": teacher}


def teacher_spec(text: str) -> tuple[float, int, bool, float | None] | None:
    """None for ``oracle``; (wait, hand rule, signal, impulse) for
    ``station:WAIT[:hand|:impulse][:signal][:IMPULSE]`` (``signal``: the teacher holds
    at each trip's start until the hand shows its way, :class:`StationOracle`'s
    ``signal``; ``IMPULSE`` [N s]: the leaky impulse's threshold of the impulse rule and
    of the signal, None for the station memory's own, 0.4)."""
    if text == "oracle":
        return None
    name, _, rest = str(text).partition(":")
    wait, _, tail = rest.partition(":")
    parts = tail.split(":") if tail else []
    impulse = None
    if parts:
        try:
            impulse = float(parts[-1])
        except ValueError:
            pass
        else:
            parts = parts[:-1]
    signal = bool(parts) and parts[-1] == "signal"
    hand = ":".join(parts[:-1] if signal else parts)
    try:
        wait_s = float(wait or 0.0)
    except ValueError:
        wait_s = -1.0
    good_impulse = impulse is None or (math.isfinite(impulse) and impulse > 0.0)
    if name != "station" or not wait_s >= 0.0 or hand not in HAND_RULES or not good_impulse:
        raise ConfigError(
            f"hyperparameters.teacher = {text!r}: expected oracle or "
            "station:WAIT[:hand|:impulse][:signal][:IMPULSE] (WAIT >= 0 s, IMPULSE > 0 N s)"
        )
    return wait_s, HAND_RULES[hand], signal, impulse


def student_network(sizes, state=None):
    """An MLP of ``sizes`` with tanh between its layers (the student), with ``state``
    loaded where given."""
    import torch

    layers = []
    for i, (a, b) in enumerate(zip(sizes[:-1], sizes[1:], strict=True)):
        layers.append(torch.nn.Linear(a, b))
        if i < len(sizes) - 2:
            layers.append(torch.nn.Tanh())
    net = torch.nn.Sequential(*layers)
    if state is not None:
        net.load_state_dict(state)
    return net


def _sizes(env, o: dict) -> tuple[int, ...]:
    """The student's layer widths, from the env: its observation and belief entries in,
    a choice per station or four levers out."""
    from teleop_gym.learning.goal_belief import GoalBelief

    belief = GoalBelief(env, memory=o["action"] == "station")
    inputs = env.observation_space.shape[0] + belief.size
    out = belief.filter.stations if o["action"] == "station" else env.action_space.shape[0]
    return (inputs, *o["hidden"], out)


def collect(job) -> tuple[np.ndarray, np.ndarray, list[float]]:
    """Episodes with the student acting (round 0: goal inference or the blend): the
    visited inputs, the teacher's labels and the returns."""
    import warnings

    import torch

    from teleop_gym.learning.evaluation import OracleAssist
    from teleop_gym.learning.goal_belief import GoalBelief, station_choice, station_levers
    from teleop_gym.learning.goal_inference import StationOracle
    from teleop_gym.learning.models import make_env
    from teleop_gym.learning.references import oracle_for

    torch.set_num_threads(1)
    state, seeds, env_id, config, o = job
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        # the lean info: the same observations and rewards (the info is not read), a
        # faster step (the collection, 2026-12-24: 1,150-1,200 -> 1,310-1,390 steps/s)
        env = make_env(env_id, deep_merge(config, {"info_level": "lean"}))
    plain = env.unwrapped
    sizes = _sizes(plain, o)
    station = teacher_spec(o["teacher"])
    student = student_network(sizes, state) if state is not None else None
    choose = o["action"] == "station"
    features, labels, returns = [], [], []
    for seed in seeds:
        if station is None:
            teacher = OracleAssist(plain, **oracle_for(env_id, plain))
        else:
            wait, hand, signal, impulse = station
            teacher = StationOracle(plain, wait=wait, hand=hand, signal=signal, impulse=impulse)
        belief = GoalBelief(plain, memory=choose)
        observation, _ = env.reset(seed=seed)
        total = 0.0
        for k in range(plain.max_steps):
            seen, levers = belief.observe(observation, start=k == 0)
            seen = np.clip(seen, -1.0, 1.0)
            label, _ = teacher.predict(observation)
            features.append(seen)
            if choose:
                if teacher.arc is None:  # the teacher follows the hand: no station to learn
                    features.pop()
                else:
                    labels.append(station_choice(belief, observation, teacher.arc))
            else:
                labels.append(np.clip(np.asarray(label, np.float64), -1.0, 1.0))
            if student is None:
                action = belief.blend_levers(observation, levers) if choose else levers
            else:
                with torch.no_grad():
                    out = student(torch.as_tensor(seen[None])).numpy()[0]
                if choose:
                    action = station_levers(belief, observation, int(np.argmax(out)))
                else:
                    action = np.clip(out, -1.0, 1.0).astype(np.float32)
            observation, reward, terminated, truncated, _ = env.step(action)
            total += float(reward)
            if terminated or truncated:
                break
        returns.append(total)
    env.close()
    return np.array(features, np.float32), np.array(labels), returns


def fit(features, labels, sizes, o: dict, seed: int) -> tuple[dict, float]:
    """A fresh student fitted on all the data: cross entropy on the stations chosen, or
    mean squared error on the levers; (its weights, the last batch's loss)."""
    import torch

    torch.manual_seed(seed)
    net = student_network(sizes)
    optimizer = torch.optim.Adam(net.parameters(), o["learning_rate"])
    x = torch.as_tensor(features, dtype=torch.float32)
    if o["action"] == "station":
        y = torch.as_tensor(labels, dtype=torch.long)
        criterion = torch.nn.CrossEntropyLoss()
    else:
        y = torch.as_tensor(labels, dtype=torch.float32)

        def criterion(out, target):
            return ((out - target) ** 2).mean()

    loss = torch.zeros(())
    for _ in range(o["epochs"]):
        order = torch.randperm(len(x))
        for i in range(0, len(x), o["batch_size"]):
            batch = order[i : i + o["batch_size"]]
            loss = criterion(net(x[batch]), y[batch])
            optimizer.zero_grad()
            loss.backward()
            optimizer.step()
    return {k: v.clone() for k, v in net.state_dict().items()}, float(loss.item())


def student_model(state, env, o: dict):
    """A PPO model (of the wrapped env) whose deterministic action is the student's."""
    from teleop_gym.learning.goal_belief import wrap_env

    net = student_network(_sizes(env.unwrapped, o), state)
    wrapped = wrap_env(env, wrapper_name(o))
    return ppo_carrying(net, wrapped, o["hidden"], choice=o["action"] == "station")


def ppo_carrying(net, env, hidden, choice: bool = False):
    """A stable-baselines3 PPO model of ``env`` whose deterministic action is ``net``'s
    (its weights copied into the policy's mean network; ``choice``: a discrete action,
    the argmax of ``net``'s logits), checked on 64 probes; ``evaluate``, ``bench`` and
    the leaderboard load it as any PPO zip."""
    import torch
    from stable_baselines3 import PPO

    model = PPO(
        "MlpPolicy",
        env,
        policy_kwargs={
            "net_arch": {"pi": list(hidden), "vf": [64, 64]},
            "activation_fn": torch.nn.Tanh,
        },
        device="cpu",
        seed=0,
    )
    linears = [m for m in net if isinstance(m, torch.nn.Linear)]
    theirs = [m for m in model.policy.mlp_extractor.policy_net if isinstance(m, torch.nn.Linear)]
    with torch.no_grad():
        for mine, their in zip(linears, [*theirs, model.policy.action_net], strict=True):
            their.weight.copy_(mine.weight)
            their.bias.copy_(mine.bias)
        width = linears[0].in_features
        probe = np.random.default_rng(0).uniform(-1, 1, (64, width)).astype(np.float32)
        ours = net(torch.as_tensor(probe)).numpy()
    actions, _ = model.predict(probe, deterministic=True)
    expected = np.argmax(ours, 1) if choice else np.clip(ours, -1, 1)
    if not np.allclose(actions, expected, atol=1e-6):
        raise RuntimeError("the PPO copy of the student acts differently from the student")
    return model


def wrapper_name(o: dict) -> str:
    return "goal_station_choice" if o["action"] == "station" else "goal_direct"


def cell_configs(base: dict, cells: dict) -> list[tuple[str, dict]]:
    """(name, config) of each of ``cells`` (name: config or None) merged over ``base``:
    DAgger's cells over ``env.config``, and PPO's rollout cells (``training.rollout_cells``)."""
    return [(name, deep_merge(base, extra or {})) for name, extra in cells.items()]


def _cells(config: dict, o: dict) -> list[tuple[str, dict]]:
    return cell_configs(config["env"]["config"], o["cells"])


def check_dagger_config(config: dict) -> None:
    """Everything a DAgger run needs, before any folder: its options, a goal id, and
    each cell's config (made once)."""
    from teleop_gym.learning.models import make_env

    o = dagger_options(config)
    if config.get("ensemble") and o["action"] != "station":
        raise ConfigError(
            f"ensemble: true needs station students (hyperparameters.action = station); "
            f"this file trains {o['action']!r}"
        )
    for seed in config.get("seeds", []):
        seed_options(o, seed)  # each seed has its teacher
    if config["wrapper"] not in ("none", wrapper_name(o)):
        raise ConfigError(
            f"wrapper = {config['wrapper']!r}: DAgger with action {o['action']} trains the "
            f"wrapper {wrapper_name(o)!r} (leave it out)"
        )
    for name, cell in _cells(config, o):
        env = make_env(config["env"]["id"], cell)
        try:
            if not hasattr(env.unwrapped, "goal_arc") or not env.unwrapped.config["operator"].get(
                "human", {}
            ).get("goals"):
                raise ConfigError(
                    f"algorithm DAgger: {config['env']['id']} (cell {name!r}) has no goal stations"
                )
        finally:
            env.close()


def train_dagger_seed(config: dict, run_dir: Path, seed: int, resume: bool, log) -> Path:
    """One seed of DAgger into ``run_dir`` (module docstring); the final model's path."""
    from teleop_gym.core.config import load_json
    from teleop_gym.core.progress import Progress
    from teleop_gym.learning.artifacts import (
        append_line,
        save_model_atomically,
        whole_model_zip,
        write_atomically,
        write_json_atomically,
    )
    from teleop_gym.learning.evaluation import mean_ci
    from teleop_gym.learning.models import make_env
    from teleop_gym.learning.references import normalised, reference

    o = seed_options(dagger_options(config), seed)
    env_id = config["env"]["id"]
    cells = _cells(config, o)
    final = run_dir / "model.zip"
    if resume and final.exists() and (run_dir / "card.json").exists() and whole_model_zip(final):
        log(f"seed {seed}: done before ({final}), skipped")
        return final
    probe = make_env(env_id, cells[0][1])
    steps_per_episode = probe.unwrapped.max_steps
    sizes = _sizes(probe.unwrapped, o)
    probe.close()
    rounds = max(1, math.ceil(config["timesteps"] / (o["episodes_per_round"] * steps_per_episode)))
    refs = []
    for _, cell in cells:
        env = make_env(env_id, cell)
        refs.append(reference(env_id, env.unwrapped.config))
        env.close()
    key = "normalised" if all(refs) else "return"
    data_path, marker_path = run_dir / "dagger_data.npz", run_dir / "checkpoint.json"
    features = labels = state = None
    done_rounds, steps, wall_before = 0, 0, 0.0
    if resume and data_path.exists() and marker_path.exists():
        import torch

        marker = load_json(marker_path, "checkpoint record")
        with np.load(data_path) as data:
            features, labels = data["features"], data["labels"]
        state = torch.load(run_dir / "student.pt", weights_only=True)
        done_rounds, steps = int(marker["round"]) + 1, int(marker["timesteps"])
        wall_before = float(marker.get("wall_time_s", 0.0))
        log(f"seed {seed}: resuming after round {done_rounds - 1} ({steps:,} steps)")
    elif (run_dir / "evaluations.jsonl").exists():
        (run_dir / "evaluations.jsonl").unlink()
    started = time.perf_counter()
    line = Progress(f"seed {seed}", rounds, " rounds", start=done_rounds)
    line.update(done_rounds)
    last = ""
    for rnd in range(done_rounds, rounds):
        first = o["collect_seed"] + 10_000 * seed + 1_000 * rnd
        jobs = [
            (state, [first + k], env_id, cells[k % len(cells)][1], o)
            for k in range(o["episodes_per_round"])
        ]
        out = [collect(job) for job in jobs]
        x = np.concatenate([r[0] for r in out])
        y = np.concatenate([r[1] for r in out])
        steps += len(x)
        features = x if features is None else np.concatenate([features, x])
        labels = y if labels is None else np.concatenate([labels, y])
        state, loss = fit(features, labels, sizes, o, seed * 100 + rnd)
        scores = []
        for c, (_, cell) in enumerate(cells):
            seeds = list(
                range(config["eval"]["seed"], config["eval"]["seed"] + config["eval"]["episodes"])
            )
            _, _, returns = collect((state, seeds, env_id, cell, o))
            scores += [normalised(r, refs[c]) if key == "normalised" else r for r in returns]
        mean, half = mean_ci(scores)
        wall = wall_before + time.perf_counter() - started
        append_line(
            run_dir / "evaluations.jsonl",
            {
                "round": rnd,
                "timesteps": steps,
                "loss": loss,
                key: mean,
                f"{key}_ci95": half,
                "wall_time_s": wall,
            },
        )

        def save_data(tmp, features=features, labels=labels):
            with open(tmp, "wb") as f:
                np.savez(f, features=features, labels=labels)

        write_atomically(data_path, save_data)
        import torch

        write_atomically(run_dir / "student.pt", lambda tmp, s=state: torch.save(s, tmp))
        write_json_atomically(
            marker_path, {"round": rnd, "timesteps": steps, "wall_time_s": wall, "seed": seed}
        )
        last = f"round {rnd}: {key} {mean:.1f}"
        line.update(rnd + 1, last)
    line.close()
    wall = wall_before + time.perf_counter() - started
    model = student_model(state, make_env(env_id, cells[0][1]), o)
    save_model_atomically(model, final)
    write_json_atomically(
        run_dir / "card.json",
        {
            "algorithm": "DAgger",
            "env_id": env_id,
            "env_config": config["env"]["config"],
            "wrapper": wrapper_name(o),
            "seed": seed,
            "timesteps": steps,
            "rounds": rounds,
            "wall_time_s": round(wall, 1),
            "threads": 1,
            "n_envs": 1,
            "hyperparameters": {**o, "net": list(sizes)},
            "format": "a stable-baselines3 PPO zip whose policy "
            + ("logits are" if o["action"] == "station" else "mean is")
            + " the student",
            "teleop_gym": __import__("teleop_gym").__version__,
        },
    )
    log(f"seed {seed}: {rounds} rounds, {steps:,} steps in {wall / 60:.1f} min -> {final} ({last})")
    return final
