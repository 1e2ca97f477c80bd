"""AssistedGoal: which station the human is after, its reward, and goal inference."""

import math

import gymnasium as gym
import numpy as np
import pytest

import teleop_gym  # noqa: F401
from teleop_gym.core.config import ConfigError
from teleop_gym.envs.goal import COST_TERMS, PROGRESS_BOUND
from teleop_gym.learning.evaluation import (
    BoostedFollower,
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


@pytest.mark.parametrize("version", [0, 1, 2])
def test_the_lever_laws_read_the_goal_observation_by_its_names(version):
    """learning/levers.py names the entries it reads (GOAL_OBSERVATION): they are the
    goal ids' own observation_names(), and the named entries hold what they say."""
    from teleop_gym.learning import levers

    env = gym.make(f"TeleopGym/AssistedGoal-v{version}").unwrapped
    assert tuple(env.observation_names()) == levers.GOAL_OBSERVATION
    observation, _ = env.reset(seed=4)
    assert observation[levers.TIME_LEFT] == pytest.approx(1.0) and levers.new_episode(observation)
    for _ in range(20):
        observation, *_ = env.step(np.array([1.0, 0.5, 0.0, 0.0], np.float32))
    assert not levers.new_episode(observation) and levers.new_episode(observation, [True])
    tangent = observation[levers.TANGENT]
    assert np.linalg.norm(tangent) == pytest.approx(1.0, abs=1e-6)
    phase = math.atan2(observation[levers.STATION_SIN], observation[levers.STATION_COS])
    assert -math.pi <= phase <= math.pi and phase != 0.0  # the slave moved off station 0
    assert levers.tangential_speed(observation) != 0.0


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
def test_on_the_headline_cell_the_oracle_beats_the_followers_and_goal_inference():
    """Paired seed by seed (the same humans and goals for every policy): the oracle
    beats the scripted follower and goal inference beyond the CI; and the boosted
    follower, a power assist without memory, beats goal inference beyond the CI, the
    measured reason this id does not yet need inference (docs/scoring.md, AssistedGoal;
    on these 6 episodes the oracle's lead over it, +116 +- 204, is within the CI)."""
    policies = ("scripted_assist", "boosted_follower", "goal_inference_assist", "oracle_assist")
    returns = {
        p: [e["return"] for e in evaluate_policy(p, GOAL, {}, episodes=6, seed=3000)["episodes"]]
        for p in policies
    }
    for better, worse in (
        ("oracle_assist", "scripted_assist"),
        ("oracle_assist", "goal_inference_assist"),
        ("boosted_follower", "goal_inference_assist"),
    ):
        gain, half = mean_ci(np.subtract(returns[better], returns[worse]))
        assert gain - half > 0, (better, worse, gain, half)


def test_the_boosted_follower_is_the_follower_with_a_gain_and_the_force_beyond_the_pace():
    """Gain 1 within the task pace: the scripted follower's levers; beyond the pace the
    target force carries the rest along the tangent (damping x missing speed); specs
    out of range are refused with the value named."""
    env = gym.make(GOAL).unwrapped
    observation, _ = env.reset(seed=0)
    scripted = make_policy("scripted_assist", env)
    plain = make_policy("boosted_follower:1:0.2", env)
    boosted = make_policy("boosted_follower:2:0.2", env)
    assert isinstance(boosted, BoostedFollower) and boosted.gain == 2.0
    pace, damping = env.task.pace, env.sim.controller.target.damping
    max_force = env.config["max_correction_force"]
    for paces in (-0.7, -0.1, 0.0, 0.3, 0.6):
        obs = observation.copy()
        obs[5] = math.tanh(paces / 2.0)  # the observation's squashed tangential speed
        a, _ = plain.predict(obs)
        b, _ = scripted.predict(obs)
        assert np.allclose(a, b, atol=1e-6), (paces, a, b)
        c, _ = boosted.predict(obs)
        speed = 2 * paces if abs(paces) > 0.2 else 0.0  # none within the dead band
        expected = min(max(speed, -1), 1)
        assert c[1] == pytest.approx(expected, abs=1e-5)
        push = damping * (speed - expected) * pace / max_force * obs[1:3]
        assert np.allclose(c[2:4], push / max(1.0, np.abs(push).max()), atol=1e-5)
    assert np.abs(c[2:4]).max() > 0.1  # 1.2 paces asked: the force gives the 0.2 beyond
    for spec in ("boosted_follower:-1", "boosted_follower:1:-0.5", "boosted_follower:x"):
        with pytest.raises(ConfigError, match="boosted_follower"):
            make_policy(spec, env)


def test_goal_blending_arbitrates_by_the_filters_confidence():
    """goal_blend_assist: the goal levers of the same filter and the power assist's,
    mixed by the belief of the most likely station (the follower's alone at the start,
    when five stations are equally likely); a bad arbitration range is refused."""
    from teleop_gym.learning.goal_inference import GoalBlendAssist

    env = gym.make(GOAL, config=CLEAN).unwrapped
    blend = make_policy("goal_blend_assist:0.3:0.6", env)
    assert isinstance(blend, GoalBlendAssist)
    goal, follow = GoalInferenceAssist(env), BoostedFollower(env)
    observation, _ = env.reset(seed=2)
    shares = []
    for k in range(400):
        action, _ = blend.predict(observation, episode_start=np.array([k == 0]))
        g, _ = goal.predict(observation, episode_start=np.array([k == 0]))
        f, _ = follow.predict(observation)
        assert np.array_equal(blend.belief, goal.belief)
        share = min(max((blend.belief.max() - 0.3) / 0.3, 0.0), 1.0)
        assert np.allclose(action, share * g + (1 - share) * f, atol=1e-6)
        shares.append(share)
        observation, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            break
    assert shares[0] == 0.0 and max(shares) == 1.0  # both ends of the arbitration met
    with pytest.raises(ConfigError, match="low"):
        make_policy("goal_blend_assist:0.9:0.5", env)


@pytest.mark.parametrize(
    "spec, message",
    [
        ("oracle_assist:fast", "expected oracle_assist:FEEDBACK:PACE_GAIN"),
        ("oracle_assist:0:1:1:2", r"pull = 2.0: expected in \[0, 1\]"),
        ("oracle_assist:nan", "feedback = nan"),
        ("oracle_assist:0:1:1:1:0:7", "each optional, from the end"),
    ],
)
def test_an_oracle_spec_out_of_range_is_refused_by_name(spec, message):
    """oracle_assist:FEEDBACK:PACE_GAIN:LEAD:PULL:VIA_FORCE: a value that is not a
    number, out of its range or one too many is refused, naming it and what is allowed."""
    from teleop_gym.learning.evaluation import make_policy

    env = gym.make("TeleopGym/AssistedGoal-v1").unwrapped
    with pytest.raises(ConfigError, match=message):
        make_policy(spec, env)
    assert make_policy("oracle_assist:0:1:1:0.5", env).pull == 0.5


def test_the_station_oracle_rules_out_only_stations_that_are_not_the_goal():
    """docs/scoring.md, "What the oracle knows": on each trip it drives to a station it
    has not ruled out, and what it rules out is never the goal, once the slave has been
    within reach of it for ``wait`` seconds of the trip."""
    env = gym.make("TeleopGym/AssistedGoal-v1", config=CLEAN).unwrapped
    dt = env.config["dt_agent"]
    for wait in (0.0, 0.4):
        policy = make_policy(f"station_oracle:{wait:g}", env)
        observation, _ = env.reset(seed=1)
        ruled, trips, near, trip = 0, set(), {}, None
        for _ in range(env.max_steps):
            before = set(policy.ruled_out) if policy.trip is not None else set()
            gaps = np.abs(policy.filter.gaps(observation))
            action, _ = policy.predict(observation)
            if policy.trip is not None:
                trips.add(policy.trip)
                assert policy.trip == env.hidden_intent()["goal"]
                assert policy.trip not in policy.ruled_out
                if policy.trip != trip:  # a new trip: the station it starts at is out
                    trip, near = policy.trip, {}
                    assert policy.ruled_out == set(np.flatnonzero(gaps < policy.filter.near))
                else:
                    new = policy.ruled_out - before
                    for station in new:  # within reach of it for the wait, then ruled out
                        assert gaps[station] < policy.filter.near
                        assert near.get(station, 0.0) >= wait - 1e-9, (station, near)
                    ruled += len(new)
            for station in np.flatnonzero(gaps < policy.filter.near):
                near[int(station)] = near.get(int(station), 0.0) + dt
            observation, _, terminated, truncated, _ = env.step(action)
            if terminated or truncated:
                break
        assert len(trips) >= 2 and ruled >= 2, (wait, trips, ruled)
    with pytest.raises(ConfigError, match=r"wait = -1.0: expected >= 0"):
        make_policy("station_oracle:-1", env)
    with pytest.raises(ConfigError, match="needs an id with goal stations"):
        make_policy("station_oracle", gym.make("TeleopGym/AssistedIntent-v1").unwrapped)


def test_the_station_memory_keeps_the_way_and_the_stations_pushed_on_from():
    """StationMemory (docs/reports/2026-12-24-assistedgoal-learners.md, "A learner with the station
    memory"): a push (the hand's leaky impulse past 0.4 N s) sets the trip's way and marks the
    station the slave is at, or has just left, as passed; a lone spike is no push; a push the other
    way, or one after a long dwell (a new trip from a goal), clears the passed; the
    time the hand pushes against a moving slave counts while it lasts."""
    from teleop_gym.learning.station_memory import StationMemory

    memory = StationMemory(6, 0.02)
    arcs = np.arange(6) * 1.0  # the stations' arcs along the task's direction [m]

    def run(seconds, along, slave, speed=0.0):
        for _ in range(round(seconds / 0.02)):
            memory.update(along, speed, arcs - slave)

    run(0.2, 0.0, 0.0)  # at station 0, the hand at rest
    assert memory.way == 0.0 and memory.at == 0 and not memory.passed.any()
    assert memory.dwell == pytest.approx(0.2)
    run(0.3, 4.0, 0.0)  # the signal
    assert memory.way == 1.0 and memory.passed.tolist() == [1, 0, 0, 0, 0, 0]
    run(1.0, 0.0, 0.5, speed=1.0)  # carried between stations
    assert memory.at == -1 and memory.dwell == 0.0
    run(0.4, 0.0, 0.9)  # stopped 0.1 m short of station 1: at it (within reach)
    assert memory.at == 1 and memory.push_on == 0.0
    memory.update(-12.0, 0.0, arcs - 0.9)  # one spike against the way: no push
    assert memory.way == 1.0 and memory.push_back == pytest.approx(0.02)
    run(0.02, 0.0, 0.9)
    memory.update(6.0, 0.0, arcs - 0.9)  # the takeover starts while at the station...
    run(0.3, 6.0, 1.1, speed=0.8)  # ...and moves the slave off before it is a push
    assert memory.passed.tolist() == [1, 1, 0, 0, 0, 0]
    run(0.5, 0.0, 2.0)  # at station 2, then a push back: a new trip the other way
    run(0.3, -5.0, 2.0)
    assert memory.way == -1.0 and memory.passed.tolist() == [0, 0, 1, 0, 0, 0]
    run(2.0, 0.0, 3.0)  # dwelt at station 3 (a goal), then the next trip's signal
    run(0.3, -5.0, 3.0)
    assert memory.passed.tolist() == [0, 0, 0, 1, 0, 0]
    features = memory.features(np.array([3, 2, 4, 1, 5, 0]))
    assert features[0] == -1.0 and features[7:].tolist() == [1, 0, 0, 0, 0, 0]
    assert features[5] == 0.0 and features[6] < -0.5  # no motion to push against
    assert np.all(np.abs(features) <= 1.0)
    run(0.5, -6.0, 3.5, speed=0.8)  # the hand against a moving slave: unbroken for 0.5 s
    assert memory.against == pytest.approx(0.5)
    memory.update(-6.0, 0.1, arcs - 3.5)  # the slave stopped: it no longer counts
    assert memory.against == 0.0
    memory.reset()
    assert memory.way == 0.0 and not memory.passed.any() and memory.at == -1


def test_the_station_memory_on_the_v1_human_marks_the_stations_it_leaves():
    """On AssistedGoal-v1 with the blend acting, the memory marks a station passed
    only where the human pushed on from it: at most a few steps of an episode (the new
    trip's goal drawn before its signal clears the old marks) see the human's goal
    marked."""
    import gymnasium as gym

    from teleop_gym.learning.goal_belief import GoalBelief
    from teleop_gym.learning.goal_inference import GoalBlendAssist

    env = gym.make("TeleopGym/AssistedGoal-v1", config={"episode_length": 12.0}).unwrapped
    for seed in (50000, 50001):
        policy, belief = GoalBlendAssist(env), GoalBelief(env, memory=True)
        observation, _ = env.reset(seed=seed)
        marked = wrong = steps = 0
        while True:
            seen, _ = belief.observe(observation, start=steps == 0)
            assert seen.shape == (55,) and np.all(np.isfinite(seen))
            action, _ = policy.predict(observation, episode_start=np.array([steps == 0]))
            goal = env.hidden_intent().get("goal")
            wrong += goal is not None and bool(belief.memory.passed[goal])
            marked = max(marked, int(belief.memory.passed.sum()))
            observation, _, terminated, truncated, _ = env.step(action)
            steps += 1
            if terminated or truncated:
                break
        assert marked >= 2, seed  # it passed the start and a station on the way
        assert wrong <= 0.02 * steps, (seed, wrong, steps)


@pytest.mark.parametrize("rule", [1, 2])
def test_the_station_oracle_with_the_hand_rules_out_when_the_hand_pushes_on(rule):
    """station_oracle:WAIT:1: a station that is not the goal is ruled out as soon as the
    hand pushes on from it (beyond 1 N along the trip's way), before the wait is up;
    station_oracle:WAIT:2: as soon as the hand's leaky impulse (beyond 1 N, 0.5 s) along
    the trip's way passes 0.4 N s, StationMemory's push; a hand that has not pushed
    leaves it to the wait."""
    from teleop_gym.learning.levers import hand_along

    env = gym.make("TeleopGym/AssistedGoal-v1", config=CLEAN).unwrapped
    dt = env.config["dt_agent"]
    policy = make_policy(f"station_oracle:5:{rule}", env)  # a wait no stop lasts
    observation, _ = env.reset(seed=1)
    ruled, at, pushed = 0, None, False  # the station reached, pushed on from since
    impulse = 0.0
    for _ in range(env.max_steps):
        before = set(policy.ruled_out) if policy.trip is not None else set()
        trip = policy.trip
        along = hand_along(observation)
        impulse = impulse * np.exp(-dt / 0.5) + (along if abs(along) > 1.0 else 0.0) * dt
        action, _ = policy.predict(observation)
        push = (along if rule == 1 else impulse / 0.4) * policy.direction > 1.0
        if policy.at != at:
            at, pushed = policy.at, False
        pushed = pushed or (at is not None and push)
        if policy.trip is not None and policy.trip == trip:
            for station in policy.ruled_out - before:
                assert station == at and pushed, (station, at)
                ruled += 1
        observation, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            break
    assert ruled >= 2
    with pytest.raises(ConfigError, match=r"hand = 3.0: expected 0, 1 .* or 2"):
        make_policy("station_oracle:0.4:3", env)


@pytest.mark.parametrize("rule", [1, 2])
def test_the_station_oracle_with_signal_holds_until_the_hand_shows_the_way(rule):
    """station_oracle:WAIT:RULE:0:0.5:1 (``signal``): at each trip's start it holds where
    the slave is (its label ``arc`` 0) until the hand shows the trip's way by its rule
    (rule 1: a push beyond 1 N along it; rule 2: the leaky impulse past 0.4 N s), then
    drives as without ``signal``; the trip's way is never used before."""
    from teleop_gym.learning.levers import hand_along

    env = gym.make("TeleopGym/AssistedGoal-v1", config=CLEAN).unwrapped
    dt = env.config["dt_agent"]
    policy = make_policy(f"station_oracle:0.6:{rule}:0:0.5:1", env)
    assert policy.signal
    observation, _ = env.reset(seed=2)
    impulse, trip, shown, held, went = 0.0, None, False, 0, set()
    for _ in range(env.max_steps):
        along = hand_along(observation)
        impulse = impulse * np.exp(-dt / 0.5) + (along if abs(along) > 1.0 else 0.0) * dt
        action, _ = policy.predict(observation)
        if policy.trip is not None:
            if policy.trip != trip:
                trip, shown = policy.trip, False
            push = along if rule == 1 else impulse / 0.4
            shown = shown or push * policy.direction > 1.0
            if not shown:
                assert policy.arc == 0.0, (trip, policy.arc)
                np.testing.assert_allclose(action[1:], 0.0, atol=1e-12)
                held += 1
            elif abs(policy.arc) > 0.0:
                went.add(trip)
        observation, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            break
    assert held >= 5 and len(went) >= 2, (held, went)


def test_the_station_oracle_gives_way_to_a_hand_that_pushes_against_it():
    """station_oracle:WAIT:HAND:GIVE: where the hand pushes beyond GIVE [N] against the
    way it drives, it follows the hand (the power assist's levers) for 0.5 s, its label
    ``arc`` None; never otherwise, and never with GIVE 0."""
    from teleop_gym.learning.levers import BLEND_DEFAULTS, follower_action, hand_along
    from teleop_gym.learning.reference_runs import NOISY_GOAL

    env = gym.make("TeleopGym/AssistedGoal-v1", config=NOISY_GOAL).unwrapped
    dt = env.config["dt_agent"]
    for give in (0.0, 3.0):
        policy = make_policy(f"station_oracle:0.6:1:{give:g}", env)
        observation, _ = env.reset(seed=3)
        since, followed = 1e9, 0  # [s] since the last push against it
        for _ in range(env.max_steps):
            push = hand_along(observation)
            action, _ = policy.predict(observation)
            drive = policy.drive
            against = abs(drive) >= policy.filter.near and push * np.sign(drive) < -give
            since = 0.0 if give > 0 and against else since + dt
            if policy.arc is None:
                assert since < 0.5 - 1e-9, since
                f = policy.filter
                d = BLEND_DEFAULTS
                expected = follower_action(
                    observation, d["gain"], d["dead"], f.pace, f.damping, f.max_force
                )
                np.testing.assert_array_equal(action, expected)
                followed += 1
            else:
                assert since >= 0.5 - 1e-9 and policy.arc == drive, since
            observation, _, terminated, truncated, _ = env.step(action)
            if terminated or truncated:
                break
        assert (followed > 0) == (give > 0), (give, followed)
    with pytest.raises(ConfigError, match=r"give = -1.0: expected >= 0"):
        make_policy("station_oracle:0.6:1:-1", env)


def test_the_learner_sees_the_nearest_station_third_with_the_memory():
    """GoalBelief.order: without the memory the stations by their arcs; with it the
    nearest is always third, two behind and three ahead along the task's direction,
    on either side of a station (where the station opposite wraps)."""
    from teleop_gym.learning.goal_belief import GoalBelief

    env = gym.make("TeleopGym/AssistedGoal-v1").unwrapped
    plain, memory = GoalBelief(env), GoalBelief(env, memory=True)
    spacing = 2.0 * memory.half / 6
    for offset in (-0.4, -1e-4, 0.0, 1e-4, 0.3):
        gaps = (np.arange(6) - 2 + offset) * spacing  # station 2 the nearest
        gaps = (gaps + memory.half) % (2 * memory.half) - memory.half
        np.testing.assert_array_equal(plain.order(gaps), np.argsort(gaps))
        assert memory.order(gaps).tolist() == [0, 1, 2, 3, 4, 5], offset


@pytest.mark.kernels  # the compiled form, and as plain Python in the README's second pass
def test_the_compiled_goal_arc_is_the_envs_on_every_branch():
    """The assistant's compiled step takes AssistedGoal's goal part in the call
    (teleop_gym/envs/assist_step.py); its arc to the goal in force equals
    ``AssistedIntentEnv.goal_arc`` bit for bit at drawn slave positions and human
    states: dwelling at a station or on a trip, either direction, and the far side
    (a goal more than 0.9 pi away on a trip, measured the way the human goes)."""
    from teleop_gym.envs.assist_step import AssistStep, _goal_arc
    from teleop_gym.operators.human_kernel import S_DIRECTION, S_GOAL, S_GOAL_PHASE, S_STATION

    env = gym.make("TeleopGym/AssistedGoal-v2").unwrapped
    env.reset(seed=11)
    env.step(np.zeros(4, np.float32))
    human = intent_holder(env.sim.operator)
    form = AssistStep(env, goal=True)  # (as plain Python the env steps without it)
    values = form.fill_goal_values(env, np.zeros(len(form.goal_values)))
    rng = np.random.default_rng(0)
    center, radius = env.task.vector[0:2], float(env.task.vector[2])
    far = dwelling = 0
    for _ in range(400):
        human.state[S_STATION] = rng.integers(0, 6)
        human.state[S_GOAL] = rng.integers(0, 6)
        human.state[S_DIRECTION] = rng.choice([-1.0, 1.0])
        on_trip = rng.random() < 0.7
        human.state[S_GOAL_PHASE] = rng.uniform(-7, 7) if on_trip else np.nan
        angle = rng.uniform(-np.pi, np.pi)
        xs = center + radius * rng.uniform(0.9, 1.1) * np.array([np.cos(angle), np.sin(angle)])
        expected = env.goal_arc(xs)
        got = _goal_arc(human.state, human._options, values, xs[0], xs[1])
        assert got == expected, (human.state[[S_STATION, S_GOAL, S_GOAL_PHASE]], xs)
        dwelling += not on_trip
        far += on_trip and abs(expected) > 0.9 * np.pi * radius * 0.999
    assert dwelling > 50 and far > 10  # both branches met
