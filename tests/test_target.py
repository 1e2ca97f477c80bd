"""docs/model.md 3b, 3c: the target systems and their sub-stepping."""

import numpy as np
import pytest

from teleop_gym.model.target import advance_target
from teleop_gym.model.velocity_field import VelocityField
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
