"""One assembly path: an open controller loop, named access, one schema, no import circles."""

import ast
import warnings
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import teleop_gym
from teleop_gym.controllers import CONTROLLERS, Controller, register
from teleop_gym.core.jit import kernel
from teleop_gym.model.loop import O_E11, O_E12, O_EXTRA, O_T1, O_T2, O_XI_D, make_loop, measured
from teleop_gym.simulation.build import build, resolve_config


@kernel(cache=False)
def _toy_tick(params, state, arm_master, arm_slave, y, meas, dt, out):
    """A joint-space PD on each arm toward the master's start (no paper, a test's toy)."""
    xm, _, xs, _, jm, js, _, _ = measured(meas)
    for i in range(2):
        out[i] = -params[0] * (y[i] - state[i]) - params[1] * y[2 + i]  # tau_master
        out[2 + i] = -params[0] * (y[4 + i] - y[i]) - params[1] * y[6 + i]  # tau_slave
        out[O_XI_D + i] = xm[i]
        out[O_E11 + i] = 0.0
        out[O_E12 + i] = xs[i] - xm[i]
        out[O_T1 + i] = 0.0
        out[O_T2 + i] = 0.0
    out[O_EXTRA] = y[0] - state[0]  # its one extra log signal


class ToyController(Controller):
    name = "toy_pd"
    loop = staticmethod(make_loop(_toy_tick, "toy_pd_loop", cache=False))
    log_signals = ("toy_error",)
    default_target_damping = 1.0
    measures = ("qm", "qm_dot", "qs", "qs_dot")
    default_gains = {"kp": 50.0, "kd": 5.0}

    def fill_parameters(self, params):
        params[0], params[1] = self.gains["kp"], self.gains["kd"]

    def initial_state(self, xi0, eta0, joints=None):
        state = super().initial_state(xi0, eta0, joints)
        if joints is not None:
            state[0:2] = joints[0:2]  # the PD's set point: where the master starts
        return state


@pytest.fixture
def toy():
    register(ToyController)
    yield ToyController
    CONTROLLERS.pop("toy_pd")


@pytest.mark.slow
def test_a_controller_added_from_a_test_file_runs_an_episode(toy):
    env = gym.make("TeleopGym/ContourFollowing-v1", config={"controller": "toy_pd"})
    obs, info = env.reset(seed=0)
    for _ in range(20):
        obs, reward, terminated, truncated, info = env.step(np.array([0.3, 0.0], np.float32))
        assert np.all(np.isfinite(obs)) and np.isfinite(reward)
    assert "toy_error" in info["controller_signals"]
    sim = env.unwrapped.sim
    assert sim.columns[-1] == "toy_error"
    assert sim.controller.target.damping == 1.0  # its own default B_T
    # the hand pushed the master off the PD's set point, and the extra column says so
    assert abs(sim.last_row[sim.column["toy_error"]]) > 1e-4


@pytest.mark.parametrize("controller", sorted(["mif", "umif", "spsd"]))
def test_every_log_column_is_written(controller):
    sim = build({"controller": controller, "world": {"type": "free"}}, warn=False)
    log = np.full((200, sim.log_width), np.nan)
    assert sim.advance(200, log) == 200
    unwritten = [c for c, i in sim.column.items() if np.isnan(log[:, i]).any()]
    assert not unwritten
    assert sim.columns[: len(sim.columns) - len(sim.controller.log_signals)] == tuple(
        c for c in sim.columns if c not in sim.controller.log_signals
    )


def test_the_old_config_names_still_work_and_warn():
    old = {
        "assist": {"gamma": 0.0, "c_o": 0.2, "contour": {"radius": 0.9}},
        "target": {"start": "paper", "damping": 1.0},
        "duration": 3.0,
        "initial": {"arms_on_target": True},
        "operator": {"type": "constant", "force": [1.0, 0.0]},
        "gains": {"umif": {"target_input": "paper"}},
    }
    new = {
        "velocity_field": {"gamma": 0.0},
        "contour": {"pace": 0.2, "radius": 0.9},
        "target_system": {"start": "given", "damping": 1.0},
        "episode_length": 3.0,
        "initial": {"placement": "target"},
        "operator": {"type": "constant", "constant": {"force": [1.0, 0.0]}},
        "gains": {"umif": {"target_input": "paper"}},
    }
    with pytest.warns(DeprecationWarning, match="'assist' is deprecated"):
        upgraded = resolve_config(old)
    assert upgraded == resolve_config(new)
    with pytest.warns(DeprecationWarning, match="target_input = 'paper' is deprecated"):
        sim = build({"controller": "umif", **new}, warn=False)
    assert sim.controller.gains["target_input"] == "coupled"


