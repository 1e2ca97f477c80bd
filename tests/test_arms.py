"""docs/model.md 1: arm dynamics, kinematics and the task-space model."""

import numpy as np
import pytest

from teleop_gym.model.arms import (
    bias_torque,
    coriolis,
    forward_kinematics,
    inertia,
    inertia_dot,
    inverse_kinematics,
    jacobian,
    jacobian_dot,
    joint_acceleration,
    make_arm,
    paper_arm,
    task_space_model,
    zas_arm,
)

# the kernels' own tests: the README's second pass runs them as plain Python
pytestmark = pytest.mark.kernels

ARMS = [paper_arm(), zas_arm()]


def random_state(rng):
    q = rng.uniform(-np.pi, np.pi, 2)
    q[1] = rng.choice([-1, 1]) * rng.uniform(0.3, 2.8)  # away from the singularity
    return q, rng.normal(0, 2, 2)


@pytest.mark.parametrize("arm", ARMS, ids=lambda a: a.name)
def test_d_dot_minus_2c_is_skew_symmetric(arm, rng):
    largest = 0.0
    for _ in range(50):
        q, qd = random_state(rng)
        n = inertia_dot(arm.vector, q, qd) - 2 * coriolis(arm.vector, q, qd)
        assert np.allclose(n + n.T, 0, atol=1e-12)
        largest = max(largest, np.abs(n).max())
    assert largest > 0.01  # the matrices tested are not trivially zero


@pytest.mark.parametrize("arm", ARMS, ids=lambda a: a.name)
def test_jacobian_and_its_derivative_match_finite_differences(arm, rng):
    v = arm.vector
    h = 1e-6
    for _ in range(20):
        q, qd = random_state(rng)
        numeric = np.stack(
            [
                (forward_kinematics(v, q + h * e) - forward_kinematics(v, q - h * e)) / (2 * h)
                for e in np.eye(2)
            ],
            axis=1,
        )
        assert np.allclose(jacobian(v, q), numeric, atol=1e-8)
        numeric_dot = (jacobian(v, q + h * qd) - jacobian(v, q - h * qd)) / (2 * h)
        assert np.allclose(jacobian_dot(v, q, qd), numeric_dot, atol=1e-7)


def _rk4(arm, z, dt):
    tau = np.zeros(2)

    def f(z):
        return np.concatenate([z[2:], joint_acceleration(arm, z[:2], z[2:], tau, np.zeros(2))])

    k1 = f(z)
    k2 = f(z + 0.5 * dt * k1)
    k3 = f(z + 0.5 * dt * k2)
    k4 = f(z + dt * k3)
    return z + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def test_task_inertia_derivative_matches_numerical_derivative_along_a_trajectory():
    arm = paper_arm().vector
    z = np.array([0.4, 1.2, 0.8, -0.6])
    dt = 1e-4
    states = [z]
    for _ in range(2000):
        states.append(_rk4(arm, states[-1], dt))
    worst = 0.0
    for k in range(100, 1900, 100):
        q, qd = states[k][:2], states[k][2:]
        _, _, mx_dot = task_space_model(arm, q, qd)
        numeric = (
            task_space_model(arm, states[k + 1][:2], states[k + 1][2:])[0]
            - task_space_model(arm, states[k - 1][:2], states[k - 1][2:])[0]
        ) / (2 * dt)
        worst = max(worst, np.abs(mx_dot - numeric).max() / (np.abs(numeric).max() + 1e-3))
    assert worst < 1e-5


def test_task_space_model_reproduces_joint_space_dynamics(rng):
    arm = paper_arm().vector
    for _ in range(20):
        q, qd = random_state(rng)
        force = rng.normal(0, 5, 2)
        qdd = joint_acceleration(arm, q, qd, jacobian(arm, q).T @ force, np.zeros(2))
        xdd = jacobian(arm, q) @ qdd + jacobian_dot(arm, q, qd) @ qd
        mx, nx, _ = task_space_model(arm, q, qd)
        assert np.allclose(mx @ xdd + nx, force, atol=1e-9)


def test_unforced_frictionless_arm_conserves_energy():
    arm = paper_arm().vector
    z = np.array([0.3, 1.0, 1.5, -2.0])

    def energy(z):
        return 0.5 * z[2:] @ inertia(arm, z[:2]) @ z[2:]

    e0 = energy(z)
    for _ in range(10000):  # 10 s at 1 ms
        z = _rk4(arm, z, 1e-3)
    assert abs(energy(z) - e0) / e0 < 1e-6


def test_friction_and_gravity_enter_the_bias_torque():
    arm = zas_arm().vector
    q, qd = np.array([0.3, 0.2]), np.array([1.0, -1.0])
    expected_gravity = np.array([38.465 * np.sin(0.3) + 1.825 * np.sin(0.5), 1.825 * np.sin(0.5)])
    bias = bias_torque(arm, q, qd)
    coriolis_part = coriolis(arm, q, qd) @ qd
    assert np.allclose(bias - coriolis_part, expected_gravity + np.array([2.288, -0.175]))


def test_inverse_kinematics_round_trip_on_both_branches(rng):
    arm = paper_arm().vector
    for _ in range(20):
        q, _ = random_state(rng)
        elbow = np.sign(np.sin(q[1]))
        back, ok = inverse_kinematics(arm, forward_kinematics(arm, q), elbow)
        assert ok
        assert np.allclose(forward_kinematics(arm, back), forward_kinematics(arm, q), atol=1e-12)
        assert np.sign(np.sin(back[1])) == elbow
    _, ok = inverse_kinematics(arm, np.array([2.5, 0.0]), 1.0)
    assert not ok


def test_unknown_arm_lists_the_known_ones():
    with pytest.raises(ValueError, match="paper_arm"):
        make_arm("ur5")
