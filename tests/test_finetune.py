"""PPO from a trained policy (``init``), its value function first (``value_warmup``),
over several cells (``cells``): docs/training.md, "Fine-tuning"
(teleop_gym/learning/training.py)."""

from __future__ import annotations

import pytest
import torch
import yaml
from station_logits import ensemble_and_member_logits

from teleop_gym.core.config import ConfigError
from teleop_gym.learning.models import load_card, load_model
from teleop_gym.learning.training import load_training_config, rollout_cells, train

ENV = {
    "id": "TeleopGym/AssistedGoal-v2",
    "config": {"episode_length": 3.0, "operator": {"population": "train"}},
}


@pytest.fixture(scope="module")
def student(tmp_path_factory):
    """A tiny DAgger station student's model.zip (2 rounds of 2 episodes)."""
    folder = tmp_path_factory.mktemp("student")
    path = folder / "dagger.yaml"
    path.write_text(
        yaml.safe_dump(
            {
                "algorithm": "DAgger",
                "env": ENV,
                "timesteps": 600,
                "seeds": [0],
                "eval": {"episodes": 1, "seed": 100000},
                "hyperparameters": {"episodes_per_round": 2, "epochs": 2, "hidden": [8, 8]},
            }
        )
    )
    (model,) = train(load_training_config(path), folder / "run", log=lambda *_: None)
    return model


def _config(tmp_path, student, **changes):
    data = {
        "algorithm": "PPO",
        "env": ENV,
        "wrapper": "goal_station_choice",
        "timesteps": 64,
        "seeds": [0],
        "n_envs": 2,
        "init": str(student),
        "value_warmup": 65,
        "eval": {"every": 10_000, "episodes": 1, "seed": 100000},
        "hyperparameters": {"n_steps": 16, "batch_size": 32, "n_epochs": 2},
    }
    data.update(changes)
    path = tmp_path / "ppo.yaml"
    path.write_text(yaml.safe_dump(data))
    return load_training_config(path)


def _nets(model):
    policy = model.policy
    actor = [*policy.mlp_extractor.policy_net.parameters(), *policy.action_net.parameters()]
    critic = [*policy.mlp_extractor.value_net.parameters(), *policy.value_net.parameters()]
    return [p.detach().clone() for p in actor], [p.detach().clone() for p in critic]


def test_the_warm_up_trains_the_value_alone_and_then_the_actor(tmp_path, student):
    """While fewer than ``value_warmup`` steps are done, PPO's updates leave the actor as
    the init had it and fit the value function; after them, the actor moves too."""
    init_actor, init_critic = _nets(load_model(student))
    warm = _config(tmp_path, student, value_warmup=65)  # every update of the 64 steps
    (path,) = train(warm, tmp_path / "warm", log=lambda *_: None)
    actor, critic = _nets(load_model(path))
    for a, b in zip(actor, init_actor, strict=True):
        torch.testing.assert_close(a, b, rtol=0, atol=0)
    assert any(not torch.equal(a, b) for a, b in zip(critic, init_critic, strict=True))
    card = load_card(path)
    assert card["init"] == str(student) and card["value_warmup"] == 65
    assert card["init_card"]["algorithm"] == "DAgger"  # what it was fine-tuned from

    free = _config(tmp_path, student, value_warmup=32)  # the second rollout's update
    (path,) = train(free, tmp_path / "free", log=lambda *_: None)
    actor, _ = _nets(load_model(path))
    assert any(not torch.equal(a, b) for a, b in zip(actor, init_actor, strict=True))


def test_the_rollout_envs_run_the_cells_in_turn(tmp_path, student):
    cells = {"mif": {}, "spsd": {"controller": "spsd"}}
    config = _config(tmp_path, student, cells=cells)
    runs = rollout_cells(config)
    assert [name for name, _ in runs] == ["mif", "spsd"]
    assert runs[1][1]["controller"] == "spsd" and runs[1][1]["info_level"] == "lean"
    assert runs[1][1]["operator"] == {"population": "train"}  # over env.config
    (path,) = train(config, tmp_path / "run", log=lambda *_: None)
    assert load_card(path)["cells"] == cells
    assert rollout_cells(_config(tmp_path, student)) == [
        ("env", {"info_level": "lean", **ENV["config"]})
    ]


def test_fine_tuned_station_students_make_an_ensemble(tmp_path, student):
    config = _config(tmp_path, student, seeds=[0, 1], ensemble=True, value_warmup=0)
    paths = train(config, tmp_path / "run", log=lambda *_: None)
    ours, logits = ensemble_and_member_logits(tmp_path / "run" / "ensemble" / "model.zip", paths)
    torch.testing.assert_close(ours, (logits[0] + logits[1]) / 2, atol=1e-5, rtol=0)
    assert load_card(tmp_path / "run" / "ensemble" / "model.zip")["algorithm"] == "PPO"


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"init": "no/such/model.zip"}, "init 'no/such/model.zip' .*not a whole"),
        ({"init": {1: "x.zip"}}, r"no model for seed\(s\) \[0\]"),
        ({"init": 3}, "init = 3: expected a model.zip"),
        ({"init": None}, "value_warmup = 65: expected 0, or steps > 0 for PPO with init"),
        ({"value_warmup": -1}, "value_warmup = -1: expected a whole number"),
        ({"hyperparameters": {"policy_kwargs": {"net_arch": [8]}}}, "leave policy_kwargs out"),
        ({"cells": {"bad": {"no_such_key": 1}}}, "cells.bad: .*no_such_key"),
        ({"cells": ["mif"]}, "cells = .*expected null, or a mapping"),
        ({"cells": {"mif": {}}, "wrapper": "none", "vec_env": "native"}, "vec_env native"),
    ],
)
def test_a_bad_fine_tuning_option_is_refused_by_name_before_any_folder(
    tmp_path, student, changes, message
):
    with pytest.raises(ConfigError, match=message):
        train(_config(tmp_path, student, **changes), tmp_path / "run", log=lambda *_: None)
    assert not (tmp_path / "run").exists()


def test_dagger_refuses_an_init(tmp_path, student):
    path = tmp_path / "d.yaml"
    path.write_text(
        yaml.safe_dump({"algorithm": "DAgger", "env": ENV, "timesteps": 600, "init": str(student)})
    )
    with pytest.raises(ConfigError, match="init = .*null for DAgger and BC"):
        load_training_config(path)
