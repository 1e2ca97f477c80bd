"""PPO fine-tuning of a DAgger station student on AssistedGoal
(docs/reports/2026-12-24-assistedgoal-learners.md, "A learner with the station memory"): imitation
gives a start, reinforcement learning on the task's own reward goes past the teacher where the
student cannot see what the teacher sees (the teacher reads the goal at each station; the student
only the hand).

    python agents/finetune_goal_ppo.py --init agents/policies/legacy/assist_goal_v1_stations \\
        --seed 0 --out runs/goal_stations_ppo/seed_0

The student (``wrapper: goal_station_choice``: 55 entries, ``Discrete(6)``, the goal
law driving to the chosen station) is loaded from ``--init`` (a DAgger run folder:
``model.zip`` and ``card.json``, a PPO zip whose logits are the student). Its value
network was never trained, so for the first ``--warmup`` steps only the value network
learns (the policy's weights frozen); then both, with a small learning rate and clip
range (a fine-tune: the policy starts good and must not be thrown away by the first
noisy advantages). The episodes run in the five headline cells of
agents/evaluate_policies.py's goal task at once (one env each, ``--envs`` processes),
the reward normalised by its running return scale (VecNormalize). Collection seeds
are 300000 + 1000 * seed, apart from every evaluation and from DAgger's collection.

At the start, at the warmup's end, at the first rollout past each multiple of
``--eval-every`` steps and at the end, the current policy is written to
``checkpoints/<steps>/`` and scored on ``--eval-episodes`` episodes per cell (seeds
100000.., as the DAgger trainer's curve), normalised (in returns for a ``--config``
variant without references): ``evaluations.jsonl``. Written
into ``--out``, atomically: ``model.zip``, ``card.json`` (``algorithm: PPO``,
``wrapper: goal_station_choice``, the start's card under ``init``).
"""

from __future__ import annotations

import argparse
import json
import time
import warnings
from pathlib import Path


def _make(env_id: str, cell: dict):
    def make():
        warnings.simplefilter("ignore")
        import gymnasium as gym

        import teleop_gym  # noqa: F401
        from teleop_gym.learning.goal_belief import GoalStationWrapper

        return GoalStationWrapper(gym.make(env_id, config=cell))

    return make


def _freeze(model, frozen: bool) -> None:
    """The policy's own weights (its hidden layers and logits) frozen or not; the value
    network always learns."""
    policy = model.policy
    for part in (policy.mlp_extractor.policy_net, policy.action_net):
        for p in part.parameters():
            p.requires_grad_(not frozen)


