"""Plain NumPy reference update of one network (eq 4.3-4.8). Defines the behaviour.

The rules are in docs/networks.md.

History
    ``history`` is an array of shape ``(D, N)`` with ``D = tau_max + 2`` rows of
    activations: after a step, row 0 holds the activations just computed (the outputs are
    read from it, eq 4.7) and row k those of k steps earlier. A fresh history (game start)
    is all zeros (:func:`new_history`, :func:`reset`).

One step, ``I(t+1) = Network(I(t), N, W)`` (eq 4.6, 4.8)
    1. The history shifts by one: row k takes row k - 1 (k = D-1 .. 1). Row 0, written
       below, is the row being computed, ``H[0]`` of docs/networks.md; ``H[k]`` is k steps ago.
    2. The L inputs are written into ``H[0, :L]`` (inputs are identity units, 4.5.1); an
       input neuron of type ``nearness`` holds ``1 - x`` for its sensor value ``x``
       (docs/networks.md, "Nearness inputs").
    3. For n = L .. N-1 *in order*, neuron n sees the vector ``i'`` of eq 4.8 shifted
       by its delay tau(n): for j < n the value ``H[tau(n), j]`` and for j >= n the value
       ``H[tau(n) + 1, j]``. With tau = 0 it sees the new values of the neurons before it
       and last step's values of itself and those after it; a delay tau shifts that whole
       view tau steps into the past. Its activation goes into ``H[0, n]`` at once, so
       later neurons of the same step see it.
    4. The outputs are ``H[0, outputs]`` (eq 4.7), raw: clipping to [-1, 1] and counting
       out-of-range commands is the game's business (5.2).

Activations (eq 4.4, 4.5, 3.3, 3.4), over the existing connections j -> n only:
    sigmoid ``1/(1+exp(-u))``, linear ``u``, step ``1 if u > 0 else 0`` with
    ``u = sum_j w_nj i_j + b_n`` (bias 0 if absent); radial ``exp(-d**2)`` with ``d`` the
    Euclidean distance between the connected weights and the matching inputs, computed
    as ``exp(-sum_j (w_nj - i_j)**2)`` (the same number, without a square root), bias
    unused. A radial unit with no connections outputs exp(0) = 1.

Arithmetic contract with the compiled kernels: the sums run over the connections in
ascending source order, left to right (``np.cumsum`` is a sequential sum), and the bias is
added last; ``exp`` is ``math.exp``. The compiled kernels do the same operations in the
same order, so they agree with this module **exactly** (bit for bit), which the tests
check. A sigmoid whose ``exp(-u)`` overflows gives 0.0, as IEEE arithmetic does.
"""

from __future__ import annotations

import math

import numpy as np

from evbots.networks.genome import BOUNDED, LINEAR, NEARNESS, RADIAL, SIGMOID, STEP, Network

__all__ = ["history_rows", "new_history", "reset", "step", "run"]


def history_rows(tau_max: int) -> int:
    """D = tau_max + 2: the row being computed plus tau_max + 1 rows of the past."""
    return int(tau_max) + 2


def new_history(net: Network) -> np.ndarray:
    """A zero history of shape (tau_max + 2, N) for one robot running ``net``."""
    return np.zeros((history_rows(net.tau_max), net.n_neurons))


def reset(history: np.ndarray) -> None:
    """Zero a history in place (start of a game)."""
    history[...] = 0.0


def _sequential_sum(values: np.ndarray) -> float:
    """Left-to-right sum (the compiled kernels' order); 0.0 for no values."""
    return float(np.cumsum(values)[-1]) if values.size else 0.0


def _sigmoid(u: float) -> float:
    try:
        return 1.0 / (1.0 + math.exp(-u))
    except OverflowError:  # exp(-u) = inf in IEEE arithmetic
        return 0.0


def step(net: Network, inputs: np.ndarray, history: np.ndarray) -> np.ndarray:
    """Advance one robot's network by one step (eq 4.8); return the two raw outputs.

    ``inputs``: shape (L,); ``history``: shape (tau_max + 2, N), updated in place.
    """
    L, N = net.n_inputs, net.n_neurons
    H = history
    H[1:] = H[:-1].copy()  # 1. shift: row k <- row k-1
    H[0, :L] = inputs  # 2. inputs
    near = net.types[:L] == NEARNESS
    if near.any():
        H[0, :L][near] = 1.0 - H[0, :L][near]
    for n in range(L, N):  # 3. ordered update
        tau = int(net.delays[n])
        view = np.concatenate([H[tau, :n], H[tau + 1, n:N]])  # i'(t+1, tau(n)) of eq 4.8
        src = net.sources(n)
        w = net.weights[n, src]
        kind = net.types[n]
        if kind == RADIAL:
            H[0, n] = math.exp(-_sequential_sum((w - view[src]) ** 2))  # eq 4.5
            continue
        u = _sequential_sum(w * view[src]) + net.weights[n, N]  # eq 4.4, bias last
        if kind == SIGMOID:
            H[0, n] = _sigmoid(u)
        elif kind == LINEAR:
            H[0, n] = u
        elif kind == BOUNDED:
            H[0, n] = min(1.0, max(-1.0, u))
        elif kind == STEP:
            H[0, n] = 1.0 if u > 0.0 else 0.0
        else:  # pragma: no cover - Network.validate() forbids it
            raise ValueError(f"unknown unit type {kind}")
    return H[0, net.outputs].copy()  # 4. eq 4.7


def run(net: Network, inputs: np.ndarray, history: np.ndarray | None = None) -> np.ndarray:
    """Run ``net`` over a sequence of inputs (T, L) from ``history`` (zeros if None).

    Returns the outputs, shape (T, 2).
    """
    h = new_history(net) if history is None else history
    return np.array([step(net, x, h) for x in np.asarray(inputs, dtype=float)]).reshape(-1, 2)
