"""The network between the sites (docs/model.md 10): two sites over a channel with delay,
jitter and loss, and the passivity tools."""

import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from teleop_gym.channel import Channel
from teleop_gym.channel.indices import CHANNEL_PARAMETERS, CP_DELAY
from teleop_gym.core.config import ConfigError
from teleop_gym.simulation.build import build

pytestmark = pytest.mark.kernels  # the two-site tick is a kernel: both passes run these

WALL = {
    "world": {"type": "wall"},
    "initial": {"placement": "contour"},
    "velocity_field": {"gamma": 0.0},
    "target_system": {"damping": 10.0},
    "operator": {"type": "constant", "constant": {"force": [0.0, 5.0]}},
}


def _sim(channel=None, controller="mif", world=None, **extra):
    config = {"controller": controller, **(world or {}), **extra}
    if channel is not None:
        config["channel"] = channel
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return build(config, warn=False)


PER_ARM = {"umif": {"observer": "per_arm", "target_input": "estimated_forces"}}


@pytest.mark.parametrize("controller", ["mif", "umif", "umif_per_arm", "spsd"])
def test_a_perfect_channel_between_two_sites_is_the_one_computer_loop(controller):
    extra = {"controller": "umif", "gains": PER_ARM} if controller == "umif_per_arm" else {}
    controller = extra.pop("controller", controller)
    one = _sim(controller=controller, **extra).run(0.3)
    two_sim = _sim({"two_sites": True}, controller=controller, **extra)
    assert two_sim.channel is not None
    two = two_sim.run(0.3)
    assert np.array_equal(one.log, two.log)


def test_two_sites_in_a_pymunk_scene_are_the_one_computer_loop():
    one = _sim(world=WALL).run(0.3)
    two = _sim({"two_sites": True}, world=WALL).run(0.3)
    assert np.array_equal(one.log, two.log)


def test_the_default_channel_runs_the_controllers_own_loop():
    sim = _sim()
    assert sim.channel is None and sim.loop is sim.controller.loop
    assert sim.channel_metrics() == {}


@pytest.mark.parametrize("k", [1, 7, 30])
def test_a_delay_of_k_ticks_shifts_what_the_other_site_receives_by_k_ticks(k):
    sim = _sim({"delay": k * 1e-3})
    xm, xs, got_xm, got_xs, sent = [], [], [], [], []
    for _ in range(60):
        log = sim.new_log(1)
        assert sim.advance(1, log) == 1
        xm.append(log[0, [sim.column["xm_x"], sim.column["xm_y"]]])
        xs.append(log[0, [sim.column["xs_x"], sim.column["xs_y"]]])
        forward = sim.channel.held(sim.cstate, sim.dt, "forward")
        back = sim.channel.held(sim.cstate, sim.dt, "back")
        got_xm.append(forward["x"])
        got_xs.append(back["x"])
        sent.append(forward["sent"])
    for n in range(60):
        if n < k:  # nothing has arrived yet: the start's handshake is held
            assert sent[n] == -1
            assert np.array_equal(got_xm[n], xm[0]) and np.array_equal(got_xs[n], xs[0])
        else:
            assert sent[n] == n - k
            assert np.array_equal(got_xm[n], xm[n - k])
            assert np.array_equal(got_xs[n], xs[n - k])


def test_a_lost_packet_leaves_the_last_one_held():
    sim = _sim({"delay": 2e-3, "loss": 0.5})
    sim.reset(rng=np.random.default_rng(3))
    xm, held, sent = [], [], []
    for _ in range(400):
        log = sim.new_log(1)
        sim.advance(1, log)
        xm.append(log[0, [sim.column["xm_x"], sim.column["xm_y"]]].copy())
        packet = sim.channel.held(sim.cstate, sim.dt, "forward")
        held.append(packet["x"])
        sent.append(packet["sent"])
    changes = 0
    for n in range(3, 400):
        if sent[n] == sent[n - 1]:  # lost: the same packet held
            assert np.array_equal(held[n], held[n - 1])
        else:
            assert sent[n] == n - 2 and np.array_equal(held[n], xm[n - 2])
            changes += 1
    metrics = sim.channel_metrics()
    assert metrics["packets_sent"] == 800
    assert 0.4 < metrics["packets_lost"] / metrics["packets_sent"] < 0.6
    assert 0.4 < changes / 397 < 0.6


