"""The goals human's populations (configs/populations/goals.yaml), the behaviours of
its types, the oracle that follows the human through every change of mind, and
AssistedGoal-v2 (docs/operators.md, "Population"; docs/envs/AssistedGoal.md)."""

from __future__ import annotations

import math
from collections import Counter

import gymnasium as gym
import numpy as np
import pytest

import teleop_gym  # noqa: F401
from teleop_gym.core.config import ConfigError
from teleop_gym.learning.evaluation import OracleAssist, make_policy, run_episode
from teleop_gym.operators.base import intent_holder
from teleop_gym.operators.population import draw_human, load_population

V2 = "TeleopGym/AssistedGoal-v2"


def test_the_populations_draw_their_types_by_weight_and_options_within_their_ranges():
    rng = np.random.default_rng(0)
    for name in ("train", "heldout"):
        population = load_population(name)
        counts = Counter()
        for _ in range(3000):
            kind, options = draw_human(population, rng)
            counts[kind] += 1
            spec = next(t for t in population.types if t.name == kind)
            for key, (low, high) in spec.ranges.items():
                assert low <= options[key] <= high, (name, kind, key)
            for key, value in spec.human.items():
                assert options[key] == value
        expected = 3000 * population.weights
        for t, e in zip(population.types, expected, strict=True):
            assert abs(counts[t.name] - e) < 5 * math.sqrt(e), (name, t.name, counts)


def test_the_held_out_population_has_types_and_ranges_no_training_human_has():
    train, heldout = load_population("train"), load_population("heldout")
    unseen = {t.name for t in heldout.types} - {t.name for t in train.types}
    assert unseen == {"clinger", "fighter", "late"}
    wider = 0
    for key, (low, high) in heldout.types[0].ranges.items():
        t_low, t_high = train.types[0].ranges.get(key, (low, high))
        assert low <= t_low and high >= t_high, key  # the training range lies inside
        wider += (low < t_low) + (high > t_high)
    assert wider >= 10


def test_v2_draws_the_held_out_human_by_default_and_the_training_one_by_config():
    kinds = {}
    for population in ("heldout", "train"):
        env = gym.make(V2, config={"operator": {"population": population}}).unwrapped
        seen = set()
        for seed in range(40):
            env.reset(seed=seed)
            seen.add(env.human_preset)
            holder = intent_holder(env.sim.operator)
            for key, value in env.human_draw.items():
                assert holder.options[key] == value
        kinds[population] = seen
    assert kinds["heldout"] == {t.name for t in load_population("heldout").types}
    assert kinds["train"] == {"signaller", "steerer", "pulser"}
    default = gym.make(V2).unwrapped
    assert default.config["operator"]["population"] == "heldout"
    _, info = default.reset(seed=3)
    _, _, _, _, info = default.step(np.zeros(4, np.float32))
    assert info["human_preset"] == default.human_preset


def test_a_seed_draws_the_same_human_and_episode_bit_for_bit():
    a, b = gym.make(V2), gym.make(V2)
    actions = np.random.default_rng(1).uniform(-1, 1, (200, 4)).astype(np.float32)
    oa, _ = a.reset(seed=21)
    ob, _ = b.reset(seed=21)
    assert a.unwrapped.human_draw == b.unwrapped.human_draw
    assert oa.tobytes() == ob.tobytes()
    for action in actions:
        ra, rb = a.step(action), b.step(action)
        assert ra[0].tobytes() == rb[0].tobytes() and ra[1] == rb[1]


@pytest.mark.parametrize(
    ("config", "message"),
    [
        ({"operator": {"population": "everyone"}}, "operator.population"),
        ({"operator": {"population": 3}}, "operator.population"),
        ({"human_presets": ["novice"]}, "human_presets"),
    ],
)
def test_a_bad_population_is_refused_by_name(config, message):
    with pytest.raises(ConfigError, match=message):
        gym.make(V2, config=config)


def _steps(env, policy, seed, steps, each):
    observation, _ = env.reset(seed=seed)
    for _ in range(steps):
        action, _ = policy.predict(observation)
        observation, _, terminated, truncated, _ = env.step(action)
        each(env)
        if terminated or truncated:
            break


def _turned(events) -> bool:
    """An odd number of reversals since the last goal drawn."""
    turned = False
    for _, kind in reversed(events):
        if kind.startswith("goal "):
            return turned
        turned ^= kind == "reversal"
    return turned


