"""What one generation of a run produced: :class:`GenerationRecord`, returned by
:meth:`evbots.evolution.generation.Evolution.tell`, handed to every reporter
(:mod:`evbots.evolution.reporters`) and written as one ``generations`` row and the
``individuals`` rows of :mod:`evbots.evolution.rundb` (docs/evolution.md)."""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any

import numpy as np

from evbots.evolution.ga import Population

__all__ = ["GenerationRecord"]


@dataclass(frozen=True, eq=False)
class GenerationRecord:
    """What happened in one generation (docs/evolution.md). Per-individual arrays are index-aligned
    with ``population`` (the population as evaluated)."""

    generation: int
    world: str
    world_index: int
    world_changed: bool
    fitness: np.ndarray
    mode2_fraction: np.ndarray
    individual_wins: np.ndarray
    wins: float
    wins_total: int
    wins_rolling: float
    neurons: np.ndarray
    connections: np.ndarray
    neuron_age_mean: float
    mutations: dict[str, int]
    population: Population
    order: np.ndarray
    seconds: float = 0.0
    oor_share: float | None = None
    blocked_share: float | None = None
    max_abs_command: float | None = None
    m_term: np.ndarray | None = None
    s_term: np.ndarray | None = None
    sensor_dependence: float | None = None
    """Diagnostics (:mod:`evbots.evolution.diagnostics`); None where not measured."""
    protected_children: int | None = None
    discarded_share: float | None = None
    inactive_share: float | None = None
    """Activity-based protection (:mod:`evbots.evolution.protection`); None when off."""

    @property
    def best_index(self) -> int:
        return int(self.order[0])

    @property
    def best_genome(self) -> Any:
        return self.population.genomes[self.best_index]

    @property
    def mode2_share(self) -> float:
        return float(self.mode2_fraction.mean())

    def row(self) -> dict[str, Any]:
        """The ``generations`` row of :mod:`evbots.evolution.rundb`."""
        b = self.best_index
        return {
            "generation": self.generation, "world": self.world,
            "world_index": self.world_index, "world_changed": int(self.world_changed),
            "fitness_best": float(self.fitness.max()),
            "fitness_mean": float(self.fitness.mean()),
            "fitness_worst": float(self.fitness.min()),
            "wins": float(self.wins), "wins_total": int(self.wins_total),
            "wins_rolling": float(self.wins_rolling), "mode2_share": self.mode2_share,
            "neurons_mean": float(self.neurons.mean()),
            "connections_mean": float(self.connections.mean()),
            "neuron_age_mean": float(self.neuron_age_mean),
            "distinct_lineages": self.population.distinct_lineages,
            "mutations_total": int(sum(self.mutations.values())),
            "mutations": json.dumps(self.mutations, sort_keys=True),
            "best_id": int(self.population.ids[b]),
            "best_lineage": int(self.population.lineage[b]),
            "seconds": float(self.seconds),
            "oor_share": self.oor_share, "blocked_share": self.blocked_share,
            "max_abs_command": self.max_abs_command,
            "sensor_dependence": self.sensor_dependence,
            "protected_children": self.protected_children,
            "discarded_share": self.discarded_share, "inactive_share": self.inactive_share,
            **_spread("m_term", self.m_term), **_spread("s_term", self.s_term),
            "best_neurons": int(self.neurons[b]), "best_connections": int(self.connections[b]),
        }

    def individual_rows(self) -> list[dict[str, Any]]:
        p = self.population
        return [{"generation": self.generation, "idx": i, "id": int(p.ids[i]),
                 "lineage": int(p.lineage[i]), "parent": int(p.parent[i]),
                 "born": int(p.born[i]), "fitness": float(self.fitness[i]),
                 "mode2_fraction": float(self.mode2_fraction[i]),
                 "wins": int(self.individual_wins[i]), "neurons": int(self.neurons[i]),
                 "connections": int(self.connections[i])} for i in range(len(p))]


def _spread(name: str, values: np.ndarray | None) -> dict[str, float | None]:
    if values is None:
        return {f"{name}_min": None, f"{name}_max": None, f"{name}_std": None}
    return {f"{name}_min": float(values.min()), f"{name}_max": float(values.max()),
            f"{name}_std": float(values.std())}
