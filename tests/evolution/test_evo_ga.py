"""The genetic algorithm (dissertation 4.5.3)."""

from __future__ import annotations

import numpy as np
import pytest

from evbots.evolution.ga import GASizes, Population, initial_population, next_generation, rank


def tagged_mutate(genome, k):
    return f"child-of-{genome}", {"m": 1, "k": k}


def pop(n=40):
    return initial_population(lambda i: f"g{i}", n)


def test_forty_gives_19_survivors_20_offspring_and_1_elite():
    s = GASizes.for_population(40)
    assert (s.survivors, s.parents, s.elites) == (19, 20, 1)
    assert s.survivors + s.parents + s.elites == 40


@pytest.mark.parametrize("p", [4, 5, 10, 39, 40, 41, 100])
def test_sizes_always_fill_the_population(p):
    s = GASizes.for_population(p)
    assert s.survivors + s.parents + s.elites == p and s.survivors >= 1


def test_rank_puts_higher_fitness_first():
    order = rank(np.array([-1.0, 3.0, 0.5, -2.5, 1.0]), np.random.default_rng(0))
    assert order.tolist() == [1, 4, 2, 0, 3]


def test_ties_are_broken_at_random_but_reproducibly():
    fit = np.zeros(10)
    orders = {tuple(rank(fit, np.random.default_rng(s)).tolist()) for s in range(20)}
    assert len(orders) > 15
    assert rank(fit, np.random.default_rng(3)).tolist() == \
        rank(fit, np.random.default_rng(3)).tolist()


def test_ties_only_reorder_within_equal_fitness():
    fit = np.array([1.0, 3.0, 1.0, 3.0, 0.0])
    for s in range(10):
        order = rank(fit, np.random.default_rng(s)).tolist()
        assert sorted(order[:2]) == [1, 3] and sorted(order[2:4]) == [0, 2] and order[4] == 4


def test_nan_fitness_is_refused():
    with pytest.raises(ValueError, match="finite"):
        rank(np.array([0.0, np.nan]), np.random.default_rng(0))


def test_next_generation_is_survivors_then_offspring_then_elite():
    p = pop()
    fitness = -np.arange(40, dtype=float)  # individual 0 fittest, 39 worst
    elite = Population(genomes=("old-best",), ids=[7], lineage=[7], parent=[-1], born=[0])
    b = next_generation(p, fitness, np.random.default_rng(0), tagged_mutate, 5, elite, 100)
    new = b.population
    assert len(new) == 40
    assert list(new.genomes[:19]) == [f"g{i}" for i in range(19)]
    assert list(new.genomes[19:39]) == [f"child-of-g{i}" for i in range(20)]
    assert new.genomes[39] == "old-best"
    assert new.ids.tolist() == list(range(19)) + list(range(100, 120)) + [7]
    assert new.parent[19:39].tolist() == list(range(20))
    assert new.lineage[19:39].tolist() == list(range(20))
    assert new.born[19:39].tolist() == [6] * 20
    assert b.next_id == 120
    assert b.best.genomes == ("g0",) and b.best.ids.tolist() == [0]
    assert b.mutations == {"m": 20, "k": sum(range(20))}


def test_at_generation_zero_the_elite_slot_takes_the_twentieth_fittest():
    p = pop()
    fitness = np.arange(40, dtype=float)  # individual 39 fittest
    b = next_generation(p, fitness, np.random.default_rng(0), tagged_mutate, 0, None, 40)
    assert list(b.population.genomes[:19]) == [f"g{i}" for i in range(39, 20, -1)]
    assert b.population.genomes[39] == "g20"


def test_the_elite_is_reinserted_even_when_it_survived_anyway():
    p = pop(4)
    b = next_generation(p, np.array([3.0, 2.0, 1.0, 0.0]), np.random.default_rng(0),
                        tagged_mutate, 1, p.take([0]), 4)
    assert b.population.genomes == ("g0", "child-of-g0", "child-of-g1", "g0")


def test_offspring_inherit_the_lineage_of_their_generation_zero_ancestor():
    rng = np.random.default_rng(4)
    p, elite, next_id = pop(10), None, 10
    for g in range(30):
        b = next_generation(p, rng.normal(size=10), rng, tagged_mutate, g, elite, next_id)
        p, elite, next_id = b.population, b.best, b.next_id
        assert set(p.lineage.tolist()) <= set(range(10))
    assert 1 <= p.distinct_lineages < 10
    assert len(set(p.ids.tolist())) >= 9  # ids unique except a re-inserted elite


def test_population_bookkeeping_round_trips_through_meta():
    p = pop(5)
    q = Population.from_meta(p.genomes, p.meta())
    assert q.meta() == p.meta() and q.genomes == p.genomes
