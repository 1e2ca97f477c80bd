"""docs/model.md 2: the coupled plant and the S transform."""

import numpy as np
import pytest

from teleop_gym.model.arms import forward_kinematics, jacobian, jacobian_dot, paper_arm, zas_arm
from teleop_gym.model.plant import (
    HAND_SIZE,
    coordinated_forces,
    coupled_model,
    plant_derivative,
    plant_step,
    split_coordinated_forces,
)
from teleop_gym.operators import PaperOperator
from teleop_gym.papers.tracking import _arm_derivative

# the kernels' own tests: the README's second pass runs them as plain Python
pytestmark = pytest.mark.kernels

PAPER_HAND = PaperOperator().hand_vector()  # (-sin t, -cos t) of (185), HAND_SIZE long
FREE = np.zeros(4)


def test_coupled_plant_equals_the_two_arms_simulated_separately():
    m, s = paper_arm().vector, zas_arm().vector
    y = np.array([1.0, 1.5, 0.2, -0.1, 0.7, 1.4, -0.3, 0.4])
    tau_m, tau_s = np.array([0.5, -0.2]), np.array([3.0, 1.0])
    zero_force = np.zeros(HAND_SIZE)
    zm, zs = y[:4].copy(), y[4:].copy()
    h = 1e-3
    for k in range(1000):
        y = plant_step(y, k * h, h, 1, m, s, tau_m, tau_s, zero_force, FREE, 0.0)
        for z, arm, tau in ((zm, m, tau_m), (zs, s, tau_s)):
            k1 = _arm_derivative(arm, z, tau)
            k2 = _arm_derivative(arm, z + 0.5 * h * k1, tau)
            k3 = _arm_derivative(arm, z + 0.5 * h * k2, tau)
            k4 = _arm_derivative(arm, z + h * k3, tau)
            z += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    assert np.allclose(y[:4], zm, atol=1e-12, rtol=0)
    assert np.allclose(y[4:], zs, atol=1e-12, rtol=0)
    assert np.linalg.norm(y[:4] - np.array([1.0, 1.5, 0.2, -0.1])) > 0.1  # it moved


def test_s_transformed_dynamics_hold_at_random_states(rng):
    arm = paper_arm().vector
    spring = np.array([0.3, 0.18, 0.0, 0.0])
    for _ in range(20):
        y = np.concatenate(
            [
                rng.uniform(0.2, 1.2, 2),
                rng.normal(0, 1, 2),
                rng.uniform(0.2, 1.2, 2),
                rng.normal(0, 1, 2),
            ]
        )
        t = rng.uniform(0, 10)
        t1, t2 = rng.normal(0, 3, 2), rng.normal(0, 3, 2)
        tau_m = jacobian(arm, y[0:2]).T @ t1
        tau_s = jacobian(arm, y[4:6]).T @ t2
        d = plant_derivative(y, t, arm, arm, tau_m, tau_s, PAPER_HAND, spring, 0.0)
        xmdd = jacobian(arm, y[0:2]) @ d[2:4] + jacobian_dot(arm, y[0:2], y[2:4]) @ y[2:4]
        xsdd = jacobian(arm, y[4:6]) @ d[6:8] + jacobian_dot(arm, y[4:6], y[6:8]) @ y[6:8]
        mbar, _, nbar = coupled_model(arm, arm, y[0:2], y[2:4], y[4:6], y[6:8])
        xs = forward_kinematics(arm, y[4:6])
        xs_dot = jacobian(arm, y[4:6]) @ y[6:8]
        fh = np.array([-np.sin(t), -np.cos(t)])
        fe = -0.3 * xs - 0.18 * xs_dot
        lhs = mbar @ np.concatenate([xmdd, xmdd - xsdd]) + nbar
        rhs = coordinated_forces(t1, t2) + coordinated_forces(fh, fe)
        assert np.allclose(lhs, rhs, atol=1e-9)
        back = split_coordinated_forces(coordinated_forces(t1, t2))
        assert np.allclose(back[0], t1) and np.allclose(back[1], t2)


def test_paper_force_scaling_gives_the_arms_m1_fh_fe_and_m2_fh_2fe():
    from teleop_gym.model.arms import task_inertia
    from teleop_gym.model.plant import received_forces

    arm = paper_arm().vector
    y = np.array([1.0, 1.5, 0.2, -0.1, 0.7, 1.4, -0.3, 0.4])
    spring = np.array([0.3, 0.18, 0.0, 0.0])
    fh, fe, fm, fs = received_forces(y, 0.7, arm, arm, PAPER_HAND, spring, 1.0)
    assert np.allclose(fm, task_inertia(arm, y[0:2]) @ (fh + fe))
    assert np.allclose(fs, task_inertia(arm, y[4:6]) @ (fh + 2 * fe))
    mbar, _, _ = coupled_model(arm, arm, y[0:2], y[2:4], y[4:6], y[6:8])
    assert np.allclose(coordinated_forces(fm, fs), mbar @ coordinated_forces(fh, fe))  # (190)


def test_the_hands_stiffness_matrix_is_its_isotropic_part_plus_its_ellipse():
    """F_H = K (aim - xm) + b_h (aim' - xm') with K = k_h I + [[a0, a1], [a1, -a0]]
    (the hand vector's k_a): the plant's force equals the matrix law at the master's
    state, and the same hand with k_a = 0 is the scalar law, bit for bit."""
    from teleop_gym.model.plant import (
        H_AIM,
        H_AIM_VELOCITY,
        H_ANISOTROPY,
        H_DAMPING,
        H_STIFFNESS,
        received_forces,
    )
    from teleop_gym.operators.drive import held_force

    arm = paper_arm().vector
    y = np.array([1.0, 1.5, 0.2, -0.1, 0.7, 1.4, -0.3, 0.4])
    hand = np.zeros(HAND_SIZE)
    hand[H_STIFFNESS], hand[H_DAMPING] = 300.0, 20.0
    hand[H_AIM : H_AIM + 2] = forward_kinematics(arm, y[0:2]) + [0.01, -0.02]
    hand[H_AIM_VELOCITY : H_AIM_VELOCITY + 2] = [0.1, 0.05]
    isotropic = received_forces(y, 0.0, arm, arm, hand, FREE, 0.0)[0].copy()
    hand[H_ANISOTROPY : H_ANISOTROPY + 2] = [150.0, -80.0]
    fh = received_forces(y, 0.0, arm, arm, hand, FREE, 0.0)[0]
    xm = forward_kinematics(arm, y[0:2])
    xm_dot = jacobian(arm, y[0:2]) @ y[2:4]
    k = np.array([[300.0 + 150.0, -80.0], [-80.0, 300.0 - 150.0]])
    expected = k @ (hand[H_AIM : H_AIM + 2] - xm) + 20.0 * (
        hand[H_AIM_VELOCITY : H_AIM_VELOCITY + 2] - xm_dot
    )
    assert np.allclose(fh, expected, rtol=1e-12, atol=1e-12)
    assert not np.allclose(fh, isotropic)  # the ellipse changes the force
    assert np.allclose(held_force(hand, 0.0, xm, xm_dot), fh, rtol=1e-12, atol=1e-12)
    hand[H_ANISOTROPY : H_ANISOTROPY + 2] = 0.0
    assert np.array_equal(received_forces(y, 0.0, arm, arm, hand, FREE, 0.0)[0], isotropic)
