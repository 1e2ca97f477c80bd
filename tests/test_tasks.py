"""The redesigned tasks (docs/envs/rewards.md): quitting never pays, a ratchet earns
nothing, the assist's levers reach the plant smoothly, the observations are bounded."""

import warnings

import gymnasium as gym
import numpy as np
import pytest

import teleop_gym
from teleop_gym.envs.task import K_POSITION
from teleop_gym.learning.evaluation import make_policy

SHORT = {"episode_length": 6.0}  # 300 steps
OPERATOR_IDS = [i for i in teleop_gym.ENV_IDS if "Assisted" not in i or "Following" in i]
ASSIST_IDS = [i for i in teleop_gym.ENV_IDS if i not in OPERATOR_IDS]


def episode_return(env, policy, seed=0):
    obs, _ = env.reset(seed=seed)
    total = 0.0
    while True:
        action = policy(env.unwrapped, obs)
        obs, reward, terminated, truncated, info = env.step(action)
        total += reward
        if terminated or truncated:
            return total, info


def push_out(env, obs):
    """Straight away from the contour's centre, as hard as the action allows."""
    xs = env.sim.slave_position() - env.task.contour.vector[0:2]
    outward = xs / np.linalg.norm(xs)
    if env.action_space.shape[0] == 2:
        return outward.astype(np.float32)
    return np.array([-1.0, 0.0, *outward], np.float32)  # assist: no field, a force out


def test_the_ids_split_into_operators_and_assists():
    assert "TeleopGym/AssistedIntent-v3" in ASSIST_IDS
    assert "TeleopGym/ContourFollowingAssisted-v4" in OPERATOR_IDS
    assert len(OPERATOR_IDS) + len(ASSIST_IDS) == len(teleop_gym.ENV_IDS)


@pytest.mark.parametrize("env_id", teleop_gym.ENV_IDS)
def test_quitting_scores_below_following(env_id):
    config = dict(SHORT)
    if env_id in ASSIST_IDS:
        config["max_correction_force"] = 60.0  # strong enough to tear the human off
        follow = make_policy("no_assist", gym.make(env_id).unwrapped)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        env = gym.make(env_id, config=config)
        if env_id in OPERATOR_IDS:
            follow = make_policy("human:expert", env.unwrapped)
        quit_return, quit_info = episode_return(env, push_out)
        follow_return, follow_info = episode_return(
            env, lambda e, o: follow.predict(o, deterministic=True)[0]
        )
    assert follow_info["termination_reason"] == "time_limit"
    assert quit_return < follow_return
    if quit_info["termination_reason"] != "time_limit":  # it quit: it lost what was left
        assert quit_info["reward_terms"]["failure"] < 0
    weights = env.unwrapped.reward_weights
    if "goal_progress" in weights:  # AssistedGoal: no constant term (tests/test_goal.py)
        assert "alive" not in weights
        return
    costs = sum(
        v
        for k, v in weights.items()
        if k not in ("progress", "alive", "failure") and not k.endswith("_scale")
    )
    assert weights["alive"] == pytest.approx(costs)  # no step but backwards is negative


@pytest.mark.kernels
def test_a_ratchet_earns_less_progress_than_honest_following():
    env = gym.make("TeleopGym/ContourFollowing-v2").unwrapped
    env.reset(seed=0)
    task = env.episode_task
    radius, pace, dt = 1.0, env.task.pace, env.config["dt_agent"]
    step = pace * dt / radius  # [rad] of one step at the pace
    column = env.sim.column

    def progress(phases):
        task.reset(env.task.direction, pace)
        start = np.array([np.cos(phases[0]), np.sin(phases[0])]) * radius
        task.state[K_POSITION : K_POSITION + 2] = start
        gained, speed = 0.0, 0.0
        for phase in phases[1:]:
            row = np.zeros(env.sim.log_width)
            row[[column["xs_x"], column["xs_y"]]] = np.array([np.cos(phase), np.sin(phase)])
            terms = task.terms(task.step(row[None][:0], row, 0.0), False)
            gained += terms["progress"]
            speed += terms["speed"]
        return gained, speed

    honest = np.arange(41) * step
    ratchet = [0.0]
    while len(ratchet) < 41:  # three steps forward at the pace, one back at three times it
        for delta in (step, step, step, -3 * step):
            ratchet.append(ratchet[-1] + delta)
    honest_gain, honest_speed = progress(honest)
    ratchet_gain, ratchet_speed = progress(np.array(ratchet[:41]))
    assert honest_gain == pytest.approx(40.0, rel=1e-3)  # one per step at the pace
    assert abs(ratchet_gain) < 1.0  # back and forth nets nothing
    assert ratchet_speed < honest_speed - 5  # and the speed term sees the back steps


# measured over 4 seeds with a 2 cm start offset: MIF <= 10.2 N m, SP-SD+ <= 3.8 N m
# after the switch, where AssistedContour-v1's gamma step gave 203-246 N m (MIF)
LEVER_TORQUE_BOUND = 15.0  # [N m], docs/envs/rewards.md


@pytest.mark.kernels
@pytest.mark.parametrize("controller", ["mif", "spsd"])
def test_switching_the_assist_on_causes_no_torque_spike(controller):
    env = gym.make(
        "TeleopGym/AssistedContour-v2",
        config={"controller": controller, "randomize": {"offset": 0.02}},
    ).unwrapped
    tau = env.sim.signal_index("tau_m")
    for seed in range(2):
        env.reset(seed=seed)
        peak = 0.0
        for k in range(40):
            env.step(np.array([-1, 0, 0, 0] if k < 10 else [1, 1, 0, 0], np.float32))
            if k >= 10:
                peak = max(peak, float(np.abs(env.step_rows[:, tau]).max()))
        assert env.role.levers[0] == 1.0  # the levers got there, in 25 steps
        assert peak < LEVER_TORQUE_BOUND, peak


