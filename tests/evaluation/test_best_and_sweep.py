"""Best-individual selection (6.1) and the sweep's choice of generations (6.3)."""

from __future__ import annotations

import numpy as np
import pytest

from evbots.evaluation.best import select_best
from evbots.evaluation.sweep import sweep_generations


def _population(n: int):
    from evbots.networks import initial_network

    return [initial_network(np.random.default_rng(i)) for i in range(n)]


def test_select_best_is_the_argmax_of_wins_and_replays_exactly() -> None:
    pop = _population(4)
    a = select_best(pop, tournaments=2, max_steps=40)
    b = select_best(pop, tournaments=2, max_steps=40)
    assert a.games_per_individual == 4
    assert a.wins.shape == (4,) and a.wins.max() <= 4
    assert a.index == int(np.argmax(a.wins))
    np.testing.assert_array_equal(a.wins, b.wins)


def test_select_best_needs_two_individuals() -> None:
    with pytest.raises(ValueError):
        select_best(_population(1), tournaments=1)


@pytest.mark.parametrize("available, chosen", [
    ([], []),
    ([0, 50, 100, 150, 200, 250], [50, 150, 250]),
    ([0, 50, 100, 150, 200], [50, 150, 200]),  # the last generation always
    ([0, 10], [10]),
])
def test_sweep_generations_are_50_150_and_the_last(available: list[int],
                                                    chosen: list[int]) -> None:
    assert sweep_generations(available) == chosen


def test_kb_strength_counts_every_game_of_every_network() -> None:
    from evbots.evaluation.strength import kb_strength

    r = kb_strength(worlds=("test1",), pairs=2, max_steps=15)
    p = r["against_population"]["test1"]
    assert r["networks"] == 40 and p["games"] == 40 * 4
    assert p["kb_wins"] + p["kb_losses"] + p["draws"] == p["games"]
    assert r["against_itself"]["test1"]["games"] == 4
