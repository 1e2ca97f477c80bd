"""Train a stable-baselines3 PPO policy on a teleop_gym environment.

    python agents/train_ppo.py --env TeleopGym/ContourFollowingAssisted-v0 \
        --timesteps 200000 --out agents/policies/contour_assisted_ppo.zip

Torch runs on one thread by default (on 2 cores it collapses when anything else
uses one); the model is written atomically (a temporary file, then a rename).
"""

from __future__ import annotations

import argparse
import os
import tempfile
from pathlib import Path


def save_atomically(model, path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, tmp = tempfile.mkstemp(suffix=".zip", dir=path.parent)
    os.close(handle)
    try:
        model.save(tmp)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def train(
    env_id: str,
    timesteps: int,
    out: Path,
    seed: int = 0,
    threads: int = 1,
    config: dict | None = None,
):
    import gymnasium as gym
    import torch
    from stable_baselines3 import PPO

    import teleop_gym  # noqa: F401  (registers the ids)

    torch.set_num_threads(threads)
    env = gym.make(env_id, config=config)
    model = PPO("MlpPolicy", env, n_steps=1024, batch_size=256, seed=seed, verbose=0)
    model.learn(total_timesteps=timesteps)
    save_atomically(model, out)
    return model


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--env", default="TeleopGym/ContourFollowingAssisted-v0")
    parser.add_argument("--timesteps", type=int, default=100_000)
    parser.add_argument("--out", type=Path, default=Path("agents/policies/ppo.zip"))
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--threads", type=int, default=1)
    args = parser.parse_args()
    train(args.env, args.timesteps, args.out, args.seed, args.threads)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
