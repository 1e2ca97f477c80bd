"""From a configuration to a ready :class:`~teleop_gym.simulation.sim.Simulation`: one
schema, one build.

:func:`default_config` is the schema: every key of a simulation, with its
default; the defaults are the paper's MIF run of [TMDB] appendix I
(docs/model.md sections 3d, 4).  The reproductions and the environments both go
through :func:`build`; an environment adds its own task and role keys
(:meth:`teleop_gym.envs.TeleopEnv.default_config`).  Every hand source comes from
the operator registry (:mod:`teleop_gym.operators`), every force law from the
world registry (:mod:`teleop_gym.world`), every controller from the controller
registry (:mod:`teleop_gym.controllers`).
"""

from __future__ import annotations

import copy
import inspect
import math

import numpy as np

from teleop_gym.channel import CHANNEL_DEFAULTS, Channel
from teleop_gym.controllers import CONTROLLERS, FieldAssist, TargetSystem, make_controller
from teleop_gym.core.config import ConfigError, merge, require, upgrade
from teleop_gym.model.arms import inverse_kinematics, jacobian, make_arm
from teleop_gym.model.contour_task import ContourTask
from teleop_gym.model.contours import SHAPES, contour_point, make_contour
from teleop_gym.model.linalg import inverse2
from teleop_gym.model.velocity_field import FIELD_SQUARES, VelocityField
from teleop_gym.operators import OPERATORS, PILOT_DEFAULTS, make_operator, wrap_pilot
from teleop_gym.simulation.sim import TARGET_STARTS, Simulation
from teleop_gym.world import PAPER_SPRING_DAMPING, PAPER_SPRING_STIFFNESS, make_world, world_names

PLACEMENTS = ("joints", "target", "contour")
# more RK4 steps of the plant per tick than this buy no accuracy (the plant's error is
# already far below the tick's zero-order hold) and make a tick cost seconds
MAX_PLANT_SUBSTEPS = 100


def _operator_defaults() -> dict:
    """Each registered operator's options with their defaults (from its signature)."""
    options = {}
    for name, cls in sorted(OPERATORS.items()):
        if cls.default_options is not None:
            options[name] = copy.deepcopy(cls.default_options)
            continue
        entries = {}
        for key, p in inspect.signature(cls.__init__).parameters.items():
            if key == "self" or p.default is inspect.Parameter.empty:
                continue
            value = p.default
            entries[key] = [float(v) for v in value] if isinstance(value, tuple) else value
        if entries:
            options[name] = entries
    return options


