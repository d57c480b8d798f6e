"""Path distances around the walls (evbots.worlds.paths; docs/worlds.md, "Path
distances"): known answers in hand-built worlds."""

from __future__ import annotations

import numpy as np
import pytest

from evbots.simulation.params import ROBOT_RADIUS
from evbots.worlds.paths import free_cells, path_distance, path_distances
from evbots.worlds.placement import WALL_CLEARANCE
from evbots.worlds.world import World


def _open(n=40):
    return World("open", 1.0, np.zeros((n, n), dtype=bool))


def test_in_an_open_world_the_path_is_the_eight_direction_grid_distance():
    w = _open()
    assert path_distance(w, (10.5, 10.5), (30.5, 10.5)) == pytest.approx(20.0)
    assert path_distance(w, (10.5, 10.5), (30.5, 30.5)) == pytest.approx(20 * np.sqrt(2))
    # a knight's move: 1 diagonal and 1 straight step
    assert path_distance(w, (10.5, 10.5), (12.5, 11.5)) == pytest.approx(1 + np.sqrt(2))


def test_a_robot_fits_only_where_its_radius_and_the_clearance_clear_the_walls():
    free = free_cells(_open())
    margin = ROBOT_RADIUS + WALL_CLEARANCE
    # the edge of the map is a wall: the free band starts at the first cell whose centre
    # (at i + 0.5 in) is the robot's radius plus the clearance from it
    first = int(np.argmax(free[20]))
    assert first + 0.5 >= margin > first - 0.5
    assert free[20, first] and not free[20, first - 1]


def test_a_wall_with_a_door_makes_the_path_go_through_the_door():
    walls = np.zeros((60, 60), dtype=bool)
    walls[:, 29:31] = True           # a wall across the map at x = 29..31
    walls[45:57, 29:31] = False      # a door 12 in wide, centred at y = 51
    w = World("door", 1.0, walls)
    a, b = (15.5, 10.5), (45.5, 10.5)
    d = path_distance(w, a, b)
    # up to the door and back down: at least the two legs to the door's middle
    via_door = 2 * np.hypot(15.0, 40.5)
    assert d >= via_door - 3 and d > 3 * 30  # far longer than the 30 in straight line
    # no door: the two halves are apart
    shut = walls.copy()
    shut[:, 29:31] = True
    assert path_distance(World("shut", 1.0, shut), a, b) == np.inf


def test_distances_from_a_point_cover_every_free_cell_it_reaches():
    w = _open(30)
    d = path_distances(w, 15.5, 15.5)
    free = free_cells(w)
    assert np.isfinite(d[free]).all() and np.isinf(d[~free]).all()
    assert d[15, 15] == 0.0
