"""DAgger station students as one policy (docs/training.md, "Imitation";
docs/reports/2026-12-24-assistedgoal-learners.md, "An ensemble of students"): the mean of the
members' logits.

Each student collapses on episodes of its own (a fight it read wrong); the mean of
their logits keeps the choice most of them make (bagging, Breiman 1996; ensembles of
DAgger students, Menda et al. 2019). The result is one stable-baselines3 PPO zip,
exactly: the members' MLPs (tanh, two hidden layers) side by side make one MLP whose
hidden layers are the members' stacked (the second block-diagonal) and whose logits
are the mean of theirs, so that ``make_policy``, ``teleop-gym evaluate``, ``bench``
and the leaderboard load it with its card (``wrapper: goal_station_choice``) like any
student.

Made by ``teleop-gym ensemble RUN... --out DIR``, or by ``teleop-gym train`` itself for
a training file with ``ensemble: true`` (into ``<out>/ensemble`` once every seed is
done). The card lists the members' cards; its ``timesteps`` is the members' sum, its
``wall_time_s`` the longest member's (the members train as runs of their own, side by
side; all of them in ``members_wall_time_s``).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from teleop_gym.core.config import ConfigError, load_json

WRAPPER = "goal_station_choice"


def combine(models: list, env):
    """One PPO model whose logits are the mean of the station students' ``models``
    (each a PPO zip of two tanh layers and a head), for the plain AssistedGoal ``env``."""
    import torch
    from stable_baselines3 import PPO

    from teleop_gym.learning.goal_belief import GoalStationWrapper

    actors = []
    for i, m in enumerate(models):
        net = m.policy.mlp_extractor.policy_net
        layers = [x for x in net if isinstance(x, torch.nn.Linear)]
        if len(layers) != 2 or not all(isinstance(x, torch.nn.Tanh) for x in net[1::2]):
            raise ConfigError(
                f"ensemble member {i}: {len(layers)} hidden layer(s); a station student has "
                "2 tanh layers"
            )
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
    if any(a[0].in_features != first.in_features for a in actors) or any(
        a[2].out_features != head.out_features for a in actors
    ):
        raise ConfigError(
            f"ensemble members: inputs {[a[0].in_features for a in actors]} and outputs "
            f"{[a[2].out_features for a in actors]}; this env's student has "
            f"{first.in_features} and {head.out_features}"
        )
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


def member_cards(folders: list[Path]) -> list[dict]:
    """The members' cards, checked: 2 or more station students of one env and config."""
    if len(folders) < 2:
        raise ConfigError(f"{len(folders)} member given: an ensemble needs 2 or more")
    cards = []
    for folder in folders:
        path = Path(folder) / "card.json"
        if not path.is_file() or not (Path(folder) / "model.zip").is_file():
            raise ConfigError(f"ensemble member {folder}: no model.zip and card.json there")
        card = load_json(path, "ensemble member's card")
        if card.get("wrapper") != WRAPPER:
            raise ConfigError(
                f"ensemble member {folder}: its wrapper is {card.get('wrapper')!r}; "
                f"expected a station student ({WRAPPER})"
            )
        cards.append(card)
    ids = {c["env_id"] for c in cards}
    configs = {json.dumps(c.get("env_config", {}), sort_keys=True) for c in cards}
    if len(ids) > 1 or len(configs) > 1:
        raise ConfigError(f"the members were trained on different envs: {sorted(ids | configs)}")
    return cards


def ensemble_runs(folders, out, arbitration=None) -> Path:
    """The students in ``folders`` (run folders of model.zip and card.json) as one model in
    ``out`` (model.zip and card.json, each written atomically); its path. ``arbitration``
    (``{"low", "high"}`` or None) goes into the card: the policy's hand-over to the
    follower where the ensemble is unsure (:class:`GoalStationPolicy`)."""
    import gymnasium as gym
    import torch

    import teleop_gym
    from teleop_gym.learning.artifacts import save_model_atomically, write_json_atomically
    from teleop_gym.learning.goal_belief import check_arbitration
    from teleop_gym.learning.models import load_model

    arbitration = check_arbitration(arbitration)  # before any member is read
    folders = [Path(f) for f in folders]
    out = Path(out)
    cards = member_cards(folders)
    torch.set_num_threads(1)
    env_id, env_config = cards[0]["env_id"], cards[0].get("env_config", {})
    models = [load_model(folder / "model.zip") for folder in folders]
    env = gym.make(env_id, config=env_config).unwrapped
    model = combine(models, env)
    env.close()
    save_model_atomically(model, out / "model.zip")
    width = model.policy.mlp_extractor.policy_net[0].out_features
    algorithms = sorted({c["algorithm"] for c in cards})  # DAgger, PPO fine-tuned, or both
    write_json_atomically(
        out / "card.json",
        {
            "algorithm": "+".join(algorithms),
            "env_id": env_id,
            "env_config": env_config,
            "wrapper": WRAPPER,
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
                "net": [
                    model.policy.observation_space.shape[0],
                    width,
                    width,
                    model.policy.action_net.out_features,
                ],
            },
            "members": cards,
            **({} if arbitration is None else {"arbitration": arbitration}),
            "member_folders": [str(f) for f in folders],
            "format": "a stable-baselines3 PPO zip whose policy logits are the mean of the "
            "members' (their MLPs side by side)",
            "teleop_gym": teleop_gym.__version__,
        },
    )
    return out / "model.zip"
