"""Virtual environments that supply F_E on the slave (SPEC 8).

``free`` (F_E = 0), ``paper_spring`` ([TMDB] (185)) and the pymunk scenes of
``configs/worlds/`` (a proxy disc joined to the slave by a virtual coupling).
"""

from teleop_gym.world.base import WORLD_TYPES, World, advance_with_world, make_world
from teleop_gym.world.fields import FreeSpace, SpringField
from teleop_gym.world.pymunk_scene import PymunkScene, scene_names

__all__ = [
    "WORLD_TYPES",
    "FreeSpace",
    "PymunkScene",
    "SpringField",
    "World",
    "advance_with_world",
    "make_world",
    "scene_names",
]
