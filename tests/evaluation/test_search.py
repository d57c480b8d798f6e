"""Homing and coverage (docs/diagnostics.md#search) on scenes whose answers are known: a
robot that first sees the goal at a known step and captures it at a known step, a robot
that drives a straight line over known 6-inch cells, and the same numbers through
``diagnose`` and ``search_diagnostics`` for both teams."""

from __future__ import annotations

import math

import numpy as np
import pytest

from evbots.controllers.registry import get_controller
from evbots.controllers.user import Controller
from evbots.evaluation.search import (
    SearchAccumulator,
    coverage,
    first_sight,
    homing_steps,
    recorded_chunks,
    search_diagnostics,
    summarise,
)
from evbots.evaluation.tournament import evaluation_games
from evbots.game.engine import play_matches
from evbots.worlds import load_world
from evbots.worlds.world import World


class Forward(Controller):
    """Both wheels full ahead: 4 in per step in a straight line (eq 4.2)."""

    name = "forward"

    def act(self, inputs: np.ndarray) -> tuple[float, float]:
        return 1.0, 1.0


def corridor_world() -> World:
    """30 x 10 cells of 6 in (180 x 60 in), enclosed by walls."""
    walls = np.zeros((10, 30), dtype=bool)
    walls[0, :] = walls[-1, :] = walls[:, 0] = walls[:, -1] = True
    return World("corridor", 6.0, walls)


def straight_run():
    """Red0 drives east along y = 21 from x = 15 at 4 in a step towards the green goal at
    (146, 21); red1 faces the east wall from 1 in away; green (idle) stays put.

    Sight: the goal's near surface is 146 - 4 - (15 + 4t) = 127 - 4t inches ahead after t
    steps, under the 60-in range first at t = 17 (59 in): the inputs of step index 17
    (step 18 counted from 1). Capture: within 3 + 4 + 6 = 13 in of the goal's centre,
    131 - 4m <= 13, first at m = 30. So homing is 30 - 18 + 1 = 13 steps."""
    robots = np.array([[[15.0, 21.0, 0.0], [30.0, 45.0, math.pi],
                        [170.0, 45.0, 0.0], [60.0, 45.0, math.pi]]])
    goals = np.array([[[100.0, 45.0], [146.0, 21.0]]])
    out = play_matches(corridor_world(), robots, goals, [Forward(), _idle()],
                       np.array([0]), np.array([1]), 120, np.array([3], dtype=np.uint64),
                       record=True, record_inputs=True)
    return out


def _idle():
    from evbots.controllers import CONTROLLERS

    return CONTROLLERS["idle"]


def test_a_robot_that_first_sees_the_goal_at_step_18_and_captures_at_30_homes_13_steps():
    out = straight_run()
    res, rec = out.results, out.record
    assert int(res.winner[0]) == 0 and int(res.steps[0]) == 30
    sight = first_sight(rec.inputs, res.steps)
    assert sight.tolist() == [[17, -1]]
    h = homing_steps(sight, res.steps, res.winner)
    assert h[0, 0] == 13.0 and np.isnan(h[0, 1])


def test_a_straight_line_covers_the_cells_it_crosses_and_the_union_counts_each_once():
    out = straight_run()
    cov = coverage(out.record.poses)
    # red0: x = 15 .. 135 on row j = 3, cells i = 2 .. 22 (21 cells); red1: cell (28, 7)
    # only; green: two robots standing in cells (5, 7) and (10, 7)
    assert cov.tolist() == [[22, 2]]
    # the union: both robots of a team in one cell count it once
    poses = np.zeros((1, 3, 4, 3))
    poses[0, :, :, 0] = [[1.0, 50.0, 2.0, 50.0], [7.0, 50.0, 3.0, 50.0],
                         [13.0, 50.0, 5.9, 50.0]]
    poses[0, :, :, 1] = 1.0
    assert coverage(poses, n_steps=2).tolist() == [[3, 1]]
    assert coverage(poses, n_steps=1).tolist() == [[2, 1]]