def test_gilbert_elliott_losses_come_in_bursts():
    sim = _sim({"burst": {"enter": 0.02, "exit": 0.2, "loss": 1.0}})
    sim.reset(rng=np.random.default_rng(5))
    sent = []
    for _ in range(3000):
        sim.advance(1, sim.new_log(1))
        sent.append(sim.channel.held(sim.cstate, sim.dt, "forward")["sent"])
    lost = np.diff(sent) == 0
    runs, length = [], 0
    for flag in lost:
        if flag:
            length += 1
        elif length:
            runs.append(length)
            length = 0
    # bursts last 1 / exit = 5 packets on average; Bernoulli losses at the same rate
    # (enter / (enter + exit) = 9 %) would average 1.1
    assert len(runs) > 20
    assert 3.0 < np.mean(runs) < 7.5
    assert 0.05 < lost.mean() < 0.14


def test_a_channel_with_jitter_and_loss_replays_under_its_seed():
    def run(seed):
        sim = _sim({"delay": 5e-3, "jitter": 8e-3, "loss": 0.2}, world=WALL)
        sim.reset(rng=np.random.default_rng(seed))
        return sim.run(0.3).log, sim.channel_metrics()

    (a, ma), (b, mb), (c, _) = run(11), run(11), run(12)
    assert np.array_equal(a, b) and ma == mb
    assert not np.array_equal(a, c)


def test_jitter_never_lets_an_older_packet_replace_a_newer_one():
    sim = _sim({"delay": 1e-3, "jitter": 20e-3})
    sim.reset(rng=np.random.default_rng(2))
    sent = []
    for _ in range(300):
        sim.advance(1, sim.new_log(1))
        sent.append(sim.channel.held(sim.cstate, sim.dt, "back")["sent"])
    assert all(b >= a for a, b in zip(sent, sent[1:], strict=False))
    assert len(set(sent)) < 300  # some were overtaken and dropped


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    delay=st.integers(0, 60),
    jitter=st.integers(0, 20),
    loss=st.sampled_from([0.0, 0.1, 0.5]),
    force=st.tuples(st.floats(-8, 8), st.floats(-8, 8)),
    controller=st.sampled_from(["mif", "umif", "umif_per_arm", "spsd"]),
    seed=st.integers(0, 2**16),
)
def test_tdpa_keeps_the_networks_energy_non_negative_at_every_tick(
    delay, jitter, loss, force, controller, seed
):
    channel = {"delay": delay * 1e-3, "jitter": jitter * 1e-3, "loss": loss, "passivity": "tdpa"}
    extra = {"gains": PER_ARM} if controller == "umif_per_arm" else {}
    if controller in ("mif", "umif_per_arm") and seed % 2:  # half with the master's spring
        channel["position_coupling"] = 500.0
    world = {**WALL, "operator": {"type": "constant", "constant": {"force": list(force)}}}
    controller = "umif" if extra else controller
    sim = _sim(channel, controller=controller, world=world, **extra)
    sim.reset(rng=np.random.default_rng(seed))
    # the two-port TDPA keeps passive: the channel's own where the motion goes forward
    # and the force back (MIF), else the network of both controllers and the channel
    own = sim.controller.channel_exchange == "motion-force"
    key = "channel_energy" if own else "network_energy"
    for _ in range(40):  # 40 steps of 5 ticks: the energy after each tick
        for _ in range(5):
            if sim.advance(1, sim.new_log(1)) == 0:
                break
            energy = sim.channel_metrics()[key]
            assert energy >= -1e-9, energy
        if sim.status:
            break


