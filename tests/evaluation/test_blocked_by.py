"""What blocked a move (docs/diagnostics.md#blocked-by): robots pressed against walls, two
teammates and two opponents driving into each other in a 1-in world, played by the
engine, with first sights placed by hand; the move-order rule, a goal, and a wall beside a
teammate on hand-built records; the streaks of hand-built blocked flags; and, through
``diagnose`` and ``search_diagnostics``, shares summing to ``blocked_share`` with every
blocked step of real games explained by the re-test."""

from __future__ import annotations

import math

import numpy as np
import pytest

from evbots.controllers.user import Controller
from evbots.evaluation.search import (
    MoveRule,
    SearchAccumulator,
    blocked_by,
    blocked_by_shares,
    blocked_streaks,
    last_tries,
)
from evbots.game.engine import play_matches
from evbots.worlds.world import World


class Forward(Controller):
    """Both wheels full ahead: 4 in per step in a straight line (eq 4.2)."""

    name = "forward"

    def act(self, inputs: np.ndarray) -> tuple[float, float]:
        return 1.0, 1.0


def box_world() -> World:
    """60 x 30 cells of 1 in, enclosed by walls (free x in [1, 59), y in [1, 29))."""
    walls = np.zeros((30, 60), dtype=bool)
    walls[0, :] = walls[-1, :] = walls[:, 0] = walls[:, -1] = True
    return World("box", 1.0, walls)


def pressing_games():
    """Two games of 20 steps, every robot driving forward (robots red0, green0, red1,
    green1; radius 3).

    Game 0: red0 drives west from x = 10 to the wall (x = 6, then 4 touching it) and is
    blocked from step index 2 on (18 steps); green0 drives north to y = 26 against the
    wall, blocked from index 2 (18); red1 (x 30 -> 34 -> 35) and green1 (x 45 -> 41) meet
    head on: green1 is blocked from index 1 (19), red1, which took the last inch, from
    index 2 (18): opponents.
    Game 1: red0 (x 10 -> 14 -> 15) and red1 (x 25 -> 21) meet: teammates, blocked from
    index 2 (18) and 1 (19); green0 (x 40 -> 44) and green1 (x 52 -> 50) likewise, both
    from index 1 (19 each). The goals stand well away from every robot."""
    robots = np.array([[[10, 8, math.pi], [50, 20, math.pi / 2], [30, 8, 0], [45, 8, math.pi]],
                       [[10, 22, 0], [40, 8, 0], [25, 22, math.pi], [52, 8, math.pi]]],
                      dtype=float)
    goals = np.array([[[20, 20], [40, 22]], [[20, 8], [50, 22]]], dtype=float)
    out = play_matches(box_world(), robots, goals, [Forward()], np.array([0, 0]),
                       np.array([0, 0]), 20, np.array([1, 2], dtype=np.uint64), record=True)
    return out.record, out.results


def test_the_last_try_is_the_first_step_length_no_longer_than_one_cell():
    x, y, h = np.array([10.0, 10.0]), np.array([5.0, 5.0]), np.array([0.0, math.pi / 2])
    cmd = np.array([[1.0, 1.0], [2.0, 5.0]])  # clipped to (1, 1): 4 in a full step
    walls = box_world().walls
    nx, ny = last_tries(x, y, h, cmd, MoveRule(walls, 1.0))  # 4, 2, then 1 in
    assert nx.tolist() == [11.0, 10.0] and ny == pytest.approx([5.0, 6.0])
    nx, _ = last_tries(x, y, h, cmd, MoveRule(walls, 6.0))  # the full step already
    assert nx[0] == 14.0


def test_walls_teammates_and_opponents_are_told_apart_and_split_at_first_sight():
    rec, res = pressing_games()
    assert res.steps.tolist() == [20, 20] and res.winner.tolist() == [-1, -1]
    assert rec.blocked[0].sum(axis=0).tolist() == [18, 18, 18, 19]
    assert rec.blocked[1].sum(axis=0).tolist() == [18, 19, 19, 19]
    # game 0: red first sees the goal at index 3, green never; game 1: green at index 10
    sight = np.array([[3, -1], [-1, 10]])
    by = blocked_by(rec.poses, rec.blocked, rec.commands, rec.goals, sight, res.steps,
                    MoveRule.of(box_world()))
    # axes: game, team, phase (searching, homing), blocker (wall, teammate, opponent,
    # goal, unexplained)
    assert by[0, 0].tolist() == [[1, 0, 1, 0, 0], [17, 0, 17, 0, 0]]  # red0 wall, red1 opp.
    assert by[0, 1].tolist() == [[18, 0, 19, 0, 0], [0, 0, 0, 0, 0]]  # never sighted
    assert by[1, 0].tolist() == [[0, 37, 0, 0, 0], [0, 0, 0, 0, 0]]
    assert by[1, 1].tolist() == [[0, 18, 0, 0, 0], [0, 20, 0, 0, 0]]  # indices 1-9, 10-19


