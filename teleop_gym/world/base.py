"""The world interface: each tick, the force law F_E on the slave obeys.

A world hands the plant a *force-law vector* ``[k_e, b_e, f0x, f0y]``, the law
``F_E = -k_e xs - b_e xs' + f0`` that acts continuously inside the tick's RK4
step (:mod:`teleop_gym.model.plant`).  A static world (free space, a spring field) keeps
one vector, so the loop runs many ticks per kernel call; a pymunk scene sets the
vector from its proxy every tick (a virtual coupling to a proxy held over the
tick is exactly such a law) and then steps its space with the opposite force.
The simulator (:class:`teleop_gym.simulation.sim.Simulation`) does that exchange.
"""

from __future__ import annotations

import numpy as np


class World:
    """Base class: a static world with a fixed force law."""

    name = "world"
    static = True

    def reset(self, rng: np.random.Generator | None = None, start=None) -> None:
        """Rebuild the world's state (a pymunk scene rebuilds its space, its proxy at
        ``start``, the slave's position)."""

    def force_law(self) -> np.ndarray:
        """The force law for the coming tick: ``[k_e, b_e, f0x, f0y]``."""
        raise NotImplementedError

    def force(self, xs, xs_dot) -> np.ndarray:
        """F_E [N] on a slave at (xs, xs') under this tick's force law."""
        k_e, b_e, f0x, f0y = self.force_law()
        return np.array(
            [-k_e * xs[0] - b_e * xs_dot[0] + f0x, -k_e * xs[1] - b_e * xs_dot[1] + f0y]
        )

    def react(self, xs: np.ndarray, xs_dot: np.ndarray, dt: float) -> None:
        """Advance the world over the tick the slave just made (from its state at the
        tick's start, which is what F_E used)."""

    def compiled(self):
        """(state, addresses) for a compiled tick of a scene that has one (a pymunk
        scene, :mod:`teleop_gym.world.chipmunk`), else None."""
        return None

    def drawables(self) -> list[tuple]:
        """Shapes for the renderer: ("segment", a, b, radius), ("disc", c, r, kind)."""
        return []

    def info(self) -> dict:
        return {}