def main() -> None:
    import torch
    from evaluate_policies import TASKS
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.vec_env import SubprocVecEnv, VecNormalize
    from train_goal_imitation import deep_merge

    import teleop_gym
    from teleop_gym.learning.evaluation import evaluate_policy, mean_ci
    from teleop_gym.learning.training import (
        append_line,
        save_model_atomically,
        write_json_atomically,
    )

    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--init", type=Path, required=True, help="a DAgger station run folder")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--steps", type=int, default=1_000_000, help="env steps, all cells")
    parser.add_argument("--warmup", type=int, default=100_000, help="steps of the value net alone")
    parser.add_argument("--learning-rate", type=float, default=1e-4)
    parser.add_argument("--clip", type=float, default=0.1)
    parser.add_argument("--ent", type=float, default=0.0, help="entropy coefficient")
    parser.add_argument("--gamma", type=float, default=0.995)
    parser.add_argument("--gae-lambda", type=float, default=0.95)
    parser.add_argument("--n-steps", type=int, default=1024, help="per env and rollout")
    parser.add_argument("--epochs", type=int, default=5)
    parser.add_argument("--batch-size", type=int, default=512)
    parser.add_argument("--eval-every", type=int, default=200_000)
    parser.add_argument("--eval-episodes", type=int, default=4, help="per cell")
    parser.add_argument(
        "--config",
        default="{}",
        help="JSON merged into every cell's config (a variant of the id; without its "
        "references the curve is in returns)",
    )
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args()
    if not (args.init / "card.json").is_file() or not (args.init / "model.zip").is_file():
        parser.error(f"--init {args.init}: expected a run folder with model.zip and card.json")
    card = json.loads((args.init / "card.json").read_text())
    if card.get("wrapper") != "goal_station_choice":
        parser.error(
            f"--init {args.init}: its wrapper is {card.get('wrapper')!r}; "
            "expected a station student (goal_station_choice)"
        )
    for name in ("steps", "n_steps", "epochs", "batch_size", "eval_every", "eval_episodes"):
        if getattr(args, name) < 1:
            parser.error(f"--{name.replace('_', '-')} {getattr(args, name)}: expected >= 1")
    if not 0 <= args.warmup < args.steps:
        parser.error(f"--warmup {args.warmup}: expected in [0, --steps)")
    torch.set_num_threads(1)
    env_id = card["env_id"]
    cells = [deep_merge(c, json.loads(args.config)) for c in TASKS["goal"]["sets"].values()]
    names = list(TASKS["goal"]["sets"])
    venv = SubprocVecEnv([_make(env_id, c) for c in cells])
    venv = VecNormalize(venv, norm_obs=False, norm_reward=True, gamma=args.gamma)
    venv.seed(300_000 + 1000 * args.seed)
    hyper = {
        "learning_rate": args.learning_rate,
        "clip_range": args.clip,
        "ent_coef": args.ent,
        "gamma": args.gamma,
        "gae_lambda": args.gae_lambda,
        "n_steps": args.n_steps,
        "n_epochs": args.epochs,
        "batch_size": args.batch_size,
    }
    model = PPO.load(args.init / "model.zip", env=venv, device="cpu", **hyper)
    model.set_random_seed(args.seed)
    args.out.mkdir(parents=True, exist_ok=True)
    curve = args.out / "evaluations.jsonl"
    if curve.exists():
        curve.unlink()
    started = time.perf_counter()

    def evaluate(steps: int) -> None:
        folder = args.out / "checkpoints" / f"{steps}"
        save_model_atomically(model, folder / "model.zip")
        write_json_atomically(folder / "card.json", {**card, "timesteps": steps})
        scores = {}
        for name, cell in zip(names, cells, strict=True):
            out = evaluate_policy(
                str(folder / "model.zip"), env_id, cell, args.eval_episodes, 100_000
            )
            key = "normalised" if "normalised" in out["summary"] else "return"
            scores[name] = out["summary"][key]
        mean, half = mean_ci(list(scores.values()))  # over the cells' means
        row = {
            "timesteps": steps,
            key: mean,
            f"{key}_ci95": half,
            "cells": scores,
            "wall_time_s": time.perf_counter() - started,
        }
        append_line(curve, row)
        print(json.dumps(row), flush=True)

    done = set()

    def score(steps: int) -> None:
        if steps not in done:
            done.add(steps)
            evaluate(steps)

    class Every(BaseCallback):
        """A score at the start of each rollout past the next multiple of
        --eval-every: after the update on every step collected so far."""

        def _on_rollout_start(self) -> None:
            steps = int(self.model.num_timesteps)
            if steps // args.eval_every > max(done) // args.eval_every:
                score(steps)

        def _on_step(self) -> bool:
            return True

    score(0)
    if args.warmup:
        _freeze(model, True)
        model.learn(args.warmup, callback=Every(), reset_num_timesteps=True)
        _freeze(model, False)
        score(int(model.num_timesteps))  # the value net trained, the policy as loaded
    model.learn(args.steps - model.num_timesteps, callback=Every(), reset_num_timesteps=False)
    score(int(model.num_timesteps))
    wall = time.perf_counter() - started
    save_model_atomically(model, args.out / "model.zip")
    write_json_atomically(
        args.out / "card.json",
        {
            "algorithm": "PPO",  # fine-tuned: the start is under "init"
            "env_id": env_id,
            "env_config": deep_merge(card.get("env_config", {}), json.loads(args.config)),
            "wrapper": "goal_station_choice",
            "seed": args.seed,
            "timesteps": int(model.num_timesteps),
            "wall_time_s": round(wall, 1),
            "threads": 1,
            "n_envs": len(cells),
            "hyperparameters": {**hyper, "warmup": args.warmup, "normalize_reward": True},
            "cells": cells,
            "init": card,
            "format": "a stable-baselines3 PPO zip whose policy logits are the student",
            "teleop_gym": teleop_gym.__version__,
        },
    )
    venv.close()
    print(f"written {args.out} ({wall / 60:.1f} min)")


if __name__ == "__main__":
    main()