@pytest.mark.parametrize("delay", [0.0, 0.01, 0.05, 0.2])
def test_the_wave_channel_is_passive_for_a_constant_delay(delay):
    sim = _sim({"delay": delay, "passivity": "wave", "wave_filter": 20.0}, world=WALL)
    lowest = np.inf
    for _ in range(300):
        sim.advance(5, sim.new_log(5))
        lowest = min(lowest, sim.channel_metrics()["wave_energy"])
    assert sim.reason == "ok"
    assert lowest >= -1e-9


def test_without_the_tools_the_delayed_contact_oscillates_and_the_tools_hold_it():
    def contact(passivity):
        sim = _sim({"delay": 0.05, "passivity": passivity, "wave_filter": 20.0}, world=WALL)
        run = sim.run(2.0)
        fe = run.pair("FE")[1000:, 1]
        return run.reason, fe.std(), sim.channel_metrics()

    reason, spread, metrics = contact("none")
    assert metrics["network_energy"] < -0.5  # the delayed channel generated energy
    assert spread > 3.0  # [N] the contact force swings (5 N pressed)
    reason, spread, metrics = contact("wave")
    assert reason == "ok" and spread < 0.5 and metrics["wave_energy"] >= 0.0
    reason, spread, metrics = contact("tdpa")
    assert reason == "ok" and metrics["channel_energy"] >= 0.0 and metrics["dissipated"] > 0


@pytest.mark.parametrize(
    ("channel", "words"),
    [
        ({"delay": -0.1}, "channel.delay"),
        ({"delay": 3.0}, "channel.delay"),
        ({"delay": "fast"}, "channel.delay"),
        ({"loss": 1.0}, "channel.loss"),
        ({"jitter": float("nan")}, "channel.jitter"),
        ({"passivity": "magic"}, "channel.passivity"),
        ({"rate": 0}, "channel.rate"),
        ({"rate": 5000.0}, "channel.rate"),
        ({"wave_impedance": 0}, "channel.wave_impedance"),
        ({"burst": {"exit": 0}}, "channel.burst.exit"),
        ({"burst": {"often": 1}}, "channel.burst.often"),
        ({"latency": 0.1}, "channel.latency"),
        ({"passivity": "tdpa", "position_coupling": -1.0}, "channel.position_coupling"),
        ({"delay": 0.1, "position_coupling": 500.0}, "channel.position_coupling"),  # no tdpa
    ],
)
def test_a_bad_channel_is_refused_with_its_key(channel, words):
    with pytest.raises(ConfigError, match=words.replace(".", r"\.")):
        _sim(channel)


@pytest.mark.parametrize("controller", ["umif", "spsd"])
def test_waves_need_the_motion_forward_and_the_force_back(controller):
    with pytest.raises(ConfigError, match="tdpa"):
        _sim({"delay": 0.01, "passivity": "wave"}, controller=controller)


def test_waves_are_refused_where_the_slaves_force_is_an_estimate():
    with pytest.raises(ConfigError, match="per arm.*tdpa"):
        _sim({"delay": 0.01, "passivity": "wave"}, controller="umif", gains=PER_ARM)


@pytest.mark.parametrize(
    ("gains", "words"),
    [
        ({"observer": "magic"}, "gains.umif.observer = 'magic'"),
        ({"observer": "per_arm", "target_input": "coupled"}, "target_input must be"),
    ],
)
def test_a_bad_umif_observer_is_refused_with_its_key(gains, words):
    with pytest.raises(ValueError, match=words):
        _sim(controller="umif", gains={"umif": gains})


UMIF_WALL = {**WALL, "target_system": {"damping": 2.0, "start": "aligned"}}