def default_config() -> dict:
    """The simulation schema with its defaults (the paper's MIF run, docs/model.md)."""
    return copy.deepcopy(
        {
            "controller": "mif",  # a name of teleop_gym.controllers.CONTROLLERS
            "dt_control": 1e-3,  # [s] control period, the tick (2.5 ms for [ZAS])
            "dt_agent": 0.02,  # [s] operator / agent period, an integer number of ticks
            "episode_length": 20.0,  # [s] a run's (an episode's) length
            "plant_substeps": 1,  # RK4 steps of the plant per tick
            "singularity_margin": 0.05,  # stop when |sin q2| falls below it (workspace boundary)
            "max_joint_speed": 50.0,  # [rad/s] a faster joint is a runaway
            "arms": {"master": "paper_arm", "slave": "paper_arm"},
            "initial": {
                # joints: the angles below | target: both arms on target_system.xi0 moving
                # with xi_d'(0) | contour: both at rest on the contour at contour.start_phase
                "placement": "joints",
                "master_q": [math.pi / 3, math.pi / 2],  # [rad]
                "slave_q": [math.pi / 4, math.pi / 2],  # [rad]
                "master_qd": [0.0, 0.0],  # [rad/s]
                "slave_qd": [0.0, 0.0],  # [rad/s]
            },
            "target_system": {
                "mass": 1.0,  # M_T [kg]
                "damping": 0.0,  # B_T [N s/m]; null: the controller's default_target_damping
                "stiffness": 0.0,  # K_T [N/m]
                "max_substep": 1e-4,  # [s] RK4 sub-step of the target (docs/model.md 3a)
                "start": "given",  # given: xi0, eta0 | aligned: the measured master state (5a)
                "xi0": [0.0, 1.0],  # [m]
                "eta0": [1.0, 0.0],  # [m/s]
            },
            "contour": {
                "shape": "circle",  # circle | ellipse | superellipse
                "center": [0.0, 0.0],  # [m]
                "radius": 1.0,  # [m] (circle; default half-axis of the others)
                "a": None,  # [m] half-axis along x (ellipse, superellipse)
                "b": None,  # [m] half-axis along y
                "exponent": 4.0,  # superellipse exponent (>= 2)
                "direction": 1.0,  # +1 counter-clockwise, -1 clockwise
                "pace": 0.25,  # [m/s] speed along the contour (the velocity field's c_o)
                "start_phase": math.pi / 2,  # [rad] polar angle of the start point
            },
            "velocity_field": {
                "gamma": 1.0,  # blend: 0 off, 1 on, between: partial
                "k_o": 3.0,  # [m/s]
                "eps": 0.005,  # [m^3]
                "mu": 20.0,  # [1/m]
                # gains on the field's two parts (docs/model.md 3a): normal, the pull
                # onto the contour (1: k_o as given); tangential, the drive along it
                # (1: at the pace, 0: a virtual fixture that only pulls onto the path)
                "normal": 1.0,
                "tangential": 1.0,
                # how an ellipse's (n = 2) |d / a| is squared: pow (C's, the papers' runs
                # and the earlier ids) | product (a few ulp apart, faster; docs/model.md 3a)
                "square": "pow",
            },
            "gains": {name: dict(cls.default_gains) for name, cls in CONTROLLERS.items()},
            # type: a name of teleop_gym.operators.OPERATORS; each one's options under its
            # name; pilot: a laggy or noisy wrapper on it (docs/operators.md)
            "operator": {"type": "paper", "pilot": dict(PILOT_DEFAULTS), **_operator_defaults()},
            "world": {
                "type": "paper_spring",  # free | paper_spring | a scene of configs/worlds/
                "stiffness": PAPER_SPRING_STIFFNESS,  # [N/m] paper_spring
                "damping": PAPER_SPRING_DAMPING,  # [N s/m] paper_spring
                "coupling": {"stiffness": None, "damping": None},  # pymunk scenes; null: scene's
            },
            # the network between the sites (docs/model.md 10): perfect by default
            "channel": dict(CHANNEL_DEFAULTS),
        }
    )


def resolve_config(override: dict | None = None, defaults: dict | None = None) -> dict:
    """Defaults deep-merged with ``override`` (old key names upgraded), then checked."""
    config = merge(defaults or default_config(), upgrade(override))
    check_config(config)
    return config