def test_the_environment_and_a_reproduction_build_the_same_simulation():
    """The environment's simulator is build()'s, from its own merged config."""
    env = gym.make("TeleopGym/ContourFollowingPaper-v0").unwrapped
    env.reset(seed=0)
    config = {k: env.config[k] for k in resolve_config({})}
    sim = build(config, warn=False)
    sim.reset(env.sim.initial_joints)
    a, b = env.sim.new_log(100), sim.new_log(100)
    env.sim.advance(100, a)
    sim.advance(100, b)
    assert np.array_equal(a, b)


def test_named_access_moves_the_plant():
    sim = build({"world": {"type": "free"}, "operator": {"type": "none"}}, warn=False)
    sim.set_hand_force([3.0, 0.0])
    sim.advance(50)
    assert sim.signal(sim.last_row, "FH").tolist() == [3.0, 0.0]
    sim.set_gamma(0.25)
    assert sim.gamma == 0.25
    qm, qs = sim.joint_positions()
    assert qm.shape == qs.shape == (2,)
    assert sim.target_position().shape == (2,)


def _top_level_imports(path: Path, package: Path) -> set[str]:
    """Modules of teleop_gym that a module imports at its top level (not in functions)."""
    tree = ast.parse(path.read_text())
    found = set()
    for node in tree.body:
        if (
            isinstance(node, ast.ImportFrom)
            and node.module
            and node.module.startswith("teleop_gym")
        ):
            found.add(node.module)
            for alias in node.names:  # `from teleop_gym.world import fields` imports a module
                candidate = f"{node.module}.{alias.name}"
                if (package.parent / (candidate.replace(".", "/") + ".py")).exists():
                    found.add(candidate)
        elif isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.startswith("teleop_gym")}
    return found


def test_no_import_circles():
    package = Path(teleop_gym.__file__).parent
    graph = {}
    for path in package.rglob("*.py"):
        name = path.relative_to(package.parent).with_suffix("").as_posix().replace("/", ".")
        name = name.removesuffix(".__init__")
        graph[name] = {m for m in _top_level_imports(path, package) if m != name}

    # a package imports its own submodules through __init__: that edge is not a circle
    def parents(m):
        parts = m.split(".")
        return {".".join(parts[:i]) for i in range(1, len(parts))}

    state, cycle = {}, []

    def visit(node, stack):
        state[node] = "open"
        for dep in graph.get(node, ()):
            if dep in parents(node):
                continue
            if state.get(dep) == "open":
                cycle.append(stack + [node, dep])
            elif dep not in state:
                visit(dep, stack + [node])
        state[node] = "done"

    for node in sorted(graph):
        if node not in state:
            visit(node, [])
    assert not cycle, cycle


def test_configs_ship_with_the_package():
    from teleop_gym.core.resources import config_dir, config_names

    assert {"mif", "umif", "spsd"} <= set(config_names("paper"))
    assert {"groove", "wall", "obstacles", "puck"} <= set(config_names("worlds"))
    assert (config_dir() / "envs").is_dir()


def test_nothing_cites_a_file_outside_the_repository():
    import re
    import subprocess

    root = Path(teleop_gym.__file__).parent.parent
    if not (root / ".git").exists():
        pytest.skip("not a checkout")
    listed = subprocess.run(
        ["git", "ls-files"], cwd=root, capture_output=True, text=True, check=True
    ).stdout.split()
    # the planning documents users do not have (spelled in pieces so this line is no hit)
    names = ("shar" + "ed/", r"\bSP" + r"EC(\.md| [0-9])", r"\bDES" + r"IGN\b")
    pattern = re.compile("|".join(names))
    hits = []
    for name in listed:
        path = root / name
        if path.suffix in (".py", ".md", ".yaml", ".toml") and path.is_file():
            for number, line in enumerate(path.read_text().splitlines(), 1):
                if pattern.search(line):
                    hits.append(f"{name}:{number}")
    assert not hits, hits[:20]


def test_warnings_stay_quiet_for_the_new_names():
    with warnings.catch_warnings():
        warnings.simplefilter("error", DeprecationWarning)
        for env_id in teleop_gym.ENV_IDS:
            gym.make(env_id).reset(seed=0)