def test_umif_per_arm_estimates_both_forces_and_renders_the_push():
    """docs/model.md 5b: on one computer each arm's observer converges to its own
    force (F_H = 5 N at the master, the wall's F_E at the slave), and the master's
    target, driven by their sum, settles with the slave pressing the push."""
    sim = _sim(controller="umif", world=UMIF_WALL, gains=PER_ARM)
    run = sim.run(4.0)
    assert run.reason == "ok"
    last = slice(2000, None)  # the last 2 s; the RISE estimates wander by some 0.3 N
    pairs = [sim.controller.observed_forces(row, run.column) for row in run.log[last]]
    hand, env = (np.mean([p[i] for p in pairs], axis=0) for i in range(2))
    fe = run.pair("FE")[last].mean(axis=0)
    assert np.allclose(hand, [0.0, 5.0], atol=0.2)
    assert np.allclose(env, fe, atol=0.2)
    assert abs(fe[1] + 5.0) < 0.02


def test_umifs_coupled_observers_over_a_channel_disagree_and_per_arm_ones_hold_the_press():
    """docs/delay.md: over a channel each site's coupled observer (61) estimates the
    slave's force for itself; the master site's settles at the push, the slave site's
    wherever its own integral went, and the slave presses that: a neutral direction.
    Per arm, the slave site's estimate is the one the master receives, and with TDPA
    and the master's spring the press holds at 100 ms."""
    from teleop_gym.controllers.layout import S_FHAT, STATE_SIZE

    channel = {"delay": 0.01, "passivity": "tdpa"}
    coupled = {"umif": {"target_input": "estimated_forces"}}  # force reflection (5a)
    sim = _sim(channel, controller="umif", world=UMIF_WALL, gains=coupled)
    run = sim.run(6.0)
    master_site = sim.cstate[S_FHAT + 3]  # each site's estimate of -F_E (y)
    slave_site = sim.cstate[STATE_SIZE + S_FHAT + 3]
    assert abs(master_site - 5.0) < 1.5 and slave_site > 15.0
    assert -run.pair("FE")[-1000:, 1].mean() > 10.0  # twice the push, and more
    channel = {"delay": 0.1, "passivity": "tdpa", "position_coupling": 500.0}
    sim = _sim(channel, controller="umif", world=UMIF_WALL, gains=PER_ARM)
    run = sim.run(6.0)
    fe = -run.pair("FE")[3000:, 1]
    assert run.reason == "ok" and fe.std() < 0.5 and 3.5 < fe.mean() < 5.2
    assert sim.channel_metrics()["channel_energy"] >= 0.0


@pytest.mark.parametrize("rate", [500.0, 100.0])
def test_umif_per_arm_holds_the_press_at_low_packet_rates(rate):
    """docs/model.md 10: with an estimated F_E the slave damper's yield velocity goes
    through a low-pass (an unfiltered yield, which the estimate answers within a tick,
    ran away in 0.1-1.2 s at 500, 250 and 100 packets a second); the press then holds,
    in contact, with the channel's two-port passive."""
    channel = {"delay": 0.1, "passivity": "tdpa", "position_coupling": 500.0, "rate": rate}
    sim = _sim(channel, controller="umif", world=UMIF_WALL, gains=PER_ARM)
    run = sim.run(6.0)
    fe = -run.pair("FE")[3000:, 1]
    assert run.reason == "ok" and fe.std() < 0.5 and 3.0 < fe.mean() < 6.0
    assert sim.channel_metrics()["channel_energy"] >= 0.0


@pytest.mark.parametrize("controller", ["umif", "spsd"])
def test_the_masters_position_spring_needs_the_motion_forward(controller):
    channel = {"delay": 0.01, "passivity": "tdpa", "position_coupling": 500.0}
    with pytest.raises(ConfigError, match="position_coupling"):
        _sim(channel, controller=controller)


