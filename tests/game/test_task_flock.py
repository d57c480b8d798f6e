"""The flocking task in the one engine (docs/tasks.md; dissertation 7.3.3): many robots of
two teams placed at random; a team whose robots all lie within the gathering radius of
their centroid wins, checked after each robot's move in the move order as a capture is;
the step loop, the fused kernel and the reference backend play the same games."""

from __future__ import annotations

import numpy as np
import pytest

from evbots.controllers import CONTROLLERS
from evbots.game.engine import play_matches
from evbots.game.stepper import Stepper
from evbots.game.types import GameOptions
from evbots.networks.initial import perceptron
from evbots.simulation.gathering import team_gathered_reference
from evbots.simulation.geometry import disc_overlaps_walls
from evbots.tasks import get_task
from evbots.worlds import load_world, random_placement
from evbots.worlds.flock import flock_start
from evbots.worlds.forage import FAR_GOALS

FLOCK = GameOptions(task="flock")
TASK = get_task("flock")


def _ring(cx, cy, n, r):
    """``n`` points on a circle of radius ``r`` round (cx, cy)."""
    a = np.arange(n) * 2.0 * np.pi / n
    return np.stack([cx + r * np.cos(a), cy + r * np.sin(a)], axis=1)


def _scene(backend, red_r, green_r):
    """One flocking game in test1 (an open arena) with red's robots on a ring of radius
    ``red_r`` round (40, 40) and green's of ``green_r`` round (100, 100)."""
    w = load_world("test1")
    s = Stepper(w, 50, options=FLOCK, backend=backend)
    s.reset(random_placement(w, np.random.default_rng(0)), [0])
    n = TASK.robots_per_team
    s.poses[0, 0::2, :2] = _ring(40.0, 40.0, n, red_r)
    s.poses[0, 1::2, :2] = _ring(100.0, 100.0, n, green_r)
    s.poses[0, :, 2] = 0.0
    return s


def test_the_flock_task_has_four_robots_a_team_and_a_radius_in_its_parameters():
    params = {p.name: p.value for p in TASK.parameters()}
    assert params["end"] == "gather" and params["robots_per_team"] == 4
    assert params["gather_radius"] == 12.0 and params["baseline"] == "flocker"
    assert TASK.n_inputs() == 150 and TASK.n_robots == 8


@pytest.mark.parametrize("backend", ["fast", "reference"])
def test_a_gathered_team_wins_at_its_first_robots_move_and_later_robots_do_not_move(backend):
    s = _scene(backend, 20.0, 11.0)  # green gathered (11 <= 12), red spread
    still = np.zeros((1, 8, 2))
    still[0, 2] = (1.0, 1.0)  # red1 would drive forward: it moves after green0
    before = s.poses[0].copy()
    _, out = s.step(still)
    assert out.done.tolist() == [True] and out.winner.tolist() == [1] and s.steps[0] == 1
    assert np.array_equal(s.poses[0, 2], before[2])  # the game ended at green0's move


@pytest.mark.parametrize("backend", ["fast", "reference"])
def test_two_teams_gathered_in_one_step_go_to_the_first_in_the_move_order(backend):
    s = _scene(backend, 8.0, 8.0)
    _, out = s.step(np.zeros((1, 8, 2)))
    assert out.winner.tolist() == [0]  # red0 moves first


@pytest.mark.parametrize("backend", ["fast", "reference"])
def test_no_team_gathered_plays_on(backend):
    s = _scene(backend, 12.5, 13.0)  # each robot just outside the radius
    _, out = s.step(np.zeros((1, 8, 2)))
    assert out.done.tolist() == [False] and out.winner.tolist() == [-1]


def test_the_start_places_every_robot_at_random_clear_of_walls_and_of_each_other():
    w = load_world("test3")
    rng = np.random.default_rng(4)
    for _ in range(20):
        p = random_placement(w, rng)
        robots, goals = flock_start(w, p.robots, p.goals, 8, 12.0)
        assert robots.shape == (8, 3) and np.array_equal(goals, FAR_GOALS)
        d = np.hypot(*(robots[:, None, :2] - robots[None, :, :2]).transpose(2, 0, 1))
        assert d[~np.eye(8, dtype=bool)].min() >= 2 * 3.0 + 2.0  # radius 3, clearance 2
        assert not any(disc_overlaps_walls(w.walls, w.cell_size, x, y, 3.0 + 1.0)
                       for x, y, _ in robots)
        assert not any(team_gathered_reference(robots, t, 12.0) for t in (0, 1))
        again, _ = flock_start(w, p.robots, p.goals, 8, 12.0)
        assert np.array_equal(again, robots)  # a pure function of the placement


def test_the_step_loop_the_fused_kernel_and_the_reference_play_the_same_flocking_games():
    w = load_world("test1")
    rng = np.random.default_rng(5)
    pls = [random_placement(w, rng) for _ in range(4)]
    robots = np.stack([p.robots for p in pls])
    goals = np.stack([p.goals for p in pls])
    ctrls = [CONTROLLERS["flocker"], CONTROLLERS["wanderer"],
             perceptron(np.random.default_rng(1), 150, 1)]
    red, green = np.array([0, 0, 2, 1]), np.array([1, 0, 0, 2])
    args = (w, robots, goals, ctrls, red, green, 120, np.arange(4))
    ref = play_matches(*args, options=FLOCK, backend="reference", record=True)
    loop = play_matches(*args, options=FLOCK, fused=False, record=True)
    fused = play_matches(*args, options=FLOCK, fused=True, record=True)
    for out in (loop, fused):
        assert np.array_equal(out.record.poses, ref.record.poses)
        assert np.array_equal(out.results.winner, ref.results.winner)
        assert np.array_equal(out.results.steps, ref.results.steps)
    assert ref.record.poses.shape[2] == 8
