"""The learned assist of AssistedGoal: imitation of the oracle from the goal
filter's belief (DAgger, Ross, Gordon and Bagnell 2011, with a privileged teacher as in
"learning by cheating", Chen et al. 2020). Shipped as agents/policies/legacy/assist_goal_dagger.

    python agents/train_goal_imitation.py --seed 0 --out runs/goal_dagger/seed_0

(the defaults, 4 rounds of 100 episodes, 600k steps, made the shipped policy of v0,
seed 2: about 10 min a seed on 2 cores; ``--env`` picks the version, by default the
goal task's of agents/evaluate_policies.py).

The student sees what ``wrapper: goal_direct`` gives a learner (the observation and the
filter's belief, :class:`teleop_gym.learning.goal_belief.GoalBelief`: 42 entries; the
filter is its memory) and puts out the four levers itself (an MLP 42-256-256-4, tanh,
the output clipped to the action box). The teacher is ``oracle_assist`` with the
cell's variant (it reads the hidden goal), or with ``--teacher station:WAIT`` the
station oracle (docs/scoring.md, "What the oracle knows": the goal only at the
stations, WAIT s after reaching each, about what the student can learn from the
hand); its action at every visited state is the label. Each round collects
``--episodes`` episodes spread over the five headline cells of
agents/evaluate_policies.py's goal task (each controller, the laggy and the noisy
pilot): round 0 visits the states of goal inference acting, every later round those of
the student acting, and the student is refit on all the data so far (mean squared
error, Adam). After each round it is evaluated on 2 episodes per cell (seeds 100000..,
apart from the reference seeds and from the collection's 200000..), normalised by each
cell's references: the learning curve.

``--base blend`` makes the student a residual on ``goal_blend_assist`` instead
(``wrapper: goal_blend_residual``): its label is the teacher's levers minus the
blend's (within the action box), its action the blend's plus its output, and round 0
visits the states of the blend acting; a student that puts out zeros is the blend.

``--inputs station`` adds the station memory to what the student sees
(:class:`teleop_gym.learning.station_memory.StationMemory`, 55 entries: the trip's way,
the dwell and the pushes at the station, the stations pushed on from), and ``--action
station`` makes it choose which station to drive to instead of the levers (``wrapper:
goal_station_choice``, an MLP 55-256-256-6, cross entropy on the station the teacher
drives to, which needs ``--teacher station:WAIT[:hand|:impulse]``; round 0 visits the
blend's states). docs/reports/2026-12-24-assistedgoal-learners.md, "A learner with the station
memory", has what they scored. ``--mixture BETA`` is DAgger's mixture roll-in: in round i >= 1 the
teacher acts at each step with probability BETA**i (drawn from the episode's seed), the student
otherwise; the labels are the teacher's at every step as before.

Written into ``--out``, each file atomically: ``model.zip`` (a stable-baselines3 PPO
zip whose policy mean is the student, so that ``make_policy``, ``teleop-gym evaluate``
and ``bench`` load it with its card), ``card.json`` (``algorithm: DAgger``,
``wrapper: goal_direct``) and ``evaluations.jsonl`` (one row per round).
"""

from __future__ import annotations

import argparse
import json
import time
import warnings
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from teleop_gym.core.config import deep_merge

SIZES = (42, 256, 256, 4)
INPUTS = {"belief": 42, "station": 55, "observation": 23}  # what the student sees: --inputs
# the card's wrapper for (--inputs, --base): the levers themselves or a residual on the blend
WRAPPER = {
    ("belief", "none"): "goal_direct",
    ("belief", "blend"): "goal_blend_residual",
    ("station", "blend"): "goal_station_residual",
    ("observation", "none"): "none",
}


# --teacher station:WAIT:RULE: the station oracle's hand rule (StationOracle's hand)
HAND_RULES = {"": 0, "hand": 1, "impulse": 2}
STATIONS = 6  # AssistedGoal's stations: the outputs of a station choice (--action station)


def _sizes(inputs: str, action: str = "levers") -> tuple[int, ...]:
    return (INPUTS[inputs], *SIZES[1:-1], STATIONS if action == "station" else SIZES[-1])


def _network(state=None, inputs: str = "belief", action: str = "levers"):
    """The student for ``inputs`` and ``action`` (the package's MLP)."""
    from teleop_gym.learning.imitation import student_network

    return student_network(_sizes(inputs, action), state)


