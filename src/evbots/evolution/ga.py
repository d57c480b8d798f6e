"""The genetic algorithm: 50 % selection and replacement with n-elitism (4.5.3, 5.2,
Table 5.2 "population replacement rate 1/2 + 1/40").

Higher fitness is better (see :mod:`evbots.evolution.fitness`). Given generation g's
population ``P_g`` ranked by fitness (ties broken at random from an explicit Generator, or,
with ``fitness.ties = "mode1"``, first by F₁ and then at random), the next generation is,
in this index order:

1. the ``survivors`` fittest of ``P_g``, unchanged (19 for P = 40);
2. one mutated offspring of each of the ``parents`` fittest (20), in rank order;
3. the ``elites`` fittest individuals of ``P_{g-1}`` — "two generations back" from
   ``P_{g+1}`` (1), unchanged, n-elitism. This protects a good individual that was unlucky
   in one tournament. It is re-inserted even if it is also among the survivors (the rule of
   dissertation 4.5.3 read literally), so the population can hold two copies of it.

At g = 0 there is no ``P_{-1}``: the elite slot takes the next-fittest individual of
``P_0`` instead (so the 20 fittest survive).

Sizes follow from P: ``parents = P // 2``, ``elites = 1``, ``survivors = P - parents - 1``.

Every individual carries an id (unique within a run), its parent's id (-1 at generation 0),
the generation it was created in, and a **lineage** id: the id of its generation-0 ancestor.
The number of distinct lineages in a population is a takeover diagnostic (7.3.1).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = ["GASizes", "Population", "Breeding", "rank", "next_generation",
           "initial_population"]


@dataclass(frozen=True)
class GASizes:
    """How the next generation is assembled (dissertation 4.5.3)."""

    population: int
    survivors: int
    parents: int
    elites: int

    @classmethod
    def for_population(cls, population: int) -> GASizes:
        """40 → 19 survivors + 20 offspring + 1 elite (replacement rate 1/2 + 1/40)."""
        if population < 4:
            raise ValueError(f"population must be >= 4, got {population}")
        parents = population // 2
        return cls(population=population, survivors=population - parents - 1,
                   parents=parents, elites=1)


def _ro(a: Any, dtype: Any) -> np.ndarray:
    a = np.array(a, dtype=dtype)
    a.flags.writeable = False
    return a


@dataclass(frozen=True, eq=False)
class Population:
    """Genomes with their bookkeeping, index-aligned.

    Attributes:
        genomes: the networks.
        ids: (P,) int64 individual ids.
        lineage: (P,) int64 id of each individual's generation-0 ancestor.
        parent: (P,) int64 parent id, -1 for generation-0 individuals.
        born: (P,) int64 generation in which the individual was created.
    """

    genomes: tuple[Any, ...]
    ids: np.ndarray
    lineage: np.ndarray
    parent: np.ndarray
    born: np.ndarray = field(repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "genomes", tuple(self.genomes))
        for name in ("ids", "lineage", "parent", "born"):
            object.__setattr__(self, name, _ro(getattr(self, name), np.int64))
            if getattr(self, name).shape != (len(self.genomes),):
                raise ValueError(f"{name} must have one entry per genome")

    def __len__(self) -> int:
        return len(self.genomes)

    def take(self, idx: Sequence[int] | np.ndarray) -> Population:
        """The individuals at ``idx``, in that order (unchanged copies)."""
        idx = np.asarray(idx, dtype=np.int64)
        return Population(genomes=tuple(self.genomes[i] for i in idx), ids=self.ids[idx],
                          lineage=self.lineage[idx], parent=self.parent[idx],
                          born=self.born[idx])

    @staticmethod
    def concat(parts: Sequence[Population]) -> Population:
        return Population(genomes=tuple(g for p in parts for g in p.genomes),
                          ids=np.concatenate([p.ids for p in parts]),
                          lineage=np.concatenate([p.lineage for p in parts]),
                          parent=np.concatenate([p.parent for p in parts]),
                          born=np.concatenate([p.born for p in parts]))

    def meta(self) -> dict[str, list[int]]:
        """The bookkeeping arrays as JSON-ready lists (for checkpoints)."""
        return {name: getattr(self, name).tolist() for name in ("ids", "lineage", "parent",
                                                                "born")}

    @classmethod
    def from_meta(cls, genomes: Sequence[Any], meta: dict[str, list[int]]) -> Population:
        return cls(genomes=tuple(genomes),
                   **{k: np.asarray(meta[k], dtype=np.int64) for k in ("ids", "lineage",
                                                                       "parent", "born")})

    @property
    def distinct_lineages(self) -> int:
        return int(np.unique(self.lineage).shape[0])


def initial_population(make: Callable[[int], Any], size: int) -> Population:
    """Generation 0: ``make(i)`` builds individual i; ids and lineages are ``0..size-1``."""
    ids = np.arange(size, dtype=np.int64)
    return Population(genomes=tuple(make(i) for i in range(size)), ids=ids, lineage=ids,
                      parent=np.full(size, -1), born=np.zeros(size))


def rank(fitness: np.ndarray, rng: np.random.Generator,
         tie_key: np.ndarray | None = None) -> np.ndarray:
    """Indices from fittest to least fit; equal fitnesses in an order drawn from ``rng``.

    ``tie_key`` (optional, (P,), higher first) orders equal fitnesses before the random
    draw does (``fitness.ties = "mode1"``: F₁ of eq 5.2-5.3; the dissertation breaks ties
    at random). The same permutation is drawn either way, so the generator's later draws
    do not depend on it.
    """
    fitness = np.asarray(fitness, dtype=np.float64)
    if fitness.ndim != 1 or not np.all(np.isfinite(fitness)):
        raise ValueError("fitness must be a finite 1-d array")
    tie_break = rng.permutation(fitness.shape[0])
    if tie_key is None:
        return np.lexsort((tie_break, -fitness)).astype(np.int64)
    tie_key = np.asarray(tie_key, dtype=np.float64)
    if tie_key.shape != fitness.shape or not np.all(np.isfinite(tie_key)):
        raise ValueError("tie_key must be finite, one value per fitness")
    return np.lexsort((tie_break, -tie_key, -fitness)).astype(np.int64)


@dataclass(frozen=True, eq=False)
class Breeding:
    """The outcome of one GA step.

    Attributes:
        population: ``P_{g+1}``.
        best: ``P_g``'s fittest individual(s) (size ``elites``), the elite of ``P_{g+2}``.
        order: ``P_g``'s ranking, fittest first.
        mutations: summed mutation counts of the offspring, by kind.
        next_id: the next unused individual id.
    """

    population: Population
    best: Population
    order: np.ndarray
    mutations: dict[str, int]
    next_id: int


MutateFn = Callable[[Any, int], tuple[Any, dict[str, int]]]


def next_generation(population: Population, fitness: np.ndarray,
                    rng: np.random.Generator | None,
                    mutate: MutateFn, generation: int, elite: Population | None,
                    next_id: int, sizes: GASizes | None = None,
                    tie_key: np.ndarray | None = None,
                    order: np.ndarray | None = None) -> Breeding:
    """Build ``P_{g+1}`` from ``P_g`` (dissertation 4.5.3).

    Args:
        population: ``P_g``.
        fitness: (P,) fitness of ``P_g`` (higher is better).
        rng: the tie-breaking generator of this generation.
        mutate: ``mutate(genome, k)`` → (child, counts) for the k-th offspring (k in rank
            order); the caller gives each child its own derived generator.
        generation: g.
        elite: ``P_{g-1}``'s fittest, or None at g = 0.
        next_id: the first id to give a new individual.
        tie_key: orders equal fitnesses before the random tie-break (see :func:`rank`).
        order: the ranking ``rank(fitness, rng, tie_key)`` if the caller made it already
            (to know each offspring's parent while mutating); ``rng`` is then not used.
    """
    p = len(population)
    sizes = sizes or GASizes.for_population(p)
    if sizes.population != p or np.shape(fitness) != (p,):
        raise ValueError(f"population of {p} with {np.shape(fitness)} fitnesses and sizes "
                         f"for {sizes.population}")
    if order is None:
        if rng is None:
            raise ValueError("next_generation needs rng or order")
        order = rank(fitness, rng, tie_key)
    order = np.asarray(order, dtype=np.int64)
    survivors = population.take(order[: sizes.survivors])
    parents = population.take(order[: sizes.parents])
    counts: dict[str, int] = {}
    children = []
    for k, genome in enumerate(parents.genomes):
        child, c = mutate(genome, k)
        children.append(child)
        for key, v in c.items():
            counts[key] = counts.get(key, 0) + int(v)
    n_new = sizes.parents
    offspring = Population(genomes=tuple(children),
                           ids=np.arange(next_id, next_id + n_new), lineage=parents.lineage,
                           parent=parents.ids, born=np.full(n_new, generation + 1))
    if elite is None:
        elite = population.take(order[sizes.survivors: sizes.survivors + sizes.elites])
    if len(elite) != sizes.elites:
        raise ValueError(f"expected {sizes.elites} elite individuals, got {len(elite)}")
    new = Population.concat([survivors, offspring, elite])
    return Breeding(population=new, best=population.take(order[: sizes.elites]), order=order,
                    mutations=counts, next_id=next_id + n_new)