def test_tdpas_limit_cycle_is_fed_by_the_drift_and_the_masters_spring_settles_it():
    """docs/delay.md: with TDPA alone MIF's master climbs into the wall (the slave's
    damper yields and stays moved) and the constant push's work along the climb is
    what the dampers dissipate; a spring to the slave as received, inside the master
    port's observer, bounds the climb, and the press settles with the channel's
    two-port still passive."""

    def press(coupling):
        channel = {"delay": 0.1, "passivity": "tdpa", "position_coupling": coupling}
        sim = _sim(channel, world=WALL)
        run = sim.run(6.0)
        fe = run.pair("FE")[3000:, 1]
        climb = run.pair("xm")[-1, 1] - run.pair("xm")[0, 1]
        return run.reason, fe.std(), climb, sim.channel_metrics()

    reason, spread, climb, metrics = press(0.0)
    assert spread > 2.0 and climb > 0.3  # [N], [m] it rings and the master climbs
    work = 5.0 * climb  # the push's work along the climb [J]
    assert 0.5 * work < metrics["dissipated"] < 1.5 * work
    reason, spread, climb, metrics = press(500.0)
    assert reason == "ok" and spread < 0.5 and abs(climb) < 0.05
    assert metrics["channel_energy"] >= 0.0


def test_the_channels_own_energy_is_zero_without_delay_and_negative_with_it():
    def energy(delay):
        sim = _sim({"delay": delay, "two_sites": True}, world=WALL)
        sim.run(2.0)
        return sim.channel_metrics()["channel_energy"]

    assert energy(0.0) == 0.0  # at zero delay what goes in at one port comes out at the other
    assert energy(0.05) < -0.1  # the delayed exchange generated energy


