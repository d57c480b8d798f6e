"""Ratings (openskill Plackett-Luce), the scheduling rule and the Bradley-Terry check."""

from __future__ import annotations

import math

import numpy as np
import pytest
from openskill.models import PlackettLuce
from scipy.optimize import check_grad

from evbots.league.bradley_terry import fit_bradley_terry, win_matrix
from evbots.league.db import Game
from evbots.league.ratings import RatingState, compute_ratings, ranks_of
from evbots.league.schedule import pair_uncertainty, schedule_round


def game(gid: int, red: int, green: int, winner: int) -> Game:
    return Game(gid, 1, 0, red, green, "test1", 1, winner, 10)


def test_winner_ranks_first_and_a_draw_ranks_both_first():
    assert ranks_of(0) == [0, 1] and ranks_of(1) == [1, 0] and ranks_of(-1) == [0, 0]
    with pytest.raises(ValueError):
        ranks_of(2)


def test_ratings_equal_openskill_applied_game_by_game_in_recorded_order():
    games = [game(1, 1, 2, 0), game(2, 2, 1, 1), game(3, 1, 3, -1), game(4, 3, 2, 0)]
    model = PlackettLuce()
    r = {k: model.rating() for k in (1, 2, 3)}
    for g in games:
        (a,), (b,) = model.rate([[r[g.red]], [r[g.green]]], ranks=ranks_of(g.winner))
        r[g.red], r[g.green] = a, b
    # Recorded order, whatever order the games are handed over in.
    state = compute_ratings(reversed(games))
    table = state.table([1, 2, 3])
    for k in (1, 2, 3):
        assert table[k][:3] == pytest.approx((r[k].mu, r[k].sigma, r[k].ordinal()), abs=1e-12)
    assert table[1][3] == 3 and table[2][3] == 3 and table[3][3] == 2
    # Entrant 1 won both its decided games against 2, so it leads.
    assert table[1][0] > 25.0 > table[2][0]


def test_order_of_games_matters_and_is_the_recorded_one():
    a = compute_ratings([game(1, 1, 2, 0), game(2, 1, 2, 1)]).table([1, 2])
    b = compute_ratings([game(1, 1, 2, 1), game(2, 1, 2, 0)]).table([1, 2])
    assert a[1][0] != b[1][0]


def test_pair_uncertainty_is_4p_1_minus_p_times_the_combined_sigma():
    state = RatingState()
    state.ratings[1] = state.model.rating(mu=30.0, sigma=2.0)
    state.ratings[2] = state.model.rating(mu=24.0, sigma=3.0)
    p = state.model.predict_win([[state.ratings[1]], [state.ratings[2]]])[0]
    assert 0.5 < p < 1.0
    assert pair_uncertainty(state, 1, 2) == pytest.approx(4 * p * (1 - p) * math.sqrt(13.0))
    fresh = RatingState()
    assert pair_uncertainty(fresh, 1, 2) == pytest.approx(math.sqrt(2) * 25 / 3)


def test_a_round_of_new_entrants_gives_every_pair_a_place_before_any_pair_a_second():
    pairs = schedule_round(RatingState(), [1, 2, 3, 4], 6, np.random.default_rng(0))
    assert sorted(pairs) == [(1, 2), (1, 3), (1, 4), (2, 3), (2, 4), (3, 4)]
    other = schedule_round(RatingState(), [1, 2, 3, 4], 6, np.random.default_rng(1))
    assert other != pairs  # ties go in the order drawn from the round seed,
    # not in the order the entrants are listed in:
    assert schedule_round(RatingState(), [4, 3, 2, 1], 6, np.random.default_rng(0)) == pairs


def test_places_go_by_highest_averages_so_a_foregone_pair_plays_less():
    state = RatingState()
    state.ratings[1] = state.model.rating(mu=45.0, sigma=1.0)  # far stronger than 2 and 3
    state.ratings[2] = state.model.rating(mu=25.0, sigma=1.0)
    state.ratings[3] = state.model.rating(mu=25.0, sigma=1.0)
    u = {p: pair_uncertainty(state, *p) for p in [(1, 2), (1, 3), (2, 3)]}
    assert u[(2, 3)] > 10 * u[(1, 2)] and u[(1, 2)] == u[(1, 3)]
    pairs = schedule_round(state, [1, 2, 3], 12, np.random.default_rng(0))
    counts = {p: pairs.count(p) for p in u}
    # D'Hondt by hand: place k of pair p is worth u[p] / k.
    worth = sorted(((u[p] / k, p) for p in u for k in range(1, 13)), reverse=True)[:12]
    assert counts == {p: sum(1 for _, q in worth if q == p) for p in u}
    assert counts[(2, 3)] >= 10


def test_bradley_terry_recovers_the_log_odds_of_two_players():
    w = np.array([[0.0, 30.0], [10.0, 0.0]])
    theta, ok = fit_bradley_terry(w, ridge=1e-8)
    assert ok and theta[0] - theta[1] == pytest.approx(math.log(3.0), abs=1e-4)
    assert theta.sum() == pytest.approx(0.0, abs=1e-4)


def test_bradley_terry_stays_finite_when_one_entrant_wins_everything():
    theta, ok = fit_bradley_terry(np.array([[0.0, 20.0], [0.0, 0.0]]))
    assert ok and np.all(np.isfinite(theta)) and theta[0] > 2.0 > -2.0 > theta[1]


def test_bradley_terry_gradient_is_the_likelihoods():
    from evbots.league import bradley_terry as bt

    rng = np.random.default_rng(3)
    w = rng.integers(0, 9, (5, 5)).astype(float)
    np.fill_diagonal(w, 0.0)

    def f(x):
        d = x[:, None] - x[None, :]
        return -float(np.sum(w * bt.log_expit(d))) + 0.5 * bt.RIDGE * float(x @ x)

    def g(x):
        d = x[:, None] - x[None, :]
        p = bt.expit(d)
        return -((w * (1 - p)).sum(1) - (w.T * p).sum(1)) + bt.RIDGE * x

    assert check_grad(f, g, rng.normal(size=5)) < 1e-5
    theta, _ = fit_bradley_terry(w)
    assert np.abs(g(theta)).max() < 1e-4


def test_draws_count_half_a_win_to_each_side_and_the_fit_orders_simulated_players():
    games = [game(1, 1, 2, -1), game(2, 2, 1, 0), game(3, 1, 3, 0)]
    w = win_matrix(games, [1, 2, 3])
    assert w.tolist() == [[0.0, 0.5, 1.0], [1.5, 0.0, 0.0], [0.0, 0.0, 0.0]]
    rng = np.random.default_rng(0)
    true = np.array([1.5, 0.5, 0.0, -1.0])
    sim = []
    for k in range(4000):
        i, j = rng.choice(4, 2, replace=False)
        p = 1 / (1 + math.exp(-(true[i] - true[j])))
        sim.append(game(k + 1, int(i), int(j), 0 if rng.random() < p else 1))
    theta, _ = fit_bradley_terry(win_matrix(sim, [0, 1, 2, 3]))
    assert np.argsort(-theta).tolist() == [0, 1, 2, 3]
    assert theta - theta.mean() == pytest.approx(true - true.mean(), abs=0.15)