def test_sight_counts_only_the_opponent_goal_and_only_steps_played():
    inputs = np.ones((3, 10, 4, 150))
    inputs[0, 4, 2, 125] = 0.5  # red1 (team 0) sees the goal at index 4
    inputs[0, 2, 1, 100] = 0.3  # green0 sees its own goal: not a sight
    inputs[1, 6, 3, 149] = 0.9  # green1 at index 6, but game 1 ended after 5 steps
    inputs[2, 1, 0, 120] = 0.99
    inputs[2, 0, 1, 130] = 0.2
    steps = np.array([8, 5, 10])
    sight = first_sight(inputs, steps)
    assert sight.tolist() == [[4, -1], [-1, -1], [1, 0]]
    h = homing_steps(sight, steps, np.array([0, 1, -1]))
    assert h[0, 0] == 4.0 and np.isnan(h[1, 1]) and np.isnan(h[2]).all()
    s = summarise(h, np.array([[5, 6], [7, 8], [9, 10]]), np.array([1, 2]),
                  np.array([10, 10]), np.array([0, 1, -1]))
    assert s[0] == {"homing_steps": 4.0, "homing_games": 1, "wins_unseen": 0,
                    "coverage_100": 7.0, "blocked_share": 0.1}
    assert s[1]["homing_steps"] is None and s[1]["wins_unseen"] == 1


def test_the_accumulator_turns_teams_into_controller_and_opponent_columns():
    out = straight_run()
    acc = SearchAccumulator(2)
    acc.add(0, out.record, out.results, np.array([0]))  # CTRL is red: forward
    acc.add(1, out.record, out.results, np.array([1]))  # CTRL is green: idle
    assert acc.winner_focal.tolist() == [1, 0]
    mine, theirs = acc.summary()
    assert mine["homing_steps"] == 13.0 and mine["homing_games"] == 1
    assert theirs["homing_steps"] == 13.0 and theirs["homing_games"] == 1
    assert mine["coverage_100"] == theirs["coverage_100"] == 12.0  # median of 22 and 2
    # red1 closes its 1-in gap to the wall on step 1 and is blocked on the 29 after it;
    # each side has 2 robots x 30 steps, the idle robots are never blocked
    assert mine["blocked_share"] == theirs["blocked_share"] == 29 / 120


def test_search_diagnostics_and_diagnose_report_the_same_for_both_teams():
    from evbots.evaluation.diagnose import diagnose

    s = search_diagnostics("kb", "kb-table", world="test1", pairs=2, seed=7, max_steps=150)
    d = diagnose("kb", "kb-table", world="test1", games=4, seed=7, max_steps=150)
    assert (s["wins"], s["losses"], s["draws"]) == tuple(
        d["sighted"][k] for k in ("wins", "losses", "draws"))
    for k in ("homing_steps", "homing_games", "wins_unseen", "coverage_100", "blocked_share"):
        assert s["controller_search"][k] == pytest.approx(d[k])
        assert s["against_search"][k] == pytest.approx(d["opponent"][k])
    assert s["controller_search"]["coverage_100"] > 5


def test_search_diagnostics_refuses_bad_values():
    with pytest.raises(ValueError, match="pairs"):
        search_diagnostics("kb", pairs=0)


def test_recorded_chunks_play_every_game_once_in_order_as_one_call_would():
    """90 evaluation games come back in chunks of 40, 40, 10, each chunk's results and
    record equal to the same games of one recorded call, CTRL on ``focal_team``'s side."""
    w = load_world("test3")
    robots, goals, seeds, focal_team = evaluation_games(w, "test3", 45, 3)
    ctrls = [get_controller("kb"), Forward()]
    whole = play_matches(w, robots, goals, ctrls, focal_team, 1 - focal_team, 6, seeds,
                         record=True)
    spans = []
    for a, b, out in recorded_chunks(w, robots, goals, seeds, focal_team, ctrls, 6,
                                     record_inputs=False):
        spans.append((a, b))
        assert out.record.inputs is None
        np.testing.assert_array_equal(out.record.poses, whole.record.poses[a:b])
        np.testing.assert_array_equal(out.results.winner, whole.results.winner[a:b])
    assert spans == [(0, 40), (40, 80), (80, 90)]
