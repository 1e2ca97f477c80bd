"""docs/model.md 3b, 3c: the target systems and their sub-stepping."""

import numpy as np
import pytest

from teleop_gym.build import build
from teleop_gym.target import advance_target
from teleop_gym.velocity_field import VelocityField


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
