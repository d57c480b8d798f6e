"""``fitness.displacement = "path"``: mode 1's d read as how far the team got around the
walls, d = D · min(1, p / P) (docs/evolution.md, "Progress around the walls as d"), in
:func:`path_displacement`, in :func:`path_map` and as the run uses it (ask/tell on
the real engine, checked against the games' recorded centres)."""

from __future__ import annotations

import numpy as np
import pytest
from evo_fakes import small_config

from evbots.evolution.fitness import path_displacement
from evbots.evolution.run import Evolution, genome_ops_for
from evbots.evolution.tournament import path_map
from evbots.game.engine import play_games, play_matches
from evbots.game.types import cell_code, cover_grid, play_batches
from evbots.worlds.paths import path_distances
from evbots.worlds.world import World

D = 72.0


def test_path_displacement_is_the_farthest_visited_cell_over_the_farthest_point():
    visited = np.zeros((2, 2, 4), dtype=bool)
    visited[0, 0, [0, 2]] = True     # game 0, red: cells 0 and 2
    visited[0, 1, [1]] = True        # game 0, green: cell 1
    visited[1, 0, [3]] = True        # game 1, red: cell 3, unreachable (inf): counts 0
    dist = np.array([[0.0, 10.0, 30.0, np.inf], [5.0, 50.0, 0.0, 20.0]])
    farthest = np.array([60.0, 100.0])
    d = path_displacement(visited, dist, farthest, D)
    np.testing.assert_allclose(d, [[D * 30 / 60, D * 50 / 100], [0.0, 0.0]])
    # capped at D
    assert path_displacement(visited, dist * 10, farthest, D)[0, 0] == D
    with pytest.raises(ValueError, match="D must be > 0"):
        path_displacement(visited, dist, farthest, 0.0)


def test_the_team_map_is_the_nearest_start_s_path_distance_cell_by_cell():
    world = World("open", 1.0, np.zeros((36, 36), dtype=bool))
    # red's robots (0 and 2) at (6.5, 6.5) and (30.5, 30.5); green's elsewhere
    robots = np.array([[6.5, 6.5, 0.0], [18.5, 6.5, 0.0], [30.5, 30.5, 0.0], [6.5, 30.5, 0.0]])
    nx, ny = cover_grid(world.width, world.height)
    cells, farthest = path_map(world, robots)
    assert cells.shape == (2, nx * ny) and farthest.shape == (2,)
    each = np.minimum(path_distances(world, 6.5, 6.5), path_distances(world, 30.5, 30.5))
    assert farthest[0] == pytest.approx(float(each[np.isfinite(each)].max()))
    # the 6-inch cell (1, 1) holds red's robot 0's 1-inch cell: distance 0
    assert cells[0, 1 * ny + 1] == 0.0
    # the cell (2, 4) is the smallest over its 1-inch cells of either start's distance
    block = each[24:30, 12:18]
    assert cells[0, 2 * ny + 4] == pytest.approx(float(block[np.isfinite(block)].min()))
    assert np.isinf(cells[0, 6 * ny + 6])  # the grid's edge row: no cell a robot fits on
    # green's map is from green's own starts
    assert cells[1, 3 * ny + 1] == 0.0 and cells[0, 3 * ny + 1] > 0.0


def test_a_run_on_the_real_engine_scores_its_losers_from_how_far_they_got_by_path():
    cfg = small_config(fitness={"displacement": "path"}, max_steps=40, population_size=4)
    ops = genome_ops_for(cfg)
    evo = Evolution(cfg, ops, Evolution.initial_state(cfg, ops))
    asked = evo.ask()
    nets = evo.networks()  # this generation's (tell breeds the next)
    results = play_batches(play_games, nets, list(asked))
    record = evo.tell(asked, results)
    world = evo.world()
    half = world.greatest_dimension / 2.0
    nx, ny = cover_grid(world.width, world.height)
    f1 = []
    for batch, tour, res in zip(asked, asked.tournaments, results, strict=True):
        robots, goals = batch.placement.robots, batch.placement.goals
        maps, farthest = path_map(world, robots)
        n = tour.n_games
        # the same games replayed with their centres recorded
        out = play_matches(world, np.repeat(robots[None], n, 0), np.repeat(goals[None], n, 0),
                           nets, batch.red_net, batch.green_net, cfg.max_steps,
                           batch.seeds, record=True)
        np.testing.assert_array_equal(out.results.displacement, res.displacement)
        g = np.arange(n)
        team = tour.focal_team.astype(int)
        d = np.zeros(n)
        for i in range(n):
            t = team[i]
            dist, far = maps[t], farthest[t]
            poses = out.record.poses[i, : int(res.steps[i]) + 1, t::2]
            codes = cell_code(poses[..., 0].ravel(), poses[..., 1].ravel(), nx, ny)
            reach = dist[codes]
            p = float(reach[np.isfinite(reach)].max(initial=0.0))
            d[i] = half * min(1.0, p / far)
        penalty = (1.0 / half) * np.maximum(0.0, half - d) + res.blocked_share[g, team] \
            + res.out_of_range[g, team]
        f1.append(-penalty.reshape(-1, 2).mean(axis=1))
    losers = record.mode2_fraction == 0
    assert losers.sum() >= 2
    np.testing.assert_allclose(record.fitness[losers], np.mean(f1, axis=0)[losers],
                               rtol=0, atol=1e-12)
