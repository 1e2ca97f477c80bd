"""DAgger as a `teleop-gym train` algorithm (teleop_gym/learning/imitation.py): a short
run trains, checkpoints each round, resumes after a kill and loads as a policy; its
options are checked by name; its student's sizes come from the environment."""

from __future__ import annotations

import json

import numpy as np
import pytest
import yaml
from station_logits import ensemble_and_member_logits

from teleop_gym.core.config import ConfigError
from teleop_gym.learning.training import load_training_config, train

TINY = {
    "algorithm": "DAgger",
    "env": {
        "id": "TeleopGym/AssistedGoal-v2",
        "config": {"episode_length": 3.0, "operator": {"population": "train"}},
    },
    "timesteps": 600,  # 2 rounds of 2 episodes of 150 steps
    "seeds": [0],
    "eval": {"episodes": 1, "seed": 100000},
    "hyperparameters": {"episodes_per_round": 2, "epochs": 2, "hidden": [16]},
}


def _config(tmp_path, **changes):
    data = json.loads(json.dumps(TINY))
    for key, value in changes.items():
        data[key] = value
    path = tmp_path / "dagger.yaml"
    path.write_text(yaml.safe_dump(data))
    return load_training_config(path)


def test_dagger_trains_checkpoints_each_round_and_loads_as_a_policy(tmp_path):
    import gymnasium as gym

    from teleop_gym.learning.evaluation import make_policy

    config = _config(tmp_path)
    (path,) = train(config, tmp_path / "run", log=lambda *_: None)
    run = path.parent
    rows = [json.loads(line) for line in (run / "evaluations.jsonl").read_text().splitlines()]
    assert [r["round"] for r in rows] == [0, 1]
    card = json.loads((run / "card.json").read_text())
    assert card["algorithm"] == "DAgger" and card["wrapper"] == "goal_station_choice"
    assert card["hyperparameters"]["net"] == [55, 16, 6]
    env = gym.make(TINY["env"]["id"], config=TINY["env"]["config"]).unwrapped
    policy = make_policy(str(path), env)
    observation, _ = env.reset(seed=1)
    action, _ = policy.predict(observation)
    assert action.shape == (4,) and np.all(np.abs(action) <= 1.0)
    assert 0 <= policy.choice < 6


def test_dagger_resumes_after_its_last_whole_round(tmp_path):
    config = _config(tmp_path)
    (path,) = train(config, tmp_path / "run", log=lambda *_: None)
    run = path.parent
    path.unlink()  # killed before the final model: the checkpoint of round 1 is whole
    (run / "card.json").unlink()
    longer = _config(tmp_path, timesteps=900)  # one round more
    lines = []
    train(longer, tmp_path / "run", resume=True, log=lines.append)
    assert any("resuming after round 1" in line for line in lines)
    rows = [json.loads(line) for line in (run / "evaluations.jsonl").read_text().splitlines()]
    assert [r["round"] for r in rows] == [0, 1, 2]
    marker = json.loads((run / "checkpoint.json").read_text())
    with np.load(run / "dagger_data.npz") as data:  # every round's states kept
        assert len(data["features"]) == marker["timesteps"] == rows[-1]["timesteps"]
        assert len(data["features"]) > 2 * rows[0]["timesteps"]


def test_the_students_sizes_come_from_the_environment(tmp_path):
    import gymnasium as gym

    from teleop_gym.learning.imitation import _sizes, dagger_options

    for goals in (4, 8):
        env = gym.make(
            "TeleopGym/AssistedGoal-v1", config={"operator": {"human": {"goals": goals}}}
        )
        o = dagger_options({"hyperparameters": {"hidden": [8]}})
        sizes = _sizes(env.unwrapped, o)
        assert sizes[-1] == goals and sizes[0] == 23 + 4 + 2 * goals + 3 + 7 + goals


def test_the_teacher_spec_names_the_wait_the_hand_rule_and_the_signal():
    from teleop_gym.learning.imitation import teacher_spec

    assert teacher_spec("oracle") is None
    assert teacher_spec("station:0.6") == (0.6, 0, False, None)
    assert teacher_spec("station:0.6:hand") == (0.6, 1, False, None)
    assert teacher_spec("station:0.6:impulse:signal") == (0.6, 2, True, None)
    assert teacher_spec("station:0.4:signal") == (0.4, 0, True, None)
    assert teacher_spec("station:0.6:impulse:signal:0.2") == (0.6, 2, True, 0.2)
    assert teacher_spec("station:0.6:impulse:0.1") == (0.6, 2, False, 0.1)


def test_the_teachers_impulse_threshold_is_its_memorys():
    import gymnasium as gym

    from teleop_gym.learning.goal_inference import StationOracle

    env = gym.make(TINY["env"]["id"], config=TINY["env"]["config"]).unwrapped
    assert StationOracle(env, hand=2).memory.impulse == 0.4  # the memory's own
    assert StationOracle(env, hand=2, signal=True, impulse=0.2).memory.impulse == 0.2
    with pytest.raises(ConfigError, match="impulse = 0.0"):
        StationOracle(env, impulse=0.0)


