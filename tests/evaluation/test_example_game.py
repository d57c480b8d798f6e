"""The demo's game figure is a game of the evaluation: the first evaluation position where no
robot starts with the opponent goal in sight, replayed as the tournament played it."""

from __future__ import annotations

import numpy as np

from evbots.controllers.registry import CONTROLLERS
from evbots.evaluation import example_game as eg
from evbots.evaluation.tournament import evaluation_placements, play_focal
from evbots.simulation.sensors.video_compiled import sense_inputs
from evbots.simulation.sight import opponent_goal_seen
from evbots.worlds import Placement, load_world, random_placement

PAIRS = 12


def _seen(world, robots, goals, turning=False):
    """Robots that see the opponent goal at step 0 (with ``turning``: once turned on the
    spot to face it), from the sensors directly."""
    robots = robots.copy()
    if turning:
        for k in range(4):
            gx, gy = goals[1 - k % 2]
            robots[k, 2] = np.arctan2(gy - robots[k, 1], gx - robots[k, 0])
    return np.any(sense_inputs(world, robots[None], goals[None])[0, :, 120:] < 1.0, axis=1)


def test_opponent_goal_seen_is_the_opponent_goal_inputs():
    world = load_world("test3")
    robots, goals = evaluation_placements(world, PAIRS, 1)
    found = [opponent_goal_seen(world, Placement(robots[i], goals[i])) for i in range(PAIRS)]
    want = [_seen(world, robots[i], goals[i]) for i in range(PAIRS)]
    np.testing.assert_array_equal(found, want)
    assert any(f.any() for f in found) and not all(f.any() for f in found)


def test_within_sight_counts_a_goal_behind_the_robot():
    # seed 0 in test3: red0 starts 31 in from the green goal in the same room, facing away
    world = load_world("test3")
    p = random_placement(world, np.random.default_rng(0))
    assert np.hypot(*(p.robots[0, :2] - p.goals[1])) < 32
    assert not opponent_goal_seen(world, p).any()
    within = opponent_goal_seen(world, p, turning=True)
    np.testing.assert_array_equal(within, _seen(world, p.robots, p.goals, turning=True))
    assert within[0]


def test_example_is_the_first_position_with_no_goal_within_sight():
    world = load_world("test2")
    robots, goals = evaluation_placements(world, PAIRS, 1)
    i, seeing = eg.example_position(world, PAIRS, 1)
    assert i == 3 and seeing == 0 and not _seen(world, robots[i], goals[i], turning=True).any()
    assert all(_seen(world, robots[k], goals[k], turning=True).any() for k in range(i))


def test_without_such_a_position_the_example_has_the_fewest_seeing(monkeypatch):
    world = load_world("test3")
    counts = iter([3, 2, 4, 1, 2, 1, 3, 2])

    def fake(world, placement, turning=False):
        assert turning
        return np.arange(4) < next(counts)

    monkeypatch.setattr("evbots.evaluation.example_game.opponent_goal_seen", fake)
    assert eg.example_position(world, 8, 1) == (3, 1)


def test_the_replayed_game_is_the_tournaments_game():
    world = load_world("test3")
    kb, rnd = CONTROLLERS["kb"], CONTROLLERS["random"]
    ex = eg.evaluation_game(kb, rnd, world, "test3", pairs=PAIRS, max_steps=150)
    assert ex.game_index == 2 * ex.position and ex.seeing == 0
    robots, goals = evaluation_placements(world, PAIRS, 1)
    np.testing.assert_array_equal(ex.game.record.poses[0, 0], robots[ex.position])
    np.testing.assert_array_equal(ex.game.record.goals[0], goals[ex.position])
    # the tournament's outcome of that game, from the evaluated (red) side
    outcome = play_focal([kb], rnd, world, "test3", PAIRS, 1, 150)[0, ex.game_index]
    assert outcome == {0: 1, 1: -1, -1: 0}[ex.game.winner]
    assert ex.describe().startswith(f"evaluation position {ex.position} of {PAIRS} (seed 1), "
                                    f"game {ex.game_index}: the first where no robot")