def check_config(c: dict) -> None:
    """Raise ConfigError naming the first bad value of a merged simulation config."""
    require(
        c["controller"] in CONTROLLERS,
        "controller",
        c["controller"],
        f"one of {sorted(CONTROLLERS)}",
    )
    for key in ("dt_control", "dt_agent", "episode_length"):
        require(c[key] > 0, key, c[key], "> 0 [s]")
    ticks = c["dt_agent"] / c["dt_control"]
    require(
        abs(ticks - round(ticks)) < 1e-9 and round(ticks) >= 1,
        "dt_agent",
        c["dt_agent"],
        f"an integer multiple of dt_control = {c['dt_control']}",
    )
    require(
        isinstance(c["plant_substeps"], int) and 1 <= c["plant_substeps"] <= MAX_PLANT_SUBSTEPS,
        "plant_substeps",
        c["plant_substeps"],
        f"an integer in [1, {MAX_PLANT_SUBSTEPS}] (RK4 steps of the plant per tick)",
    )
    require(
        0 < c["singularity_margin"] < 1,
        "singularity_margin",
        c["singularity_margin"],
        "a value in (0, 1)",
    )
    require(c["max_joint_speed"] > 0, "max_joint_speed", c["max_joint_speed"], "> 0 [rad/s]")
    placement = c["initial"]["placement"]
    require(placement in PLACEMENTS, "initial.placement", placement, f"one of {list(PLACEMENTS)}")
    start = c["target_system"]["start"]
    require(start in TARGET_STARTS, "target_system.start", start, f"one of {list(TARGET_STARTS)}")
    damping = c["target_system"]["damping"]
    require(
        damping is None or isinstance(damping, (int, float)),
        "target_system.damping",
        damping,
        "a number >= 0 [N s/m] or null (the controller's default)",
    )
    require(
        0 < c["target_system"]["max_substep"] <= c["dt_control"],
        "target_system.max_substep",
        c["target_system"]["max_substep"],
        f"> 0 and <= dt_control = {c['dt_control']} [s]",
    )
    square = c["velocity_field"]["square"]
    require(
        square in FIELD_SQUARES, "velocity_field.square", square, f"one of {list(FIELD_SQUARES)}"
    )
    ct = c["contour"]
    require(ct["shape"] in SHAPES, "contour.shape", ct["shape"], f"one of {list(SHAPES)}")
    require(ct["pace"] > 0, "contour.pace", ct["pace"], "> 0 [m/s]")
    require(ct["direction"] in (1.0, -1.0), "contour.direction", ct["direction"], "+1 or -1")
    kind = c["operator"]["type"]
    require(kind in OPERATORS, "operator.type", kind, f"one of {sorted(OPERATORS)}")
    worlds = world_names()
    require(c["world"]["type"] in worlds, "world.type", c["world"]["type"], f"one of {worlds}")
    for key, unit in (("stiffness", "N/m"), ("damping", "N s/m")):
        value = c["world"][key]
        require(value >= 0, f"world.{key}", value, f">= 0 [{unit}]")
    Channel.from_config(c["channel"])


# -- the parts -----------------------------------------------------------------------
def build_contour(config: dict):
    ct = config["contour"]
    try:
        return make_contour(
            ct["shape"], ct["center"], ct["radius"], ct["a"], ct["b"], ct["exponent"]
        )
    except ValueError as error:
        raise ConfigError(f"contour: {error}") from None


def build_task(config: dict, contour=None) -> ContourTask:
    ct = config["contour"]
    return ContourTask(contour or build_contour(config), ct["direction"], ct["pace"])


def build_field_assist(config: dict, contour=None) -> FieldAssist:
    """The velocity field of the task contour, moving at its pace and direction."""
    v, ct = config["velocity_field"], config["contour"]
    try:
        for key in ("normal", "tangential"):
            if not 0.0 <= v[key] <= 1.0:
                raise ValueError(f"{key} must be in [0, 1], got {v[key]!r}")
        field = VelocityField(
            contour or build_contour(config),
            v["k_o"] * v["normal"],
            v["eps"],
            ct["pace"] * v["tangential"],
            v["mu"],
            ct["direction"],
            products=v["square"] == "product",
        )
        return FieldAssist(v["gamma"], field)
    except ValueError as error:
        raise ConfigError(f"velocity_field: {error}") from None


def target_damping(config: dict) -> float:
    """B_T [N s/m]: the config's, or the controller's default where it is null."""
    damping = config["target_system"]["damping"]
    if damping is None:
        return float(CONTROLLERS[config["controller"]].default_target_damping)
    return float(damping)


def build_controller(config: dict, contour=None):
    t = config["target_system"]
    name = config["controller"]
    try:
        target = TargetSystem(t["mass"], target_damping(config), t["stiffness"], t["max_substep"])
        return make_controller(
            name,
            target=target,
            field_assist=build_field_assist(config, contour),
            **config["gains"][name],
        )
    except ConfigError:
        raise
    except ValueError as error:
        raise ConfigError(str(error)) from None


def build_arms(config: dict, controller=None):
    controller = controller or build_controller(config)
    friction = controller.arm_friction()
    arms = []
    for side in ("master", "slave"):
        try:
            arm = make_arm(config["arms"][side])
        except ValueError as error:
            raise ConfigError(f"arms.{side}: {error}") from None
        arms.append(arm.replace(friction=friction) if friction is not None else arm)
    return arms


