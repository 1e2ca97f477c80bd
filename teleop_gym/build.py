"""From a configuration to a :class:`~teleop_gym.sim.Simulation` (DESIGN: config -> build).

:func:`default_config` is the schema: every key a run may set, with its default.
The defaults are the paper's MIF run of [TMDB] appendix I (SPEC 3d, 4).
"""

from __future__ import annotations

import copy
import math

import numpy as np

from teleop_gym.arms import make_arm
from teleop_gym.assist import VelocityField
from teleop_gym.config import ConfigError, merge, require
from teleop_gym.contours import make_contour
from teleop_gym.controllers import CONTROLLERS, Assist, TargetImpedance, make_controller
from teleop_gym.sim import Simulation

OPERATOR_TYPES = ("paper", "harmonic", "constant", "none")
WORLD_TYPES = ("paper_spring", "free")


def default_config() -> dict:
    """The simulation schema with its defaults (the paper's MIF run, SPEC 3d, 4, 7)."""
    return copy.deepcopy(
        {
            "controller": "mif",  # mif | umif | spsd
            "dt_control": 1e-3,  # [s] control period (2.5 ms for [ZAS])
            "plant_substeps": 1,  # RK4 steps of the plant per tick
            "duration": 20.0,  # [s]
            "singularity_margin": 0.05,  # stop when |sin q2| falls below it (workspace boundary)
            "max_joint_speed": 50.0,  # [rad/s] a faster joint is a runaway
            "arms": {"master": "paper_arm", "slave": "paper_arm"},
            "initial": {
                "master_q": [math.pi / 3, math.pi / 2],  # [rad]
                "slave_q": [math.pi / 4, math.pi / 2],  # [rad]
                "master_qd": [0.0, 0.0],  # [rad/s]
                "slave_qd": [0.0, 0.0],  # [rad/s]
                # place both arms on xi0 moving with xi_d'(0) (IK on master_q's elbow branch)
                "arms_on_target": False,
            },
            "target": {
                "mass": 1.0,  # M_T [kg]
                "damping": 0.0,  # B_T [N s/m]
                "stiffness": 0.0,  # K_T [N/m]
                "max_substep": 1e-4,  # [s] RK4 sub-step of the target (SPEC 3a)
                "start": "paper",  # paper: xi0, eta0 | aligned: the measured master state (5a)
                "xi0": [0.0, 1.0],  # [m]
                "eta0": [1.0, 0.0],  # [m/s]
            },
            "assist": {
                "gamma": 1.0,  # 0 off, 1 on, between: blended
                "k_o": 3.0,  # [m/s]
                "eps": 0.005,  # [m^3]
                "c_o": 0.25,  # [m/s]
                "mu": 20.0,  # [1/m]
                "direction": 1.0,  # +1 counter-clockwise, -1 clockwise
                "contour": {
                    "shape": "circle",
                    "center": [0.0, 0.0],
                    "radius": 1.0,
                    "a": None,
                    "b": None,
                    "exponent": 4.0,
                },
            },
            "gains": {name: dict(cls.default_gains) for name, cls in CONTROLLERS.items()},
            "operator": {  # F_H = force + sin sin(omega t) + cos cos(omega t)
                "type": "paper",  # paper: (-sin t, -cos t) of (185) | harmonic | constant | none
                "force": [0.0, 0.0],  # [N]
                "sin": [-1.0, 0.0],  # [N]
                "cos": [0.0, -1.0],  # [N]
                "omega": 1.0,  # [rad/s]
            },
            "world": {  # F_E = -stiffness xs - damping xs'
                "type": "paper_spring",  # paper_spring: (185) | free
                "stiffness": 0.3,  # [N/m]
                "damping": 0.18,  # [N s/m]
            },
        }
    )


def resolve_config(override: dict | None = None, defaults: dict | None = None) -> dict:
    """Defaults deep-merged with ``override``, then checked value by value."""
    config = merge(defaults or default_config(), override)
    check_config(config)
    return config


def check_config(config: dict) -> None:
    """Raise ConfigError naming the first bad value."""
    require(
        config["controller"] in CONTROLLERS,
        "controller",
        config["controller"],
        f"one of {sorted(CONTROLLERS)}",
    )
    require(config["dt_control"] > 0, "dt_control", config["dt_control"], "> 0 [s]")
    require(
        isinstance(config["plant_substeps"], int) and config["plant_substeps"] >= 1,
        "plant_substeps",
        config["plant_substeps"],
        "an integer >= 1",
    )
    require(config["duration"] > 0, "duration", config["duration"], "> 0 [s]")
    require(
        0 < config["singularity_margin"] < 1,
        "singularity_margin",
        config["singularity_margin"],
        "a value in (0, 1)",
    )
    require(
        config["max_joint_speed"] > 0, "max_joint_speed", config["max_joint_speed"], "> 0 [rad/s]"
    )
    require(
        config["target"]["start"] in ("paper", "aligned"),
        "target.start",
        config["target"]["start"],
        "'paper' or 'aligned'",
    )
    require(
        config["operator"]["type"] in OPERATOR_TYPES,
        "operator.type",
        config["operator"]["type"],
        f"one of {list(OPERATOR_TYPES)}",
    )
    require(
        config["world"]["type"] in WORLD_TYPES,
        "world.type",
        config["world"]["type"],
        f"one of {list(WORLD_TYPES)}",
    )
    require(
        config["world"]["stiffness"] >= 0,
        "world.stiffness",
        config["world"]["stiffness"],
        ">= 0 [N/m]",
    )
    require(
        config["world"]["damping"] >= 0, "world.damping", config["world"]["damping"], ">= 0 [N s/m]"
    )
    require(
        config["operator"]["omega"] >= 0,
        "operator.omega",
        config["operator"]["omega"],
        ">= 0 [rad/s]",
    )


