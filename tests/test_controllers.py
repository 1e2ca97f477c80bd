"""Controllers: interface, registry, information hiding, saturation, conditions."""

import inspect
import warnings

import numpy as np
import pytest

from teleop_gym.arms import paper_arm, zas_arm
from teleop_gym.controllers import ConditionWarning, make_controller
from teleop_gym.controllers.mif import mif_control
from teleop_gym.controllers.saturation import FAMILY_SPSD, FAMILY_TANH, saturation
from teleop_gym.controllers.spsd import spsd_teleop_control, spsd_torque
from teleop_gym.controllers.umif import umif_control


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