def build_world(config: dict, contour=None):
    w = config["world"]
    options = {}
    if w["type"] == "paper_spring":
        options = {"stiffness": w["stiffness"], "damping": w["damping"]}
    elif w["type"] != "free":
        coupling = {k: float(v) for k, v in w["coupling"].items() if v is not None}
        options = {"coupling": coupling} if coupling else {}
    try:
        return make_world(
            w["type"], contour=contour or build_contour(config), dt=config["dt_control"], **options
        )
    except ConfigError:
        raise
    except ValueError as error:
        raise ConfigError(f"world: {error}") from None


def build_operator(config: dict):
    o = config["operator"]
    try:
        return wrap_pilot(make_operator(o["type"], **o.get(o["type"], {})), o["pilot"])
    except ConfigError:
        raise
    except (TypeError, ValueError) as error:
        raise ConfigError(f"operator: {error}") from None


# -- the start -------------------------------------------------------------------------
def contour_start_joints(arm, contour, phase: float, offset: float, margin: float) -> np.ndarray:
    """Both arms at rest on the contour point at polar angle ``phase``, moved by ``offset``
    along the normal (elbow up); ConfigError outside the arms' workspace."""
    start, _ = contour_point(contour, phase, offset)
    q, ok = inverse_kinematics(arm.vector, start, 1.0)
    if not ok or abs(math.sin(q[1])) < 2 * margin:
        # |sin q2| >= 2 margin keeps the start away from the folded and stretched arm
        c = math.sqrt(1.0 - min(1.0, 4 * margin * margin))
        near = math.sqrt(max(0.0, arm.l1**2 + arm.l2**2 - 2 * arm.l1 * arm.l2 * c))
        far = math.sqrt(arm.l1**2 + arm.l2**2 + 2 * arm.l1 * arm.l2 * c)
        raise ConfigError(
            f"contour start point {np.round(start, 4).tolist()} is "
            f"{float(np.hypot(*start)):.3g} m from the arms' base; a start must lie between "
            f"{near:.3g} and {far:.3g} m from it (singularity_margin = {margin:g}): move "
            "or resize the contour (contour.center, contour.radius, contour.a, contour.b), "
            "or change contour.start_phase"
        )
    return np.array([q[0], q[1], 0.0, 0.0, q[0], q[1], 0.0, 0.0])


def initial_joints(config: dict, arms, controller, contour=None) -> np.ndarray:
    init = config["initial"]
    if init["placement"] == "contour":
        return contour_start_joints(
            arms[0],
            contour or build_contour(config),
            config["contour"]["start_phase"],
            0.0,
            config["singularity_margin"],
        )
    y = np.array([*init["master_q"], *init["master_qd"], *init["slave_q"], *init["slave_qd"]])
    if init["placement"] == "target":
        xi0 = np.asarray(config["target_system"]["xi0"], float)
        eta0 = np.asarray(config["target_system"]["eta0"], float)
        assist = controller.field_assist
        velocity = eta0 + assist.gamma * assist.field(xi0)
        for i, arm in enumerate(arms):
            elbow = 1.0 if math.sin(init["master_q"][1]) >= 0 else -1.0
            q, ok = inverse_kinematics(arm.vector, xi0, elbow)
            if not ok:
                raise ConfigError(
                    f"initial.placement = 'target': target_system.xi0 = {list(xi0)} is out "
                    f"of reach of the {('master', 'slave')[i]} arm"
                )
            y[4 * i : 4 * i + 2] = q
            y[4 * i + 2 : 4 * i + 4] = inverse2(jacobian(arm.vector, q)) @ velocity
    return y