def build_assist(config: dict) -> Assist:
    a = config["assist"]
    c = a["contour"]
    try:
        contour = make_contour(c["shape"], c["center"], c["radius"], c["a"], c["b"], c["exponent"])
        field = VelocityField(contour, a["k_o"], a["eps"], a["c_o"], a["mu"], a["direction"])
        return Assist(a["gamma"], field)
    except ValueError as error:
        raise ConfigError(f"assist: {error}") from None


def build_controller(config: dict):
    t = config["target"]
    name = config["controller"]
    try:
        target = TargetImpedance(t["mass"], t["damping"], t["stiffness"], t["max_substep"])
        return make_controller(
            name, target=target, assist=build_assist(config), **config["gains"][name]
        )
    except ConfigError:
        raise
    except ValueError as error:
        raise ConfigError(str(error)) from None


def hand_vector(operator: dict) -> np.ndarray:
    """The plant's hand vector for the scripted operator types of the config."""
    kind = operator["type"]
    if kind == "none":
        return np.zeros(7)
    if kind == "paper":
        return np.array([0, 0, -1, 0, 0, -1, 1], dtype=np.float64)
    if kind == "constant":
        return np.array([*operator["force"], 0, 0, 0, 0, 0], dtype=np.float64)
    return np.array(
        [*operator["force"], *operator["sin"], *operator["cos"], operator["omega"]],
        dtype=np.float64,
    )


def environment_vector(world: dict) -> np.ndarray:
    if world["type"] == "free":
        return np.zeros(4)
    return np.array([world["stiffness"], world["damping"], 0.0, 0.0], dtype=np.float64)


def build_arms(config: dict):
    friction = None
    if config["controller"] == "spsd":  # SPEC 6a: the friction Assumption 2 needs
        friction = tuple(config["gains"]["spsd"]["arm_friction"])
    arms = []
    for side in ("master", "slave"):
        try:
            arm = make_arm(config["arms"][side])
        except ValueError as error:
            raise ConfigError(f"arms.{side}: {error}") from None
        arms.append(arm.replace(friction=friction) if friction is not None else arm)
    return arms


def initial_joints(config: dict, arms, controller) -> np.ndarray:
    from teleop_gym.arms import inverse_kinematics, jacobian
    from teleop_gym.linalg import inverse2

    init = config["initial"]
    y = np.array([*init["master_q"], *init["master_qd"], *init["slave_q"], *init["slave_qd"]])
    if init["arms_on_target"]:
        xi0 = np.asarray(config["target"]["xi0"], float)
        eta0 = np.asarray(config["target"]["eta0"], float)
        velocity = eta0 + controller.assist.gamma * controller.assist.field(xi0)
        for i, arm in enumerate(arms):
            elbow = 1.0 if math.sin(init["master_q"][1]) >= 0 else -1.0
            q, ok = inverse_kinematics(arm.vector, xi0, elbow)
            if not ok:
                raise ConfigError(
                    f"initial.arms_on_target: target.xi0 = {list(xi0)} is out of "
                    f"reach of the {('master', 'slave')[i]} arm"
                )
            y[4 * i : 4 * i + 2] = q
            y[4 * i + 2 : 4 * i + 4] = inverse2(jacobian(arm.vector, q)) @ velocity
    return y


def build_simulation(override: dict | None = None, warn: bool = True) -> Simulation:
    """A ready Simulation from a config (defaults merged); warns on paper conditions."""
    config = resolve_config(override)
    controller = build_controller(config)
    arms = build_arms(config)
    if warn:
        controller.warn_conditions(arms)
    require(
        config["target"]["max_substep"] <= config["dt_control"],
        "target.max_substep",
        config["target"]["max_substep"],
        f"<= dt_control = {config['dt_control']}",
    )
    t = config["target"]
    return Simulation(
        arms[0],
        arms[1],
        controller,
        dt_control=config["dt_control"],
        plant_substeps=config["plant_substeps"],
        singularity_margin=config["singularity_margin"],
        max_joint_speed=config["max_joint_speed"],
        initial_joints=initial_joints(config, arms, controller),
        target_start=t["start"],
        xi0=t["xi0"],
        eta0=t["eta0"],
        hand=hand_vector(config["operator"]),
        environment=environment_vector(config["world"]),
    )
