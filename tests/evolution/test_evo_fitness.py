"""Bimodal fitness (eq 5.1-5.3, Table 5.1)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from evbots.evolution.fitness import (
    DRAW,
    LOSE,
    WIN,
    FitnessConstants,
    bimodal_fitness,
    mean_fitness,
    mode1_fitness,
    mode2_points,
)

D = 36.0  # half of train1's 72 in

TABLE_5_1 = [
    ((WIN, WIN), 3.0),
    ((WIN, DRAW), 1.0),
    ((WIN, LOSE), 0.5),
    ((DRAW, DRAW), 0.0),
    ((DRAW, LOSE), 0.0),
    ((LOSE, LOSE), 0.0),
]


@pytest.mark.parametrize(("pair", "points"), TABLE_5_1)
@pytest.mark.parametrize("swap", [False, True], ids=["as-listed", "colours-swapped"])
def test_mode2_points_match_every_row_of_table_5_1(pair, points, swap):
    outcome = np.array([pair[::-1] if swap else pair])
    assert mode2_points(outcome).tolist() == [points]


def test_mode2_points_are_vectorised_over_the_population():
    outcome = np.array([pair for pair, _ in TABLE_5_1])
    assert mode2_points(outcome).tolist() == [3.0, 1.0, 0.5, 0.0, 0.0, 0.0]


def test_a_single_win_uses_mode2_and_discards_a_terrible_mode1():
    # stuck, never moved, always out of range: F1 would be -3, but one win gives 0.5
    fit = bimodal_fitness(np.array([[WIN, LOSE]]), np.zeros((1, 2)), np.ones((1, 2), bool),
                          np.ones((1, 2)), D)
    assert fit.fitness.tolist() == [0.5]
    assert fit.mode2.tolist() == [True]
    assert fit.f1.tolist() == [-3.0]


def test_no_win_uses_mode1_value_computed_by_hand():
    # game 1: d = 18 of D = 36 -> 0.5, immobilised -> +1, oor 0.2 -> +0.2: penalty 1.7
    # game 2: d = 40 >= D -> 0, mobile, oor 0 -> penalty 0
    fit = bimodal_fitness(np.array([[DRAW, LOSE]]), np.array([[18.0, 40.0]]),
                          np.array([[True, False]]), np.array([[0.2, 0.0]]), D)
    assert fit.mode2.tolist() == [False]
    assert fit.fitness[0] == pytest.approx(-(1.7 + 0.0) / 2)


def test_mode_switch_within_one_population():
    outcome = np.array([[WIN, WIN], [DRAW, DRAW], [LOSE, WIN], [LOSE, LOSE]])
    d = np.array([[0.0, 0.0], [36.0, 36.0], [0.0, 0.0], [9.0, 27.0]])
    fit = bimodal_fitness(outcome, d, np.zeros((4, 2), bool), np.zeros((4, 2)), D)
    assert fit.fitness.tolist() == [3.0, 0.0, 0.5, -0.5]
    assert fit.mode2.tolist() == [True, False, True, False]
    assert fit.wins.tolist() == [2, 0, 1, 0]


def test_mode1_extremes_are_minus_three_and_zero():
    worst = mode1_fitness(np.zeros((1, 2)), np.ones((1, 2), bool), np.ones((1, 2)), D)
    best = mode1_fitness(np.full((1, 2), D), np.zeros((1, 2), bool), np.zeros((1, 2)), D)
    assert worst.tolist() == [-3.0]
    assert best.tolist() == [0.0]


def test_travelling_beyond_half_the_world_earns_nothing_more():
    near = mode1_fitness(np.full((1, 2), D), np.zeros((1, 2), bool), np.zeros((1, 2)), D)
    far = mode1_fitness(np.full((1, 2), 5 * D), np.zeros((1, 2), bool), np.zeros((1, 2)), D)
    assert near.tolist() == far.tolist() == [0.0]


@settings(max_examples=200, deadline=None)
@given(d=st.lists(st.floats(0, 1e4), min_size=2, max_size=2),
       imm=st.lists(st.booleans(), min_size=2, max_size=2),
       oor=st.lists(st.floats(0, 1), min_size=2, max_size=2),
       half=st.floats(1.0, 1e3))
def test_mode1_always_lies_in_minus_three_to_zero(d, imm, oor, half):
    f1 = mode1_fitness(np.array([d]), np.array([imm]), np.array([oor]), half)
    assert -3.0 <= f1[0] <= 0.0


def test_constants_are_configurable():
    c = FitnessConstants(win_win=5.0, win_draw=2.0, win_lose=0.25, alpha=0.1, s=2.0, m=0.0)
    outcome = np.array([[WIN, WIN], [WIN, DRAW], [WIN, LOSE], [DRAW, DRAW]])
    d = np.array([[0, 0], [0, 0], [0, 0], [26.0, 36.0]])
    imm = np.array([[0, 0], [0, 0], [0, 0], [1, 0]], bool)
    fit = bimodal_fitness(outcome, d, imm, np.ones((4, 2)), D, c)
    # last: alpha*(36-26) = 1 plus s = 2 in game 1, 0 in game 2, m = 0 -> -(3 + 0)/2
    assert fit.fitness.tolist() == [5.0, 2.0, 0.25, -1.5]


def test_mode2_points_must_stay_positive():
    with pytest.raises(ValueError, match="win_lose"):
        FitnessConstants(win_lose=0.0)


def test_fitness_integration_averages_tournaments_and_counts_mode2_share():
    a = bimodal_fitness(np.array([[WIN, WIN], [DRAW, DRAW]]), np.zeros((2, 2)),
                        np.zeros((2, 2), bool), np.zeros((2, 2)), D)
    b = bimodal_fitness(np.array([[LOSE, LOSE], [DRAW, DRAW]]), np.full((2, 2), D),
                        np.zeros((2, 2), bool), np.zeros((2, 2)), D)
    fit, mode2 = mean_fitness([a, b])
    assert fit.tolist() == [1.5, -0.5]
    assert mode2.tolist() == [0.5, 0.0]


def test_bad_shapes_and_codes_are_refused():
    with pytest.raises(ValueError, match=r"\(P, 2\)"):
        mode2_points(np.array([WIN, WIN]))
    with pytest.raises(ValueError, match="outcome codes"):
        mode2_points(np.array([[2, 0]]))
