"""``kb-table`` (Table 6.1's nine rules read as a robot that means to find the goal):
compiled kernels equal the plain reference, rules 1-5 and 9 are the literal reading's,
and rules 6-8 do what docs/controllers.md says on hand-built scenes."""

from __future__ import annotations

import numpy as np
import pytest
from kb_table_inputs import OPP_GOAL, OPP_ROBOT, OWN_GOAL, OWN_ROBOT, WALL, blank, crafted_sequence

from evbots.controllers import CONTROLLERS, KIND_KB_TABLE, KIND_KB_TABLE_LITERAL
from evbots.controllers import knowledge_table as lit
from evbots.controllers import knowledge_table_competent as kc
from evbots.controllers.knowledge_table_competent import (
    MEMORY_SIZE,
    kb_table_act,
    kb_table_act_batch,
    kb_table_behaviour_reference,
    new_memory,
)


def act(x: np.ndarray, m: np.ndarray | None = None, u: float = 0.3) -> tuple[float, float, int]:
    return kb_table_behaviour_reference(x, new_memory(1)[0] if m is None else m, u)


@pytest.mark.parametrize("source", ["random", "crafted"])
def test_compiled_one_robot_and_batch_equal_the_reference_over_sequences(source: str) -> None:
    rng = np.random.default_rng(12)
    n, steps = 16, 150
    if source == "random":
        xs = np.where(
            rng.random((steps, n, 150)) < 0.3, rng.uniform(0.01, 0.999, (steps, n, 150)), 1.0
        )
    else:
        xs = np.stack([crafted_sequence(rng, steps) for _ in range(n)], axis=1)
    mem_ref, mem_one, mem_batch = new_memory(n), new_memory(n), new_memory(n)
    out_one, out_batch = np.zeros((n, 2)), np.zeros((n, 2))
    mask = np.ones(n, dtype=bool)
    codes = set()
    for t in range(steps):
        u = rng.random(n)
        kb_table_act_batch(xs[t], mem_batch, u, mask, out_batch)
        for i in range(n):
            left, right, code = kb_table_behaviour_reference(xs[t, i], mem_ref[i], float(u[i]))
            assert kb_table_act(xs[t, i], mem_one[i], float(u[i]), out_one[i]) == code
            codes.add(code)
            assert (
                (left, right)
                == (out_one[i, 0], out_one[i, 1])
                == (out_batch[i, 0], out_batch[i, 1])
            ), (t, i, code)
        np.testing.assert_array_equal(mem_ref, mem_one)
        np.testing.assert_array_equal(mem_ref, mem_batch)
    if source == "crafted":
        assert codes == set(range(1, 10))  # every behaviour of Table 6.1 reached


def test_both_readings_are_registered_with_kinds_and_memories_of_their_own() -> None:
    new, old = CONTROLLERS["kb-table"], CONTROLLERS["kb-table-literal"]
    assert (new.kind, old.kind) == (KIND_KB_TABLE, KIND_KB_TABLE_LITERAL) == (7, 6)
    assert new.memory_size == MEMORY_SIZE == lit.MEMORY_SIZE + 1 == 94
    assert old.memory_size == 93 and new.draws == old.draws == "uniform"
    x = blank()
    x[WALL : WALL + 15] = 0.4  # a wall on the left, 24 in: the readings differ here
    assert new.act_reference(x, np.zeros(94), 0.3) != old.act_reference(x, np.zeros(93), 0.3)


@pytest.mark.parametrize(
    "block, lo, hi, value",
    [
        (OPP_GOAL, 3, 9, 0.7),
        (OWN_GOAL, 10, 16, 0.3),
        (OWN_ROBOT, 5, 9, 0.2),
        (OPP_ROBOT, 12, 17, 0.2),
        (OPP_ROBOT, 12, 17, 0.5),
    ],
)
def test_behaviours_1_to_5_are_the_literal_readings(block, lo, hi, value) -> None:
    x = blank()
    x[WALL : WALL + 30] = np.linspace(0.3, 0.9, 30)
    x[block + lo : block + hi] = value
    got = act(x)
    assert got == lit.kb_table_behaviour_reference(x, lit.new_memory(1)[0], 0.3)
    assert got[2] in (1, 2, 3, 4, 5)


def test_behaviour6_extracts_from_a_close_wall_ahead_towards_the_more_open_half() -> None:
    x = blank()
    x[WALL : WALL + 30] = np.linspace(0.3, 0.05, 30)  # closest on the right, ahead under 9 in
    left, right, code = act(x)
    assert code == kc.B_EXTRACT and (left, right) == (-0.5, 0.5)  # spins left, 53 deg a step
    x[WALL : WALL + 30] = np.linspace(0.05, 0.3, 30)
    assert act(x)[:2] == (0.5, -0.5)  # spins right


