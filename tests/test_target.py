"""docs/model.md 3b, 3c: the target systems and their sub-stepping."""

import numpy as np
import pytest

import teleop_gym
from teleop_gym.controllers.layout import (
    P_DAMPING,
    P_FIELD,
    P_GAMMA,
    P_MASS,
    P_STIFFNESS,
    P_TARGET_FORCE,
    S_TARGET,
)
from teleop_gym.model.target import advance_target
from teleop_gym.model.velocity_field import FIELD_SIZE, VelocityField
from teleop_gym.simulation.build import build


@pytest.mark.kernels
def test_free_target_follows_the_papers_circle():
    """Fig. 1: gamma = 0, F = F_H = (-sin t, -cos t), M_T = 1 gives xi_d = (sin t, cos t)."""
    field = VelocityField().vector
    state = np.array([0.0, 1.0, 1.0, 0.0, 0.0, 1.0])
    dt = 1e-3
    for k in range(3000):
        t = k * dt
        force = np.array([-np.sin(t), -np.cos(t)])  # held over the tick
        advance_target(state, 2, force, 0.0, 1.0, 0.0, 0.0, field, dt, 1e-4)
    t = 3.0
    assert np.allclose(state[0:2], [np.sin(t), np.cos(t)], atol=2e-3)


@pytest.mark.kernels
def test_stiff_field_is_integrated_stably_and_converges():
    field = VelocityField().vector
    results = []
    for substep in (1e-4, 5e-5):
        state = np.array([1.3, 0.2, 0.0, 0.0, 1.3, 0.2])
        for _ in range(2000):
            advance_target(state, 2, np.zeros(2), 1.0, 1.0, 0.0, 0.0, field, 1e-3, substep)
        results.append(state[0:2].copy())
    assert abs(np.linalg.norm(results[0]) - 1.0) < 1e-3  # pulled onto the circle
    assert np.linalg.norm(results[0] - results[1]) < 1e-8


@pytest.mark.parametrize("controller", ["mif", "umif"])
def test_halving_the_target_substep_changes_xi_d_by_less_than_1e_4_up_to_5_s(controller):
    runs = []
    for substep in (1e-4, 5e-5):
        config = {
            "controller": controller,
            "episode_length": 5.0,
            "target_system": {"max_substep": substep},
        }
        if controller == "umif":
            config["gains"] = {"umif": {"paper_force_scaling": True}}
        runs.append(build(config, warn=False).run(5.0))
    assert runs[0].reason == runs[1].reason == "ok"
    difference = np.abs(runs[0].pair("xid") - runs[1].pair("xid")).max()
    assert difference < 1e-4
    assert difference > 0  # the two runs really used different sub-steps


def _rk4_sub_steps(state, n, accel, mass, damping, stiffness, dt, max_substep):
    """The linear target's tick as RK4 sub-steps written out (gamma = 0)."""
    steps = max(1, int(np.ceil(dt / max_substep - 1e-9)))
    h = dt / steps

    def derivative(s):
        eta, lam = s[n : 2 * n], s[2 * n :]
        return np.concatenate([eta, accel - (damping * eta + stiffness * lam) / mass, eta])

    s = state.copy()
    for _ in range(steps):
        k1 = derivative(s)
        k2 = derivative(s + 0.5 * h * k1)
        k3 = derivative(s + 0.5 * h * k2)
        k4 = derivative(s + h * k3)
        s = s + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return s


@pytest.mark.kernels
@pytest.mark.parametrize("n", [2, 4])
def test_the_linear_targets_tick_map_is_its_rk4_sub_steps(n):
    """Without the field the tick is one linear map (teleop_gym.model.target): the same RK4,
    its rounding only differs, to a few ulps of the state."""
    field = VelocityField().vector
    rng = np.random.default_rng(n)
    for _ in range(100):
        state = rng.normal(size=3 * n)
        accel = 10.0 * rng.normal(size=n)
        mass, damping, stiffness = rng.uniform(0.5, 3.0), rng.uniform(0, 20), rng.uniform(0, 50)
        dt, substep = 1e-3, rng.choice([1e-3, 2.5e-4, 1e-4, 3e-5])
        mapped = state.copy()
        advance_target(mapped, n, accel, 0.0, mass, damping, stiffness, field, dt, substep)
        expected = _rk4_sub_steps(state, n, accel, mass, damping, stiffness, dt, substep)
        assert np.abs(mapped - expected).max() <= 1e-14 * max(1.0, np.abs(expected).max())


@pytest.mark.kernels
def test_the_kept_tick_map_is_made_again_when_the_target_changes():
    """A controller keeps the map in its parameters across ticks; a changed damping (or
    mass, stiffness, tick, sub-step) makes it again, so no tick uses a stale map."""
    from teleop_gym.controllers.layout import P_PROPAGATOR
    from teleop_gym.model.target import PROPAGATOR_SIZE, TARGET_WORK_SIZE, advance_target_into

    field = VelocityField().vector
    cache = np.zeros(PROPAGATOR_SIZE)
    work = np.empty(TARGET_WORK_SIZE)
    state = np.array([0.1, 0.2, 1.0, -0.5, 0.1, 0.2])
    expected = state.copy()
    for damping in (2.0, 2.0, 10.0, 10.0, 0.5):
        accel = np.array([0.3, -0.1])
        advance_target_into(state, 2, accel, 0.0, 1.0, damping, 4.0, field, 1e-3, 1e-4, work, cache)
        expected = _rk4_sub_steps(expected, 2, accel, 1.0, damping, 4.0, 1e-3, 1e-4)
        assert np.abs(state - expected).max() < 1e-14
    assert P_PROPAGATOR + PROPAGATOR_SIZE <= len(build({}, warn=False).params)


