"""Worlds (docs/worlds.md; dissertation 4.3, Fig 5.1, 6.1, 3.2): grid mazes, their text format,
the built-in worlds and random initial placement."""

from evbots.worlds.format import WorldError, format_world, parse_world, read_world_file
from evbots.worlds.placement import Placement, PlacementError, random_placement
from evbots.worlds.registry import (
    BUILTIN_WORLDS,
    TEST_WORLDS,
    TRAINING_SEQUENCE,
    builtin_description,
    load_world,
)
from evbots.worlds.world import World

__all__ = [
    "BUILTIN_WORLDS", "TEST_WORLDS", "TRAINING_SEQUENCE", "Placement", "PlacementError",
    "World", "WorldError", "builtin_description", "format_world", "load_world", "parse_world",
    "random_placement", "read_world_file",
]
