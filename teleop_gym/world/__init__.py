"""Virtual environments that supply F_E on the slave (docs/worlds.md), by name.

``free`` (F_E = 0), ``paper_spring`` ([TMDB] (185)) and the pymunk scenes of
``configs/worlds/`` (a proxy disc joined to the slave by a virtual coupling).

May import: core, model, controllers (a scene binds a controller's tick into its loop).
"""

from __future__ import annotations

from teleop_gym.world.base import World
from teleop_gym.world.fields import (
    PAPER_SPRING_DAMPING,
    PAPER_SPRING_STIFFNESS,
    FreeSpace,
    SpringField,
)

FIELD_WORLDS = ("free", "paper_spring")


def scene_names() -> list[str]:
    """The pymunk scenes shipped in ``configs/worlds/``."""
    from teleop_gym.core.resources import config_names

    return config_names("worlds")


def world_names() -> list[str]:
    return list(FIELD_WORLDS) + scene_names()


def make_world(kind: str, contour=None, dt: float = 1e-3, **options) -> World:
    """A world by name: ``free``, ``paper_spring`` (options ``stiffness``, ``damping``)
    or a scene of configs/worlds/ (option ``coupling``), around the task ``contour``."""
    if kind == "free":
        return FreeSpace()
    if kind == "paper_spring":
        return SpringField(**options)
    if kind in scene_names():
        from teleop_gym.world.pymunk_scene import PymunkScene

        return PymunkScene.from_name(kind, contour=contour, dt=dt, **options)
    raise ValueError(f"unknown world {kind!r}; known worlds: {world_names()}")


def __getattr__(name):  # the pymunk scene loads pymunk only when asked for
    if name == "PymunkScene":
        from teleop_gym.world.pymunk_scene import PymunkScene

        return PymunkScene
    raise AttributeError(name)


__all__ = [
    "FIELD_WORLDS",
    "PAPER_SPRING_DAMPING",
    "PAPER_SPRING_STIFFNESS",
    "FreeSpace",
    "PymunkScene",
    "SpringField",
    "World",
    "make_world",
    "scene_names",
    "world_names",
]
