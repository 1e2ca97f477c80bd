"""The world interface: each tick, F_E on the slave from its position and velocity.

A world hands the plant an *environment vector* ``[k_e, b_e, f0x, f0y]``, the force
law ``F_E = -k_e xs - b_e xs' + f0`` that acts continuously inside the tick's RK4
step (:mod:`teleop_gym.plant`).  A static world (free space, a spring field) keeps
one vector, so the loop runs many ticks per kernel call; a pymunk scene sets the
vector from its proxy every tick (a virtual coupling to a proxy held over the
tick is exactly such a law) and then steps its space with the opposite force.
"""

from __future__ import annotations

import numpy as np

from teleop_gym.sim import COLUMN, Simulation

XS = [COLUMN["xs_x"], COLUMN["xs_y"]]
XS_DOT = [COLUMN["xs_dot_x"], COLUMN["xs_dot_y"]]


class World:
    """Base class: a static world with a fixed environment vector."""

    name = "world"
    static = True

    def reset(self, rng: np.random.Generator | None = None, start=None) -> None:
        """Rebuild the world's state (a pymunk scene rebuilds its space, its proxy at
        ``start``, the slave's position)."""

    def environment_vector(self) -> np.ndarray:
        """The force law for the coming tick: ``[k_e, b_e, f0x, f0y]``."""
        raise NotImplementedError

    def force(self, xs, xs_dot) -> np.ndarray:
        """F_E [N] on a slave at (xs, xs') under this tick's force law."""
        k_e, b_e, f0x, f0y = self.environment_vector()
        return np.array(
            [-k_e * xs[0] - b_e * xs_dot[0] + f0x, -k_e * xs[1] - b_e * xs_dot[1] + f0y]
        )

    def react(self, xs: np.ndarray, xs_dot: np.ndarray, dt: float) -> None:
        """Advance the world over the tick the slave just made (from its state at the
        tick's start, which is what F_E used)."""

    def drawables(self) -> list[tuple]:
        """Shapes for the renderer: ("segment", a, b, radius), ("disc", c, r, kind)."""
        return []

    def info(self) -> dict:
        return {}


def advance_with_world(sim: Simulation, world: World, count: int, log: np.ndarray) -> int:
    """Run ``count`` ticks of ``sim`` in ``world``; returns the ticks done."""
    if world.static:
        sim.environment[:] = world.environment_vector()
        return sim.advance(count, log)
    for k in range(count):
        sim.environment[:] = world.environment_vector()
        if sim.advance(1, log[k : k + 1]) == 0:
            return k
        world.react(log[k, XS], log[k, XS_DOT], sim.dt)
    return count


WORLD_TYPES = ("free", "paper_spring")


def make_world(kind: str, contour=None, **options) -> World:
    """A world by type: ``free``, ``paper_spring`` or a scene name of configs/worlds/."""
    from teleop_gym.world.fields import FreeSpace, SpringField
    from teleop_gym.world.pymunk_scene import PymunkScene, scene_names

    if kind == "free":
        return FreeSpace()
    if kind == "paper_spring":
        return SpringField(options.get("stiffness", 0.3), options.get("damping", 0.18))
    if kind in scene_names():
        return PymunkScene.from_name(kind, contour=contour, **options)
    raise ValueError(f"unknown world {kind!r}; known worlds: {list(WORLD_TYPES) + scene_names()}")
