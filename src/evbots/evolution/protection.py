"""Activity-based protection from mutation in the run (``mutation.protect_inactive``;
dissertation 7.3.4; not the dissertation's algorithm, which proposes it as future research).

When on, every tournament of a generation is played with neuron activity records
(:mod:`evbots.networks.activity`): per game and team, the smallest and largest output of
each neuron of the team's network over its robot-steps. :func:`inactive_neurons` folds them
into one record per individual (over all its games of the generation's tournaments, as
focal individual and as opponent; min and max are order-free) and calls a neuron
(inputs included) **inactive** when its range max - min does not exceed
``mutation.activity_threshold``. The children of the individuals scored by mode 2 (F₂ > 0,
"the best performing networks"; with several tournaments, in at least one of them) are
then bred with :func:`evbots.networks.protection.mutate_protected`; the other children
mutate as without protection.

Recorded per generation (:func:`protection_measures`, columns of
:mod:`evbots.evolution.rundb`): ``protected_children``, ``discarded_share`` (the share of
all mutations drawn for the generation's children that were discarded) and
``inactive_share`` (the mean share of inactive neurons of the protected parents).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from evbots.evolution.tournament import Tournament
from evbots.game.types import GameResults

__all__ = ["DISCARDED_PREFIX", "inactive_neurons", "split_counts", "protection_measures"]

#: Mutation counts with this prefix count discarded mutations, not changes to the child.
DISCARDED_PREFIX = "discarded_"


def inactive_neurons(tours: Sequence[Tournament], results: Sequence[GameResults],
                     sizes: Sequence[int], threshold: float) -> list[np.ndarray]:
    """Per individual, bool ``(N_i,)``: its neurons whose output range over all its games of
    the generation did not exceed ``threshold`` (module docstring)."""
    p = len(sizes)
    activity = [_activity(r) for r in results]
    width = max(int(lo.shape[2]) for lo, _ in activity)
    mins = np.full((p, width), np.inf)
    maxs = np.full((p, width), -np.inf)
    for tour, (lo, hi) in zip(tours, activity, strict=True):
        k = lo.shape[2]
        nets = np.stack([tour.red_net, tour.green_net], axis=1).reshape(-1)
        np.minimum.at(mins[:, :k], nets, lo.reshape(-1, k))
        np.maximum.at(maxs[:, :k], nets, hi.reshape(-1, k))
    with np.errstate(invalid="ignore"):  # inf - inf: a constant infinite output
        spread = maxs - mins
    return [~(spread[i, :n] > threshold) for i, n in enumerate(sizes)]


def _activity(results: GameResults) -> tuple[np.ndarray, np.ndarray]:
    """``(activity_min, activity_max)`` of results played with ``record_activity``."""
    if results.activity_min is None or results.activity_max is None:
        raise ValueError("inactive_neurons needs results with activity records "
                         "(GameBatch.record_activity)")
    return results.activity_min, results.activity_max


def split_counts(counts: dict[str, int]) -> tuple[dict[str, int], dict[str, int]]:
    """Mutation counts as (the mutations made, the mutations discarded)."""
    made = {k: v for k, v in counts.items() if not k.startswith(DISCARDED_PREFIX)}
    return made, {k: v for k, v in counts.items() if k.startswith(DISCARDED_PREFIX)}


def protection_measures(made: dict[str, int], discarded: dict[str, int],
                        protected: Sequence[np.ndarray]) -> dict[str, Any]:
    """The generation's protection diagnostics (module docstring); ``protected``: the
    inactive-neuron arrays of the protected parents."""
    drawn = sum(made.values()) + sum(discarded.values())
    return {
        "protected_children": len(protected),
        "discarded_share": sum(discarded.values()) / drawn if drawn else 0.0,
        "inactive_share": (float(np.mean([a.mean() for a in protected])) if protected
                           else None),
    }