# -- the field's ids: the target's sub-steps against the converged integration -----------
def _record_inputs(env_id: str, seconds: float, seed: int):
    """An episode of ``env_id`` (MIF, actions uniform in [-0.5, 0.5] from ``seed``):
    each step's controller parameters (the field's gains, the assistant's force) and
    target state before its ticks, and its ticks' log rows."""
    import warnings

    import gymnasium as gym

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        env = gym.make(env_id, config={"controller": "mif", "episode_length": seconds})
    sim = env.unwrapped.sim
    steps, advance = [], sim.advance_into

    def recorded(count, log):
        before = sim.params.copy(), sim.cstate[S_TARGET : S_TARGET + 6].copy()
        done = advance(count, log)
        steps.append((*before, log[:done].copy()))
        return done

    sim.advance_into = recorded
    rng = np.random.default_rng(seed)
    env.reset(seed=seed)
    env.unwrapped.compiled_step = False  # the step in Python calls advance_into (same bits)
    terminated = truncated = False
    while not (terminated or truncated):
        action = rng.uniform(-0.5, 0.5, env.action_space.shape).astype(np.float32)
        _, _, terminated, truncated, info = env.step(action)
    assert info["termination_reason"] == "time_limit"
    return sim, steps


def _replay(sim, steps, max_substep: float) -> np.ndarray:
    """MIF's target driven open loop by the recorded inputs, (21): its input
    (F_H + F_E + the assistant's force) / M_T held over each tick; xi_d before each."""
    c = sim.column
    hand, environment = [c["FH_x"], c["FH_y"]], [c["FE_x"], c["FE_y"]]
    state = steps[0][1].copy()
    out = []
    for params, _, log in steps:
        mass, damping, stiffness = params[P_MASS], params[P_DAMPING], params[P_STIFFNESS]
        gamma, field = params[P_GAMMA], params[P_FIELD : P_FIELD + FIELD_SIZE].copy()
        force = params[P_TARGET_FORCE : P_TARGET_FORCE + 2]
        for row in log:
            out.append(state[0:2].copy())
            accel = (row[hand] + row[environment] + force) / mass
            advance_target(
                state, 2, accel, gamma, mass, damping, stiffness, field, sim.dt, max_substep
            )
    return np.array(out)


FIELD_IDS = [  # the current ids whose velocity field is on: their sub-steps are set
    env_id
    for env_id, (_, preset) in teleop_gym.ENVIRONMENTS.items()
    if "max_substep" in preset.get("target_system", {})
]


def test_every_current_id_with_the_field_on_has_its_sub_steps_set():
    import warnings

    import gymnasium as gym

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        on = [
            i for i in teleop_gym.ENV_IDS if gym.make(i).unwrapped.config["velocity_field"]["gamma"]
        ]
    # every one (AssistedGoal-v2, retired, keeps its 0.1 ms: docs/envs/AssistedGoal.md)
    assert set(on) == set(FIELD_IDS) and "TeleopGym/AssistedGoal-v3" in on


@pytest.mark.parametrize("env_id", FIELD_IDS)
def test_a_field_ids_target_is_within_1e_6_m_of_the_converged_integration_over_30_s(env_id):
    """The budget of the field's ids' sub-steps (docs/model.md 3a): 30 s of the id's
    recorded inputs through its own sub-steps and through the converged 0.0125 ms ones."""
    sim, steps = _record_inputs(env_id, 30.0, seed=3)
    substep = sim.controller.target.max_substep
    assert substep == 5e-4
    assert any(params[P_GAMMA] != 0.0 for params, _, _ in steps)  # the field acted
    own = _replay(sim, steps, substep)
    logged = np.concatenate([log for _, _, log in steps])
    c = sim.column
    assert len(logged) == 30_000
    # the replay is the run's own integration: its target, bit for bit
    assert np.array_equal(own, logged[:, [c["xid_x"], c["xid_y"]]])
    converged = _replay(sim, steps, 1.25e-5)
    error = np.abs(own - converged).max()
    assert 1e-12 < error < 1e-6


def test_the_fields_pull_is_its_jacobians_fastest_decay_on_the_contour():
    from teleop_gym.simulation.build import field_rate

    # the circle: k_o |grad f|^2 / eps, |grad f| = 2 r on it (docs/model.md 3a)
    assert field_rate(VelocityField()) == pytest.approx(3.0 * 4.0 / 0.005, rel=1e-3)
    sim = build({"contour": {"radius": 0.5}}, warn=False)
    assert field_rate(sim.controller.field_assist.field) == pytest.approx(600.0, rel=1e-3)


def test_a_sub_step_that_rk4_cannot_run_through_the_field_is_refused_with_the_largest_that_runs():
    from teleop_gym.core.config import ConfigError

    stiff = {"contour": {"shape": "superellipse", "a": 1.0, "b": 0.6, "exponent": 4.0}}
    # 9600 1/s on its flat sides (|grad f| = 4 a there): 0.5 ms runs 4.8, past RK4's 2.785
    with pytest.raises(ConfigError, match=r"target_system\.max_substep = 0\.0005") as caught:
        build({**stiff, "target_system": {"max_substep": 5e-4}}, warn=False)
    assert "at most 0.00029 s" in str(caught.value)
    build({**stiff, "target_system": {"max_substep": 2.9e-4}}, warn=False)  # runs
    # with the field off the same sub-step runs: nothing integrates the pull
    build({**stiff, "target_system": {"max_substep": 5e-4}, "velocity_field": {"gamma": 0.0}})
