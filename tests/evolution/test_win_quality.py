"""``fitness.win_speed`` / ``fitness.win_blocked``: mode 2 sees how the wins were made
(F₂ · (1 + w_t·q_t − w_b·q_b)), in :func:`win_quality` and as the run uses it (ask/tell,
several tournaments); with both weights 0 the dissertation's F₂ is unchanged."""

from __future__ import annotations

import numpy as np
import pytest
from evo_fakes import FakeOps, small_config

from evbots.evolution.fitness import DRAW, LOSE, WIN, FitnessConstants, bimodal_fitness, win_quality
from evbots.evolution.run import Evolution
from evbots.game.types import GameResults


def test_win_quality_averages_time_left_and_blocked_share_over_the_won_games_only():
    c = FitnessConstants(win_speed=1.0, win_blocked=0.5)
    outcome = np.array([[WIN, WIN], [WIN, LOSE], [DRAW, LOSE], [LOSE, WIN]])
    time_left = np.array([[0.8, 0.4], [0.6, 0.9], [0.9, 0.9], [0.9, 0.2]])
    blocked = np.array([[0.2, 0.0], [0.4, 0.9], [0.9, 0.9], [0.9, 0.6]])
    q = win_quality(outcome, time_left, blocked, c)
    np.testing.assert_allclose(q, [1 + 0.6 - 0.05, 1 + 0.6 - 0.2, 1.0, 1 + 0.2 - 0.3])


def test_quick_wins_score_more_and_no_winner_leaves_mode_2():
    c = FitnessConstants(win_speed=1.0, win_blocked=0.9)
    outcome = np.array([[WIN, WIN], [WIN, WIN], [WIN, LOSE], [LOSE, LOSE]])
    zeros = np.zeros((4, 2))
    quality = win_quality(outcome, np.array([[0.9, 0.9], [0.1, 0.1], [0.0, 0.0], [1, 1]]),
                          np.array([[0.0, 0.0], [0.0, 0.0], [1.0, 1.0], [0, 0]]), c)
    f = bimodal_fitness(outcome, zeros, zeros, zeros, 50.0, c, quality)
    np.testing.assert_allclose(f.f2, [3 * 1.9, 3 * 1.1, 0.5 * 0.1, 0.0])
    assert f.mode2.tolist() == [True, True, True, False]
    assert f.fitness[2] > 0 > f.fitness[3]


def test_weighing_wins_without_their_quality_is_refused():
    zeros = np.zeros((1, 2))
    with pytest.raises(ValueError, match="win quality"):
        bimodal_fitness(np.array([[WIN, WIN]]), zeros, zeros, zeros, 50.0,
                        FitnessConstants(win_speed=1.0))


@pytest.mark.parametrize("bad", [{"win_blocked": 1.0}, {"win_blocked": -0.1},
                                 {"win_speed": -1.0}])
def test_weights_that_could_push_a_winner_out_of_mode_2_are_refused(bad):
    with pytest.raises(ValueError, match="win_"):
        FitnessConstants(**bad)


def tell(cfg, steps_of, blocked_of):
    """One generation where every individual wins both games, individual i's captures
    come after ``steps_of[i]`` steps with its team blocked on ``blocked_of[i]`` of them."""
    ops = FakeOps()
    evo = Evolution(cfg, ops, Evolution.initial_state(cfg, ops))
    results = []
    asked = evo.ask()
    for batch, tour in zip(asked, asked.tournaments, strict=True):
        g = batch.n_games
        focal, team = tour.focal, tour.focal_team.astype(int)
        blocked = np.zeros((g, 2))
        blocked[np.arange(g), team] = blocked_of[focal]
        results.append(GameResults(
            winner=team.astype(np.int8), steps=steps_of[focal].astype(np.int32),
            displacement=np.zeros((g, 2)), immobilised=np.zeros((g, 2), bool),
            out_of_range=np.zeros((g, 2)), blocked_share=blocked))
    return evo.tell(asked, results)


@pytest.mark.parametrize("tournaments", [1, 3])
def test_with_win_speed_the_run_ranks_equal_winners_by_how_quickly_they_won(tournaments):
    p = 12
    cfg = small_config(fitness={"win_speed": 1.0}, tournaments_per_generation=tournaments)
    steps = np.random.default_rng(0).permutation(np.linspace(10, cfg.max_steps, p).astype(int))
    record = tell(cfg, steps, np.zeros(p))
    assert record.order.tolist() == np.argsort(steps, kind="stable").tolist()
    np.testing.assert_allclose(record.fitness, 3.0 * (2.0 - steps / cfg.max_steps))


def test_with_win_blocked_the_run_ranks_equal_winners_by_how_cleanly_they_won():
    p = 12
    blocked = np.random.default_rng(1).permutation(np.linspace(0.0, 0.9, p))
    cfg = small_config(fitness={"win_blocked": 0.5})
    record = tell(cfg, np.full(p, cfg.max_steps // 2), blocked)
    assert record.order.tolist() == np.argsort(blocked, kind="stable").tolist()


def test_with_no_weights_the_run_ignores_how_quickly_equal_winners_won():
    p = 12
    steps = np.random.default_rng(0).permutation(np.linspace(10, 200, p).astype(int))
    records = [tell(small_config(seed=s), steps, np.zeros(p)) for s in range(4)]
    assert len({tuple(r.order.tolist()) for r in records}) == 4
    assert all(np.all(r.fitness == 3.0) for r in records)


def test_the_win_weights_round_trip_through_config_json(tmp_path):
    import json

    from evbots.evolution.run_dir import load_run_config

    (tmp_path / "config.json").write_text(json.dumps(
        small_config(fitness={"win_speed": 1.5, "win_blocked": 0.25}).to_json()))
    f = load_run_config(tmp_path).fitness
    assert (f.win_speed, f.win_blocked) == (1.5, 0.25)
