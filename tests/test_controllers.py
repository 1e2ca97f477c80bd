"""Controllers: interface, registry, information hiding, saturation, conditions."""

import inspect
import warnings

import numpy as np
import pytest

from teleop_gym.controllers import ConditionWarning, make_controller
from teleop_gym.controllers.mif import mif_control
from teleop_gym.controllers.saturation import FAMILY_SPSD, FAMILY_TANH, saturation
from teleop_gym.controllers.spsd import spsd_teleop_control, spsd_torque
from teleop_gym.controllers.umif import umif_control
from teleop_gym.model.arms import paper_arm, zas_arm
from teleop_gym.model.velocity_field import FIELD_SIZE

# the kernels' own tests: the README's second pass runs them as plain Python
pytestmark = pytest.mark.kernels


def _parameters(kernel):
    return set(inspect.signature(getattr(kernel, "py_func", kernel)).parameters)


def test_each_kernel_receives_only_what_its_paper_measures():
    mif, umif = _parameters(mif_control), _parameters(umif_control)
    spsd, law = _parameters(spsd_teleop_control), _parameters(spsd_torque)
    assert {"hand_force", "environment_force", "xm", "xs", "xm_dot", "xs_dot"} <= mif
    assert not {"qm", "qs", "arm_master", "arm_slave"} & mif  # model-free
    assert not {"hand_force", "environment_force"} & umif  # forces are not measured
    assert {"qm", "qm_dot", "qs", "qs_dot", "arm_master", "arm_slave"} <= umif
    assert not {"qm_dot", "qs_dot", "xm_dot", "xs_dot"} & spsd  # positions only
    assert "q" in law and not {"q_dot", "qd"} & law


def test_registry_lists_known_names_and_gains():
    with pytest.raises(ValueError, match=r"\['mif', 'spsd', 'umif'\]"):
        make_controller("pid")
    with pytest.raises(ValueError, match="unknown gain.*kp.*allowed"):
        make_controller("mif", kp=3)
    with pytest.raises(ValueError, match="gains.mif.ks"):
        make_controller("mif", ks=0)
    with pytest.raises(ValueError, match="target_input"):
        make_controller("umif", target_input="guess")
    with pytest.raises(ValueError, match="linear_ratio"):
        make_controller("spsd", linear_ratio=1.2)
    with pytest.raises(ValueError, match="gains.spsd.K1"):
        make_controller("spsd", K1=[1.0, 2.0, 3.0])


def test_mif_paper_gains_warn_that_alpha_is_not_above_2():
    with pytest.warns(ConditionWarning, match="alpha1 > 2"):
        make_controller("mif").warn_conditions()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        make_controller("mif", alpha1=2.5, alpha2=2.5).warn_conditions()


def test_zas_experiment_gains_meet_every_condition_with_both_constant_sets():
    arm = zas_arm()
    controller = make_controller(
        "spsd",
        K1=[150, 10],
        K2=[500, 150],
        bounds1=[65, 5],
        bounds2=[25, 2.5],
        torque_bounds=[150, 15],
        max_joint_velocity=1.0,
        max_joint_acceleration=1.0,
    )
    found = controller.conditions([arm])
    assert len(found) == 10
    assert all(c.holds for c in found), [str(c) for c in found if not c.holds]
    computed = [c for c in found if "(9), joint 2 (model" in c.name][0]
    assert "8.2" in computed.detail  # 15 - 2.533 - 0.138 - 2.288 - 1.825


def test_teleoperator_spsd_defaults_meet_the_conditions_and_bad_ones_warn():
    controller = make_controller("spsd")
    arm = paper_arm(friction=tuple(controller.gains["arm_friction"]))
    assert all(c.holds for c in controller.conditions([arm]))
    fast = make_controller("spsd", max_joint_velocity=5.0)
    with pytest.warns(ConditionWarning, match="Assumption 2"):
        fast.warn_conditions([arm])


@pytest.mark.parametrize("family", [FAMILY_SPSD, FAMILY_TANH])
def test_saturation_is_a_generalized_saturation_function(family):
    s = np.linspace(-50, 50, 2001)
    values = np.array([saturation(x, 5.0, 4.5, family) for x in s])
    assert np.all(np.abs(values) <= 5.0)
    assert np.all(np.diff(values) >= 0)
    assert np.all(s[s != 0] * values[s != 0] > 0)
    if family == FAMILY_SPSD:
        inside = np.abs(s) <= 4.5
        assert np.allclose(values[inside], s[inside])
    else:
        assert np.allclose(values, 5.0 * np.tanh(s / 5.0))


