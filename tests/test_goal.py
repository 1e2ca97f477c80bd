"""AssistedGoal: which station the human is after, its reward, and goal inference."""

import math

import gymnasium as gym
import numpy as np
import pytest

import teleop_gym  # noqa: F401
from teleop_gym.core.config import ConfigError
from teleop_gym.envs.goal import COST_TERMS, PROGRESS_BOUND
from teleop_gym.learning.evaluation import (
    GoalInferenceAssist,
    OracleAssist,
    evaluate_policy,
    make_policy,
    mean_ci,
)
from teleop_gym.operators.base import intent_holder

GOAL = "TeleopGym/AssistedGoal-v0"
# a human without noise, tremor, drift or changes of mind
CLEAN = {
    "human_presets": ["expert"],
    "operator": {"human": {"tremor": 0.0, "motor_noise": 0.0, "drift": 0.0, "goal_change": 0.0}},
}


def test_the_stations_are_observed_from_station_0_and_the_goal_never():
    env = gym.make(GOAL).unwrapped
    observation, _ = env.reset(seed=3)
    assert env.observation_space.shape == (23,)
    assert env.observation_names()[21:] == ["station_cos", "station_sin"]
    assert observation[21] == pytest.approx(1.0) and observation[22] == pytest.approx(0.0, abs=1e-6)
    env.step(np.zeros(4, np.float32))
    holder = intent_holder(env.sim.operator)
    assert holder.options["goals"] == 6
    assert holder.start_phase == pytest.approx(env.role.start_phase, abs=1e-12)
    assert "goal_progress" in env.reward_weights and "alive" not in env.reward_weights


def test_the_goal_id_needs_a_human_with_stations():
    with pytest.raises(ConfigError, match="operator.human.goals"):
        gym.make(GOAL, config={"operator": {"human": {"goals": 0}}})
    with pytest.raises(ConfigError, match="goal_inference_assist"):
        make_policy("goal_inference_assist", gym.make("TeleopGym/AssistedIntent-v1").unwrapped)
    with pytest.raises(ConfigError, match=r"agree = 1.5: expected in \(0.5, 1\)"):
        GoalInferenceAssist(gym.make(GOAL).unwrapped, agree=1.5)
    with pytest.raises(ConfigError, match="goal_time = nan"):
        GoalInferenceAssist(gym.make(GOAL).unwrapped, goal_time=float("nan"))


def test_progress_toward_the_goal_pays_and_away_from_it_costs():
    """The oracle heads for the goal; the same levers mirrored (the drive reversed)
    head away from it: the step's goal_progress has the sign of the arc closed."""
    env = gym.make(GOAL, config=CLEAN).unwrapped
    observation, _ = env.reset(seed=1)
    oracle = OracleAssist(env)
    toward = away = 0
    for _ in range(150):
        action, _ = oracle.predict(observation)
        before = env.goal_arc(env.last_row[env.slave_columns])
        observation, _, _, _, info = env.step(action)
        now = env.goal_arc(env.last_row[env.slave_columns])
        progress = info["reward_terms"]["goal_progress"]
        if before is not None and now is not None and intent_holder(env.sim.operator).goal_phase:
            expected = (abs(before) - abs(now)) / (env.task.pace * env.config["dt_agent"])
            assert progress == pytest.approx(np.clip(expected, -2, 2), abs=1e-9)
            toward += progress > 0
            away += progress < 0
    assert toward > 100 and away < 10
    mirrored = gym.make(GOAL, config=CLEAN).unwrapped  # the levers away from the goal
    observation, _ = mirrored.reset(seed=1)
    mirrored.step(np.zeros(4, np.float32))  # the human's first step draws its goal
    total = 0.0
    for _ in range(150):
        away = -math.copysign(1.0, mirrored.goal_arc(mirrored.last_row[mirrored.slave_columns]))
        push = away * np.asarray(observation[1:3])  # the target force along the tangent
        action = np.array([1.0, away, *push], np.float32)
        observation, _, _, _, info = mirrored.step(action)
        total += info["reward_terms"]["goal_progress"]
    assert total < 0


def test_no_step_is_worse_than_the_failure_charges_for_it():
    """A failure forfeits each step left at the worst a step can be, so quitting never
    beats staying: every reward of random levers stays above that worst."""
    env = gym.make(GOAL, config={"episode_length": 4.0}).unwrapped
    w = env.reward_weights
    worst = PROGRESS_BOUND * w["goal_progress"] + sum(w[k] for k in COST_TERMS)
    rng = np.random.default_rng(0)
    env.reset(seed=0)
    for _ in range(env.max_steps):
        _, reward, terminated, truncated, info = env.step(rng.uniform(-1, 1, 4).astype(np.float32))
        assert reward >= -worst - 1e-9
        if terminated or truncated:
            break
    assert env.episode_task.failure({}, w, 10) == pytest.approx(-(env.max_steps - 10) * worst)


def test_the_goal_inference_posterior_finds_the_goal_of_a_noise_free_human():
    """Driving with its own belief, the filter holds the true goal at > 0.8 once the
    human holds at it, on every trip of several episodes; it reads the observation
    only."""
    env = gym.make(GOAL, config=CLEAN).unwrapped
    policy = GoalInferenceAssist(env)
    # it keeps no handle on the env (so none on its hidden intent): the observation only
    assert not any(hasattr(v, "hidden_intent") for v in vars(policy).values())
    checked = 0
    for seed in range(3):
        observation, _ = env.reset(seed=seed)
        for _ in range(env.max_steps):
            action, _ = policy.predict(observation)
            observation, _, terminated, truncated, _ = env.step(action)
            holder = intent_holder(env.sim.operator)
            arrived = [t for t, kind in holder.events if kind == f"at {holder.station}"]
            holding = holder.goal_phase is None and arrived and env.sim.t > arrived[-1] + 0.6
            if holding and env.sim.t < holder.pause_until:
                assert policy.belief[holder.station] > 0.8, (seed, env.sim.t, policy.belief)
                checked += 1
            if terminated or truncated:
                break
    assert checked > 100


@pytest.mark.slow
def test_on_the_headline_cell_the_oracle_beats_every_heuristic_beyond_the_ci():
    """Paired seed by seed (the same humans and goals for every policy)."""
    returns = {
        p: [e["return"] for e in evaluate_policy(p, GOAL, {}, episodes=6, seed=3000)["episodes"]]
        for p in ("scripted_assist", "goal_inference_assist", "oracle_assist")
    }
    for heuristic in ("scripted_assist", "goal_inference_assist"):
        gain, half = mean_ci(np.subtract(returns["oracle_assist"], returns[heuristic]))
        assert gain - half > 0, (heuristic, gain, half)
    assert math.isfinite(np.mean(returns["goal_inference_assist"]))