def test_only_the_steps_played_count():
    rec, res = pressing_games()
    steps = np.array([5, 20])  # as if game 0 had ended after 5 steps
    by = blocked_by(rec.poses, rec.blocked, rec.commands, rec.goals, np.full((2, 2), -1),
                    steps, MoveRule.of(box_world()))
    # indices 0-4: red0, green0 and red1 blocked at 2-4, green1 at 1-4
    assert by[0, 0, 0].tolist() == [3, 0, 3, 0, 0] and by[0, 1, 0].tolist() == [3, 0, 4, 0, 0]
    assert by[0].sum() == 13 and by[1].sum() == 75


def hand_built(n_steps: int):
    """Poses ``(1, n_steps + 1, 4, 3)`` (all at (50, 15) heading 0), blocked flags
    (none), full-ahead commands and far goals, to fill in."""
    poses = np.zeros((1, n_steps + 1, 4, 3))
    poses[..., :2] = (50.0, 15.0)
    poses[0, :, 3, :2] = (50.0, 5.0)
    blocked = np.zeros((1, n_steps, 4), dtype=bool)
    commands = np.ones((1, n_steps, 4, 2))
    goals = np.array([[[55.0, 25.0], [40.0, 25.0]]])
    return poses, blocked, commands, goals


def test_a_mover_sees_the_robots_before_it_after_their_move_and_those_after_before():
    # green0 (index 1) at (20, 20) is blocked on both steps, driving west, then east.
    # Step 0: red0 (index 0, moving before it) drives up to touch it. Step 1: red0 drives
    # away again, and red1 (index 2, moving after it), which arrived in step 0, touches
    # it and then leaves.
    poses, blocked, commands, goals = hand_built(2)
    poses[0, :, 1] = [(20.0, 20.0, math.pi), (20.0, 20.0, 0.0), (20.0, 20.0, 0.0)]
    poses[0, :, 0, :2] = [(5.0, 20.0), (14.0, 20.0), (5.0, 20.0)]  # red0: 6 in at row 1
    poses[0, :, 2, :2] = [(40.0, 28.0), (26.0, 20.0), (30.0, 20.0)]  # red1: 6 in at row 1
    blocked[0, :, 1] = True
    rule, none, two = MoveRule.of(box_world()), np.array([[-1, -1]]), np.array([2])
    by = blocked_by(poses, blocked, commands, goals, none, two, rule)
    assert by[0, 1, 0].tolist() == [0, 0, 2, 0, 0]  # both opponent contacts
    # read against everyone's poses before the step, step 0 would be unexplained
    before = poses.copy()
    before[0, 1, 0] = before[0, 0, 0]
    assert blocked_by(before, blocked, commands, goals, none, two,
                      rule)[0, 1, 0].tolist() == [0, 0, 1, 0, 1]
    # and against red1 after its move, step 1 would be
    after = poses.copy()
    after[0, :2, 2] = after[0, 2, 2]
    assert blocked_by(after, blocked, commands, goals, none, two,
                      rule)[0, 1, 0].tolist() == [0, 0, 1, 0, 1]


def test_a_goal_and_a_wall_beside_a_teammate_are_told_apart():
    poses, blocked, commands, goals = hand_built(1)
    # red0 drives north towards its own goal, 7.9 in away (touching at 7): the 1-in try
    # overlaps it. green0 drives west into the wall (x < 1), touching it, while green1
    # touches green0 from the north at (4, 26): the try (3, 20) misses green1 (6.08 in).
    poses[0, :, 0] = (10.0, 10.0, math.pi / 2)
    goals[0, 0] = (10.0, 17.9)
    poses[0, :, 1] = (4.0, 20.0, math.pi)
    poses[0, :, 3] = (4.0, 26.0, 0.0)
    blocked[0, 0, :2] = True
    by = blocked_by(poses, blocked, commands, goals, np.array([[-1, -1]]), np.array([1]),
                    MoveRule.of(box_world()))
    assert by[0, 0, 0].tolist() == [0, 0, 0, 1, 0]
    assert by[0, 1, 0].tolist() == [1, 0, 0, 0, 0]


