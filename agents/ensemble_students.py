"""An ensemble of DAgger station students as one policy (docs/scoring.md, "An
ensemble of students"): the mean of the members' logits, each member a student of
``agents/train_goal_imitation.py --action station`` trained from its own seed.

    python agents/ensemble_students.py runs/stations/seed_0 runs/stations/seed_1 \\
        runs/stations/seed_2 --out agents/policies/assist_goal_v1_station_ensemble

The students disagree where each is unsure, and each collapses on episodes of its own
(a fight it read wrong); the mean of their logits keeps the choice most of them make
(bagging, Breiman 1996; ensembles of DAgger students, Menda et al. 2019). The result
is written as one stable-baselines3 PPO zip, exactly: the members' MLPs (55-256-256-6,
tanh) side by side make one MLP 55-(256 K)-(256 K)-6 whose hidden layers are the
members' stacked (the second block-diagonal) and whose logits are the mean of theirs,
so that ``make_policy``, ``teleop-gym evaluate`` and ``bench`` load it with its card
(``wrapper: goal_station_choice``) like any student. The card lists the members'
cards; its ``timesteps`` is the members' sum, its ``wall_time_s`` the longest member's
(each member a run of its own, side by side; all of them in ``members_wall_time_s``).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np


def combine(models: list, env):
    """One PPO model whose logits are the mean of the station students' ``models``."""
    import torch
    from stable_baselines3 import PPO

    from teleop_gym.learning.goal_belief import GoalStationWrapper

    actors = []
    for m in models:
        net = m.policy.mlp_extractor.policy_net
        layers = [x for x in net if isinstance(x, torch.nn.Linear)]
        if len(layers) != 2 or not all(isinstance(x, torch.nn.Tanh) for x in net[1::2]):
            raise ValueError("an ensemble member must be a station student (2 tanh layers)")
        actors.append((*layers, m.policy.action_net))
    k = len(actors)
    width = [a[0].out_features for a in actors]
    total = sum(width)
    model = PPO(
        "MlpPolicy",
        GoalStationWrapper(env),
        policy_kwargs={
            "net_arch": {"pi": [total, total], "vf": [64, 64]},
            "activation_fn": torch.nn.Tanh,
        },
        device="cpu",
        seed=0,
    )
    policy = model.policy
    first, second = policy.mlp_extractor.policy_net[0], policy.mlp_extractor.policy_net[2]
    head = policy.action_net
    with torch.no_grad():
        second.weight.zero_()
        at = 0
        for (a, b, c), w in zip(actors, width, strict=True):
            first.weight[at : at + w] = a.weight
            first.bias[at : at + w] = a.bias
            second.weight[at : at + w, at : at + w] = b.weight
            second.bias[at : at + w] = b.bias
            head.weight[:, at : at + w] = c.weight / k
            at += w
        head.bias.copy_(sum(c.bias for _, _, c in actors) / k)
        size = policy.observation_space.shape[0]
        probe = torch.as_tensor(
            np.random.default_rng(0).uniform(-1, 1, (64, size)), dtype=torch.float32
        )
        mean = sum(m.policy.action_net(m.policy.mlp_extractor.forward_actor(probe)) for m in models)
        ours = head(policy.mlp_extractor.forward_actor(probe))
    if not torch.allclose(ours, mean / k, atol=1e-5):
        raise RuntimeError("the ensemble's logits are not the mean of its members'")
    return model


def main() -> None:
    import gymnasium as gym
    import torch

    import teleop_gym
    from teleop_gym.learning.models import load_model
    from teleop_gym.learning.training import save_model_atomically, write_json_atomically

    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("members", type=Path, nargs="+", help="DAgger station run folders")
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args()
    if len(args.members) < 2:
        parser.error(f"{len(args.members)} member given: an ensemble needs 2 or more")
    cards = []
    for folder in args.members:
        path = folder / "card.json"
        if not path.is_file():
            parser.error(f"member {folder}: no card.json there")
        card = json.loads(path.read_text())
        if card.get("wrapper") != "goal_station_choice":
            parser.error(
                f"member {folder}: its wrapper is {card.get('wrapper')!r}; "
                "expected a station student (goal_station_choice)"
            )
        cards.append(card)
    ids = {c["env_id"] for c in cards}
    configs = {json.dumps(c.get("env_config", {}), sort_keys=True) for c in cards}
    if len(ids) > 1 or len(configs) > 1:
        parser.error(f"the members were trained on different envs: {sorted(ids | configs)}")
    torch.set_num_threads(1)
    env_id, env_config = cards[0]["env_id"], cards[0].get("env_config", {})
    models = [load_model(folder / "model.zip") for folder in args.members]
    model = combine(models, gym.make(env_id, config=env_config).unwrapped)
    save_model_atomically(model, args.out / "model.zip")
    width = model.policy.mlp_extractor.policy_net[0].out_features
    write_json_atomically(
        args.out / "card.json",
        {
            "algorithm": "DAgger",
            "env_id": env_id,
            "env_config": env_config,
            "wrapper": "goal_station_choice",
            "seed": [c["seed"] for c in cards],
            "timesteps": sum(int(c["timesteps"]) for c in cards),
            # the members train as runs of their own, side by side: the longest of them
            "wall_time_s": max(float(c["wall_time_s"]) for c in cards),
            "members_wall_time_s": [float(c["wall_time_s"]) for c in cards],
            "threads": 1,
            "n_envs": 1,
            "hyperparameters": {
                "members": len(cards),
                "combination": "the mean of the members' logits",
                "net": [model.policy.observation_space.shape[0], width, width, 6],
            },
            "members": cards,
            "format": "a stable-baselines3 PPO zip whose policy logits are the mean of the "
            "members' (their MLPs side by side)",
            "teleop_gym": teleop_gym.__version__,
        },
    )
    print(f"written {args.out}: {len(cards)} members")


if __name__ == "__main__":
    main()
