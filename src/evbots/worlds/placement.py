"""Random initial placement of robots and goals (docs/worlds.md, dissertation 5.3.2).

Objects are placed uniformly at random in free space, robots with uniform random
headings. **Decision** (docs/worlds.md): every object is clear of walls by at least
``wall_clearance`` (1 in), of every other object by at least ``object_clearance`` (2 in),
and each robot is at least ``goal_distance`` (24 in) from the opponent goal, so no game is
won at step 0. Goals are placed first (red, green), then the robots in move order
``[red0, green0, red1, green1]``; each object is drawn by rejection sampling from the
explicit generator, so a placement depends only on the generator's state.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from evbots.simulation.geometry import disc_overlaps_walls
from evbots.simulation.params import GOAL_RADIUS, ROBOT_RADIUS, ROBOTS_PER_TEAM
from evbots.worlds.format import WorldError
from evbots.worlds.world import World

WALL_CLEARANCE = 1.0
OBJECT_CLEARANCE = 2.0
GOAL_DISTANCE = 24.0
MAX_TRIES_PER_OBJECT = 20_000
MAX_RESTARTS = 50


class PlacementError(RuntimeError):
    """No placement satisfying the clearances could be found in the world."""


@dataclass(frozen=True, eq=False)
class Placement:
    """Initial state of one game.

    Attributes:
        robots: float64 ``(2 * robots_per_team, 3)``: x, y, heading (radians) in move order
            ``[red0, green0, red1, green1, ...]``; team of robot ``k`` is ``k % 2``.
        goals: float64 ``(2, 2)``: the red goal, then the green goal.
    """

    robots: np.ndarray
    goals: np.ndarray

    def __eq__(self, other: object) -> bool:
        return (isinstance(other, Placement) and np.array_equal(self.robots, other.robots)
                and np.array_equal(self.goals, other.goals))

    __hash__ = None  # type: ignore[assignment]  # unhashable, as __eq__ compares arrays


def _free_point(world: World, rng: np.random.Generator, radius: float,
                placed: list[tuple[float, float, float]],
                far_from: tuple[float, float] | None,
                tries: int = MAX_TRIES_PER_OBJECT) -> tuple[float, float] | None:
    walls, c = world.walls, world.cell_size
    for _ in range(tries):
        x = rng.uniform(0.0, world.width)
        y = rng.uniform(0.0, world.height)
        if disc_overlaps_walls(walls, c, x, y, radius + WALL_CLEARANCE):
            continue
        if any((x - px) ** 2 + (y - py) ** 2 < (radius + pr + OBJECT_CLEARANCE) ** 2
               for px, py, pr in placed):
            continue
        if far_from is not None and (x - far_from[0]) ** 2 + (y - far_from[1]) ** 2 \
                < GOAL_DISTANCE ** 2:
            continue
        return x, y
    return None


def random_placement(world: World, rng: np.random.Generator,
                     robots_per_team: int = ROBOTS_PER_TEAM,
                     robot_radius: float = ROBOT_RADIUS,
                     goal_radius: float = GOAL_RADIUS, *,
                     tries: int = MAX_TRIES_PER_OBJECT,
                     restarts: int = MAX_RESTARTS) -> Placement:
    """Draw one initial placement from ``rng`` (docs/worlds.md), with at most ``tries`` draws per
    object and ``restarts`` fresh starts.

    Raises:
        PlacementError: the world has no room for the objects.
    """
    for _ in range(restarts):
        placed: list[tuple[float, float, float]] = []
        goals = []
        for _team in range(2):
            p = _free_point(world, rng, goal_radius, placed, None, tries)
            if p is None:
                break
            goals.append(p)
            placed.append((p[0], p[1], goal_radius))
        if len(goals) < 2:
            continue
        robots = []
        for k in range(2 * robots_per_team):
            opponent_goal = goals[1 - k % 2]
            p = _free_point(world, rng, robot_radius, placed, opponent_goal, tries)
            if p is None:
                break
            heading = rng.uniform(-np.pi, np.pi)
            robots.append((p[0], p[1], heading))
            placed.append((p[0], p[1], robot_radius))
        if len(robots) == 2 * robots_per_team:
            return Placement(robots=np.array(robots, dtype=np.float64),
                             goals=np.array(goals, dtype=np.float64))
    raise PlacementError(f"world {world.name!r}: no room to place {2 * robots_per_team} robots "
                         "and 2 goals with the required clearances")


def _surely_no_room(world: World) -> bool:
    """A quick sufficient test that no placement exists (so a hopeless world is refused
    in milliseconds, not after a million rejected draws).

    For a point in free cell ``c``, its clearance from the walls is at most the distance
    between the centres of ``c`` and the nearest wall cell plus half the cell's diagonal
    (scipy's exact Euclidean distance transform gives the former). No point clears a goal's
    radius plus the wall clearance: no room. Robots must also lie ``GOAL_DISTANCE`` from
    the opponent goal, so the region where objects fit must be at least that wide.
    """
    # local: SciPy takes 1.5 s to import, needed only here
    from scipy.ndimage import distance_transform_edt

    c = world.cell_size
    padded = np.pad(~world.walls, 1, constant_values=False)  # outside the map is wall
    bound = distance_transform_edt(padded)[1:-1, 1:-1] * c + 0.5 * np.sqrt(2.0) * c
    fits = (bound >= GOAL_RADIUS + WALL_CLEARANCE) & ~world.walls
    if not fits.any():
        return True
    jj, ii = np.nonzero(bound >= ROBOT_RADIUS + WALL_CLEARANCE)
    span = np.hypot((ii.max() - ii.min() + 1) * c, (jj.max() - jj.min() + 1) * c)
    return bool(span < GOAL_DISTANCE)


#: Draws per object and restarts :func:`check_room` allows: a world whose placement is not
#: found within them is refused (in well under a second) as having too little room; every
#: built-in world places its objects within a few dozen draws.
CHECK_TRIES, CHECK_RESTARTS = 1000, 3


def check_room(world: World, path: str | None = None) -> None:
    """Refuse a world with no (or too little) room for the objects of a game (a
    :class:`WorldError`): none can exist (:func:`_surely_no_room`), or seed 0 finds no
    placement within :data:`CHECK_TRIES` draws per object and :data:`CHECK_RESTARTS`
    restarts."""
    try:
        if _surely_no_room(world):
            raise PlacementError(world.name)
        random_placement(world, np.random.default_rng(0), tries=CHECK_TRIES,
                         restarts=CHECK_RESTARTS)
    except PlacementError:
        raise WorldError(f"{path or world.name}: no room for 4 robots and 2 goals (each clear "
                         f"of walls by {WALL_CLEARANCE:g} in, of each other by "
                         f"{OBJECT_CLEARANCE:g} in, robots {GOAL_DISTANCE:g} in from the "
                         "opponent goal)") from None