def test_behaviour6_ignores_a_close_wall_beside_the_path() -> None:
    """The literal reading spins at a wall 9 in away anywhere in view; a wall close on one
    side with the way ahead clear is left to behaviour 7, which drives on."""
    x = blank()
    x[WALL : WALL + 4] = 0.12  # groups 0-3 (about 20 deg left), 7 in away
    x[WALL + 4 : WALL + 30] = 0.8
    left, right, code = act(x)
    assert code == kc.B_FOLLOW and left > 0.0 and right > 0.0
    assert lit.kb_table_behaviour_reference(x, lit.new_memory(1)[0], 0.3)[2] == lit.B_EXTRACT


def test_behaviour6_keeps_its_spin_direction_until_the_way_ahead_is_clear() -> None:
    m = new_memory(1)[0]
    x = blank()
    x[WALL : WALL + 30] = np.linspace(0.3, 0.05, 30)  # more room on the left
    assert act(x, m)[:2] == (-0.5, 0.5) and m[kc.M_SPIN_DIR] == 1.0
    y = blank()
    y[WALL : WALL + 30] = np.linspace(0.05, 0.3, 30)  # the corner turns: more room right
    assert act(y, m)[:2] == (-0.5, 0.5)  # still left: no dithering in the corner
    clear = blank()
    clear[WALL : WALL + 30] = 0.8
    assert act(clear, m)[2] == kc.B_FOLLOW and m[kc.M_SPIN_DIR] == 0.0
    assert act(y, m)[:2] == (0.5, -0.5)  # a new extraction chooses afresh


def test_behaviour7_steers_at_the_deepest_opening() -> None:
    x = blank()
    x[WALL : WALL + 30] = 0.5
    x[WALL + 22 : WALL + 27] = 0.9  # the corridor goes on to the right
    left, right, code = act(x)
    theta = kc.deepest_opening(x)
    assert code == kc.B_FOLLOW and theta < 0.0 and left > right  # turns right
    assert theta == pytest.approx(0.5 * (lit._BEARING[22] + lit._BEARING[26]))
    x[WALL + 22 : WALL + 27] = 0.5
    x[WALL + 2 : WALL + 7] = 0.9  # now to the left
    left, right, _ = act(x)
    assert left < right


def test_behaviour7_takes_the_leftmost_of_equally_deep_openings() -> None:
    x = blank()
    x[WALL : WALL + 30] = 0.5
    x[WALL + 0 : WALL + 5] = 0.9
    x[WALL + 25 : WALL + 30] = 0.9
    assert kc.deepest_opening(x) == pytest.approx(0.5 * (lit._BEARING[0] + lit._BEARING[4]))


@pytest.mark.parametrize("ahead, speed", [(0.2, 0.5), (0.3, 0.75), (0.4, 1.0), (0.9, 1.0)])
def test_behaviour7_slows_as_the_wall_ahead_nears(ahead: float, speed: float) -> None:
    x = blank()
    x[WALL : WALL + 30] = ahead  # a wall straight across...
    x[WALL + 12 : WALL + 18] = (
        ahead + 0.05
    )  # ...a little deeper straight ahead: no turn to speak of
    left, right, code = act(x)
    assert code == kc.B_FOLLOW and abs(left - right) < 0.01
    assert 0.5 * (left + right) == pytest.approx(speed, abs=0.005)


def test_behaviour8_full_speed_in_free_space() -> None:
    assert act(blank()) == (1.0, 1.0, kc.B_FORWARD)


def test_behaviour9_rotates_after_3_unchanged_steps_and_clears_the_spin_direction() -> None:
    x = blank()
    x[WALL : WALL + 30] = np.linspace(0.3, 0.05, 30)  # a close wall ahead: behaviour 6
    m = new_memory(1)[0]
    codes = [act(x, m, 0.125)[2] for _ in range(lit.IMMOBILE_STEPS)]
    assert codes == [kc.B_EXTRACT] * 3
    left, right, code = act(x, m, 0.125)  # frozen view: 45 deg to the left, one step
    assert code == kc.B_ROTATE and right == pytest.approx(5 / 8 * np.sin(np.radians(45.0)))
    assert m[kc.M_SPIN_DIR] == 0.0


def test_behaviour1_takes_precedence_over_extracting_from_a_wall_ahead() -> None:
    x = blank()
    x[WALL : WALL + 30] = np.linspace(0.3, 0.05, 30)  # behaviour 6 would apply...
    x[OPP_GOAL + 3 : OPP_GOAL + 6] = 0.5  # ...but the enemy goal is in view, to the left
    left, right, code = act(x)
    assert code == lit.B_HOME and right > left


def test_in_test3_self_play_it_draws_less_and_covers_more_than_the_literal_reading() -> None:
    """Tuning positions (seed 2), 20 games: the competent reading's robots find goals."""
    from evbots.evaluation.search import search_diagnostics

    new = search_diagnostics("kb-table", "kb-table", world="test3", pairs=10, seed=2)
    old = search_diagnostics(
        "kb-table-literal", "kb-table-literal", world="test3", pairs=10, seed=2
    )
    assert new["games"] == old["games"] == 20
    assert (new["draws"], old["draws"]) == (2, 13)  # of 20
    assert new["controller_search"]["coverage_100"] > 1.5 * old["controller_search"]["coverage_100"]
