"""The shipped policies of agents/policies/: each folder holds a model that loads and
acts in its environment, a card that says what made it, and a model card with its
evaluation and limits."""

import json
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import teleop_gym

POLICIES = Path(__file__).resolve().parents[1] / "agents" / "policies"
# the shipped policies: one per id at the top (the best), earlier ones under legacy/
CURRENT = sorted(p for p in POLICIES.glob("*") if (p / "card.json").is_file())
SHIPPED = CURRENT + sorted(p for p in POLICIES.glob("legacy/*") if (p / "card.json").is_file())


def test_the_operator_and_assist_policies_are_shipped_one_per_id():
    names = [str(p.relative_to(POLICIES)) for p in SHIPPED]
    shipped = {
        "operator_ppo",
        "assist_intent_ppo",
        "assist_goal_v2_station_ensemble",
        "legacy/assist_goal_v1_station_ensemble",
        "legacy/assist_goal_v2_impulse_ensemble",
        "legacy/assist_goal_dagger",
        "legacy/assist_goal_v1_dagger",
        "legacy/assist_goal_v1_stations",
    }
    assert shipped <= set(names), names
    ids = [json.loads((p / "card.json").read_text())["env_id"] for p in CURRENT]
    assert len(ids) == len(set(ids)), ids  # at most one current policy per id
    known = [*CURRENT, POLICIES / "legacy"]
    others = [p for p in POLICIES.iterdir() if p.is_dir() and p not in known]
    assert not others, others  # every folder a policy or legacy/


@pytest.mark.parametrize("folder", SHIPPED, ids=lambda p: p.name)
def test_a_shipped_policy_loads_acts_and_has_its_card(folder):
    from teleop_gym.learning.evaluation import make_policy
    from teleop_gym.learning.goal_belief import wrap_env
    from teleop_gym.learning.training import load_model

    card = json.loads((folder / "card.json").read_text())
    for key in ("algorithm", "env_id", "env_config", "seed", "timesteps", "wall_time_s"):
        assert key in card, key
    # a current id, or an earlier one (replaying as before) for the policy made on it
    assert card["env_id"] in teleop_gym.ENV_IDS + teleop_gym.LEGACY_ENV_IDS
    assert card["wall_time_s"] < 3600  # each run within an hour on 2 cores
    readme = (folder / "README.md").read_text()
    for section in ("## Evaluation", "## Learning curve", "## Known limits"):
        assert section in readme, section
    report = json.loads((folder / "evaluation.json").read_text())
    assert report["episodes"] >= 50
    model = load_model(folder / "model.zip")
    env = gym.make(card["env_id"], config=card["env_config"])
    obs, _ = env.reset(seed=0)
    if card.get("wrapper", "none") == "none":
        assert model.observation_space.shape == env.observation_space.shape
    else:  # the model sees the wrapper's observation; make_policy puts it in front
        wrapped = wrap_env(gym.make(card["env_id"], config=card["env_config"]), card["wrapper"])
        assert model.observation_space.shape == wrapped.observation_space.shape
    policy = make_policy(str(folder / "model.zip"), env.unwrapped)
    for _ in range(20):
        action, _ = policy.predict(obs, deterministic=True)
        assert env.action_space.contains(np.clip(action, -1, 1).astype(np.float32))
        obs, *_ = env.step(action)


@pytest.mark.slow
def test_the_operator_policy_tracks_closer_than_the_scripted_expert():
    """Three seeded episodes (the model card has fifty): lower contour error at the pace."""
    from teleop_gym.learning.evaluation import evaluate_policy

    folder = POLICIES / "operator_ppo"
    learned = evaluate_policy(str(folder / "model.zip"), "TeleopGym/ContourFollowing-v2", {}, 3, 0)
    expert = evaluate_policy("human:expert", "TeleopGym/ContourFollowing-v2", {}, 3, 0)
    for rows in (learned["episodes"], expert["episodes"]):
        assert all(r["termination_reason"] == "time_limit" for r in rows)
        assert all(r["progress_laps"] > 1.0 for r in rows)  # a lap at least, at the pace
    assert learned["summary"]["contour_error_rms_m"] < expert["summary"]["contour_error_rms_m"]


@pytest.mark.slow
def test_the_assist_policy_beats_no_assist_and_the_full_field():
    """Three seeded episodes of AssistedIntent-v1 (the model card has fifty per preset
    set): a higher mean return than no assist and than the full field. (Not seed by
    seed: where the human goes the field's way round, the full field does as well.)"""
    from teleop_gym.learning.evaluation import evaluate_policy

    folder = POLICIES / "assist_intent_ppo"
    env_id = "TeleopGym/AssistedIntent-v1"
    learned = evaluate_policy(str(folder / "model.zip"), env_id, {}, 3, 0)["summary"]
    for baseline in ("no_assist", "full_assist"):
        other = evaluate_policy(baseline, env_id, {}, 3, 0)["summary"]
        assert learned["return"] > other["return"], (baseline, learned["return"], other["return"])


@pytest.mark.slow
def test_the_goal_assist_beats_goal_inference_on_every_headline_controller():
    """Two seeded episodes of AssistedGoal-v0 per controller (the model card has fifty
    per headline cell): the learned assist's mean return above goal inference's, its
    strongest baseline, and below the oracle's only by a margin."""
    from teleop_gym.learning.evaluation import evaluate_policy

    model = str(POLICIES / "legacy" / "assist_goal_dagger" / "model.zip")
    env_id = "TeleopGym/AssistedGoal-v0"
    for controller in ("mif", "umif", "spsd"):
        config = {"controller": controller}
        learned = evaluate_policy(model, env_id, config, 2, 0)["summary"]
        other = evaluate_policy("goal_inference_assist", env_id, config, 2, 0)["summary"]
        assert learned["return"] > other["return"], (controller, learned, other)
        assert learned["normalised"] > 70, (controller, learned["normalised"])


@pytest.mark.parametrize("folder", CURRENT, ids=lambda p: p.name)
def test_a_current_policy_names_the_train_config_and_seeds_that_make_it(folder):
    """Every policy at the top of agents/policies/ is made by `teleop-gym train <its
    card's training_config> --seeds <its card's seeds>`: the config exists under
    configs/train/, trains the card's id with the card's env config and algorithm, and
    holds the card's seeds (a policy made by a script lives under legacy/)."""
    import yaml

    card = json.loads((folder / "card.json").read_text())
    config_path = POLICIES.parents[1] / card["training_config"]
    assert card["training_config"].startswith("configs/train/"), card["training_config"]
    assert config_path.is_file(), card["training_config"]
    config = yaml.safe_load(config_path.read_text())
    assert config["env"]["id"] == card["env_id"]
    assert (config["env"].get("config") or {}) == card["env_config"]
    assert config["algorithm"] == card["algorithm"]
    seeds = card["seed"] if isinstance(card["seed"], list) else [card["seed"]]
    assert set(seeds) <= set(config["seeds"]), (seeds, config["seeds"])
    # the hand-over the file writes into an ensemble's card is the shipped card's
    assert card.get("arbitration") == config.get("arbitration"), card.get("arbitration")