@pytest.mark.parametrize(
    ("hyperparameters", "message"),
    [
        ({"teacher": "wizard"}, "hyperparameters.teacher"),
        ({"teacher": "station:-1"}, "hyperparameters.teacher"),
        ({"teacher": "station:0.6:signal:impulse"}, "hyperparameters.teacher"),
        ({"teacher": "station:0.6:impulse:signal:0"}, "IMPULSE > 0 N s"),
        ({"teacher": "station:0.6:impulse:nan"}, "hyperparameters.teacher"),
        ({"action": "dance"}, "hyperparameters.action"),
        ({"episodes": 3}, "unknown DAgger key"),
        ({"hidden": [0]}, "hyperparameters.hidden"),
        ({"learning_rate": 2.0}, "hyperparameters.learning_rate"),
        ({"cells": {"bad": {"controller": "nope"}}}, "controller"),
    ],
)
def test_a_bad_dagger_option_is_refused_by_name_before_any_folder(
    tmp_path, hyperparameters, message
):
    config = _config(tmp_path, hyperparameters=hyperparameters)
    with pytest.raises(ConfigError, match=message):
        train(config, tmp_path / "run", log=lambda *_: None)
    assert not (tmp_path / "run").exists()


def test_a_teacher_per_seed_teaches_each_seed_and_names_a_seed_without_one(tmp_path):
    """``teacher`` as a mapping of seed: teacher: each seed is taught by its own rule
    (its card names it); a seed the mapping lacks, or a key that is not a seed, is
    refused by name before any folder."""
    teachers = {0: "station:0.6:impulse", 1: "station:0.6:hand:signal"}
    hyper = {**TINY["hyperparameters"], "teacher": teachers}
    config = _config(tmp_path, seeds=[0, 1], timesteps=300, hyperparameters=hyper)
    paths = train(config, tmp_path / "run", log=lambda *_: None)
    taught = [json.loads((p.parent / "card.json").read_text())["hyperparameters"] for p in paths]
    assert [t["teacher"] for t in taught] == [teachers[0], teachers[1]]
    for seeds, teacher, message in (
        ([0, 2], teachers, "no teacher for seed 2"),
        ([0], {"zero": "station:0.6"}, "key 'zero'; expected a seed"),
        ([0], {0: "station:0.6:slow"}, "hyperparameters.teacher"),
    ):
        bad = _config(tmp_path, seeds=seeds, hyperparameters={**hyper, "teacher": teacher})
        with pytest.raises(ConfigError, match=message):
            train(bad, tmp_path / "bad", log=lambda *_: None)
        assert not (tmp_path / "bad").exists()


def test_dagger_needs_a_goal_id(tmp_path):
    config = _config(tmp_path, env={"id": "TeleopGym/AssistedIntent-v1", "config": {}})
    with pytest.raises(ConfigError, match="goal stations"):
        train(config, tmp_path / "run", log=lambda *_: None)


def test_an_ensemble_run_writes_the_seeds_as_one_policy_with_their_mean_logits(tmp_path):
    """``ensemble: true``: once every seed is done, ``<out>/ensemble`` holds one model
    whose logits are the mean of the seeds' students' (teleop_gym/learning/ensemble.py),
    with a card listing its members."""
    import torch

    from teleop_gym.learning.models import load_card

    hyper = {**TINY["hyperparameters"], "hidden": [8, 8]}
    config = _config(tmp_path, seeds=[0, 1], ensemble=True, hyperparameters=hyper)
    paths = train(config, tmp_path / "run", log=lambda *_: None)
    ours, logits = ensemble_and_member_logits(tmp_path / "run" / "ensemble" / "model.zip", paths)
    torch.testing.assert_close(ours, (logits[0] + logits[1]) / 2, atol=1e-5, rtol=0)
    assert not torch.allclose(logits[0], logits[1], atol=1e-3)  # two students, not one
    card = load_card(tmp_path / "run" / "ensemble" / "model.zip")
    assert card["seed"] == [0, 1] and card["hyperparameters"]["net"] == [55, 16, 16, 6]
    assert card["timesteps"] == sum(load_card(p)["timesteps"] for p in paths)
    assert "arbitration" not in card  # no hand-over unless the file asks for one


