"""Tournaments (dissertation 5.3.2)."""

from __future__ import annotations

import numpy as np
import pytest
from evo_fakes import results_from

from evbots.evolution.fitness import DRAW, LOSE, WIN
from evbots.evolution.tournament import OPPONENT_FORMS, build_tournament, focal_outcomes


@pytest.mark.parametrize("form", OPPONENT_FORMS)
def test_forty_individuals_play_eighty_games_each_once_red_once_green(form):
    t = build_tournament(40, form, np.random.default_rng(0))
    assert t.n_games == 80
    assert np.bincount(t.focal).tolist() == [2] * 40
    for i in range(40):
        assert t.red_net[2 * i] == i and t.green_net[2 * i + 1] == i
    assert t.focal_team.tolist() == [0, 1] * 40


@pytest.mark.parametrize("form", OPPONENT_FORMS)
@pytest.mark.parametrize("seed", range(20))
def test_nobody_plays_against_itself(form, seed):
    t = build_tournament(10, form, np.random.default_rng(seed))
    assert np.all(t.red_net != t.green_net)
    assert np.all(t.opponent != t.focal)


@pytest.mark.parametrize("seed", range(10))
def test_constant_opponent_plays_every_other_individuals_games(seed):
    t = build_tournament(40, "constant", np.random.default_rng(seed))
    opp = t.opponent.reshape(40, 2)
    values, counts = np.unique(opp, return_counts=True)
    c = values[np.argmax(counts)]
    others = np.arange(40) != c
    assert np.all(opp[others] == c)
    assert opp[c, 0] == opp[c, 1] != c


def test_random_opponent_is_drawn_anew_for_every_game():
    t = build_tournament(40, "random", np.random.default_rng(1))
    opp = t.opponent.reshape(40, 2)
    assert np.count_nonzero(opp[:, 0] != opp[:, 1]) > 30  # independent draws per game
    many = np.concatenate([build_tournament(5, "random", np.random.default_rng(s)).opponent
                           .reshape(5, 2)[0] for s in range(2000)])
    # individual 0's opponents are uniform over the other four
    assert np.bincount(many, minlength=5)[0] == 0
    assert np.allclose(np.bincount(many, minlength=5)[1:] / many.size, 0.25, atol=0.03)


def test_random_pair_form_uses_one_opponent_for_both_games_of_a_pair():
    t = build_tournament(40, "random_pair", np.random.default_rng(2))
    opp = t.opponent.reshape(40, 2)
    assert np.all(opp[:, 0] == opp[:, 1])


def test_same_generator_gives_the_same_tournament():
    a = build_tournament(40, "random", np.random.default_rng(7))
    b = build_tournament(40, "random", np.random.default_rng(7))
    assert a.red_net.tolist() == b.red_net.tolist()
    assert a.green_net.tolist() == b.green_net.tolist()


def test_unknown_form_and_tiny_population_are_refused():
    with pytest.raises(ValueError, match="unknown opponent form"):
        build_tournament(4, "swiss", np.random.default_rng(0))  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="at least 2"):
        build_tournament(1, "random", np.random.default_rng(0))


def test_focal_outcomes_take_the_focal_teams_side_of_each_game():
    t = build_tournament(2, "random", np.random.default_rng(0))
    # game 0: focal 0 red, red wins; game 1: focal 0 green, red wins;
    # game 2: focal 1 red, draw;      game 3: focal 1 green, green wins
    disp = np.array([[1.0, 2.0], [3.0, 4.0], [5.0, 6.0], [7.0, 8.0]])
    imm = np.array([[True, False], [False, True], [False, False], [True, False]])
    oor = np.array([[0.1, 0.2], [0.3, 0.4], [0.5, 0.6], [0.7, 0.8]])
    outcome, d, im, o = focal_outcomes(t, results_from([0, 0, -1, 1], disp, imm, oor))
    assert outcome.tolist() == [[WIN, LOSE], [DRAW, WIN]]
    assert d.tolist() == [[1.0, 4.0], [5.0, 8.0]]
    assert im.tolist() == [[True, True], [False, False]]
    assert o.tolist() == [[0.1, 0.4], [0.5, 0.8]]
