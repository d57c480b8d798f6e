"""The knowledge-based controller (Table 6.1): compiled kernels equal the plain reference,
and each behaviour does what the table says on crafted inputs."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from evbots.controllers import knowledge_based as kb
from evbots.controllers.knowledge_based import (
    MEMORY_SIZE,
    kb_act,
    kb_act_batch,
    kb_act_reference,
    kb_behaviour_reference,
    new_memory,
)

WALL, OWN_ROBOT, OPP_ROBOT, OWN_GOAL, OPP_GOAL = 0, 30, 60, 90, 120


def blank() -> np.ndarray:
    return np.ones(150)


def moving_memory() -> np.ndarray:
    """Memory of a robot in the middle of a run (no look-around due, nothing pending)."""
    m = new_memory(1)[0]
    m[kb.M_RUN_LEFT] = 10.0
    m[kb.M_PREF_LEFT] = 50.0
    m[kb.M_SCAN_TARGET] = np.pi  # the chosen opening is behind: no course to hold
    return m


def random_inputs(rng: np.random.Generator, n: int) -> np.ndarray:
    """Sparse views: each reading seen with probability 0.3, else 1.0."""
    seen = rng.random((n, 150)) < 0.3
    return np.where(seen, rng.uniform(0.01, 0.999, (n, 150)), 1.0)


def crafted_sequence(rng: np.random.Generator, steps: int) -> np.ndarray:
    """Inputs that trigger every behaviour: frozen views (immobilisation), walls, goals,
    robots, empty views, repeated for several steps each."""
    frames = []
    for _ in range(steps):
        kind = rng.integers(7)
        x = blank()
        if kind == 1:
            x[OPP_GOAL + rng.integers(25):][:5] = rng.uniform(0.1, 0.9)
            x[WALL:WALL + 30] = rng.uniform(0.05, 1.0, 30)
        elif kind == 2:
            x[OWN_GOAL + 10:OWN_GOAL + 16] = 0.2
        elif kind == 3:
            x[OWN_ROBOT + 5:OWN_ROBOT + 9] = rng.uniform(0.05, 0.5)
        elif kind == 4:
            x[OPP_ROBOT + 12:OPP_ROBOT + 17] = rng.uniform(0.05, 0.7)
        elif kind == 5:
            x[WALL:WALL + 30] = rng.uniform(0.03, 0.3, 30)
        elif kind == 6:
            x[WALL:WALL + 30] = np.linspace(0.2, 0.9, 30)
        repeat = int(rng.integers(1, 6))
        frames.extend([x] * repeat)
    return np.array(frames[:steps])


def test_memory_size_is_exported_and_zero_memory_is_valid() -> None:
    assert MEMORY_SIZE == 19
    m = new_memory(3)
    assert m.shape == (3, MEMORY_SIZE) and not m.any()


@pytest.mark.parametrize("source", ["random", "crafted"])
def test_compiled_serial_and_batch_equal_reference_over_sequences(source: str) -> None:
    rng = np.random.default_rng(7)
    n, steps = 24, 150
    if source == "random":
        xs = [random_inputs(rng, n) for _ in range(steps)]
    else:
        seqs = [crafted_sequence(rng, steps) for _ in range(n)]
        xs = [np.array([seqs[i][t] for i in range(n)]) for t in range(steps)]
    mem_ref, mem_one, mem_batch = new_memory(n), new_memory(n), new_memory(n)
    out_one, out_batch = np.zeros((n, 2)), np.zeros((n, 2))
    mask = np.ones(n, dtype=bool)
    codes = set()
    for t in range(steps):
        u = rng.random(n)
        kb_act_batch(xs[t], mem_batch, u, mask, out_batch)
        for i in range(n):
            left, right, code = kb_behaviour_reference(xs[t][i], mem_ref[i], float(u[i]))
            codes.add(code)
            kb_act(xs[t][i], mem_one[i], float(u[i]), out_one[i])
            assert (left, right) == (out_one[i, 0], out_one[i, 1]) == \
                (out_batch[i, 0], out_batch[i, 1]), (t, i, code)
        np.testing.assert_array_equal(mem_ref, mem_one)
        np.testing.assert_array_equal(mem_ref, mem_batch)
    if source == "crafted":  # the crafted inputs reach every behaviour of Table 6.1
        assert {1, 2, 3, 4, 5, 6, 7, 9}.issubset(codes)


def test_batch_leaves_masked_rows_untouched() -> None:
    rng = np.random.default_rng(1)
    x = random_inputs(rng, 6)
    mem = new_memory(6)
    out = np.full((6, 2), 7.0)
    mask = np.array([True, False, True, False, False, True])
    kb_act_batch(x, mem, rng.random(6), mask, out)
    assert np.all(out[~mask] == 7.0) and not mem[~mask].any()
    assert np.all(np.abs(out[mask]) <= 1.0)


def test_reference_returns_commands_in_range_and_updates_memory() -> None:
    m = new_memory(1)[0]
    left, right = kb_act_reference(blank(), m, 0.5)
    assert -1.0 <= left <= 1.0 and -1.0 <= right <= 1.0
    assert m.any()


def test_first_step_is_a_look_around_spin() -> None:
    left, right, code = kb_behaviour_reference(blank(), new_memory(1)[0], 0.3)
    assert code == kb.B_SCAN and left == -right and right > 0


@pytest.mark.parametrize("groups, turns", [((2, 6), "left"), ((24, 28), "right"),
                                            ((13, 17), "straight")])
def test_behaviour1_homes_on_the_opponent_goal(groups: tuple[int, int], turns: str) -> None:
    x = blank()
    x[OPP_GOAL + groups[0]:OPP_GOAL + groups[1]] = 0.5
    left, right, code = kb_behaviour_reference(x, moving_memory(), 0.3)
    assert code == kb.B_HOME
    assert left > 0 and right > 0
    if turns == "left":
        assert right > left
    elif turns == "right":
        assert left > right
    else:
        assert abs(left - right) < 0.05


def test_behaviour1_preempts_a_look_around_and_everything_else() -> None:
    x = blank()
    x[OPP_GOAL + 14:OPP_GOAL + 16] = 0.8
    x[OWN_GOAL + 3:OWN_GOAL + 5] = 0.1
    x[OPP_ROBOT + 20:OPP_ROBOT + 22] = 0.1
    m = new_memory(1)[0]  # a look-around is due
    _, _, code = kb_behaviour_reference(x, m, 0.3)
    assert code == kb.B_HOME and m[kb.M_SCAN_STEP] == 0.0


def test_behaviour1_steers_past_a_wall_corner_on_the_goal_line() -> None:
    x = blank()
    x[OPP_GOAL + 14:OPP_GOAL + 16] = 0.8  # goal dead ahead, 48 in
    x[WALL + 16:WALL + 19] = 0.25  # a wall corner just right of the line, 15 in away
    left, right, code = kb_behaviour_reference(x, moving_memory(), 0.3)
    assert code == kb.B_HOME and right > left  # aims left of the corner


def test_behaviour2_turns_away_from_the_own_goal() -> None:
    x = blank()
    x[OWN_GOAL + 3:OWN_GOAL + 7] = 0.2  # own goal on the left, 12 in
    left, right, code = kb_behaviour_reference(x, moving_memory(), 0.3)
    assert code == kb.B_OWN_GOAL and left > right  # turns right, away


def test_behaviour3_passes_a_teammate_on_the_right() -> None:
    x = blank()
    x[OWN_ROBOT + 13:OWN_ROBOT + 17] = 0.25  # teammate dead ahead
    left, right, code = kb_behaviour_reference(x, moving_memory(), 0.3)
    assert code == kb.B_TEAMMATE and left > right  # veers right: teammate on our left


def test_behaviour4_blocks_a_close_enemy_then_gives_up() -> None:
    x = blank()
    x[OPP_ROBOT + 3:OPP_ROBOT + 7] = 0.2  # enemy on the left, 12 in
    m = moving_memory()
    codes = []
    for _ in range(kb.BLOCK_STEPS + 1):
        x_step = x.copy()
        x_step[WALL + 29] = 0.9 - 0.01 * len(codes)  # the scene changes: not stuck
        left, right, code = kb_behaviour_reference(x_step, m, 0.3)
        codes.append(code)
        if code == kb.B_BLOCK:
            assert right > left  # turns towards the enemy
    assert codes[:kb.BLOCK_STEPS] == [kb.B_BLOCK] * kb.BLOCK_STEPS
    assert codes[-1] == kb.B_AVOID_ENEMY  # cool-down: avoided instead


def test_behaviour5_avoids_a_distant_enemy() -> None:
    x = blank()
    x[OPP_ROBOT + 20:OPP_ROBOT + 23] = 0.5  # enemy on the right, 30 in
    left, right, code = kb_behaviour_reference(x, moving_memory(), 0.3)
    assert code == kb.B_AVOID_ENEMY and right > left  # turns left, away


def test_behaviour6_spins_out_of_a_corner_towards_the_open_side() -> None:
    x = blank()
    x[WALL:WALL + 30] = np.linspace(0.3, 0.06, 30)  # closer on the right
    m = moving_memory()
    left, right, code = kb_behaviour_reference(x, m, 0.3)
    assert code == kb.B_EXTRACT and left == -right and right > 0  # spins left
    x2 = x.copy()
    x2[WALL:WALL + 30] = np.linspace(0.06, 0.3, 30)[::-1]  # still a corner, now mirrored
    x2[WALL + 29] = 0.061
    _, right2, code2 = kb_behaviour_reference(x2, m, 0.3)
    assert code2 == kb.B_EXTRACT and right2 > 0  # keeps its direction: no dithering


def test_behaviour7_follows_a_corridor_towards_open_space() -> None:
    x = blank()
    x[WALL:WALL + 30] = np.concatenate([np.full(15, 0.9), np.full(15, 0.4)])
    left, right, code = kb_behaviour_reference(x, moving_memory(), 0.3)
    assert code == kb.B_FOLLOW and right > left > 0  # veers left, into the open


def test_behaviour7_holds_the_course_of_the_chosen_opening_while_it_is_clear() -> None:
    x = blank()
    x[WALL:WALL + 30] = np.concatenate([np.full(15, 0.9), np.full(15, 0.4)])
    m = moving_memory()
    m[kb.M_SCAN_TARGET] = -np.radians(10.0)  # the opening: 10 deg to the right
    left, right, code = kb_behaviour_reference(x, m, 0.3)
    assert code == kb.B_FOLLOW and left > right  # holds course to the right
    x[WALL + 10:WALL + 24] = 0.15  # the course is now blocked 9 in ahead
    left, right, code = kb_behaviour_reference(x, m, 0.3)
    assert code == kb.B_FOLLOW and right > left  # back to following the open space


def test_behaviour8_moves_forward_in_free_space() -> None:
    left, right, code = kb_behaviour_reference(blank(), moving_memory(), 0.3)
    assert code == kb.B_FORWARD and left == right == 1.0


@pytest.mark.parametrize("uniform, direction", [(0.2, 1.0), (0.7, -1.0)])
def test_behaviour9_unchanged_readings_start_a_random_rotation(uniform: float,
                                                               direction: float) -> None:
    x = blank()
    x[WALL:WALL + 30] = 0.5  # a wall in view that does not change: stuck
    m = moving_memory()
    codes = [kb_behaviour_reference(x, m, uniform)[2] for _ in range(kb.UNCHANGED_STEPS)]
    assert kb.B_ESCAPE not in codes
    left, right, code = kb_behaviour_reference(x, m, uniform)
    assert code == kb.B_ESCAPE and (left, right) == (-1.0, -1.0)  # backs up first
    left, right, code = kb_behaviour_reference(x, m, 0.99)
    assert code == kb.B_ESCAPE and np.sign(right) == direction and left == -right
    frac = 2 * uniform - (0 if uniform < 0.5 else 1)
    angle = kb.ESCAPE_MIN_DEG + (kb.ESCAPE_MAX_DEG - kb.ESCAPE_MIN_DEG) * frac
    spins = int(np.ceil(angle / kb.ESCAPE_STEP_DEG))
    assert m[kb.M_SPIN_LEFT] == spins - 1


def test_behaviour9_is_not_triggered_in_open_space() -> None:
    m = moving_memory()
    codes = [kb_behaviour_reference(blank(), m, 0.3)[2] for _ in range(8)]
    assert kb.B_ESCAPE not in codes


def test_escape_is_not_preempted_by_the_goal() -> None:
    x = blank()
    x[WALL:WALL + 30] = 0.5
    m = moving_memory()
    for _ in range(kb.UNCHANGED_STEPS + 1):
        kb_behaviour_reference(x, m, 0.2)
    goal = x.copy()
    goal[OPP_GOAL + 14] = 0.5
    assert kb_behaviour_reference(goal, m, 0.2)[2] == kb.B_ESCAPE


def test_look_around_turns_to_the_deepest_opening() -> None:
    """A look-around; only the second view (SCAN_STEP_DEG to the left) has an opening;
    after the last view the robot turns back to it (more than 90 deg: two steps)."""
    m = new_memory(1)[0]
    m[kb.M_PREF_LEFT] = 100.0  # keep the preferred direction 0
    codes = []
    for k in range(kb.SCAN_VIEWS):
        x = blank()
        x[WALL:WALL + 30] = 0.2 + 0.01 * k  # each view differs (not a frozen scene)
        if k == 1:
            x[WALL + 12:WALL + 18] = 1.0
        codes.append(kb_behaviour_reference(x, m, 0.0)[2])
    assert codes[:-1] == [kb.B_SCAN] * (kb.SCAN_VIEWS - 1)
    assert codes[-1] == kb.B_TURN
    target = m[kb.M_SCAN_TARGET]
    expected = np.radians(kb.SCAN_STEP_DEG)
    assert abs(((target - expected) + np.pi) % (2 * np.pi) - np.pi) < 0.05
    left, right, code = kb_behaviour_reference(x, m, 0.0)  # the turn goes on
    assert code == kb.B_TURN


_reading = st.one_of(st.just(1.0), st.floats(min_value=1e-3, max_value=1.0))


@settings(max_examples=60, deadline=None)
@given(frames=st.lists(st.lists(_reading, min_size=150, max_size=150), min_size=1,
                       max_size=12),
       uniforms=st.lists(st.floats(min_value=0.0, max_value=0.999999), min_size=12,
                         max_size=12),
       repeat=st.integers(min_value=1, max_value=5))
def test_property_commands_in_range_and_twins_agree(frames: list[list[float]],
                                                    uniforms: list[float],
                                                    repeat: int) -> None:
    """Any input sequence (each frame held ``repeat`` steps, so escapes happen): commands
    are finite and in [-1, 1], and the compiled kernel equals the reference."""
    m_ref, m_k = new_memory(1)[0], new_memory(1)[0]
    out = np.zeros(2)
    t = 0
    for frame in frames:
        x = np.array(frame)
        for _ in range(repeat):
            u = uniforms[t % len(uniforms)]
            t += 1
            left, right = kb_act_reference(x, m_ref, u)
            kb_act(x, m_k, u, out)
            assert (left, right) == (out[0], out[1])
            assert np.isfinite([left, right]).all() and max(abs(left), abs(right)) <= 1.0
    np.testing.assert_array_equal(m_ref, m_k)