def test_an_ensemble_with_a_hand_over_follows_the_hand_by_its_confidence(tmp_path):
    """``arbitration: {low, high}`` goes into the ensemble's card, and its policy hands
    over to the follower by the ensemble's confidence (the largest probability of the
    mean logits' softmax): with the range [0, 1] the levers are ``c`` times the
    station's and ``1 - c`` times the follower's; the choice stays the argmax of the
    mean logits, and a range that every confidence is above drives as without it."""
    import gymnasium as gym
    import torch

    from teleop_gym.learning.evaluation import make_policy
    from teleop_gym.learning.goal_belief import GoalBelief, GoalStationPolicy, station_levers
    from teleop_gym.learning.levers import blend_follower
    from teleop_gym.learning.models import load_model

    hyper = {**TINY["hyperparameters"], "hidden": [8, 8]}
    config = _config(
        tmp_path,
        seeds=[0, 1],
        ensemble=True,
        hyperparameters=hyper,
        arbitration={"low": 0.0, "high": 1.0},
    )
    paths = train(config, tmp_path / "run", log=lambda *_: None)
    path = tmp_path / "run" / "ensemble" / "model.zip"
    assert json.loads((path.parent / "card.json").read_text())["arbitration"] == {
        "low": 0.0,
        "high": 1.0,
    }
    members = [load_model(p).policy for p in paths]
    env = gym.make(TINY["env"]["id"], config=TINY["env"]["config"]).unwrapped
    policy = make_policy(str(path), env)
    assert isinstance(policy, GoalStationPolicy) and policy.arbitration == {"low": 0.0, "high": 1.0}
    plain = GoalStationPolicy(policy.model, env, {"low": 0.0, "high": 1e-9})
    check = GoalBelief(env, memory=True)
    observation, _ = env.reset(seed=3)
    shares = []
    for k in range(40):
        action, _ = policy.predict(observation)
        steady, _ = plain.predict(observation)
        seen, _ = check.observe(observation, start=k == 0)
        x = torch.as_tensor(np.clip(seen, -1, 1)[None], dtype=torch.float32)
        with torch.no_grad():
            logits = sum(m.action_net(m.mlp_extractor.forward_actor(x)) for m in members) / 2
        probabilities = torch.softmax(logits, -1)[0].numpy()
        assert policy.choice == int(np.argmax(probabilities)) == plain.choice
        assert policy.confidence == pytest.approx(float(probabilities.max()), abs=1e-5)
        levers = station_levers(check, observation, policy.choice)
        follow = blend_follower(check.filter, observation)
        c = policy.confidence
        np.testing.assert_allclose(action, c * levers + (1 - c) * follow, atol=1e-6)
        assert np.array_equal(steady, levers)  # every confidence above the range
        shares.append(c)
        observation, *_ = env.step(action)
    assert 1 / 6 <= min(shares) and max(shares) < 1.0


@pytest.mark.parametrize(
    ("arbitration", "message"),
    [
        ({"low": 0.5}, "exactly \\['low', 'high'\\]"),
        ({"low": 0.5, "high": 0.8, "to": "blend"}, "exactly"),
        ({"low": 0.8, "high": 0.5}, "expected 0 <= low < high <= 1"),
        ({"low": -0.1, "high": 0.5}, "expected 0 <= low < high <= 1"),
        ({"low": 0.1, "high": True}, "arbitration.high = True: expected a number"),
        ("0.5,0.8", "expected null or a mapping"),
    ],
)
def test_a_bad_hand_over_is_refused_before_any_folder(tmp_path, arbitration, message):
    with pytest.raises(ConfigError, match=message):
        config = _config(tmp_path, seeds=[0, 1], ensemble=True, arbitration=arbitration)
        train(config, tmp_path / "run", log=lambda *_: None)
    assert not (tmp_path / "run").exists()


def test_a_hand_over_needs_an_ensemble(tmp_path):
    with pytest.raises(ConfigError, match="arbitration.*with ensemble: true"):
        _config(tmp_path, arbitration={"low": 0.5, "high": 0.8})


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"ensemble": True}, "2 or more seeds"),  # one seed
        ({"ensemble": True, "seeds": [0, 1], "algorithm": "PPO", "hyperparameters": {}}, "DAgger"),
        (
            {"ensemble": True, "seeds": [0, 1], "hyperparameters": {"action": "levers"}},
            "needs station students",
        ),
        ({"ensemble": "yes"}, "ensemble.*expected a bool"),
    ],
)
def test_an_ensemble_that_cannot_be_made_is_refused_before_any_folder(tmp_path, changes, message):
    with pytest.raises(ConfigError, match=message):
        config = _config(tmp_path, **changes)
        train(config, tmp_path / "run", log=lambda *_: None)
    assert not (tmp_path / "run").exists()


def test_the_ensemble_command_refuses_a_bad_hand_over_by_name(tmp_path, capsys):
    from teleop_gym.app.cli import main

    members = [str(tmp_path / "a"), str(tmp_path / "b")]
    code = main(["ensemble", *members, "--out", str(tmp_path / "x"), "--arbitration", "0.5"])
    assert code == 2
    assert "--arbitration '0.5': expected LOW,HIGH" in capsys.readouterr().err
    code = main(["ensemble", *members, "--out", str(tmp_path / "x"), "--arbitration", "0.9,0.5"])
    assert code == 2
    assert "expected 0 <= low < high <= 1" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()


def test_a_hand_over_is_a_station_choosers_only():
    import gymnasium as gym

    from teleop_gym.learning.goal_belief import wrap_policy

    env = gym.make(TINY["env"]["id"], config=TINY["env"]["config"]).unwrapped
    with pytest.raises(ConfigError, match="arbitration .* with wrapper 'goal_direct'"):
        wrap_policy(object(), env, "goal_direct", {"low": 0.5, "high": 0.8})
    with pytest.raises(ConfigError, match="low = nan"):
        wrap_policy(object(), env, "goal_station_choice", {"low": float("nan"), "high": 0.8})