def test_the_oracle_drives_where_the_human_heads_through_every_kind_of_change_of_mind():
    """On every trip step of humans that change their minds often (every event kind)
    the oracle's goal is the human's. v2's human turns to a station the other way at
    each reversal on a trip (a new goal that way, at once), so the oracle drives to
    its goal; v1's human keeps its goal behind it and heads for its intended point,
    and there the oracle's target is that point."""
    busy = {"change_rate": 0.6, "goal_change": 0.2, "lapse_rate": 0.2}
    kinds = Counter()
    for env_id, reversal_goal in ((V2, True), ("TeleopGym/AssistedGoal-v1", False)):
        config = {"operator": {"human": busy}}
        if env_id == V2:  # v2's human with the rates set (a population would draw them)
            config = {"operator": {"population": None, "human": {**busy, "reversal_goal": 1}}}
        env = gym.make(env_id, config=config).unwrapped
        oracle = OracleAssist(env)
        checked = {"trip": 0, "turned": 0}

        def each(env, reversal_goal=reversal_goal, checked=checked):
            holder = intent_holder(env.sim.operator)
            intent = env.hidden_intent()
            if holder.goal_phase is None or holder.phase is None:
                return
            checked["trip"] += 1
            assert intent["goal"] == holder.goal
            if reversal_goal:  # a reversal on a trip is a goal the new way, at once
                assert not _turned(holder.events)
                assert intent["target_arc"] == intent["goal_arc"]
                return
            xs = env.last_row[env.slave_columns]
            if _turned(holder.events):  # v1 after a reversal: to its intended point
                checked["turned"] += 1
                assert holder.direction * (holder.goal_phase - holder.phase) < 0.1
                center = env.task.vector[0:2]
                here = math.atan2(xs[1] - center[1], xs[0] - center[0])
                gap = (holder.phase - here + math.pi) % (2 * math.pi) - math.pi
                arc = gap * env.task.vector[2] * env.task.direction
                assert intent["target_arc"] == pytest.approx(arc, abs=1e-12)
            else:
                assert intent["target_arc"] == intent["goal_arc"]

        for seed in range(6):
            _steps(env, oracle, seed, 1500, each)
            events = intent_holder(env.sim.operator).events
            kinds.update(kind.split()[0] for _, kind in events)
            if reversal_goal:
                for k, (when, kind) in enumerate(events):
                    if kind == "reversal" and k + 1 < len(events):
                        following = events[k + 1]
                        assert following[0] != when or following[1].startswith("goal ")
        assert checked["trip"] > 1000
        if not reversal_goal:
            assert checked["turned"] > 0  # the v1 case was met
    for kind in ("goal", "at", "lapse", "reversal", "pause", "detour", "takes", "lets"):
        assert kinds[kind] > 0, kinds


def test_the_v1_oracle_no_longer_drives_against_a_human_that_reversed():
    """Seed 9410 of AssistedGoal-v1's headline cell: a novice reverses at 3.24 s; the
    oracle that kept driving to the goal behind it returned 326 with no goal reached
    (the hand pushing against it for 23 s); the station hopper returned 1,391."""
    env = gym.make("TeleopGym/AssistedGoal-v1")
    row = run_episode(env, OracleAssist(env.unwrapped, goal_time=0.3), 9410)
    hopper = run_episode(env, make_policy("station_hopper", env.unwrapped), 9410)
    assert row["return"] > 1200 and row["return"] >= hopper["return"]


def _hand_during(env_id, config, seed, seconds):
    env = gym.make(env_id, config=config).unwrapped
    env.reset(seed=seed)
    forces, times = [], []  # the hand force at each step's end, the step's start time
    for _ in range(int(seconds / env.config["dt_agent"])):
        times.append(env.sim.t)
        _, _, terminated, truncated, info = env.step(np.array([-1, 0, 0, 0], np.float32))
        forces.append(float(np.hypot(*info["F_H"])))
        if terminated or truncated:
            break
    return np.array(times), np.array(forces), intent_holder(env.sim.operator)


def test_a_late_signaller_holds_still_before_it_pushes():
    human = {"signal_delay": 0.6, "goal_release": 0.5, "tremor": 0.0, "motor_noise": 0.0}
    config = {"human_presets": [], "operator": {"human": human}}
    t, force, _ = _hand_during("TeleopGym/AssistedGoal-v1", config, 2, 1.5)
    prompt = {"operator": {"human": {**human, "signal_delay": 0.0}}, "human_presets": []}
    t0, force0, _ = _hand_during("TeleopGym/AssistedGoal-v1", prompt, 2, 1.5)
    assert force[(t > 0.3) & (t < 0.55)].max() < 0.5 * force0[(t0 > 0.3) & (t0 < 0.55)].max()
    assert force[(t > 0.8) & (t < 1.2)].max() > 2.0  # then it signals


def test_a_pulsing_signaller_rests_between_its_pulses():
    human = {"signal_pulse": 0.1, "goal_release": 0.8, "tremor": 0.0, "motor_noise": 0.0}
    config = {"human_presets": [], "operator": {"human": human}}
    t, force, _ = _hand_during("TeleopGym/AssistedGoal-v1", config, 2, 0.8)
    on = force[(t % 0.2 > 0.03) & (t % 0.2 < 0.09) & (t > 0.2)]
    off = force[(t % 0.2 > 0.13) & (t % 0.2 < 0.19) & (t > 0.2)]
    assert off.max() < 0.05 * on.max() and on.min() > 0.5


