"""Collisions, blocking, move order and win check (4.3, 5.1; docs/motion.md).

Every scene runs through BOTH the compiled mover and the plain reference, and the two must
agree exactly before the expected values are checked.
"""

from __future__ import annotations

import math

import numba
import numpy as np
import pytest

from evbots.simulation.collisions import MoveState, move_game, move_games, wheel_noise_factors
from evbots.simulation.geometry import disc_overlaps_walls_reference
from evbots.simulation.motion import step_pose
from evbots.simulation.move_reference import move_games_reference
from evbots.simulation.params import SimParams
from evbots.worlds import load_world

CELL = 1.0
PARAMS = SimParams()
# Parking spots for robots and goals a scene does not use: far from everything else.
PARK_ROBOTS = [(10.0, 90.0), (20.0, 90.0), (30.0, 90.0), (40.0, 90.0)]
PARK_GOALS = [(10.0, 10.0), (90.0, 10.0)]


def box_walls(size: int = 100, extra: list[tuple[int, int]] | None = None) -> np.ndarray:
    """A ``size``×``size`` world enclosed by a one-cell border, plus ``extra`` wall cells."""
    walls = np.zeros((size, size), dtype=bool)
    walls[0, :] = walls[-1, :] = walls[:, 0] = walls[:, -1] = True
    for i, j in extra or []:
        walls[j, i] = True
    return walls


def column_wall(i: int, size: int = 100) -> np.ndarray:
    """The box world with a full-height wall in column ``i`` (x ∈ [i, i+1))."""
    return box_walls(size, [(i, j) for j in range(size)])


