"""docs/model.md 8: the virtual environment, felt through the virtual coupling."""

import warnings

import gymnasium as gym
import numpy as np
import pytest

import teleop_gym  # noqa: F401
from teleop_gym.controllers import ConditionWarning
from teleop_gym.world import make_world, scene_names
from teleop_gym.world.pymunk_scene import PymunkScene, coupling_conditions

CONTROLLERS = ["mif", "umif", "spsd"]


def press(controller, force, seconds, world="wall", **config):
    """Push straight up (+y) from the top of the circle; per-step F_E and world info."""
    env = gym.make(
        "TeleopGym/ContourFollowing-v0",
        config={"controller": controller, "world": {"type": world}, **config},
    ).unwrapped
    env.reset(seed=0)
    forces, infos = [], []
    action = np.array([0.0, force / env.config["max_hand_force"]])
    for _ in range(int(seconds / env.config["dt_agent"])):
        _, _, terminated, _, info = env.step(action)
        assert not terminated, info.get("termination_reason")
        forces.append(info["F_E"])
        infos.append(info["world"])
    return env, np.array(forces), infos


def test_scenes_are_listed():
    assert {"groove", "wall", "obstacles", "puck"} <= set(scene_names())
    with pytest.raises(ValueError, match="known worlds"):
        make_world("moon")


@pytest.mark.kernels
@pytest.mark.parametrize("controller", CONTROLLERS)
def test_pressing_into_the_wall_settles_to_the_hand_force(controller):
    env, forces, infos = press(controller, 5.0, 6.0)
    settled = forces[-50:]  # the last second
    magnitude = np.linalg.norm(settled, axis=1)
    assert np.all(np.abs(magnitude - 5.0) < 0.05)  # within 1 %
    assert np.all(settled[:, 1] < 0)  # the wall pushes down on the slave
    assert env.world.max_penetration < 1e-3
    print(
        f"{controller}: |F_E| = {magnitude.mean():.4f} N, ripple "
        f"{np.ptp(magnitude):.2e} N, max penetration {env.world.max_penetration:.2e} m"
    )


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_a_slave_held_in_contact_does_not_oscillate_more_and_more(controller):
    env, forces, _ = press(controller, 5.0, 10.0)
    magnitude = np.linalg.norm(forces, axis=1)
    middle, late = magnitude[250:350], magnitude[400:500]  # [5, 7] s and [8, 10] s
    assert np.ptp(late) <= 1.1 * np.ptp(middle) + 1e-3
    energy = env.world.proxy_energy(env.sim.slave_position())
    assert energy < 0.5 * 5.0**2 / env.world.stiffness * 1.1  # the spring's static energy


@pytest.mark.kernels
def test_sliding_along_the_groove_gives_a_normal_and_a_bounded_tangential_force():
    env = gym.make("TeleopGym/ContourFollowing-v0", config={"world": {"type": "groove"}}).unwrapped
    obs, _ = env.reset(seed=0)
    normals, tangentials = [], []
    for k in range(250):
        tangent = obs[13:15]
        outward = np.array([tangent[1], -tangent[0]])
        obs, _, terminated, _, info = env.step(0.3 * tangent + 0.3 * outward)
        assert not terminated
        if k >= 100:
            normals.append(info["F_E"] @ -outward)
            tangentials.append(info["F_E"] @ tangent)
    normals, tangentials = np.array(normals), np.array(tangentials)
    assert normals.min() > 1.0  # the outer wall pushes back inward
    assert np.abs(tangentials).max() < 0.5 * normals.mean()  # friction-sized drag
    assert info["metrics"]["progress_laps"] > 0.05  # and it slides


@pytest.mark.kernels
@pytest.mark.parametrize("world", ["wall", "obstacles"])
def test_the_proxy_never_tunnels_at_the_largest_hand_force(world):
    env = gym.make(
        "TeleopGym/ContourFollowing-v0",
        config={"world": {"type": world}, "termination": {"max_contact_force": 1e3}},
    ).unwrapped
    env.reset(seed=0)
    direction = np.array([0.0, 1.0]) if world == "wall" else np.array([0.7071, 0.7071])
    for _ in range(150):
        _, _, terminated, _, info = env.step(direction)
        if terminated:
            break
        proxy = info["world"]["proxy_position"]
        if world == "wall":
            assert proxy[1] < 1.0 + 1e-3
    assert env.world.max_penetration < 1e-3


def test_same_seed_same_contact_history():
    def history():
        env = gym.make(
            "TeleopGym/ContourFollowing-v0",
            config={"world": {"type": "puck"}, "velocity_field": {"gamma": 1.0}},
        ).unwrapped
        env.reset(seed=4)
        rng = np.random.default_rng(4)
        out = []
        for a in rng.uniform(-0.3, 0.3, (200, 2)):
            _, _, terminated, _, info = env.step(a)
            out.append(
                np.concatenate(
                    [info["world"]["contact_force"], info["F_E"], info["world"]["proxy_position"]]
                )
            )
            if terminated:
                break
        return np.array(out)

    a, b = history(), history()
    assert np.array_equal(a, b)
    assert np.abs(a[:, 0:2]).max() > 0  # the puck was touched


def test_default_coupling_meets_both_stability_conditions_and_a_bad_one_warns():
    for condition in coupling_conditions(500.0, 10.0, 0.05, 1e-3).values():
        assert condition["holds"], condition
    with pytest.warns(ConditionWarning, match="proxy_update"):
        PymunkScene.from_name("wall", dt=1e-3, proxy={"mass": 0.002})
    with pytest.warns(ConditionWarning, match="colgate_passivity"):
        PymunkScene.from_name("wall", dt=1e-3, coupling={"stiffness": 500.0, "damping": 0.1})


