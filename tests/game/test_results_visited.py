"""The results carry each team's visited 6-inch cells (``GameResults.visited``), the set
that ``cells`` counts, the same from the fused kernel and the step loop."""

from __future__ import annotations

import numpy as np

from evbots.game.engine import play_matches
from evbots.game.types import COVERAGE_CELL, cell_code
from evbots.networks import initial_network
from evbots.worlds import load_world, random_placement


def _games(n=6, seed=3):
    world = load_world("test1")
    rng = np.random.default_rng(seed)
    ps = [random_placement(world, rng) for _ in range(n)]
    robots = np.stack([p.robots for p in ps])
    goals = np.stack([p.goals for p in ps])
    nets = [initial_network(np.random.default_rng(s)) for s in (1, 2)]
    return world, robots, goals, nets


def test_visited_is_the_set_cells_counts_and_holds_every_recorded_centre():
    world, robots, goals, nets = _games()
    n = robots.shape[0]
    out = play_matches(world, robots, goals, nets, np.zeros(n, int), np.ones(n, int), 60,
                       np.arange(n, dtype=np.uint64) + 7, record=True)
    res, rec = out.results, out.record
    assert res.visited is not None and res.visited.dtype == np.bool_
    np.testing.assert_array_equal(res.visited.sum(axis=2), res.cells)
    # the grid of the world's extent, its far edge included (a centre on it stays in)
    nx = int(np.floor(world.width / COVERAGE_CELL)) + 1
    ny = int(np.floor(world.height / COVERAGE_CELL)) + 1
    assert res.visited.shape == (n, 2, nx * ny)
    for g in range(n):
        for k in range(4):
            t_end = int(res.steps[g]) + 1
            codes = cell_code(rec.poses[g, :t_end, k, 0], rec.poses[g, :t_end, k, 1], nx, ny)
            assert res.visited[g, k % 2, codes].all()
