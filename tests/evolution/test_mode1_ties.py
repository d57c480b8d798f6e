"""``fitness.ties``: equal F ordered by F₁ (mode1) or at random (the dissertation), in
:func:`evbots.evolution.ga.rank` and as the run uses it (ask/tell, several tournaments)."""

from __future__ import annotations

import numpy as np
import pytest
from evo_fakes import FakeOps, small_config

from evbots.evolution.ga import rank
from evbots.evolution.run import Evolution
from evbots.game.types import GameResults


def test_rank_orders_equal_fitness_by_the_tie_key_then_at_random():
    fit = np.array([3.0, 3.0, 0.5, 3.0, 0.5, 3.0])
    key = np.array([-0.2, -0.1, -0.9, -0.1, 0.0, -0.5])
    for s in range(10):
        order = rank(fit, np.random.default_rng(s), key).tolist()
        assert sorted(order[:2]) == [1, 3] and order[2:4] == [0, 5] and order[4:] == [4, 2]
    assert len({tuple(rank(fit, np.random.default_rng(s), key)[:2]) for s in range(10)}) == 2


def test_rank_draws_the_same_permutation_with_or_without_a_tie_key():
    a, b = np.random.default_rng(4), np.random.default_rng(4)
    rank(np.zeros(7), a)
    rank(np.zeros(7), b, np.arange(7.0))
    assert a.random() == b.random()


def test_rank_refuses_a_tie_key_of_the_wrong_shape():
    with pytest.raises(ValueError, match="tie_key"):
        rank(np.zeros(3), np.random.default_rng(0), np.zeros(2))


def tell(cfg, wins_of, disp_of):
    """One generation where individual i wins its games iff ``wins_of[i]`` and its team
    moves ``disp_of[i] * D`` (the opponent's side of each game is not scored)."""
    ops = FakeOps()
    evo = Evolution(cfg, ops, Evolution.initial_state(cfg, ops))
    half = evo.world().greatest_dimension / 2.0
    results = []
    asked = evo.ask()
    for batch, tour in zip(asked, asked.tournaments, strict=True):
        g = batch.n_games
        focal, team = tour.focal, tour.focal_team.astype(int)
        winner = np.where(wins_of[focal], team, -1)
        disp = np.zeros((g, 2))
        disp[np.arange(g), team] = disp_of[focal] * half
        results.append(GameResults(
            winner=winner, steps=np.full(g, cfg.max_steps), displacement=disp,
            immobilised=np.zeros((g, 2), bool), out_of_range=np.zeros((g, 2))))
    return evo.tell(asked, results), evo.state.population  # and what the run bred from it


@pytest.mark.parametrize("tournaments", [1, 3])
def test_with_mode1_ties_the_run_ranks_equal_winners_by_how_far_they_went(tournaments):
    p = 12
    wins = np.array([True] * 8 + [False] * 4)  # 8 winners, F2 = 3 each: tied
    disp = np.linspace(0.05, 0.95, p)[np.random.default_rng(0).permutation(p)]
    cfg = small_config(fitness={"ties": "mode1"}, tournaments_per_generation=tournaments)
    record, nxt = tell(cfg, wins, disp)
    winners = np.flatnonzero(wins)
    expect = winners[np.argsort(-disp[winners])]
    assert record.order[:8].tolist() == expect.tolist()
    losers = np.flatnonzero(~wins)
    assert record.order[8:].tolist() == losers[np.argsort(-disp[losers])].tolist()
    # the next generation's survivors (5 of 12) and the offspring's parents follow it
    assert nxt.ids[:5].tolist() == expect[:5].tolist()
    assert nxt.parent[5:11].tolist() == expect[:6].tolist()


def test_with_random_ties_the_run_ignores_how_far_equal_winners_went():
    p = 12
    wins = np.array([True] * 8 + [False] * 4)
    disp = np.linspace(0.05, 0.95, p)[np.random.default_rng(0).permutation(p)]
    orders = set()
    for seed in range(4):
        record, _ = tell(small_config(seed=seed), wins, disp)
        assert set(record.order[:8].tolist()) == set(range(8))
        orders.add(tuple(record.order[:8].tolist()))
    winners = np.arange(8)
    assert tuple(winners[np.argsort(-disp[winners])].tolist()) not in orders
    assert len(orders) == 4


def test_with_mode1_ties_a_higher_win_level_still_beats_a_better_mode1_value():
    wins = np.array([True, False] * 6)
    disp = np.where(wins, 0.1, 0.9)
    record, _ = tell(small_config(fitness={"ties": "mode1"}), wins, disp)
    assert set(record.order[:6].tolist()) == set(np.flatnonzero(wins).tolist())


def test_the_ties_reading_round_trips_through_config_json(tmp_path):
    import json

    from evbots.evolution.run_dir import load_run_config

    (tmp_path / "config.json").write_text(json.dumps(
        small_config(fitness={"ties": "mode1"}).to_json()))
    assert load_run_config(tmp_path).fitness.ties == "mode1"