def test_a_fighter_pushes_harder_when_it_takes_over():
    """The same seed with and without takeover_gain: the same episode until the human
    first takes over (the gain draws nothing), a harder push from then on."""
    human = {"takeover_gain": 1.0, "tremor": 0.0, "motor_noise": 0.0}
    config = {"human_presets": [], "operator": {"human": human}}
    t, calm, holder = _hand_during("TeleopGym/AssistedGoal-v1", config, 4, 6.0)
    first = next(when for when, kind in holder.events if kind == "takes over")
    human["takeover_gain"] = 2.5
    t2, fierce, _ = _hand_during("TeleopGym/AssistedGoal-v1", config, 4, 6.0)
    before, after = t < first, (t >= first) & (t < first + 0.4)
    assert np.array_equal(calm[before], fierce[before])
    assert fierce[after].max() > 1.5 * calm[after].max()


V3 = "TeleopGym/AssistedGoal-v3"


def test_version_2_of_the_populations_aligns_each_human_with_people():
    """configs/populations/goals-v2.yaml (AssistedGoal-v3's): version 1's types and
    ranges with the held-out delay at most 0.27 s, tremor from 0.15 N, the arm's
    ellipse drawn and each human's reaction time its own delay, at least 0.15 s."""
    from teleop_gym.operators.population import population_file

    assert population_file(1) == "goals" and population_file(2) == "goals-v2"
    rng = np.random.default_rng(3)
    for name in ("train", "heldout"):
        old, new = load_population(name), load_population(name, population_file(2))
        assert new.version == 2 and old.version == 1 and new.reaction_floor == 0.15
        assert [t.name for t in new.types] == [t.name for t in old.types]
        floors = 0
        for _ in range(2000):
            kind, options = draw_human(new, rng)
            assert options["goal_reaction"] == max(options["delay"], 0.15)
            floors += options["goal_reaction"] == 0.15
            assert options["tremor"] >= 0.15 and options["delay"] <= 0.27
            assert 1.5 <= options["stiffness_ratio"] <= 6.0
        assert floors > 0  # the floor acts on the quickest humans
        for t_old, t_new in zip(old.types, new.types, strict=True):
            moved = {k for k in t_old.ranges if t_old.ranges[k] != t_new.ranges.get(k)}
            assert moved <= {"delay", "tremor"}, (name, t_new.name, moved)
            assert set(t_new.ranges) - set(t_old.ranges) == {"stiffness_ratio", "stiffness_angle"}
    train, heldout = (load_population(n, population_file(2)) for n in ("train", "heldout"))
    wider = 0
    for key, (low, high) in heldout.types[0].ranges.items():  # still the wider
        t_low, t_high = train.types[0].ranges[key]
        assert low <= t_low and high >= t_high, key
        wider += low < t_low or high > t_high
    assert wider == len(heldout.types[0].ranges) == 14  # on every drawn option
    assert heldout.types[0].ranges["stiffness_ratio"] == (1.5, 6.0)
    assert train.types[0].ranges["stiffness_ratio"] == (2.0, 4.0)


def test_v3_draws_from_version_2_and_v2_keeps_version_1():
    for env_id, version in ((V2, 1), (V3, 2)):
        for population in ("heldout", "train"):
            env = gym.make(env_id, config={"operator": {"population": population}}).unwrapped
            assert env.population.version == version
            env.reset(seed=4)
            holder = intent_holder(env.sim.operator)
            drawn = env.human_draw
            assert ("goal_reaction" in drawn) == (version == 2)
            if version == 2:
                assert holder.options["goal_reaction"] == max(drawn["delay"], 0.15)
                assert holder.options["stiffness_ratio"] == drawn["stiffness_ratio"] > 1.0
            else:
                assert holder.options["goal_reaction"] == 0.0
                assert holder.options["stiffness_ratio"] == 1.0
    assert gym.make(V3).unwrapped.config["target_system"]["max_substep"] == 5e-4
    assert gym.make(V2).unwrapped.config["target_system"]["max_substep"] == 1e-4


@pytest.mark.parametrize(
    ("version", "message"),
    [
        (0, r"population_version = 0: expected one of \[1, 2\]"),
        (3, r"population_version = 3: expected one of \[1, 2\]"),
        ("2", r"population_version'?: expected a number"),
        (None, r"population_version'?: expected a number"),
    ],
)
def test_a_bad_population_version_is_refused_by_name(version, message):
    with pytest.raises(ConfigError, match=message):
        gym.make(V3, config={"operator": {"population_version": version}})


def test_a_bad_reaction_floor_is_refused_by_name(monkeypatch):
    from teleop_gym.operators import population as module

    data = {"version": 2, "populations": {"p": {"reaction_floor": "fast", "types": {"a": {}}}}}
    monkeypatch.setattr(module, "_population_file", lambda file: data)
    module.load_population.cache_clear()
    try:
        with pytest.raises(ConfigError, match=r"p\.reaction_floor = 'fast'"):
            module.load_population("p", "goals-v2")
    finally:
        module.load_population.cache_clear()