def check_sampled_loop(config: dict, controller, arms, joints) -> None:
    """ConfigError where the sampled loop cannot run (docs/configuration.md, "Ranges
    that run"): the target system's RK4 sub-steps must not grow (|R(h lambda)| <= 1
    for both roots of M_T s^2 + B_T s + K_T), and the controller's gains must keep
    its loops, held over a tick, stable (:meth:`Controller.sampled_limits`)."""
    from teleop_gym.controllers.conditions import (
        RK4_IMAGINARY_LIMIT,
        RK4_REAL_LIMIT,
        target_growth,
        target_substep,
    )

    dt, t = config["dt_control"], controller.target
    h = target_substep(dt, t.max_substep)
    growth = target_growth(t.mass, t.damping, t.stiffness, h)
    if not growth <= 1.0 + 1e-12:
        raise ConfigError(
            f"target_system: mass = {t.mass:g}, damping = {t.damping:g}, stiffness = "
            f"{t.stiffness:g} grow by {growth:.4g} per RK4 sub-step of h = {h:g} s; the "
            f"target runs with damping / mass < {RK4_REAL_LIMIT:.3f} / h = "
            f"{RK4_REAL_LIMIT / h:.4g} 1/s and sqrt(stiffness / mass) < "
            f"{RK4_IMAGINARY_LIMIT:.3f} / h = {RK4_IMAGINARY_LIMIT / h:.4g} 1/s "
            "(raise target_system.mass or lower target_system.max_substep)"
        )
    gamma = config["velocity_field"]["gamma"]
    if gamma != 0.0:
        rate = field_rate(controller.field_assist.field) * gamma
        if not h * rate <= RK4_REAL_LIMIT:
            raise ConfigError(
                f"target_system.max_substep = {t.max_substep:g}: the velocity field pulls "
                f"onto its contour at up to {rate:.4g} 1/s (k_o = "
                f"{controller.field_assist.field.k_o:g}, eps = "
                f"{controller.field_assist.field.eps:g}), and an RK4 sub-step of h = {h:g} s "
                f"runs only below {RK4_REAL_LIMIT:.3f} / h = {RK4_REAL_LIMIT / h:.4g} 1/s: "
                f"lower max_substep to at most {RK4_REAL_LIMIT / rate:.3g} s (docs/model.md 3a)"
            )
    for key, value, limit, why in controller.sampled_limits(dt, arms, joints):
        if not value < limit:
            raise ConfigError(
                f"{key} = {value:g} cannot run at dt_control = {dt:g} s: needs {key} < "
                f"{limit:.4g} ({why})"
            )


def field_rate(field, points: int = 256) -> float:
    """The velocity field's fastest pull onto its contour [1/s]: the largest decay rate,
    ``-Re(lambda)``, of its Jacobian's eigenvalues at ``points`` points on the contour
    (``k_o |grad f|^2 / eps`` for the circle: 2400 1/s for the paper's, docs/model.md 3a);
    kept per field, since every environment's build asks for it."""
    key = (*field.vector.tolist(), points)
    if key not in _FIELD_RATES:
        if len(_FIELD_RATES) >= 256:  # a sweep over many fields: start again
            _FIELD_RATES.clear()
        rate = 0.0
        for p in field.contour.points(points):
            rate = max(rate, -float(np.linalg.eigvals(field.jacobian(p)).real.min()))
        _FIELD_RATES[key] = rate
    return _FIELD_RATES[key]


_FIELD_RATES: dict[tuple, float] = {}


def build(override: dict | None = None, warn: bool = True) -> Simulation:
    """A ready Simulation from a config (defaults merged): controller, arms, world,
    operator and task; warns (ConditionWarning) where a paper's condition fails."""
    config = resolve_config(override)
    return build_resolved(config, warn)


def build_resolved(config: dict, warn: bool = True) -> Simulation:
    """:func:`build` for a config that :func:`resolve_config` has already checked."""
    contour = build_contour(config)
    controller = build_controller(config, contour)
    arms = build_arms(config, controller)
    if warn:
        controller.warn_conditions(arms)
    joints = initial_joints(config, arms, controller, contour)
    check_sampled_loop(config, controller, arms, joints)
    controller.warn_sampling(config["dt_control"])  # whatever warn says: a runaway ahead
    t = config["target_system"]
    return Simulation(
        arms[0],
        arms[1],
        controller,
        build_world(config, contour),
        operator=build_operator(config),
        task=build_task(config, contour),
        dt_control=config["dt_control"],
        operator_period=config["dt_agent"],
        plant_substeps=config["plant_substeps"],
        singularity_margin=config["singularity_margin"],
        max_joint_speed=config["max_joint_speed"],
        initial_joints=joints,
        target_start=t["start"],
        xi0=t["xi0"],
        eta0=t["eta0"],
        channel=Channel.from_config(config["channel"]),
    )


build_simulation = build  # the name before 0.2
