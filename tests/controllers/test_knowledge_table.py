"""``kb-table-literal`` (Table 6.1 read literally; ``kb-table`` before the competent reading):
compiled kernels equal the plain reference, each behaviour does what the table says on
crafted inputs, the precedence is the table's, and behaviour 9 is the only one with memory."""

from __future__ import annotations

import numpy as np
import pytest
from kb_table_inputs import OPP_GOAL, OPP_ROBOT, OWN_GOAL, OWN_ROBOT, WALL, blank, crafted_sequence

from evbots.controllers import CONTROLLERS, KIND_KB_TABLE_LITERAL
from evbots.controllers import knowledge_table as kt
from evbots.controllers.knowledge_table import (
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
    rng = np.random.default_rng(11)
    n, steps = 16, 150
    if source == "random":
        xs = np.where(rng.random((steps, n, 150)) < 0.3,
                      rng.uniform(0.01, 0.999, (steps, n, 150)), 1.0)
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
            assert (left, right) == (out_one[i, 0], out_one[i, 1]) == \
                (out_batch[i, 0], out_batch[i, 1]), (t, i, code)
        np.testing.assert_array_equal(mem_ref, mem_one)
        np.testing.assert_array_equal(mem_ref, mem_batch)
    if source == "crafted":
        assert codes == set(range(1, 10))  # every behaviour of Table 6.1 reached


def test_registered_with_its_own_kind_and_memory_for_behaviour_9_only() -> None:
    c = CONTROLLERS["kb-table-literal"]
    assert c.kind == KIND_KB_TABLE_LITERAL == 6 and c.kind != CONTROLLERS["kb"].kind
    assert c.memory_size == MEMORY_SIZE == 93 and c.draws == "uniform"


def test_memory_holds_only_behaviour_9_state() -> None:
    """Outside behaviour 9 the commands are a function of this step's inputs alone."""
    rng = np.random.default_rng(2)
    for _ in range(50):
        x = np.where(rng.random(150) < 0.3, rng.uniform(0.01, 0.999, 150), 1.0)
        stale = new_memory(1)[0]
        stale[:kt.N_STATIC] = rng.uniform(0.01, 1.0, kt.N_STATIC)  # other past views
        a = act(x.copy(), stale)
        b = act(x.copy())
        assert a == b and a[2] != kt.B_ROTATE


@pytest.mark.parametrize("groups, turns", [((2, 6), "left"), ((24, 28), "right"),
                                            ((13, 17), "straight")])
def test_behaviour1_homes_on_the_opponent_goal_at_any_range(groups, turns) -> None:
    x = blank()
    x[OPP_GOAL + groups[0]:OPP_GOAL + groups[1]] = 0.99  # 59 in: seen at all
    left, right, code = act(x)
    assert code == kt.B_HOME and left > 0 and right > 0
    assert {"left": right > left, "right": left > right,
            "straight": abs(left - right) < 0.05}[turns]


def test_behaviour1_takes_precedence_over_everything_else() -> None:
    x = blank()
    x[OPP_GOAL + 14:OPP_GOAL + 16] = 0.9
    x[OWN_GOAL + 3:OWN_GOAL + 5] = 0.1
    x[OWN_ROBOT + 8:OWN_ROBOT + 10] = 0.1
    x[OPP_ROBOT + 20:OPP_ROBOT + 22] = 0.1
    x[WALL:WALL + 30] = 0.05
    assert act(x)[2] == kt.B_HOME


def test_behaviour2_turns_away_from_the_own_goal_within_24_inches() -> None:
    x = blank()
    x[OWN_GOAL + 3:OWN_GOAL + 7] = 0.39  # on the left, 23.4 in
    left, right, code = act(x)
    assert code == kt.B_OWN_GOAL and left > right  # turns right, away
    x[OWN_GOAL + 3:OWN_GOAL + 7] = 0.41  # 24.6 in: too far, ignored
    assert act(x)[2] == kt.B_FORWARD


def test_behaviour3_passes_a_teammate_on_the_right_within_24_inches() -> None:
    x = blank()
    x[OWN_ROBOT + 13:OWN_ROBOT + 17] = 0.3  # dead ahead
    left, right, code = act(x)
    assert code == kt.B_TEAMMATE and left > right  # veers right
    x[OWN_GOAL + 13:OWN_GOAL + 15] = 0.3  # the own goal near too: behaviour 2 first
    assert act(x)[2] == kt.B_OWN_GOAL


def test_behaviour4_drives_at_a_close_enemy_and_5_turns_from_a_distant_one() -> None:
    x = blank()
    x[OPP_ROBOT + 3:OPP_ROBOT + 7] = 0.24  # left, 14.4 in
    left, right, code = act(x)
    assert code == kt.B_BLOCK and right > left  # towards it
    x[OPP_ROBOT + 3:OPP_ROBOT + 7] = 0.5  # left, 30 in
    left, right, code = act(x)
    assert code == kt.B_AVOID_ENEMY and left > right  # away from it
    x[OPP_ROBOT + 3:OPP_ROBOT + 7] = 0.61  # beyond 36 in: ignored
    assert act(x)[2] == kt.B_FORWARD


def test_behaviour6_spins_in_place_towards_the_more_open_half() -> None:
    x = blank()
    x[WALL:WALL + 30] = np.linspace(0.6, 0.14, 30)  # closest on the right, under 9 in
    left, right, code = act(x)
    assert code == kt.B_EXTRACT and left == -right and right > 0  # spins left
    x[WALL:WALL + 30] = np.linspace(0.14, 0.6, 30)
    left, right, code = act(x)
    assert code == kt.B_EXTRACT and left == -right and right < 0  # spins right


def test_behaviour7_drives_each_wheel_from_the_opposite_half() -> None:
    x = blank()
    x[WALL:WALL + 15] = 0.4  # walls on the left, 24 in
    left, right, code = act(x)
    assert code == kt.B_FOLLOW and (left, right) == (1.0, pytest.approx(0.4))  # veers right
    x[OWN_ROBOT + 20] = 0.9  # a far teammate is "not detected": still behaviour 7
    assert act(x)[2] == kt.B_FOLLOW


def test_behaviour8_full_speed_in_free_space() -> None:
    assert act(blank()) == (1.0, 1.0, kt.B_FORWARD)


def test_behaviour9_rotates_by_a_random_angle_after_3_unchanged_steps() -> None:
    x = blank()
    x[WALL:WALL + 30] = 0.5
    m = new_memory(1)[0]
    codes = [act(x, m, 0.125)[2] for _ in range(kt.IMMOBILE_STEPS)]
    assert kt.B_ROTATE not in codes  # first sight, then 2 unchanged steps
    left, right, code = act(x, m, 0.125)  # 3rd unchanged: 45 deg to the left, one step
    assert code == kt.B_ROTATE and left == -right
    assert right == pytest.approx(5 / 8 * np.sin(np.radians(45.0)))
    assert act(x, m, 0.9)[2] == kt.B_FOLLOW  # finished: the count started again


@pytest.mark.parametrize("u, steps, sign", [(0.25, 1, 1.0), (0.5, 2, 1.0), (0.75, 1, -1.0),
                                            (0.95, 1, -1.0)])
def test_behaviour9_turns_360u_degrees_the_short_way_in_steps_of_90(u, steps, sign) -> None:
    x = blank()
    x[WALL:WALL + 30] = 0.5
    m = new_memory(1)[0]
    for _ in range(kt.IMMOBILE_STEPS):
        act(x, m, 0.0)
    out = [act(x, m, u) for _ in range(steps)]
    assert all(c == kt.B_ROTATE for _, _, c in out)
    angle = 360 * u if u <= 0.5 else 360 * u - 360
    per_step = np.degrees(np.arcsin(8 / 5 * abs(out[0][1])))
    assert np.sign(out[0][1]) == sign and per_step * steps == pytest.approx(abs(angle))
    assert act(x, m, u)[2] != kt.B_ROTATE


def test_behaviour9_never_fires_in_an_empty_view() -> None:
    m = new_memory(1)[0]
    assert all(act(blank(), m, 0.2)[2] == kt.B_FORWARD for _ in range(10))


def test_behaviour9_detects_frozen_walls_while_a_robot_moves() -> None:
    x = blank()
    x[WALL:WALL + 30] = 0.5
    m = new_memory(1)[0]
    codes = []
    for t in range(kt.IMMOBILE_STEPS + 1):
        y = x.copy()
        y[OPP_ROBOT + t] = 0.9  # a far enemy moving across the view
        codes.append(act(y, m, 0.2)[2])
    assert codes[-1] == kt.B_ROTATE


def test_strength_measurement_plays_kb_table_literal_against_the_unevolved_population() -> None:
    from evbots.evaluation.strength import kb_strength

    r = kb_strength("kb-table-literal", worlds=("test1",), pairs=1, max_steps=10)
    p = r["against_population"]["test1"]
    assert r["controller"] == "kb-table-literal" and p["games"] == 40 * 2
    assert p["kb_wins"] + p["kb_losses"] + p["draws"] == 80