@pytest.mark.kernels
def test_the_levers_move_at_their_rate():
    env = gym.make("TeleopGym/AssistedContour-v2").unwrapped
    env.reset(seed=0)
    env.step(np.array([1, 1, 1, 1], np.float32))
    rates, dt = env.config["assist_rates"], env.config["dt_agent"]
    expected = [rates["gain"] * dt, rates["gain"] * dt, rates["force"] * dt, rates["force"] * dt]
    np.testing.assert_allclose(env.role.levers, expected)
    for _ in range(30):
        *_, info = env.step(np.array([1, 1, 1, 1], np.float32))
    assert info["levers"]["normal"] == info["levers"]["tangential"] == 1.0
    np.testing.assert_allclose(info["levers"]["target_force"], [5.0, 5.0])


@pytest.mark.kernels
@pytest.mark.parametrize("env_id", teleop_gym.ENV_IDS)
def test_observations_are_bounded_and_an_episode_holds_a_lap(env_id):
    env = gym.make(env_id)
    assert np.all(env.observation_space.low == -1) and np.all(env.observation_space.high == 1)
    u = env.unwrapped
    lap_time = u.episode_task.perimeter / u.task.pace
    assert u.config["episode_length"] >= lap_time
    obs, _ = env.reset(seed=3)
    rng = np.random.default_rng(0)
    for _ in range(30):
        obs, *_, terminated, truncated, info = env.step(rng.uniform(-1, 1, env.action_space.shape))
        assert env.observation_space.contains(obs)
        if terminated or truncated:
            break


@pytest.mark.kernels
def test_the_assist_does_not_see_the_humans_intent():
    """Episodes that differ only in the human's hidden direction start with the same
    observation; the direction shows only in what follows (the hand force, the motion)."""
    observations = {}
    for reverse in (0.0, 1.0):
        env = gym.make(
            "TeleopGym/AssistedIntent-v1",
            config={"human_presets": ["expert"], "operator": {"human": {"reverse_start": reverse}}},
        ).unwrapped
        first, _ = env.reset(seed=5)
        later = [env.step(np.zeros(4, np.float32))[0] for _ in range(25)][-1]
        observations[env.sim.operator.direction] = (first, later)
    assert set(observations) == {-1.0, 1.0}
    (a_first, a_later), (b_first, b_later) = observations.values()
    assert np.array_equal(a_first, b_first)
    assert not np.allclose(a_later, b_later, atol=0.05)


@pytest.mark.kernels
@pytest.mark.parametrize("controller", ["mif", "umif"])
def test_the_compiled_task_step_follows_the_documented_formulas(controller):
    """EpisodeTask.step (one compiled call) against docs/envs/rewards.md's terms and the
    observation's entries written plainly in Python, step by step over an episode's
    start: the progress is the potential's difference, the speed term tracks the pace,
    the cost terms are clipped, the observation's F_E is the controller's own."""
    env = gym.make("TeleopGym/ContourFollowing-v2", config={"controller": controller}).unwrapped
    env.reset(seed=4)
    sim, r = env.sim, env.config["reward"]
    contour, dt, pace = env.task, env.config["dt_agent"], env.task.pace
    goal = pace * env.config["episode_length"]
    arc, nominal, position = 0.0, 0.0, sim.slave_position()
    rng, score = np.random.default_rng(0), 0.0
    for _ in range(40):
        _, reward, terminated, _, info = env.step(rng.uniform(-1, 1, 2).astype(np.float32))
        assert not terminated
        rows, last = env.step_rows, env.last_row
        xs = sim.signal(last, "xs")
        distance, tangent, phase = contour.features(xs)
        step_arc = contour.arc_progress(position, xs)  # the task's own direction
        position, nominal = xs, nominal + step_arc

        def potential(s):
            return min(max(s, -goal), goal) / (pace * dt)

        before, arc = arc, arc + step_arc
        e12 = rows[:, sim.signal_index("e12")]
        coordination = np.sqrt(np.max(np.sum(e12**2, axis=1)))
        expected = {
            "progress": potential(arc) - potential(before),
            "speed": -min(((step_arc / dt - pace) / pace) ** 2, 1.0),
            "contour_error": -np.sqrt(min(abs(distance) / r["contour_error_scale"], 1.0)),
            "coordination": -min(coordination / r["coordination_scale"], 1.0),
        }
        for key, value in expected.items():
            assert info["reward_terms"][key] == pytest.approx(value, rel=1e-9, abs=1e-12), key
        _, fe = sim.observed_forces(last)
        outward = np.array([tangent[1], -tangent[0]]) * contour.direction
        observation = np.clip(
            [
                np.tanh(distance / 0.05),
                *tangent,
                np.cos(phase),
                np.sin(phase),
                np.tanh(float(sim.signal(last, "xs_dot") @ tangent) / (2 * pace)),
                np.tanh(float(sim.signal(last, "xs_dot") @ outward) / (2 * pace)),
                *np.tanh((xs - sim.signal(last, "xm")) / 0.01),
                *np.tanh((sim.signal(last, "xid") - sim.signal(last, "xm")) / 0.01),
                *np.tanh(fe / 10.0),
                np.tanh((nominal - pace * sim.t) / pace),
                max(0.0, 1.0 - sim.t / env.config["episode_length"]),
            ],
            -1,
            1,
        )
        mine = env.task_observation(last)
        np.testing.assert_allclose(mine, observation, rtol=1e-6, atol=1e-7)
        assert info["metrics"]["arc_length_m"] == pytest.approx(arc, rel=1e-12, abs=1e-15)
        score += reward
    assert info["metrics"]["return"] == pytest.approx(score, rel=1e-12)
