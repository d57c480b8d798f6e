"""Which pairs play next: the most uncertain results first.

**Scheduling rule.** Before each round, every pair ``(i, j)`` of active entrants gets the
score

    ``u(i, j) = 4 p (1 - p) * sqrt(sigma_i^2 + sigma_j^2)``

where ``p`` is openskill's predicted probability that ``i`` beats ``j``
(``PlackettLuce.predict_win``). The first factor is 1 for a coin toss and falls to 0 for a
foregone result; the second is the pair's combined rating uncertainty, so that a pair that
has played to a stable tie (two ``idle`` entrants, always drawing) gives way to pairs that
still have something to tell. A round of ``R`` reciprocal pairs is then allotted by the
highest-averages (D'Hondt) rule: each of the ``R`` places goes to the pair with the largest
``u / (1 + c)``, ``c`` the places it already has in this round, so the most uncertain pairs
get several places (different starts) and every pair with a non-zero score has its turn.
Exact ties (e.g. the first round, where every entrant is new) go in an order drawn from the
round's seed, so no entrant is favoured by the order of adding.

Ratings change only between rounds: the round's games are played in one batch per world
and then rated in order. The round size is therefore part of the rule (``--round-pairs``,
recorded with every session), not an engine batch size.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Sequence
from itertools import combinations

import numpy as np

from evbots.league.ratings import RatingState

__all__ = ["pair_uncertainty", "schedule_round"]


def pair_uncertainty(state: RatingState, i: int, j: int) -> float:
    """``u(i, j)`` of the module docstring."""
    a, b = state.rating(i), state.rating(j)
    p = float(state.model.predict_win([[a], [b]])[0])
    return 4.0 * p * (1.0 - p) * math.sqrt(a.sigma ** 2 + b.sigma ** 2)


def schedule_round(state: RatingState, entrants: Sequence[int], n_pairs: int,
                   rng: np.random.Generator) -> list[tuple[int, int]]:
    """``n_pairs`` pairs ``(i, j)``, ``i < j``, for the next round (module docstring), in
    the order their places were allotted.

    Raises:
        ValueError: fewer than two entrants, or ``n_pairs`` below 1.
    """
    ids = sorted(set(entrants))
    if len(ids) < 2:
        raise ValueError(f"a round needs at least 2 active entrants, got {len(ids)}")
    if n_pairs < 1:
        raise ValueError(f"n_pairs must be >= 1, got {n_pairs}")
    pairs = list(combinations(ids, 2))
    scores = [pair_uncertainty(state, i, j) for i, j in pairs]
    order = rng.permutation(len(pairs))
    heap = [(-s, int(order[k]), k) for k, s in enumerate(scores)]
    heapq.heapify(heap)
    places = [0] * len(pairs)
    chosen: list[tuple[int, int]] = []
    for _ in range(n_pairs):
        _, tie, k = heapq.heappop(heap)
        chosen.append(pairs[k])
        places[k] += 1
        heapq.heappush(heap, (-scores[k] / (1 + places[k]), tie, k))
    return chosen
