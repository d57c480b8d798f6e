"""The start of a flocking game (dissertation 7.3.3; docs/tasks.md, "flock").

7.3.3: "many robots of two teams placed at random". A flocking game starts from the
game's ordinary placement (drawn from the game's seeded placement stream as in Capture the
Flag), changed by :func:`flock_start`, a pure function of that placement and the world,
as the foraging start is (:mod:`evbots.worlds.forage`):

* **No goals.** Both goals move to :data:`~evbots.worlds.forage.FAR_GOALS`, far outside
  every world: nothing captures, nothing sees them (the goal inputs read 1.0).
* **Every robot at random** (no groups): the ``n_robots`` robots (two teams, move order
  red0, green0, red1, green1, ...) are drawn one by one at uniformly random free points,
  each clear of the walls by ``WALL_CLEARANCE`` and of the robots before it by
  ``OBJECT_CLEARANCE`` (as every placed object, docs/worlds.md), with uniform random
  headings. A draw in which a team already starts gathered
  (:func:`~evbots.simulation.gathering.team_gathered_reference`) is drawn again, up to
  :data:`~evbots.worlds.placement.MAX_RESTARTS` times, so no game is won at step 1 by
  its start alone.

The draws come from a generator seeded by the placement's own numbers
(:func:`~evbots.worlds.forage.start_rng`), so every caller that places a game places a
flocking game with no change, and the same placement always starts the same game.
"""

from __future__ import annotations

import numpy as np

from evbots.simulation.gathering import team_gathered_reference
from evbots.simulation.params import ROBOT_RADIUS
from evbots.worlds.forage import FAR_GOALS, start_rng
from evbots.worlds.placement import MAX_RESTARTS, PlacementError, _free_point
from evbots.worlds.world import World

__all__ = ["flock_start"]


def _draw(world: World, rng: np.random.Generator, n_robots: int,
          robot_radius: float) -> np.ndarray:
    placed: list[tuple[float, float, float]] = []
    out = np.empty((n_robots, 3))
    for k in range(n_robots):
        p = _free_point(world, rng, robot_radius, placed, None)
        if p is None:
            raise PlacementError(f"world {world.name!r}: no room to place {n_robots} robots "
                                 "with the required clearances")
        out[k] = p[0], p[1], rng.uniform(-np.pi, np.pi)
        placed.append((p[0], p[1], robot_radius))
    return out


def flock_start(world: World, robots: np.ndarray, goals: np.ndarray, n_robots: int,
                gather_radius: float, robot_radius: float = ROBOT_RADIUS
                ) -> tuple[np.ndarray, np.ndarray]:
    """``(robots (n_robots, 3), goals (2, 2))`` of a flocking game from its placement
    ``robots``, ``goals`` (module docstring).

    Raises:
        PlacementError: the world has no room for the robots.
    """
    rng = start_rng(robots, goals)
    out = _draw(world, rng, n_robots, robot_radius)
    for _ in range(MAX_RESTARTS):
        if not any(team_gathered_reference(out, t, gather_radius) for t in (0, 1)):
            break
        out = _draw(world, rng, n_robots, robot_radius)
    return out, np.array(FAR_GOALS)
