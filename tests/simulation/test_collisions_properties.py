"""Invariants of the mover under any command sequence (hypothesis; docs/motion.md, docs/limits.md).

After every step, in random walled worlds with crowded random scenes:

* no robot overlaps a wall cell, another robot or a goal (touching is allowed);
* no robot crosses a wall: the straight segment between a robot's successive centres
  never meets a wall cell (closed square). This is sound as a "no tunnelling" check
  because a move is at most v_max·Δt = 4 in < 2·robot_radius = 6 in: a wall point on the
  segment would lie within 2 in < r of one of the two (accepted, non-overlapping) discs.
  For the ``exact`` model the segment is the chord of the arc;
* poses are finite, headings in (−π, π]; a blocked robot's pose is unchanged; no robot
  moves more than v_max·Δt; after a win no later robot of that game moved;
* the compiled and the reference movers agree exactly.
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from evbots.simulation.collisions import MoveState, move_games
from evbots.simulation.geometry import disc_overlaps_walls_reference
from evbots.simulation.move_reference import move_games_reference

R_ROBOT, R_GOAL, STEP_MAX = 3.0, 4.0, 4.0
SIZE_IN = 60.0


def random_world(rng: np.random.Generator, cell: float) -> np.ndarray:
    """A SIZE_IN-inch square box with a few random wall rectangles, ``walls[j, i]``."""
    n = int(round(SIZE_IN / cell))
    walls = np.zeros((n, n), dtype=bool)
    walls[0, :] = walls[-1, :] = walls[:, 0] = walls[:, -1] = True
    for _ in range(rng.integers(0, 5)):
        i0, j0 = rng.integers(0, n, 2)
        wi, wj = rng.integers(1, max(2, n // 4), 2)
        walls[j0:j0 + wj, i0:i0 + wi] = True
    return walls


def crowded_scene(walls: np.ndarray, cell: float, n_games: int,
                  rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray] | None:
    """Rejection-sample goals then robots, non-overlapping, robots out of win range."""
    poses = np.zeros((n_games, 4, 3))
    goals = np.zeros((n_games, 2, 2))
    for g in range(n_games):
        placed: list[tuple[float, float, float]] = []
        for slot in range(6):
            r = R_GOAL if slot < 2 else R_ROBOT
            for _ in range(2000):
                x, y = rng.uniform(0, SIZE_IN), rng.uniform(0, SIZE_IN)
                if disc_overlaps_walls_reference(walls, cell, x, y, r + 0.05):
                    continue
                if any((x - px) ** 2 + (y - py) ** 2 < (r + pr + 0.05) ** 2
                       for px, py, pr in placed):
                    continue
                if slot >= 2:
                    ox, oy = goals[g, 1 - (slot - 2) % 2]
                    if (x - ox) ** 2 + (y - oy) ** 2 <= (R_ROBOT + R_GOAL + cell + 0.5) ** 2:
                        continue
                break
            else:
                return None
            placed.append((x, y, r))
            if slot < 2:
                goals[g, slot] = (x, y)
            else:
                poses[g, slot - 2] = (x, y, rng.uniform(-np.pi, np.pi))
    return poses, goals


def segment_meets_box(p0: np.ndarray, p1: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> bool:
    """Liang-Barsky: does the segment p0→p1 meet the closed box [lo, hi]?"""
    t0, t1 = 0.0, 1.0
    for a in range(2):
        d = p1[a] - p0[a]
        if d == 0.0:
            if p0[a] < lo[a] or p0[a] > hi[a]:
                return False
            continue
        ta, tb = (lo[a] - p0[a]) / d, (hi[a] - p0[a]) / d
        if ta > tb:
            ta, tb = tb, ta
        t0, t1 = max(t0, ta), min(t1, tb)
        if t0 > t1:
            return False
    return True


def segment_crosses_wall(walls: np.ndarray, cell: float, p0: np.ndarray,
                         p1: np.ndarray) -> bool:
    h, w = walls.shape
    i0, i1 = sorted((int(math.floor(p0[0] / cell)), int(math.floor(p1[0] / cell))))
    j0, j1 = sorted((int(math.floor(p0[1] / cell)), int(math.floor(p1[1] / cell))))
    for j in range(j0 - 1, j1 + 2):
        for i in range(i0 - 1, i1 + 2):
            inside = 0 <= i < w and 0 <= j < h
            if inside and not walls[j, i]:
                continue
            lo = np.array([i * cell, j * cell])
            if segment_meets_box(p0, p1, lo, lo + cell):
                return True
    return False


def check_invariants(walls: np.ndarray, cell: float, before: np.ndarray, after: np.ndarray,
                     goals: np.ndarray, state: MoveState, was_active: np.ndarray) -> None:
    assert np.all(np.isfinite(after))
    assert np.all((after[..., 2] > -math.pi) & (after[..., 2] <= math.pi))
    for g in range(after.shape[0]):
        for k in range(4):
            x, y = after[g, k, :2]
            assert not disc_overlaps_walls_reference(walls, cell, x, y, R_ROBOT)
            for j in range(k + 1, 4):
                assert (x - after[g, j, 0]) ** 2 + (y - after[g, j, 1]) ** 2 >= 36.0
            for q in range(2):
                assert (x - goals[g, q, 0]) ** 2 + (y - goals[g, q, 1]) ** 2 >= 49.0
            assert not segment_crosses_wall(walls, cell, before[g, k, :2], after[g, k, :2])
            step = math.hypot(*(after[g, k, :2] - before[g, k, :2]))
            assert step <= STEP_MAX + 1e-12
            if state.blocked[g, k]:
                np.testing.assert_array_equal(after[g, k], before[g, k])
        if was_active[g] and state.winner[g] >= 0:
            winner_k = next(k for k in range(4)
                            if k % 2 == state.winner[g]
                            and np.hypot(*(after[g, k, :2] - goals[g, 1 - k % 2]))
                            <= R_ROBOT + R_GOAL + cell + 1e-12)
            np.testing.assert_array_equal(after[g, winner_k + 1:], before[g, winner_k + 1:])
        if not was_active[g]:
            np.testing.assert_array_equal(after[g], before[g])


scenario = dict(
    seed=st.integers(0, 2**32 - 1),
    cell=st.sampled_from([1.0, 2.0, 0.5]),
    model=st.sampled_from(["nelson2003", "exact"]),
    n_steps=st.integers(1, 25),
    forward_bias=st.floats(0.0, 0.8),
)


def draw_commands(rng: np.random.Generator, n_games: int, bias: float) -> np.ndarray:
    c = rng.uniform(-1.3, 1.3, (n_games, 4, 2)) + bias
    c[rng.random(c.shape) < 0.02] = np.nan
    return c


@settings(deadline=None, max_examples=40)
@given(**scenario)
def test_no_overlap_no_wall_crossing_after_any_commands(seed: int, cell: float, model: str,
                                                        n_steps: int,
                                                        forward_bias: float) -> None:
    rng = np.random.default_rng(seed)
    walls = random_world(rng, cell)
    made = crowded_scene(walls, cell, 6, rng)
    assume(made is not None)  # the random walls may leave no room
    poses, goals = made
    state = MoveState.new(6)
    active = np.ones(6, dtype=bool)
    for _ in range(n_steps):
        before, was_active = poses.copy(), active.copy()
        move_games(walls, cell, poses, goals, draw_commands(rng, 6, forward_bias), active,
                   *state.arrays(), model=model)
        check_invariants(walls, cell, before, poses, goals, state, was_active)


@settings(deadline=None, max_examples=25)
@given(**scenario)
def test_compiled_mover_equals_reference_on_any_commands(seed: int, cell: float, model: str,
                                                         n_steps: int,
                                                         forward_bias: float) -> None:
    rng = np.random.default_rng(seed)
    walls = random_world(rng, cell)
    made = crowded_scene(walls, cell, 4, rng)
    assume(made is not None)
    poses, goals = made
    fast, ref = (poses.copy(), MoveState.new(4), np.ones(4, bool)), \
        (poses.copy(), MoveState.new(4), np.ones(4, bool))
    for _ in range(n_steps):
        c = draw_commands(rng, 4, forward_bias)
        move_games(walls, cell, fast[0], goals, c, fast[2], *fast[1].arrays(), model=model)
        move_games_reference(walls, cell, ref[0], goals, c, ref[2], *ref[1].arrays(),
                             model=model)
        np.testing.assert_array_equal(fast[0], ref[0])
        for a, b in zip(fast[1].arrays(), ref[1].arrays(), strict=True):
            np.testing.assert_array_equal(a, b)
        np.testing.assert_array_equal(fast[2], ref[2])
