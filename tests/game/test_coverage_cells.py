"""The ground covered (GameResults.cells): the distinct 6-inch cells of each team's robot
centres, start cells included, counted alike by the step loop, its NumPy reference and the
fused kernel, and equal to evaluation.search.coverage over the whole record."""

from __future__ import annotations

import numpy as np
import pytest
from scenes import open_world

from evbots.evaluation.search import coverage
from evbots.evolution.tournament import build_tournament
from evbots.game.engine import play_matches
from evbots.game.stepper import Stepper
from evbots.game.types import GameResults, cell_code
from evbots.networks.initial import initial_network
from evbots.worlds import load_world, random_placement


def crossing_scene():
    """Red 0 drives +x along row 11 from (15, 69); red 1 drives +y up column 6 from
    (39, 21) and crosses row 11 six steps after red 0 left cell (6, 11); green idles."""
    robots = np.array([[[15.0, 69.0, 0.0], [120.0, 120.0, 0.0],
                        [39.0, 21.0, np.pi / 2], [120.0, 20.0, 0.0]]])
    goals = np.array([[[20.0, 120.0], [120.0, 70.0]]])
    commands = np.zeros((1, 4, 2))
    commands[0, [0, 2]] = 1.0  # red at full speed, 4 in a step
    return robots, goals, commands


@pytest.mark.parametrize("backend", ["fast", "reference"])
def test_start_cells_count_and_a_straight_drive_enters_the_cells_of_its_row(backend):
    robots, goals, commands = crossing_scene()
    commands[0, 2] = 0.0  # red 1 idles in its start cell (6, 3)
    stepper = Stepper(open_world(), 50, backend=backend)
    stepper.reset((robots, goals), [0])
    assert stepper.cells.tolist() == [[2, 2]]  # one start cell per robot
    for _ in range(10):
        stepper.step(commands)
    # x = 15, 19, ..., 55: cells 2 .. 9 of row 11, and red 1's start cell
    assert stepper.poses[0, 0, 0] == pytest.approx(55.0)
    assert stepper.results().cells.tolist() == [[8 + 1, 2]]


@pytest.mark.parametrize("backend", ["fast", "reference"])
def test_a_cell_both_robots_of_a_team_cross_counts_once(backend):
    robots, goals, commands = crossing_scene()
    stepper = Stepper(open_world(), 50, backend=backend)
    stepper.reset((robots, goals), [0])
    for _ in range(14):
        stepper.step(commands)
    # red 0: x 15 .. 71, cells 2 .. 11 of row 11; red 1: y 21 .. 77, rows 3 .. 12 of
    # column 6; both crossed (6, 11)
    assert stepper.poses[0, 0, 0] == pytest.approx(71.0)
    assert stepper.poses[0, 2, 1] == pytest.approx(77.0)
    assert stepper.results().cells.tolist() == [[10 + 10 - 1, 2]]


def test_cell_code_reads_the_grid_anchored_at_the_world_origin():
    x = np.array([0.0, 5.999, 6.0, 143.0])
    y = np.array([0.0, 6.0, 11.9, 0.5])
    assert cell_code(x, y, 25, 25).tolist() == [0, 1, 25 + 1, 23 * 25]


def test_results_without_cells_report_zeros_and_negative_cells_are_refused():
    base = dict(winner=np.zeros(1), steps=np.ones(1), displacement=np.zeros((1, 2)),
                immobilised=np.zeros((1, 2)), out_of_range=np.zeros((1, 2)))
    assert GameResults(**base).cells.tolist() == [[0, 0]]
    assert GameResults(**base).cells.dtype == np.int64
    with pytest.raises(ValueError, match="cells"):
        GameResults(**base, cells=np.array([[-1, 0]]))


@pytest.fixture(scope="module")
def tournament_games():
    rng = np.random.default_rng(23)
    nets = [initial_network(rng) for _ in range(4)]
    w = load_world("train7")
    t = build_tournament(len(nets), "random", rng)
    p = random_placement(w, rng)
    g = t.n_games
    return (w, np.broadcast_to(p.robots, (g, 4, 3)), np.broadcast_to(p.goals, (g, 2, 2)),
            nets, t.red_net, t.green_net, np.arange(g, dtype=np.uint64) + 11)


def test_fused_step_loop_and_record_count_the_same_cells_in_real_games(tournament_games):
    w, robots, goals, nets, red, green, seeds = tournament_games
    steps = 120
    fused = play_matches(w, robots, goals, nets, red, green, steps, seeds, fused=True,
                         record=True)
    loop = play_matches(w, robots, goals, nets, red, green, steps, seeds, fused=False)
    assert np.array_equal(fused.results.cells, loop.results.cells)
    assert np.array_equal(fused.results.cells, coverage(fused.record.poses, steps))
    assert fused.results.cells.max() > 2  # the networks moved


def test_the_reference_backend_counts_the_cells_of_the_fused_kernel(tournament_games):
    w, robots, goals, nets, red, green, seeds = tournament_games
    fused = play_matches(w, robots[:2], goals[:2], nets, red[:2], green[:2], 12, seeds[:2],
                         fused=True)
    ref = play_matches(w, robots[:2], goals[:2], nets, red[:2], green[:2], 12, seeds[:2],
                       backend="reference")
    assert np.array_equal(fused.results.cells, ref.results.cells)