def _umif_reference(params, state, arm_master, arm_slave, qm, qm_dot, qs, qs_dot, dt, out):
    """UMIF's tick in vector form (the expressions its compiled tick writes out element
    by element), from the package's allocating kernels."""
    from teleop_gym.controllers import layout as L
    from teleop_gym.controllers.rise import (
        coordination_errors,
        rise_term,
        write_coordination_output,
    )
    from teleop_gym.model.arms import forward_kinematics, jacobian
    from teleop_gym.model.linalg import matvec
    from teleop_gym.model.loop import O_EXTRA
    from teleop_gym.model.plant import coupled_inverse_apply, coupled_model
    from teleop_gym.model.target import advance_target, target_velocity_acceleration

    field = params[L.P_FIELD : L.P_FIELD + FIELD_SIZE]
    gamma, mass = params[L.P_GAMMA], params[L.P_MASS]
    damping, stiffness = params[L.P_DAMPING], params[L.P_STIFFNESS]
    coupled = params[L.P_TARGET_INPUT] == L.TARGET_COUPLED
    n = 4 if coupled else 2
    target = state[L.S_TARGET : L.S_TARGET + 3 * n]
    xm, xs = forward_kinematics(arm_master, qm), forward_kinematics(arm_slave, qs)
    xm_dot = matvec(jacobian(arm_master, qm), qm_dot)
    xs_dot = matvec(jacobian(arm_slave, qs), qs_dot)
    mbar, mbar_dot, nbar = coupled_model(arm_master, arm_slave, qm, qm_dot, qs, qs_dot)
    args = (gamma, mass, damping, stiffness, field)
    xi_dot, _ = target_velocity_acceleration(target, n, np.zeros(n), *args)
    e1, e1_dot = coordination_errors(target, xi_dot, xm, xm_dot, xs, xs_dot)
    alpha = params[L.P_ALPHA1]
    e2 = matvec(mbar, e1_dot + alpha * e1)
    fhat = -rise_term(state, e2, params[L.P_KS] + 1.0, 1.0, params[L.P_BETA], dt)
    accel = coupled_inverse_apply(mbar, fhat) if coupled else fhat[0:2] / mass
    for i in range(2):
        accel[i] += params[L.P_TARGET_FORCE + i] / mass
    _, xi_ddot = target_velocity_acceleration(target, n, accel, *args)
    reference = np.zeros(4)
    reference[0:2] = xi_ddot[0:2]
    tbar1 = matvec(mbar_dot, e1_dot) + alpha * matvec(mbar_dot, e1) + alpha * matvec(mbar, e1_dot)
    tbar = tbar1 + matvec(mbar, reference) + nbar - fhat
    write_coordination_output(out, tbar, target, xi_dot, e1)
    out[O_EXTRA : O_EXTRA + 4] = fhat
    state[L.S_FHAT : L.S_FHAT + 4] = fhat
    advance_target(target, n, accel, *args[:4], field, dt, params[L.P_SUBSTEP])


@pytest.mark.parametrize("target_input", ["coupled", "estimated_forces"])
@pytest.mark.parametrize("gamma", [0.0, 1.0])
def test_umifs_compiled_tick_equals_its_vector_form_bit_for_bit(target_input, gamma):
    """The tick writes UMIF's vector expressions element by element into work space:
    the same arithmetic in the same order, so the same bits (outputs and state)."""
    from teleop_gym.model.loop import CONTROL_WORK_SIZE, OUTPUT_SIZE
    from teleop_gym.simulation.build import build

    config = {
        "controller": "umif",
        "gains": {"umif": {"target_input": target_input}},
        "velocity_field": {"gamma": gamma},
    }
    sim = build(config, warn=False)
    sim.advance(300)  # away from the start's zeros
    arms = sim._arm_vectors
    for _ in range(40):
        y = sim.y
        args = (arms[0], arms[1], y[0:2], y[2:4], y[4:6], y[6:8], sim.dt)
        compiled_state, reference_state = sim.cstate.copy(), sim.cstate.copy()
        compiled_out, reference_out = np.zeros(OUTPUT_SIZE), np.zeros(OUTPUT_SIZE)
        compiled_params, reference_params = sim.params.copy(), sim.params.copy()
        work = np.zeros(CONTROL_WORK_SIZE)
        umif_control(compiled_params, compiled_state, *args, compiled_out, work)
        _umif_reference(reference_params, reference_state, *args, reference_out)
        assert np.array_equal(compiled_out, reference_out)
        assert np.array_equal(compiled_state, reference_state)
        assert sim.advance(5) == 5


def test_spsd_teleop_tick_in_floats_equals_its_vector_form_bit_for_bit():
    """The teleoperator's SP-SD+ tick works in floats in the loop's work space (nothing
    allocated); its parts give the vector kernels' numbers exactly."""
    from teleop_gym.controllers import layout as L
    from teleop_gym.controllers.spsd import (
        desired_joint_motion,
        desired_joint_motion_into,
        spsd_torque_into,
    )

    arm = paper_arm().vector
    sp = make_controller("spsd").parameter_vector()[L.P_SPSD : L.P_SPSD + L.SPSD_SIZE]
    rng = np.random.default_rng(3)
    checked = 0
    for _ in range(300):
        q = rng.uniform([-3, 0.2], [3, 2.9])
        xi = rng.uniform(-1.9, 1.9, 2)
        xd, xdd = rng.uniform(-2, 2, 2), rng.uniform(-20, 20, 2)
        elbow = float(rng.choice([-1.0, 1.0]))
        vmax, amax = rng.uniform(0.5, 5), rng.uniform(5, 50)
        qd, qdd_, qddd, status, limited = desired_joint_motion(
            arm, q, xi, xd, xdd, elbow, vmax, amax
        )
        out = np.zeros(6)
        status2, limited2 = desired_joint_motion_into(
            arm, q[0], xi[0], xi[1], xd[0], xd[1], xdd[0], xdd[1], elbow, vmax, amax, out
        )
        assert status2 == status
        if status != 0.0:
            continue
        assert limited2 == limited
        assert np.array_equal(out, np.concatenate([qd, qdd_, qddd]))
        qc = rng.uniform(-0.1, 0.1, 2)
        tau, qt = spsd_torque(arm, sp, q, qc, qd, qdd_, qddd)
        tau2, qt2 = np.zeros(2), np.zeros(2)
        spsd_torque_into(arm, sp, q[0], q[1], qc, out, tau2, qt2)
        assert np.array_equal(tau, tau2) and np.array_equal(qt, qt2)
        checked += 1
    assert checked > 150  # most draws are reachable