def test_breaking_the_proxy_condition_really_destabilises_the_proxy():
    """The condition is not vacuous: past it, the free proxy's update diverges."""
    energies = {}
    for mass in (0.05, 0.002):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ConditionWarning)
            scene = PymunkScene.from_name("wall", dt=1e-3, proxy={"mass": mass})
        scene.reset(start=(0.0, 0.5))
        xs = np.array([0.01, 0.5])
        for _ in range(200):
            scene.react(xs, np.zeros(2), 1e-3)
        energies[mass] = scene.proxy_energy(xs)
    assert energies[0.05] < 1e-3
    assert energies[0.002] > 1.0


@pytest.mark.kernels
def test_umif_never_sees_the_measured_force_and_mif_does():
    """UMIF's observation carries the observer's estimate, MIF's the measurement."""
    for controller in ("mif", "umif"):
        env, _, _ = press(controller, 5.0, 3.0)
        row = env.last_row
        _, seen = env.sim.observed_forces(row)
        measured = env.sim.signal(row, "FE")
        if controller == "mif":
            assert np.array_equal(seen, measured)
        else:
            assert not np.array_equal(seen, measured)
            # an estimate within the observer's sampled-sgn ripple (docs/model.md 7: < 0.9 N)
            assert np.linalg.norm(seen - measured) < 0.9


@pytest.mark.kernels
def test_world_force_is_the_law_the_plant_integrates():
    from teleop_gym.simulation.sim import COLUMN

    env, _, _ = press("mif", 5.0, 1.0)
    world, row = env.world, env.last_row
    xs = row[[COLUMN["xs_x"], COLUMN["xs_y"]]]
    xs_dot = row[[COLUMN["xs_dot_x"], COLUMN["xs_dot_y"]]]
    # the law of the coming tick, at the last logged slave state, against the coupling itself
    p, v = np.array(world.proxy.position), np.array(world.proxy.velocity)
    expected = -world.stiffness * (xs - p) - world.damping * (xs_dot - v)
    assert np.allclose(world.force(xs, xs_dot), expected)
    spring = make_world("paper_spring")
    assert np.allclose(spring.force([1.0, 2.0], [0.5, 0.0]), [-0.3 - 0.09, -0.6])


def _scene_episode(world, controller, python_tick, steps, seed, action, **config):
    """Per step: observation, reward, F_E, proxy, contact force, penetration."""
    env = gym.make(
        "TeleopGym/ContourFollowing-v0",
        config={"controller": controller, "world": {"type": world}, **config},
    ).unwrapped
    env.reset(seed=seed)
    env.world.python_tick = python_tick
    rng = np.random.default_rng(seed)
    rows = []
    for k in range(steps):
        obs, reward, terminated, truncated, info = env.step(action(rng, k))
        w = info["world"]
        rows.append(
            np.concatenate(
                [
                    obs,
                    [reward, w["penetration"], w["max_penetration"], env.sim.ticks],
                    info["F_E"],
                    w["proxy_position"],
                    w["contact_force"],
                    env.sim.last_row,  # every logged signal of the step's last tick
                ]
            )
        )
        if terminated or truncated:
            break
    return env, np.array(rows)


def _needs_compiled_scenes():
    import os
    import sys

    from teleop_gym.world.chipmunk import bridge

    if os.environ.get("NUMBA_DISABLE_JIT", "0") not in ("", "0") or sys.platform == "win32":
        pytest.skip("the compiled scene tick needs numba's JIT and a System V / AArch64 ABI")
    assert bridge() is not None  # its round trip against pymunk's API passed


def test_the_round_trip_that_guards_the_compiled_scene_tick_can_fail():
    """Chipmunk's functions at the wrong addresses (position and velocity swapped) give
    other numbers than pymunk's API: the guard would fall back to the Python tick."""
    from teleop_gym.world import chipmunk

    _needs_compiled_scenes()
    functions = chipmunk.bridge()
    assert chipmunk._round_trip(functions)
    swapped = functions.copy()
    swapped[chipmunk.A_GET_POSITION] = functions[chipmunk.A_GET_VELOCITY]
    swapped[chipmunk.A_GET_VELOCITY] = functions[chipmunk.A_GET_POSITION]
    assert not chipmunk._round_trip(swapped)


SCENE_CASES = [
    ("wall", lambda rng, k: np.array([0.0, 0.5])),  # pressed into the wall
    ("groove", lambda rng, k: np.array([0.6, 0.6]) * np.sign(np.sin(0.05 * k))),
    ("puck", lambda rng, k: rng.uniform(-0.3, 0.3, 2)),  # the case that touches the puck
]


@pytest.mark.parametrize("controller", CONTROLLERS)
@pytest.mark.parametrize("world, action", SCENE_CASES, ids=[c[0] for c in SCENE_CASES])
def test_the_compiled_scene_tick_equals_the_python_tick_bit_for_bit(world, action, controller):
    """teleop_gym.world.chipmunk: the ticks of a step in one compiled call make the same
    calls into Chipmunk as the Python tick: proxy, forces and contacts to the bit."""
    _needs_compiled_scenes()
    config = {"velocity_field": {"gamma": 1.0}} if world == "puck" else {}
    env, compiled = _scene_episode(world, controller, False, 250, 4, action, **config)
    assert env.world.compiled() is not None  # the compiled tick ran
    _, python = _scene_episode(world, controller, True, 250, 4, action, **config)
    assert compiled.shape == python.shape and len(compiled) > 200
    assert np.array_equal(compiled, python)
    assert np.abs(compiled[:, -2:]).max() > 0.1  # there were contacts to compare
