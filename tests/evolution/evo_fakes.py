"""Test doubles for evolution: a fast fake game engine and light fake genomes.

``fake_play`` follows the :data:`evbots.game.types.PlayFn` contract: game g's result is a
pure function of the two genomes' skills, the placement and ``seeds[g]``. A team's chance
of winning grows with its skill, so evolution has something to select for.
"""

from __future__ import annotations

import json
import os
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from evbots.evolution.config import EvolutionConfig, config_from_dict, preset
from evbots.game.types import GameOptions, GameResults

#: Seconds the fake engine sleeps per batch (lets the kill test hit a generation mid-way).
SLEEP_ENV = "EVBOTS_FAKE_ENGINE_SLEEP"


@dataclass(frozen=True, eq=False)
class FakeGenome:
    """A genome with one evolvable number and a list of neuron birth generations."""

    skill: float
    births: tuple[int, ...] = (0, 0, 0)

    def equals(self, other: FakeGenome) -> bool:
        return self.skill == other.skill and self.births == other.births


class FakeOps:
    """:class:`evbots.evolution.genomes.GenomeOps` for :class:`FakeGenome`."""

    def initial(self, rng: np.random.Generator) -> FakeGenome:
        return FakeGenome(skill=float(rng.normal(0.0, 1.0)))

    def mutate(self, genome: FakeGenome, rng: np.random.Generator, generation: int
               ) -> tuple[FakeGenome, dict[str, int]]:
        skill = genome.skill + float(rng.normal(0.0, 0.5))
        births = genome.births
        added = int(rng.random() < 0.5)
        if added:
            births = births + (generation,)
        return FakeGenome(skill=skill, births=births), {"skill": 1, "neurons_added": added}

    def n_neurons(self, genome: FakeGenome) -> int:
        return len(genome.births)

    def n_connections(self, genome: FakeGenome) -> int:
        return 2 * len(genome.births)

    def birth(self, genome: FakeGenome) -> np.ndarray:
        return np.array(genome.births, dtype=np.int64)

    def dumps(self, genomes: Sequence[FakeGenome]) -> bytes:
        return json.dumps([[g.skill, list(g.births)] for g in genomes]).encode()

    def loads(self, data: bytes) -> list[FakeGenome]:
        from evbots.evolution.genomes import GenomeFormatError

        try:
            return [FakeGenome(skill=float(s), births=tuple(int(b) for b in bs))
                    for s, bs in json.loads(data)]
        except (ValueError, TypeError) as exc:
            raise GenomeFormatError(str(exc)) from None

    def pack(self, genome: FakeGenome) -> bytes:
        return self.dumps([genome])

    def unpack(self, data: bytes) -> FakeGenome:
        genomes = self.loads(data)
        if len(genomes) != 1:
            from evbots.evolution.genomes import GenomeFormatError

            raise GenomeFormatError("expected one genome")
        return genomes[0]

    def equals(self, a: FakeGenome, b: FakeGenome) -> bool:
        return a.equals(b)


def skill_of(net: Any) -> float:
    """A FakeGenome's skill, or a real network's (the mean of its weights, scaled)."""
    if isinstance(net, FakeGenome):
        return net.skill
    return float(net.weights.sum() / max(1, net.n_weights)) * 30.0


def fake_play(networks: Sequence[Any], world: Any, placement: Any, red_net: np.ndarray,
              green_net: np.ndarray, max_steps: int, seeds: np.ndarray, *,
              options: GameOptions = GameOptions()) -> GameResults:
    """A pure fake engine (see the module docstring)."""
    pause = os.environ.get(SLEEP_ENV)
    if pause:
        time.sleep(float(pause))
    g = len(red_net)
    winner = np.full(g, -1, dtype=np.int8)
    steps = np.full(g, max_steps, dtype=np.int32)
    disp = np.zeros((g, 2))
    imm = np.zeros((g, 2), dtype=bool)
    oor = np.zeros((g, 2))
    offset = float(placement.robots[0, 0] % 1.0)
    half = world.greatest_dimension / 2.0
    for k in range(g):
        rng = np.random.default_rng(int(seeds[k]))
        sk = np.array([skill_of(networks[red_net[k]]), skill_of(networks[green_net[k]])])
        p_win = 0.45 / (1.0 + np.exp(-(sk - 1.5)))
        u = rng.random(2)
        if u[0] < p_win[0]:
            winner[k] = 0
        elif u[1] < p_win[1]:
            winner[k] = 1
        if winner[k] >= 0:
            steps[k] = int(rng.integers(1, max_steps))
        disp[k] = np.clip(half * (0.5 + 0.3 * sk) + rng.normal(0, 3, 2) + offset, 0, None)
        imm[k] = rng.random(2) < 0.3 / (1.0 + np.exp(sk))
        oor[k] = rng.uniform(0, 0.2, 2)
    return GameResults(winner=winner, steps=steps, displacement=disp, immobilised=imm,
                       out_of_range=oor)


def results_from(winner: Sequence[int], displacement: Any = None, immobilised: Any = None,
                 out_of_range: Any = None, steps: Any = None) -> GameResults:
    """Hand-built results (defaults: zero displacement, mobile, in range)."""
    g = len(winner)
    return GameResults(
        winner=np.asarray(winner), steps=np.full(g, 10) if steps is None else steps,
        displacement=np.zeros((g, 2)) if displacement is None else displacement,
        immobilised=np.zeros((g, 2), bool) if immobilised is None else immobilised,
        out_of_range=np.zeros((g, 2)) if out_of_range is None else out_of_range)


def small_config(name: str = "population4-sees", **changes) -> EvolutionConfig:
    """A preset shrunk for tests: 12 individuals, short runs, frequent snapshots."""
    base = preset(name).to_json()
    base.update({"population_size": 12, "generations": 12, "snapshot_interval": 5,
                 "threshold": 4.0})
    base.update(changes)
    return config_from_dict(base, "test config")


def even_beat_guests(asked: Any, population_size: int, max_steps: int) -> list[GameResults]:
    """Results for ``asked`` (an Evolution's generation) in which individual i wins its
    games against the population's guests (networks from ``population_size`` on: the hall
    of fame, the trainers) iff i is even, and loses every other game, standing still."""
    results = []
    for batch, tour in zip(asked, asked.tournaments, strict=True):
        g = batch.n_games
        team = tour.focal_team.astype(np.int8)
        guest_game = tour.opponent >= population_size
        winner = np.where(guest_game & (tour.focal % 2 == 0), team, 1 - team).astype(np.int8)
        results.append(GameResults(
            winner=winner, steps=np.full(g, max_steps), displacement=np.zeros((g, 2)),
            immobilised=np.zeros((g, 2), bool), out_of_range=np.zeros((g, 2))))
    return results
