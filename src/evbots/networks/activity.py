"""Neuron activity records: the range of every neuron's output over a game (dissertation
7.3.4, "neurons actively participating in the expression of a behavior will produce
varying levels of output over the course of a testing session").

The engine keeps, per robot and neuron (the inputs included), the smallest and the largest
output seen over the robot's steps (:func:`update_reference` after a reference step,
:func:`record_compiled` after a compiled population step; both give the same numbers, as
the activations they read agree bit for bit). A NaN output (a runaway linear unit) sets
the record to (-inf, +inf): it counts as the widest range. Records start at (+inf, -inf)
(nothing seen). Min and max do not depend on the order of the steps, the games or the
threads, so neither do the records.
"""

from __future__ import annotations

import numpy as np

from evbots._numba import inline_kernel, kernel

__all__ = ["fold_lane", "new_records", "update_reference", "record_compiled", "team_records"]

#: Largest record (robots x neurons) an engine allocates (bounds memory: 2 x 8 bytes each).
MAX_RECORD_ENTRIES = 1 << 27


def new_records(n_robots: int, n_neurons: int) -> tuple[np.ndarray, np.ndarray]:
    """Empty records ``(mins, maxs)``, each ``(n_robots, n_neurons)`` float64."""
    if n_robots * n_neurons > MAX_RECORD_ENTRIES:
        raise ValueError(f"an activity record of {n_robots} robots x {n_neurons} neurons is "
                         f"more than {MAX_RECORD_ENTRIES} entries")
    return np.full((n_robots, n_neurons), np.inf), np.full((n_robots, n_neurons), -np.inf)


def update_reference(mins: np.ndarray, maxs: np.ndarray, robot: int,
                     outputs: np.ndarray) -> None:
    """Fold one robot-step's neuron outputs ``(N,)`` into row ``robot`` (NumPy)."""
    n = outputs.shape[0]
    nan = np.isnan(outputs)
    mins[robot, :n] = np.where(nan, -np.inf, np.minimum(mins[robot, :n], outputs))
    maxs[robot, :n] = np.where(nan, np.inf, np.maximum(maxs[robot, :n], outputs))


@kernel
def record_compiled(history, block, lane, n_neurons, robots, active, max_neurons, mins,
                    maxs):  # pragma: no cover - compiled
    """Fold the latest step of every active robot of a packed population into the records.

    ``history`` is the population's history (:mod:`evbots.networks.packed`) right after a
    step; robot i of the population (``block[i]``, ``lane[i]``, ``n_neurons[i]`` neurons,
    ``active[i]``) writes row ``robots[i]`` of ``mins``/``maxs``. The latest activations
    are the ring's physical row ``history[block, 0, max_neurons, 0]``.
    """
    for i in range(robots.shape[0]):
        if active[i]:
            fold_lane(history, block[i], lane[i], n_neurons[i], robots[i], mins, maxs)


@inline_kernel
def fold_lane(history, b, ln, n, r, mins, maxs):  # pragma: no cover - compiled
    """Fold the latest activations of the robot in lane ``ln`` of block ``b`` (``n``
    neurons) into row ``r`` of the records; the one compiled copy of the rule, called by
    :func:`record_compiled` and by the fused tournament kernel (:mod:`evbots.game.fused`)
    after each block's step."""
    p = np.int64(history[b, 0, history.shape[2] - 1, 0])
    for j in range(n):
        v = history[b, p, j, ln]
        if v != v:
            mins[r, j] = -np.inf
            maxs[r, j] = np.inf
        else:
            if v < mins[r, j]:
                mins[r, j] = v
            if v > maxs[r, j]:
                maxs[r, j] = v


def team_records(mins: np.ndarray, maxs: np.ndarray, n_games: int, n_robots: int
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Per-robot records ``(G * R, K)`` (robots in the move order, team ``k % 2``) as per
    game and team ``(G, 2, K)``: the min / max over the team's robots."""
    k = mins.shape[1]
    lo = mins.reshape(n_games, n_robots, k)
    hi = maxs.reshape(n_games, n_robots, k)
    return (np.stack([lo[:, 0::2].min(axis=1), lo[:, 1::2].min(axis=1)], axis=1),
            np.stack([hi[:, 0::2].max(axis=1), hi[:, 1::2].max(axis=1)], axis=1))