def scene(robots: dict[int, tuple[float, float, float]],
          goals: dict[int, tuple[float, float]] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """One game's ``poses`` (1, 4, 3) and ``goals`` (1, 2, 2); unlisted objects parked."""
    poses = np.array([[(*PARK_ROBOTS[k], 0.0) for k in range(4)]], dtype=np.float64)
    for k, pose in robots.items():
        poses[0, k] = pose
    g = np.array([PARK_GOALS], dtype=np.float64)
    for q, xy in (goals or {}).items():
        g[0, q] = xy
    return poses, g


def run_both(walls: np.ndarray, poses: np.ndarray, goals: np.ndarray,
             commands_per_step: list[np.ndarray], model: str = "nelson2003",
             state: MoveState | None = None,
             active: np.ndarray | None = None) -> tuple[np.ndarray, MoveState, np.ndarray]:
    """Run the steps through the compiled and the reference mover; assert they agree."""
    g = poses.shape[0]
    state = MoveState.new(g) if state is None else state
    active = np.ones(g, dtype=bool) if active is None else active
    fast = (poses.copy(), state.copy(), active.copy())
    ref = (poses.copy(), state.copy(), active.copy())
    for commands in commands_per_step:
        commands = np.ascontiguousarray(commands, dtype=np.float64).reshape(g, 4, 2)
        move_games(walls, CELL, fast[0], goals, commands, fast[2], *fast[1].arrays(),
                   model=model)
        move_games_reference(walls, CELL, ref[0], goals, commands, ref[2], *ref[1].arrays(),
                             model=model)
        np.testing.assert_array_equal(fast[0], ref[0])
        for a, b in zip(fast[1].arrays(), ref[1].arrays(), strict=True):
            np.testing.assert_array_equal(a, b)
        np.testing.assert_array_equal(fast[2], ref[2])
    return fast


def cmds(**by_robot: tuple[float, float]) -> np.ndarray:
    """Commands for one game: ``cmds(r0=(1, 1), g0=(0, 0))``; unlisted robots stop."""
    names = {"r0": 0, "g0": 1, "r1": 2, "g1": 3}
    c = np.zeros((1, 4, 2))
    for name, lr in by_robot.items():
        c[0, names[name]] = lr
    return c


# --------------------------------------------------------------------------- free space


@pytest.mark.parametrize("model", ["nelson2003", "exact"])
def test_free_space_move_equals_step_pose(model: str) -> None:
    poses, goals = scene({0: (50.0, 50.0, 0.3), 1: (60.0, 40.0, -2.0)})
    out, state, _ = run_both(box_walls(), poses, goals,
                             [cmds(r0=(0.7, -0.2), g0=(-0.4, -0.9))], model)
    assert tuple(out[0, 0]) == step_pose(50.0, 50.0, 0.3, 0.7, -0.2, model)
    assert tuple(out[0, 1]) == step_pose(60.0, 40.0, -2.0, -0.4, -0.9, model)
    assert not state.blocked.any()


def test_out_of_range_commands_are_clipped_before_motion() -> None:
    poses, goals = scene({0: (50.0, 50.0, 0.0)})
    out, _, _ = run_both(box_walls(), poses, goals, [cmds(r0=(3.0, 1.7))])
    assert tuple(out[0, 0]) == (54.0, 50.0, 0.0)


# --------------------------------------------------------------------------- walls


def test_robot_touching_wall_slides_along_it_unblocked() -> None:
    # The border column covers x ∈ [0, 1); a robot at x = 4 touches it (distance = r).
    poses, goals = scene({0: (4.0, 50.0, math.pi / 2)})
    out, state, _ = run_both(box_walls(), poses, goals, [cmds(r0=(1.0, 1.0))] * 3)
    assert out[0, 0, 0] == 4.0
    assert out[0, 0, 1] == pytest.approx(62.0, abs=1e-12)
    assert not state.blocked.any()


def test_halved_step_that_just_touches_the_wall_is_accepted() -> None:
    # Wall at x ∈ [60, 61); robot edge 2 in away: Δt overlaps, Δt/2 ends touching.
    poses, goals = scene({0: (55.0, 50.0, 0.0)})
    out, state, _ = run_both(column_wall(60), poses, goals, [cmds(r0=(1.0, 1.0))])
    assert tuple(out[0, 0]) == (57.0, 50.0, 0.0)
    assert not state.blocked[0, 0]


def test_halving_continues_to_one_cell_displacement() -> None:
    # gap 1.5: 4 in and 2 in overlap, 1 in (= one cell) fits.
    poses, goals = scene({0: (55.5, 50.0, 0.0)})
    out, state, _ = run_both(column_wall(60), poses, goals, [cmds(r0=(1.0, 1.0))])
    assert tuple(out[0, 0]) == (56.5, 50.0, 0.0)
    assert not state.blocked[0, 0]


@pytest.mark.parametrize("model", ["nelson2003", "exact"])
def test_halved_move_recomputes_turn_with_the_shorter_step(model: str) -> None:
    poses, goals = scene({0: (55.0, 50.0, 0.0)})
    out, state, _ = run_both(column_wall(60), poses, goals, [cmds(r0=(0.9, 1.0))], model)
    assert tuple(out[0, 0]) == step_pose(55.0, 50.0, 0.0, 0.9, 1.0, model, dt=0.5)
    assert not state.blocked[0, 0]


def test_robot_blocked_when_one_cell_move_still_overlaps_neither_moves_nor_turns() -> None:
    # gap 0.5: 4, 2 and 1 in all overlap → blocked, pose unchanged (heading too).
    poses, goals = scene({0: (56.5, 50.0, 0.1)})
    out, state, _ = run_both(column_wall(60), poses, goals, [cmds(r0=(0.8, 1.0))])
    assert tuple(out[0, 0]) == (56.5, 50.0, 0.1)
    assert state.blocked[0].tolist() == [True, False, False, False]
    assert state.blocked_run[0].tolist() == [1, 0, 0, 0]


def test_blocked_robot_escapes_by_backing_up() -> None:
    poses, goals = scene({0: (56.5, 50.0, 0.0)})
    out, state, _ = run_both(column_wall(60), poses, goals,
                             [cmds(r0=(1.0, 1.0)), cmds(r0=(-1.0, -1.0))])
    assert tuple(out[0, 0]) == (52.5, 50.0, 0.0)
    assert not state.blocked[0, 0]
    assert state.blocked_run[0, 0] == 0


@pytest.mark.parametrize("model", ["nelson2003", "exact"])
def test_spin_in_place_and_stop_are_never_blocked_even_touching_walls(model: str) -> None:
    # Robot touching the wall at x = 60 (edge at 60).
    poses, goals = scene({0: (57.0, 50.0, 0.0)})
    out, state, _ = run_both(column_wall(60), poses, goals,
                             [cmds(r0=(-1.0, 1.0)), cmds(r0=(0.0, 0.0))], model)
    turn = math.pi / 2 if model == "nelson2003" else 1.6
    assert tuple(out[0, 0]) == (57.0, 50.0, turn)
    assert not state.blocked.any()
    assert state.blocked_run[0, 0] == 0


def test_immobilised_after_ten_consecutive_blocked_steps_and_stays_so() -> None:
    poses, goals = scene({0: (57.0, 50.0, 0.0)})
    walls = column_wall(60)
    _, state, _ = run_both(walls, poses, goals, [cmds(r0=(1.0, 1.0))] * 9)
    assert state.blocked_run[0, 0] == 9 and not state.immobilised[0, 0]
    _, state, _ = run_both(walls, poses, goals, [cmds(r0=(1.0, 1.0))] * 10)
    assert state.blocked_run[0, 0] == 10 and state.immobilised[0].tolist() == [True] + [False] * 3
    _, state, _ = run_both(walls, poses, goals, [cmds(r0=(1.0, 1.0))] * 10
                           + [cmds(r0=(-1.0, -1.0))])
    assert state.blocked_run[0, 0] == 0 and state.immobilised[0, 0]


def test_blocked_run_counts_only_consecutive_steps() -> None:
    poses, goals = scene({0: (57.0, 50.0, 0.0)})
    # 6 pushes into the wall, a stop (never blocked), 6 more pushes: 12 blocked, ≤ 6 in a row
    steps = [cmds(r0=(1.0, 1.0))] * 6 + [cmds(r0=(0.0, 0.0))] + [cmds(r0=(1.0, 1.0))] * 6
    _, state, _ = run_both(column_wall(60), poses, goals, steps)
    assert state.blocked_run[0, 0] == 6
    assert not state.immobilised[0, 0]


@pytest.mark.parametrize("model", ["nelson2003", "exact"])
def test_robot_sliding_past_a_wall_cell_face_and_corner_is_not_blocked(model: str) -> None:
    # Single wall cell [60, 61) × [60, 61); robot at x = 57 moving up touches its face.
    walls = box_walls(100, [(60, 60)])
    poses, goals = scene({0: (57.0, 50.0, math.pi / 2)})
    out, state, _ = run_both(walls, poses, goals, [cmds(r0=(1.0, 1.0))] * 5, model)
    assert out[0, 0, 0] == 57.0
    assert out[0, 0, 1] == pytest.approx(70.0, abs=1e-12)
    assert not state.blocked.any()


def test_straight_moves_grazing_a_corner_pass_iff_clear_and_twins_agree() -> None:
    # Wall cell [60, 61)²; robots drive straight down-right past its corner (60, 60) with
    # closest centre approach s. s > r: the disc never overlaps, so never blocked.
    walls = box_walls(100, [(60, 60)])
    rng = np.random.default_rng(7)
    g = 300
    phi = -np.pi / 4 + rng.uniform(-0.5, 0.5, g)
    d = np.stack([np.cos(phi), np.sin(phi)], axis=1)
    away = np.stack([-np.sin(phi), np.cos(phi)], axis=1) * -1.0  # the side away from the cell
    s = rng.uniform(2.0, 3.5, g)
    start = 60.0 + s[:, None] * away + rng.uniform(-9.0, -5.0, g)[:, None] * d
    poses = np.zeros((g, 4, 3))
    for k in range(4):
        poses[:, k, :2] = PARK_ROBOTS[k]
    poses[:, 0, :2] = start
    poses[:, 0, 2] = phi
    goals = np.ascontiguousarray(np.broadcast_to(np.array(PARK_GOALS), (g, 2, 2)))
    out, state, _ = run_both(walls, poses, goals, [cmds(r0=(1.0, 1.0)).repeat(g, 0)] * 5)
    for x, y in out[:, 0, :2]:
        assert not disc_overlaps_walls_reference(walls, CELL, x, y, 3.0)
    clear = s > 3.0 + 1e-9
    assert not state.blocked_run[clear, 0].any()
    moved = np.hypot(*(out[:, 0, :2] - start).T)
    np.testing.assert_allclose(moved[clear], 20.0, atol=1e-9)
    assert (state.blocked_run[~clear, 0] > 0).sum() > 10  # close passes do get stuck


# --------------------------------------------------------------------------- robots


def test_head_on_robots_first_in_order_advances_second_is_blocked() -> None:
    # centres 8.5 apart: red0 fits at Δt/2 (6.5 apart); green0 then cannot move ≥ 1 in.
    poses, goals = scene({0: (40.0, 50.0, 0.0), 1: (48.5, 50.0, math.pi)})
    out, state, _ = run_both(box_walls(), poses, goals, [cmds(r0=(1.0, 1.0), g0=(1.0, 1.0))])
    assert tuple(out[0, 0]) == (42.0, 50.0, 0.0)
    assert tuple(out[0, 1]) == (48.5, 50.0, math.pi)
    assert state.blocked[0].tolist() == [False, True, False, False]


def test_later_robot_sees_earlier_robot_already_moved() -> None:
    # green0 follows red0 touching it; red0 moves first, so green0 can follow (touching).
    poses, goals = scene({0: (46.0, 50.0, 0.0), 1: (40.0, 50.0, 0.0)})
    out, state, _ = run_both(box_walls(), poses, goals, [cmds(r0=(1.0, 1.0), g0=(1.0, 1.0))])
    assert out[0, 0, 0] == 50.0 and out[0, 1, 0] == 44.0
    assert not state.blocked.any()


def test_earlier_robot_is_blocked_by_one_that_has_not_moved_yet() -> None:
    # the same pair with the leader later in the order: red0 bumps into green0 first.
    poses, goals = scene({0: (40.0, 50.0, 0.0), 1: (46.0, 50.0, 0.0)})
    out, state, _ = run_both(box_walls(), poses, goals, [cmds(r0=(1.0, 1.0), g0=(1.0, 1.0))])
    assert out[0, 0, 0] == 40.0 and out[0, 1, 0] == 50.0
    assert state.blocked[0].tolist() == [True, False, False, False]


def test_robot_touching_its_own_goal_collides_and_does_not_win() -> None:
    # red0 drives into the red goal (goal 0): blocked at touching distance 7.
    poses, goals = scene({0: (40.0, 50.0, 0.0)}, {0: (50.0, 50.0)})
    out, state, active = run_both(box_walls(), poses, goals, [cmds(r0=(1.0, 1.0))] * 3)
    assert out[0, 0, 0] == 43.0
    assert state.blocked[0, 0] and state.winner[0] == -1 and active[0]


# --------------------------------------------------------------------------- winning


def test_robot_reaching_opponent_goal_wins_and_later_robots_do_not_move() -> None:
    # red0 ends 8 in (= 3 + 4 + 1 cell) from the green goal: red wins at once.
    poses, goals = scene({0: (58.0, 50.0, 0.0)}, {1: (70.0, 50.0)})
    everyone = cmds(r0=(1.0, 1.0), g0=(1.0, 1.0), r1=(1.0, 1.0), g1=(-1.0, 1.0))
    out, state, active = run_both(box_walls(), poses, goals, [everyone])
    assert out[0, 0, 0] == 62.0
    np.testing.assert_array_equal(out[0, 1:], poses[0, 1:])
    assert state.winner[0] == 0 and not active[0]
    assert not state.blocked.any()


def test_just_outside_win_range_is_no_win() -> None:
    poses, goals = scene({0: (58.0, 50.0, 0.0)}, {1: (70.0 + 1e-9, 50.0)})
    _, state, active = run_both(box_walls(), poses, goals, [cmds(r0=(1.0, 1.0))])
    assert state.winner[0] == -1 and active[0]


def test_both_teams_able_to_win_first_in_order_wins() -> None:
    goals_xy = {0: (20.0, 50.0), 1: (80.0, 50.0)}
    # red0 (k=0) and green0 (k=1) both reach the opponent goal this step: red wins.
    poses, goals = scene({0: (68.0, 50.0, 0.0), 1: (32.0, 50.0, math.pi)}, goals_xy)
    both = cmds(r0=(1.0, 1.0), g0=(1.0, 1.0))
    out, state, _ = run_both(box_walls(), poses, goals, [both])
    assert state.winner[0] == 0
    assert tuple(out[0, 1]) == (32.0, 50.0, math.pi)
    # green0 (k=1) before red1 (k=2): green wins, red1 never moves.
    poses, goals = scene({2: (68.0, 50.0, 0.0), 1: (32.0, 50.0, math.pi)}, goals_xy)
    both = cmds(r1=(1.0, 1.0), g0=(1.0, 1.0))
    out, state, _ = run_both(box_walls(), poses, goals, [both])
    assert state.winner[0] == 1
    assert tuple(out[0, 2]) == (68.0, 50.0, 0.0)


def test_inactive_games_are_not_touched_and_won_games_stop() -> None:
    poses, goals = scene({0: (58.0, 50.0, 0.0)}, {1: (70.0, 50.0)})
    poses = np.concatenate([poses, poses])
    goals = np.concatenate([goals, goals])
    state = MoveState.new(2)
    state.blocked[1] = True
    state.blocked_run[1] = 3
    active = np.array([True, False])
    steps = [np.concatenate([cmds(r0=(1.0, 1.0), g0=(1.0, 1.0))] * 2)] * 2
    out, state, active = run_both(box_walls(), poses, goals, steps, state=state, active=active)
    assert out[0, 0, 0] == 62.0  # won on step 1, not moved on step 2
    np.testing.assert_array_equal(out[1], poses[1])
    assert state.blocked[1].all() and (state.blocked_run[1] == 3).all()
    assert state.winner.tolist() == [0, -1] and active.tolist() == [False, False]


# --------------------------------------------------------------------------- random scenes


def scatter_scene(walls: np.ndarray, n_games: int, rng: np.random.Generator,
                  gap: float = 0.5) -> tuple[np.ndarray, np.ndarray]:
    """Rejection sampling: goals then robots, clear of walls and of each other by ``gap``."""
    h, w = walls.shape
    poses = np.zeros((n_games, 4, 3))
    goals = np.zeros((n_games, 2, 2))
    for g in range(n_games):
        placed: list[tuple[float, float, float]] = []
        for slot in range(6):
            r = 4.0 if slot < 2 else 3.0
            while True:
                x, y = rng.uniform(0, w * CELL), rng.uniform(0, h * CELL)
                if disc_overlaps_walls_reference(walls, CELL, x, y, r + gap):
                    continue
                if any((x - px) ** 2 + (y - py) ** 2 < (r + pr + gap) ** 2
                       for px, py, pr in placed):
                    continue
                if slot >= 2:  # keep robots out of the opponent goal's win range
                    ox, oy = goals[g, 1 - (slot - 2) % 2]
                    if (x - ox) ** 2 + (y - oy) ** 2 <= 10.0 ** 2:
                        continue
                break
            placed.append((x, y, r))
            if slot < 2:
                goals[g, slot] = (x, y)
            else:
                poses[g, slot - 2] = (x, y, rng.uniform(-np.pi, np.pi))
    return poses, goals


@pytest.mark.parametrize("model", ["nelson2003", "exact"])
@pytest.mark.parametrize("world_name", ["train1", "test3"])
def test_random_scenes_compiled_equals_reference(world_name: str, model: str) -> None:
    world = load_world(world_name)
    rng = np.random.default_rng(11)
    poses, goals = scatter_scene(world.walls, 24, rng)
    steps = []
    for _ in range(30):
        c = rng.uniform(-1.3, 1.3, (24, 4, 2))
        c[rng.random(c.shape) < 0.01] = np.nan
        steps.append(c)
    _, state, _ = run_both(world.walls, poses, goals, steps, model)
    assert state.blocked_run.max() >= 1  # the scenes did exercise collisions


def test_serial_and_parallel_batched_kernels_give_identical_results() -> None:
    world = load_world("test2")
    rng = np.random.default_rng(3)
    poses, goals = scatter_scene(world.walls, 16, rng)
    runs = []
    for parallel in (True, False):
        p, state, active = poses.copy(), MoveState.new(16), np.ones(16, dtype=bool)
        step_rng = np.random.default_rng(4)
        for _ in range(25):
            move_games(world.walls, world.cell_size, p, goals,
                       step_rng.uniform(-1.0, 1.0, (16, 4, 2)) + 0.3, active,
                       *state.arrays(), parallel=parallel)
        runs.append((p, *state.arrays(), active))
    for a, b in zip(*runs, strict=True):
        np.testing.assert_array_equal(a, b)
    assert runs[0][2].max() >= 1  # some robot was blocked


def test_serial_move_game_composes_inside_another_compiled_function() -> None:
    # The later game loop calls move_game from its own njit code: prove that works and
    # gives the same result as the batched mover.
    @numba.njit
    def play(walls, cell, poses, goals, commands, blocked, blocked_run, immobilised):
        winners = np.full(poses.shape[0], -1, dtype=np.int32)
        for g in range(poses.shape[0]):
            for step in range(commands.shape[0]):
                w = move_game(walls, cell, poses[g], goals[g], commands[step, g], blocked[g],
                              blocked_run[g], immobilised[g], 0, 3.0, 4.0, 5.0, 4.0, 1.0, 10)
                if w >= 0:
                    winners[g] = w
                    break
        return winners

    world = load_world("train1")
    rng = np.random.default_rng(9)
    poses, goals = scatter_scene(world.walls, 8, rng)
    commands = rng.uniform(-0.5, 1.0, (20, 8, 4, 2))
    composed, state = poses.copy(), MoveState.new(8)
    winners = play(world.walls, 1.0, composed, goals, commands, state.blocked,
                   state.blocked_run, state.immobilised)
    batched = run_both(world.walls, poses, goals, list(commands))
    np.testing.assert_array_equal(composed, batched[0])
    np.testing.assert_array_equal(winners, batched[1].winner)
    np.testing.assert_array_equal(state.blocked_run, batched[1].blocked_run)


def test_wheel_noise_factors_are_one_without_noise_and_reproducible() -> None:
    rng = np.random.default_rng(0)
    state_before = rng.bit_generator.state
    assert (wheel_noise_factors(rng, (3, 4, 2), 0.0) == 1.0).all()
    assert rng.bit_generator.state == state_before
    a = wheel_noise_factors(np.random.default_rng(5), (3, 4, 2), 0.15)
    b = wheel_noise_factors(np.random.default_rng(5), (3, 4, 2), 0.15)
    np.testing.assert_array_equal(a, b)
    assert 0.5 < a.mean() < 1.5 and a.std() > 0
    with pytest.raises(ValueError, match="sigma"):
        wheel_noise_factors(rng, (1,), -0.1)


# --------------------------------------------------------------------------- validation


def test_public_mover_rejects_bad_arrays_with_clear_errors() -> None:
    poses, goals = scene({})
    state = MoveState.new(1)
    active = np.ones(1, dtype=bool)
    c = np.zeros((1, 4, 2))
    walls = box_walls()
    for mover in (move_games, move_games_reference):
        with pytest.raises(TypeError, match="poses must have dtype float64"):
            mover(walls, CELL, poses.astype(np.float32), goals, c, active, *state.arrays())
        with pytest.raises(ValueError, match=r"commands must have shape \(1, 4, 2\)"):
            mover(walls, CELL, poses, goals, np.zeros((1, 4, 3)), active, *state.arrays())
        with pytest.raises(TypeError, match="blocked_run must have dtype int32"):
            mover(walls, CELL, poses, goals, c, active, state.blocked,
                  state.blocked_run.astype(np.int64), state.immobilised, state.winner)
        with pytest.raises(ValueError, match="cell"):
            mover(walls, 0.0, poses, goals, c, active, *state.arrays())
        with pytest.raises(ValueError, match="unknown motion model"):
            mover(walls, CELL, poses, goals, c, active, *state.arrays(), model="fly")
        bad = poses.copy()
        bad[0, 0, 0] = np.nan
        with pytest.raises(ValueError, match="poses and goals must be finite"):
            mover(walls, CELL, bad, goals, c, active, *state.arrays())