def test_a_lower_packet_rate_holds_each_packet_for_its_period():
    sim = _sim({"rate": 250.0})  # one packet every 4 ticks
    sent = []
    for _ in range(20):
        sim.advance(1, sim.new_log(1))
        sent.append(sim.channel.held(sim.cstate, sim.dt, "forward")["sent"])
    assert sent == [4 * (n // 4) for n in range(20)]
    assert sim.channel_metrics()["packets_sent"] == 10


def test_channel_from_config_defaults_are_perfect():
    channel = Channel.from_config({})
    assert channel.perfect and not channel.active
    assert Channel.from_config({"two_sites": True}).active


@pytest.mark.parametrize(
    ("env_id", "controller"),
    [
        ("TeleopGym/ContourFollowing-v2", "mif"),
        ("TeleopGym/ContourFollowing-v2", "umif"),
        ("TeleopGym/ContourFollowing-v2", "spsd"),
        ("TeleopGym/AssistedIntent-v1", "mif"),
        ("TeleopGym/ContourFollowingGroove-v2", "mif"),
    ],
)
def test_a_seeded_episode_over_two_sites_and_a_perfect_channel_is_todays(env_id, controller):
    import gymnasium as gym

    import teleop_gym  # noqa: F401

    def episode(config):
        env = gym.make(env_id, config={"controller": controller, **config})
        obs, _ = env.reset(seed=7)
        actions = np.random.default_rng(1).uniform(-1, 1, (25, *env.action_space.shape))
        seen = [obs]
        for a in actions:
            obs, reward, terminated, truncated, info = env.step(a.astype(np.float32))
            seen.append(np.append(obs, reward))
            if terminated or truncated:
                break
        return np.concatenate(seen), env.unwrapped.sim

    today, sim = episode({})
    two, two_sim = episode({"channel": {"two_sites": True}})
    assert sim.channel is None and two_sim.channel is not None
    assert np.array_equal(today, two)


def _delay_env(env_id="TeleopGym/ContourFollowingDelay-v0", **config):
    import gymnasium as gym

    import teleop_gym  # noqa: F401

    return gym.make(env_id, config=config).unwrapped


def test_the_delay_ids_draw_their_delay_per_episode_and_replay_it_under_the_seed():
    env = _delay_env(delay_range=[0.02, 0.15])
    delays = [env.reset(seed=s)[1]["delay"] for s in range(12)]
    assert all(0.02 <= d <= 0.15 for d in delays) and len(set(delays)) == 12
    assert env.reset(seed=3)[1]["delay"] == delays[3]
    channel = env.sim.params[-CHANNEL_PARAMETERS:]  # the channel's parameters, then
    assert channel[CP_DELAY] == round(delays[3] / 1e-3)  # its delay in ticks
    with pytest.raises(ConfigError, match="delay_range"):
        _delay_env(delay_range=[0.2, 0.1])


@pytest.mark.parametrize(
    ("delayed", "today"),
    [
        ("TeleopGym/ContourFollowingDelay-v0", "TeleopGym/ContourFollowing-v2"),
        ("TeleopGym/AssistedIntentDelay-v0", "TeleopGym/AssistedIntent-v1"),
    ],
)
def test_without_a_delay_the_master_sites_view_is_the_ids_own(delayed, today):
    a = _delay_env(delayed, delay_range=[0.0, 0.0])
    b = _delay_env(today)
    actions = np.random.default_rng(4).uniform(-1, 1, (20, *a.action_space.shape))
    oa, ob = a.reset(seed=5)[0], b.reset(seed=5)[0]
    assert np.array_equal(oa[:-1], ob) and oa[-1] == 0.0
    for action in actions.astype(np.float32):
        oa, ra, *_ = a.step(action)
        ob, rb, *_ = b.step(action)
        assert np.array_equal(oa[:-1], ob) and ra == rb


def test_the_agent_at_the_master_site_sees_the_slave_as_it_was_a_delay_ago():
    env = _delay_env(delay_range=[0.1, 0.1])  # 100 ticks: five steps
    env.reset(seed=2)
    rows = []
    action = np.array([0.4, 0.2], np.float32)
    for _ in range(12):
        observation, *_ = env.step(action)
        rows.append(env.step_rows.copy())
    log = np.concatenate(rows)
    xs = log[:, [env.sim.column["xs_x"], env.sim.column["xs_y"]]]
    then = xs[len(log) - 1 - 100]  # the slave 100 ticks before the last one
    phase = np.arctan2(then[1] - env.task.contour.center[1], then[0] - env.task.contour.center[0])
    assert observation[3] == pytest.approx(np.cos(phase), abs=1e-6)
    assert observation[4] == pytest.approx(np.sin(phase), abs=1e-6)
    now = xs[-1]
    assert np.linalg.norm(now - then) > 0.01  # the slave has moved since
    assert observation[-1] == 1.0


def test_a_bench_row_over_a_channel_carries_its_delay_packets_and_energies():
    from teleop_gym.benchmark.runner import run_episode
    from teleop_gym.benchmark.suites import AXES, Episode

    episode = Episode(
        suite="test",
        group="delay",
        kind="episodes",
        env_id="TeleopGym/ContourFollowingDelay-v0",
        labels={a: "-" for a in AXES},
        seed=1,
        config={"episode_length": 0.5},
        policy="zero",
    )
    row = run_episode(episode)
    assert 0.0 <= row["channel_delay"] <= 0.2
    assert row["channel_packets_sent"] == 1000 and row["channel_packets_lost"] == 0
    assert {"channel_network_energy", "channel_energy", "channel_dissipated"} <= set(row)


@pytest.mark.parametrize(
    ("sweep", "words"),
    [
        ({"controllers": ["mif", "umif_split"]}, "sweep.controllers has \\['umif_split'\\]"),
        ({"variants": {"v": {"controller": "pid"}}}, "sweep.variants.v"),
        ({"variants": {"v": {"controller": "umif", "gain": {}}}}, r"unknown key\(s\) \[.gain.\]"),
        ({"passivity": ["none", "magic"]}, "sweep.passivity has \\['magic'\\]"),
        ({"rates": {"rates": [100.0, 0.0]}}, r"sweep.rates.rates has \[0.0\]"),
        ({"rates": {"controllers": ["pid"]}}, r"sweep.rates.controllers has \['pid'\]"),
        ({"rates": {"every": 2}}, r"unknown key\(s\) \[.every.\]"),
    ],
)
def test_a_bad_delay_sweep_is_refused_with_its_key(sweep, words):
    from teleop_gym.papers.delay import check_spec

    with pytest.raises(ConfigError, match=words):
        check_spec({"simulation": {}, "sweep": sweep})