def test_streaks_are_runs_of_consecutive_blocked_steps_within_the_game():
    b = np.zeros((2, 8, 4), dtype=bool)
    b[0, 1:4, 0] = True        # red0: a run of 3
    b[0, 5, 0] = True          # and of 1
    b[0, 6:8, 2] = True        # red1: 2, running to the record's end
    b[0, 0:8, 1] = True        # green0: 8, but game 0 played 7 steps
    b[1, 2:4, 3] = True        # game 1, green1: 2
    runs = blocked_streaks(b, np.array([7, 8]))
    assert runs[0].tolist() == [3, 1, 1]  # red1's run cut to 1 by the game's end
    assert runs[1].tolist() == [7, 2]


def test_the_shares_of_each_grouping_sum_to_the_blocked_share():
    counts = np.array([[3, 1, 0, 0, 0], [2, 0, 4, 0, 0]])  # phase x blocker
    s = blocked_by_shares(counts, 100)
    assert s == {"wall": 0.05, "teammate": 0.01, "opponent": 0.04, "goal": 0.0,
                 "unexplained": 0.0, "searching": 0.04, "homing": 0.06}


def test_the_accumulator_gives_controller_and_opponent_their_own_counts():
    rec, res = pressing_games()
    rec.inputs = np.ones((2, 20, 4, 150))  # no sights: everything searching
    acc = SearchAccumulator(2, MoveRule.of(box_world()))
    acc.add(0, rec, res, np.array([0, 1]))  # CTRL red in game 0, green in game 1
    mine, theirs = acc.blocked_by_summary()
    # CTRL: red of game 0 (wall 18, opponent 18) and green of game 1 (teammate 38)
    assert mine == {"wall": 18 / 80, "teammate": 38 / 80, "opponent": 18 / 80, "goal": 0.0,
                    "unexplained": 0.0, "searching": 74 / 80, "homing": 0.0, "streak_median": 18.5,
                    "step_streak_median": 19.0, "homing_time": 0.0}
    # streaks 18, 18, 19, 19: of the 74 blocked steps, 38 lie in 19-step streaks
    assert theirs["wall"] == 18 / 80 and theirs["opponent"] == 19 / 80
    assert theirs["teammate"] == 37 / 80 and theirs["streak_median"] == 18.5
    # with sights: red sees the goal at index 3 in game 0, green at 10 in game 1
    rec.inputs[0, 3, 2, 125] = rec.inputs[1, 10, 1, 140] = 0.5
    acc = SearchAccumulator(2, MoveRule.of(box_world()))
    acc.add(0, rec, res, np.array([0, 1]))
    mine, theirs = acc.blocked_by_summary()
    assert mine["homing"] == (17 + 17 + 20) / 80 and mine["homing_time"] == (34 + 20) / 80
    assert theirs["homing"] == theirs["homing_time"] == 0.0


def test_every_blocked_step_of_real_games_is_explained_and_the_shares_sum_up():
    from evbots.evaluation.diagnose import diagnose
    from evbots.evaluation.search import search_diagnostics

    # random wheel commands run into walls and robots often; kb rarely
    d = diagnose("random", "kb", world="test3", games=4, seed=7, max_steps=150)
    s = search_diagnostics("random", "kb", world="test3", pairs=2, seed=7, max_steps=150)
    for side, share in (("controller", d["blocked_share"]),
                        ("opponent", d["opponent"]["blocked_share"])):
        by = d["blocked_by"][side]
        assert share > 0 and by["unexplained"] == 0.0  # the re-test finds every blocker
        assert by["wall"] + by["teammate"] + by["opponent"] + by["goal"] == \
            pytest.approx(share)
        assert by["searching"] + by["homing"] == pytest.approx(share)
    assert s["controller_blocked_by"] == d["blocked_by"]["controller"]
    assert s["against_blocked_by"] == d["blocked_by"]["opponent"]
