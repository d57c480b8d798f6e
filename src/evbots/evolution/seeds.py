"""Every random number of a run, derived from (seed, purpose, generation, ...).

The rule is in docs/limits.md (randomness and reproducibility).

No generator is carried from one generation to the next: each generation's generators are
rebuilt from ``numpy.random.SeedSequence([seed, purpose, *keys])``, so a checkpoint needs
no generator state, a resumed run draws exactly what an uninterrupted one would, and a
game's randomness depends only on (run seed, generation, tournament, game id) — never on
batch size, processes or evaluation order.

=====================  ===================================================================
purpose                keys
=====================  ===================================================================
``INITIAL``            individual index (seeded by the *initial-population* seed)
``PLACEMENT``          generation, tournament
``OPPONENTS``          generation, tournament
``GAME``               generation, tournament, game id → one uint64 seed per game
``RANKING``            generation (random tie-breaking)
``MUTATION``           generation, offspring index
``HALL``               generation, hall tournament (which hall member each individual meets)
``TRAINERS``           generation, trainer tournament (which trainer each individual meets)
``ES_NOISE``           generation (the evolution strategy's perturbations, ``optimizer = "es"``)
=====================  ===================================================================
"""

from __future__ import annotations

from enum import IntEnum

import numpy as np

__all__ = ["Purpose", "generator", "game_seeds"]


class Purpose(IntEnum):
    """The stream a generator is for (part of its seed)."""

    INITIAL = 1
    PLACEMENT = 2
    OPPONENTS = 3
    GAME = 4
    RANKING = 5
    MUTATION = 6
    HALL = 7
    TRAINERS = 8
    ES_NOISE = 9


def generator(seed: int, purpose: Purpose, *keys: int) -> np.random.Generator:
    """The generator for ``purpose`` at ``keys`` (e.g. generation, tournament)."""
    return np.random.default_rng(np.random.SeedSequence([int(seed), int(purpose),
                                                         *(int(k) for k in keys)]))


def game_seeds(seed: int, generation: int, tournament: int, n_games: int) -> np.ndarray:
    """(n_games,) uint64: game g's seed, from (seed, generation, tournament, g) only."""
    return np.array([np.random.SeedSequence([int(seed), int(Purpose.GAME), int(generation),
                                             int(tournament), g]).generate_state(1, np.uint64)[0]
                     for g in range(n_games)], dtype=np.uint64)