def _episodes(job):
    """Run episodes: (features, teacher labels, returns); the student acts unless None."""
    warnings.simplefilter("ignore")
    import gymnasium as gym
    import torch

    import teleop_gym  # noqa: F401
    from teleop_gym.learning.evaluation import OracleAssist
    from teleop_gym.learning.goal_belief import (
        GoalBelief,
        base_levers,
        residual_action,
        station_choice,
        station_levers,
    )
    from teleop_gym.learning.goal_inference import StationOracle
    from teleop_gym.learning.references import oracle_for

    torch.set_num_threads(1)
    state, seeds, env_id, config, inputs, base, station, kind, mixture = job
    env = gym.make(env_id, config=config)
    plain = env.unwrapped
    student = _network(state, inputs, kind) if state is not None else None
    features, labels, returns = [], [], []
    for seed in seeds:
        if station is None:  # the oracle, or the station oracle (fresh per episode)
            teacher = OracleAssist(plain, **oracle_for(env_id, plain))
        else:
            teacher = StationOracle(plain, wait=station[0], hand=station[1])
        belief = GoalBelief(plain, memory=inputs == "station")
        coin = np.random.default_rng(seed)  # the mixture's draws: the teacher acts or not
        observation, _ = env.reset(seed=seed)
        total = 0.0
        for k in range(plain.max_steps):
            seen, levers = belief.observe(observation, start=k == 0)
            seen = np.clip(observation if inputs == "observation" else seen, -1.0, 1.0)
            under = base_levers(belief, base, observation, levers)
            label, _ = teacher.predict(observation)
            features.append(seen)
            if kind == "station":  # the station the teacher drives to
                labels.append(station_choice(belief, observation, teacher.arc))
            else:  # the residual to learn, within the action box as the wrapper takes it
                labels.append(np.clip(np.asarray(label, np.float64) - under, -1.0, 1.0))
            if student is not None and mixture > 0.0 and coin.random() < mixture:
                action = label  # DAgger's mixture roll-in: the teacher acts this step
            elif student is None:  # round 0: goal inference, or the blend (under its residual)
                if kind == "station":
                    action = belief.blend_levers(observation, levers)
                else:
                    action = under if base == "blend" else levers
            else:
                with torch.no_grad():
                    out = student(torch.as_tensor(seen[None])).numpy()[0]
                if kind == "station":
                    action = station_levers(belief, observation, int(np.argmax(out)))
                else:
                    action = residual_action(np.clip(out, -1.0, 1.0), under)
            observation, reward, terminated, truncated, _ = env.step(action)
            total += float(reward)
            if terminated or truncated:
                break
        returns.append(total)
    return np.array(features), np.array(labels), returns


def _fit(features, labels, seed: int, epochs=15, inputs="belief", action="levers"):
    """The student refit on all the data (the package's fit): mean squared error on the
    levers, or cross entropy on the station chosen."""
    from teleop_gym.learning.imitation import fit

    options = {"action": action, "epochs": epochs, "batch_size": 512, "learning_rate": 1e-3}
    return fit(features, labels, _sizes(inputs, action), options, seed)


def student_model(state, env, inputs: str = "belief", base: str = "none", action="levers"):
    """A PPO model whose deterministic action is the student's (its mean network, or its
    logits with ``action`` station, carry the student's weights; the value net and the
    log std are unused)."""
    import torch
    from stable_baselines3 import PPO

    from teleop_gym.learning.goal_belief import GoalBeliefWrapper, GoalStationWrapper

    hidden = list(SIZES[1:-1])
    if action == "station":
        wrapped = GoalStationWrapper(env)
    elif inputs == "observation":
        wrapped = env
    else:
        wrapped = GoalBeliefWrapper(env, base=base, memory=inputs == "station")
    model = PPO(
        "MlpPolicy",
        wrapped,
        policy_kwargs={"net_arch": {"pi": hidden, "vf": [64, 64]}, "activation_fn": torch.nn.Tanh},
        device="cpu",
        seed=0,
    )
    net = _network(state, inputs, action)
    policy = model.policy
    with torch.no_grad():
        for mine, theirs in (
            (net[0], policy.mlp_extractor.policy_net[0]),
            (net[2], policy.mlp_extractor.policy_net[2]),
            (net[4], policy.action_net),
        ):
            theirs.weight.copy_(mine.weight)
            theirs.bias.copy_(mine.bias)
        probe = torch.as_tensor(
            np.random.default_rng(0).uniform(-1, 1, (64, INPUTS[inputs])), dtype=torch.float32
        )
        ours = net(probe).numpy()
    actions, _ = model.predict(probe.numpy(), deterministic=True)
    expected = np.argmax(ours, 1) if action == "station" else np.clip(ours, -1, 1)
    if not np.allclose(actions, expected, atol=1e-6):
        raise RuntimeError("the PPO copy of the student acts differently from the student")
    return model


