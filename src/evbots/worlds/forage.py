"""The start of a foraging game (dissertation 7.3.3; docs/tasks.md, "forage").

A foraging game starts from the game's ordinary placement (:func:`~.placement.
random_placement`, drawn from the game's seeded placement stream as in Capture the Flag),
changed by :func:`forage_start`, a pure function of that placement and the world:

* **No goals.** Both goals move to :data:`FAR_GOALS`, far outside every world, beyond
  every sensor's range and every robot's reach: nothing captures, nothing sees them (the
  goal inputs read 1.0, "nothing seen").
* **Teams start as groups** (7.3.3: "Robots would start in a group"): each team's first
  robot (red0, green0) keeps its place; its second robot (red1, green1) is drawn within
  ``group_radius`` of the first, clear of the walls and the other robots by the
  placement's clearances; where no such point is found in :data:`GROUP_TRIES` draws it
  keeps its own place. Headings are the placement's.
* **Food.** ``n_food`` items at random free positions: each clear of the walls by
  ``WALL_CLEARANCE`` and of the robots and the other items by ``OBJECT_CLEARANCE``
  (as every placed object, docs/worlds.md), by rejection sampling.

The draws come from a generator seeded by the placement's own numbers (its 64-bit
floats as 32-bit words), so a game's food follows from its placement: every caller that
places a game (tournaments, evaluation, the environments, the league, the web app) places
its food, with no change, and the same placement always has the same food.
"""

from __future__ import annotations

import numpy as np

from evbots.simulation.geometry import disc_overlaps_walls
from evbots.simulation.params import ROBOT_RADIUS
from evbots.worlds.placement import (
    MAX_TRIES_PER_OBJECT,
    OBJECT_CLEARANCE,
    WALL_CLEARANCE,
    PlacementError,
)
from evbots.worlds.world import World

__all__ = ["FAR_GOALS", "GROUP_TRIES", "forage_start", "start_rng"]

#: Where a foraging game's goals are: far outside every world (module docstring).
FAR_GOALS = np.array([[-1.0e5, -1.0e5], [-1.0e5, -2.0e5]])
FAR_GOALS.setflags(write=False)
#: Draws for a team's second robot near its first before it keeps its own place.
GROUP_TRIES = 2000


def start_rng(robots: np.ndarray, goals: np.ndarray) -> np.random.Generator:
    """The generator of a game's foraging start: seeded by the placement's numbers."""
    words = np.concatenate([np.ascontiguousarray(robots, dtype=np.float64).ravel(),
                            np.ascontiguousarray(goals, dtype=np.float64).ravel()])
    return np.random.default_rng(words.view(np.uint32))


def _clear(world: World, x: float, y: float, r: float,
           placed: list[tuple[float, float, float]]) -> bool:
    if disc_overlaps_walls(world.walls, world.cell_size, x, y, r + WALL_CLEARANCE):
        return False
    return all((x - px) ** 2 + (y - py) ** 2 >= (r + pr + OBJECT_CLEARANCE) ** 2
               for px, py, pr in placed)


def _near_point(world: World, rng: np.random.Generator, cx: float, cy: float,
                radius: float, r: float,
                placed: list[tuple[float, float, float]]) -> tuple[float, float] | None:
    for _ in range(GROUP_TRIES):
        d = radius * np.sqrt(rng.uniform(0.0, 1.0))
        a = rng.uniform(-np.pi, np.pi)
        x, y = cx + d * np.cos(a), cy + d * np.sin(a)
        if _clear(world, x, y, r, placed):
            return float(x), float(y)
    return None


def forage_start(world: World, robots: np.ndarray, goals: np.ndarray, n_food: int,
                 food_radius: float, group_radius: float,
                 robot_radius: float = ROBOT_RADIUS
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(robots (4, 3), goals (2, 2), food (n_food, 2))`` of a foraging game from its
    placement ``robots (4, 3)`` (move order red0, green0, red1, green1), ``goals (2, 2)``
    (module docstring).

    Raises:
        PlacementError: the world has no room for the food.
    """
    rng = start_rng(robots, goals)
    out = np.array(robots, dtype=np.float64)
    placed = [(float(out[0, 0]), float(out[0, 1]), robot_radius),
              (float(out[1, 0]), float(out[1, 1]), robot_radius)]
    for k in (2, 3):  # each team's second robot near its first
        lead = out[k - 2]
        p = _near_point(world, rng, float(lead[0]), float(lead[1]), group_radius,
                        robot_radius, placed)
        if p is not None:
            out[k, 0], out[k, 1] = p
        placed.append((float(out[k, 0]), float(out[k, 1]), robot_radius))
    food = np.empty((n_food, 2))
    for i in range(n_food):
        for _ in range(MAX_TRIES_PER_OBJECT):
            x = float(rng.uniform(0.0, world.width))
            y = float(rng.uniform(0.0, world.height))
            if _clear(world, x, y, food_radius, placed):
                break
        else:
            raise PlacementError(f"world {world.name!r}: no room to place {n_food} food "
                                 "items with the required clearances")
        food[i] = x, y
        placed.append((x, y, food_radius))
    return out, np.array(FAR_GOALS), food