def main() -> None:
    import gymnasium as gym
    import torch
    from evaluate_policies import TASKS

    import teleop_gym  # noqa: F401
    from teleop_gym.learning.evaluation import mean_ci
    from teleop_gym.learning.references import normalised, reference
    from teleop_gym.learning.training import (
        save_model_atomically,
        write_atomically,
        write_json_atomically,
    )

    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--env", default=TASKS["goal"]["env_id"], help="the AssistedGoal version")
    parser.add_argument("--rounds", type=int, default=4)
    parser.add_argument("--episodes", type=int, default=100, help="collected per round")
    parser.add_argument("--epochs", type=int, default=15)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument(
        "--config",
        default="{}",
        help="JSON merged into every cell's config (a variant of the id; without its "
        "references the curve is in returns)",
    )
    parser.add_argument(
        "--inputs",
        choices=sorted(INPUTS),
        default="belief",
        help="belief: the observation and the filter's belief (its memory); station: "
        "those and the station memory (StationMemory: what the hand said at the "
        "stations, 55 entries; with --base blend); observation: the 23 entries alone "
        "(the ablation: no memory)",
    )
    parser.add_argument(
        "--base",
        choices=("none", "blend"),
        default="none",
        help="none: the student puts out the levers (wrapper goal_direct); blend: a "
        "residual on goal_blend_assist's levers (wrapper goal_blend_residual), the "
        "teacher's label minus the blend's, round 0 on the blend's states",
    )
    parser.add_argument(
        "--teacher",
        default="oracle",
        help="oracle: oracle_assist with the cell's variant (it reads the goal); "
        "station:WAIT[:hand|:impulse]: station_oracle:WAIT (the goal only at the stations, WAIT s "
        "after reaching each: a teacher with about the student's information; with hand, "
        "or as soon as the hand pushes on from the station: station_oracle:WAIT:1; with "
        "impulse, as soon as the hand's leaky impulse does: station_oracle:WAIT:2)",
    )
    parser.add_argument(
        "--action",
        choices=("levers", "station"),
        default="levers",
        help="levers: the four levers (or a residual, --base); station: which station to "
        "drive to (wrapper goal_station_choice: the goal law drives; the label the station "
        "the teacher drives to, cross entropy; round 0 on the blend's states)",
    )
    parser.add_argument(
        "--mixture",
        type=float,
        default=0.0,
        help="DAgger's mixture roll-in (Ross et al. 2011): in round i >= 1 the teacher "
        "acts at each step with probability MIXTURE**i, the student otherwise (0: the "
        "student alone)",
    )
    parser.add_argument("--out", type=Path, required=True, help="the run folder")
    args = parser.parse_args()
    station = None  # the station oracle's (wait, hand)
    if args.teacher != "oracle":
        name, _, rest = args.teacher.partition(":")
        wait, _, hand = rest.partition(":")
        try:
            station = (float(wait or 0.0), HAND_RULES.get(hand, -1))
        except ValueError:
            station = (-1.0, 0)
        if name != "station" or not station[0] >= 0.0 or station[1] < 0:
            parser.error(
                f"--teacher {args.teacher!r}: expected oracle or "
                "station:WAIT[:hand|:impulse], WAIT >= 0"
            )
    if args.action == "station" and (station is None or args.inputs != "station"):
        parser.error(
            "--action station needs --teacher station:WAIT (its label is the station the "
            "teacher drives to) and --inputs station (the memory)"
        )
    if args.action == "levers" and (args.inputs, args.base) not in WRAPPER:
        parser.error(
            f"--inputs {args.inputs} --base {args.base}: allowed: "
            + ", ".join(f"--inputs {i} --base {b}" for i, b in WRAPPER)
        )
    if not 0.0 <= args.mixture < 1.0:
        parser.error(f"--mixture {args.mixture!r}: expected in [0, 1)")
    torch.set_num_threads(1)
    cells = [deep_merge(c, json.loads(args.config)) for c in TASKS["goal"]["sets"].values()]
    refs = [reference(args.env, gym.make(args.env, config=c).unwrapped.config) for c in cells]
    key = "normalised" if all(refs) else "return"  # a variant without references: returns
    started = time.perf_counter()
    curve = []
    features = labels = None
    state = None
    steps = 0
    with ProcessPoolExecutor(args.jobs) as pool:

        def run(state, seeds, mixture=0.0):
            """Episode k of ``seeds`` in cell k mod 5; returns also per episode's cell."""
            jobs = [
                (
                    state,
                    [s],
                    args.env,
                    cells[k % len(cells)],
                    args.inputs,
                    args.base,
                    station,
                    args.action,
                    mixture,
                )
                for k, s in enumerate(seeds)
            ]
            out = list(pool.map(_episodes, jobs))
            x = np.concatenate([o[0] for o in out])
            y = np.concatenate([o[1] for o in out])
            scores = [
                normalised(o[2][0], refs[k % len(cells)]) if key == "normalised" else o[2][0]
                for k, o in enumerate(out)
            ]
            return x, y, scores

        for rnd in range(args.rounds):
            first = 200_000 + 10_000 * args.seed + 1_000 * rnd  # apart from every evaluation
            # (round 0 has no student: the blend or goal inference acts whatever the draw)
            x, y, acting = run(state, list(range(first, first + args.episodes)), args.mixture**rnd)
            steps += len(x)
            features = x if features is None else np.concatenate([features, x])
            labels = y if labels is None else np.concatenate([labels, y])
            state, loss = _fit(
                features, labels, args.seed * 100 + rnd, args.epochs, args.inputs, args.action
            )
            _, _, score = run(state, list(range(100_000, 100_000 + 2 * len(cells))))
            mean, half = mean_ci(score)
            row = {
                "round": rnd,
                "timesteps": steps,
                f"acting_{key}": float(np.mean(acting)),
                "loss": loss,
                key: mean,
                f"{key}_ci95": half,
                "wall_time_s": time.perf_counter() - started,
            }
            curve.append(row)
            print(json.dumps(row), flush=True)
    wall = time.perf_counter() - started
    model = student_model(state, gym.make(args.env), args.inputs, args.base, args.action)
    save_model_atomically(model, args.out / "model.zip")
    write_json_atomically(
        args.out / "card.json",
        {
            "algorithm": "DAgger",
            "env_id": args.env,
            "env_config": json.loads(args.config),
            "wrapper": "goal_station_choice"
            if args.action == "station"
            else WRAPPER[args.inputs, args.base],
            "seed": args.seed,
            "timesteps": steps,
            "wall_time_s": round(wall, 1),
            "threads": 1,
            "n_envs": 1,
            "hyperparameters": {
                "rounds": args.rounds,
                "episodes_per_round": args.episodes,
                "epochs": args.epochs,
                "batch_size": 512,
                "learning_rate": 1e-3,
                "net": list(_sizes(args.inputs, args.action)),
                "action": args.action,
                "inputs": args.inputs,
                "teacher": "oracle_assist (the cell's variant)"
                if station is None
                else f"station_oracle:{station[0]:g}"
                + {v: f":{v} ({k})" for k, v in HAND_RULES.items() if v}.get(station[1], ""),
                "mixture": args.mixture,
                "round_0_actor": "goal_blend_assist"
                if args.base == "blend" or args.action == "station"
                else "goal_inference_assist",
                "base": args.base,
            },
            "cells": cells,
            "format": "a stable-baselines3 PPO zip whose policy "
            + ("logits are" if args.action == "station" else "mean is")
            + " the student",
            "teleop_gym": teleop_gym.__version__,
        },
    )
    text = "".join(json.dumps(r) + "\n" for r in curve)
    write_atomically(args.out / "evaluations.jsonl", lambda tmp: Path(tmp).write_text(text))
    print(f"written {args.out} ({wall / 60:.1f} min)")


if __name__ == "__main__":
    main()
