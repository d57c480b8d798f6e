"""Mutation of the generalised networks, C' = M_s(M_c(M_w(C))) (eq 4.10; docs/networks.md; 4.5.3).

Applied in this order to a copy of the parent (the parent is never changed):

1. **M_w** -- every existing weight and bias is perturbed, independently with probability
   ``weight_p`` (0.25), by U(-1, 1) (``weight_reading="per_weight"``, 4.5.3). The other
   reading, ``"per_network"`` (not the dissertation's): with probability ``weight_p`` one
   existing weight or bias, drawn uniformly among all of them, is perturbed by U(-1, 1);
   otherwise none, as M_c and M_s act on one connection / one neuron.
2. **M_c** -- with probability ``connection_p`` (0.7), one connection is added (a pair
   drawn uniformly among the *possible* pairs that are absent, weight U(-1, 1)) or one is
   removed (drawn uniformly among the existing ones), with equal chance. Biases are not
   connections here: M_c never adds or removes a bias. If the chosen direction is
   impossible (nothing absent / nothing present) nothing happens.
3. **M_s** -- with probability ``neuron_p`` (0.7), one internal neuron is added or removed,
   with equal chance. A new neuron takes a uniformly drawn place among the N - L + 1
   places after the inputs, a type from {sigmoid 0.7, linear 0.1, step 0.1, radial 0.1},
   delay 0, a U(-1, 1) bias, incoming and outgoing connections with the initial
   feedforward / feedback probabilities (0.6 / 0.2) and U(-1, 1) weights, and birth =
   ``generation``. Removal takes a uniformly drawn non-input, non-output neuron with all
   its connections; if there is none, nothing happens.
4. **Delay** (docs/networks.md decision) -- with probability ``delay_p`` (0.1), one uniformly drawn
   non-input neuron's delay is set to a value drawn uniformly from the *other* values of
   ``0..tau_max`` (so the delay always changes).

"Possible" pairs are those of :func:`evbots.networks.initial.possible_connections`.
All draws come from the ``numpy.random.Generator`` passed in, in a fixed order, so the
same generator state always gives the same child.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from evbots.networks.genome import LINEAR, RADIAL, SIGMOID, STEP, Network

__all__ = [
    "MutationRates",
    "WEIGHT_READINGS",
    "mutate",
    "mutate_weights",
    "mutate_connections",
    "mutate_structure",
    "mutate_delay",
    "add_neuron",
    "remove_neuron",
]

#: The readings of M_w's rate (:attr:`MutationRates.weight_reading`).
WEIGHT_READINGS = ("per_weight", "per_network")


@dataclass(frozen=True)
class MutationRates:
    """Rates of eq 4.10 (4.5.3: "mutation rates were set at 25%", "70% chance")."""

    #: Probability that each existing weight and bias is perturbed (M_w), or, with
    #: ``weight_reading="per_network"``, that the child gets one weight perturbation.
    weight_p: float = 0.25
    #: Half-width of the uniform weight perturbation, U(-w, w).
    weight_range: float = 1.0
    #: Probability of adding or removing one connection (M_c).
    connection_p: float = 0.7
    #: Probability of adding or removing one internal neuron (M_s).
    neuron_p: float = 0.7
    #: Probability of changing one neuron's delay (docs/networks.md decision).
    delay_p: float = 0.1
    #: Connection probabilities of a new neuron (Table 5.2's initial connectivity).
    feedforward_p: float = 0.6
    feedback_p: float = 0.2
    #: Type probabilities of a new neuron: sigmoid, linear, step, radial.
    new_type_p: tuple[float, float, float, float] = (0.7, 0.1, 0.1, 0.1)
    #: How ``weight_p`` is read: ``"per_weight"`` (each weight and bias, 4.5.3) or
    #: ``"per_network"`` (one weight or bias of the child, with probability ``weight_p``).
    weight_reading: str = "per_weight"

    def __post_init__(self) -> None:
        if self.weight_reading not in WEIGHT_READINGS:
            raise ValueError(f"unknown weight_reading {self.weight_reading!r}; known: "
                             f"{', '.join(WEIGHT_READINGS)}")



_NEW_TYPES = np.array([SIGMOID, LINEAR, STEP, RADIAL], dtype=np.int8)


def _arrays(net: Network, *changed: str) -> dict:
    """The fields of ``net`` with fresh copies of the ``changed`` arrays; the others are
    the parent's own (read-only, so safely shared by parent and child)."""
    a = {
        "n_inputs": net.n_inputs,
        "types": net.types,
        "delays": net.delays,
        "outputs": net.outputs,
        "birth": net.birth,
        "weights": net.weights,
        "mask": net.mask,
        "tau_max": net.tau_max,
    }
    for name in changed:
        a[name] = a[name].copy()
    return a


def _network(a: dict) -> Network:
    """``Network(**a)`` taking over the arrays of ``a`` (made read-only first, so the
    constructor need not copy them again)."""
    for v in a.values():
        if isinstance(v, np.ndarray):
            v.flags.writeable = False
    return Network(**a)


def mutate_weights(
    net: Network, rng: np.random.Generator, rates: MutationRates = MutationRates()
) -> Network:
    """M_w: perturb each existing weight and bias with probability ``weight_p`` by U(-1, 1)
    (or, ``per_network``, one drawn weight or bias with probability ``weight_p``).

    Draws, per_weight: one uniform per existing entry (row-major order), then one U(-w, w)
    per chosen. per_network: one uniform; if below ``weight_p`` (and the network has a
    weight), the entry's rank among the existing ones, then its U(-w, w).
    """
    a = _arrays(net, "weights")
    idx = np.flatnonzero(a["mask"])
    if rates.weight_reading == "per_network":
        hit = idx[:0]
        if rng.random() < rates.weight_p and idx.size:
            hit = idx[[rng.integers(idx.size)]]
    else:
        hit = idx[rng.random(idx.size) < rates.weight_p]
    w = a["weights"].reshape(-1)
    w[hit] += rng.uniform(-rates.weight_range, rates.weight_range, size=hit.size)
    return _network(a)


def mutate_connections(
    net: Network, rng: np.random.Generator, rates: MutationRates = MutationRates()
) -> Network:
    """M_c: with probability ``connection_p`` add or remove one connection (equal chance)."""
    if rng.random() >= rates.connection_p:
        return net
    a = _arrays(net, "weights", "mask")
    n, L = net.n_neurons, net.n_inputs
    conn = a["mask"][:, :n]
    if rng.random() < 0.5:
        absent = np.flatnonzero(~conn[L:])
        if absent.size == 0:
            return net
        k = absent[rng.integers(absent.size)]
        row, col = divmod(int(k), n)
        a["mask"][L + row, col] = True
        a["weights"][L + row, col] = rng.uniform(-rates.weight_range, rates.weight_range)
    else:
        present = np.flatnonzero(conn)
        if present.size == 0:
            return net
        row, col = divmod(int(present[rng.integers(present.size)]), n)
        a["mask"][row, col] = False
        a["weights"][row, col] = 0.0
    return _network(a)


def _spread(a: np.ndarray, p: int) -> np.ndarray:
    """An (n, n + 1) neuron array grown to (n + 1, n + 2) with a zero row and column at p
    (the bias column stays last), by block copies (fancy indexing
    with ``np.ix_`` cost most of a mutation)."""
    n = a.shape[0]
    out = np.zeros((n + 1, n + 2), dtype=a.dtype)
    out[:p, :p] = a[:p, :p]
    out[:p, p + 1:] = a[:p, p:]
    out[p + 1:, :p] = a[p:, :p]
    out[p + 1:, p + 1:] = a[p:, p:]
    return out


def _squeeze(a: np.ndarray, r: int) -> np.ndarray:
    """An (n, n + 1) neuron array without row and column r (the bias column stays last)."""
    n = a.shape[0]
    out = np.empty((n - 1, n), dtype=a.dtype)
    out[:r, :r] = a[:r, :r]
    out[:r, r:] = a[:r, r + 1:]
    out[r:, :r] = a[r + 1:, :r]
    out[r:, r:] = a[r + 1:, r + 1:]
    return out


def add_neuron(
    net: Network,
    rng: np.random.Generator,
    rates: MutationRates = MutationRates(),
    generation: int = 0,
) -> Network:
    """Insert one new neuron at a random place after the inputs (M_s, addition).

    Draws: place, type, then one uniform per possible incoming and outgoing pair, then
    the U(-1, 1) weights of the drawn connections and the bias.
    """
    n, L = net.n_neurons, net.n_inputs
    p = int(rng.integers(L, n + 1))  # new index; old neurons >= p move up by one
    tp = np.asarray(rates.new_type_p, dtype=float)
    new_type = _NEW_TYPES[rng.choice(4, p=tp / tp.sum())]
    m = n + 1
    mask = _spread(net.mask, p)
    weights = _spread(net.weights, p)
    # incoming j -> p for every neuron j (self included): ff if j < p, fb if j >= p
    j = np.arange(m)
    p_in = np.where(j < p, rates.feedforward_p, rates.feedback_p)
    inc = rng.random(m) < p_in
    # outgoing p -> k for every non-input k other than p: ff if p < k, fb if p > k
    k = np.arange(L, m)
    k = k[k != p]
    p_out = np.where(p < k, rates.feedforward_p, rates.feedback_p)
    out = k[rng.random(k.size) < p_out]
    wr = rates.weight_range
    mask[p, :m] = inc
    weights[p, :m] = np.where(inc, rng.uniform(-wr, wr, size=m), 0.0)
    mask[out, p] = True
    weights[out, p] = rng.uniform(-wr, wr, size=out.size)
    mask[p, m] = True
    weights[p, m] = rng.uniform(-wr, wr)
    types = np.insert(net.types, p, new_type)
    delays = np.insert(net.delays, p, 0)
    birth = np.insert(net.birth, p, generation)
    outputs = np.where(net.outputs >= p, net.outputs + 1, net.outputs)
    return Network(
        n_inputs=L,
        types=types,
        delays=delays,
        outputs=outputs,
        birth=birth,
        weights=weights,
        mask=mask,
        tau_max=net.tau_max,
    )


def remove_neuron(net: Network, rng: np.random.Generator) -> Network:
    """Remove a random non-input, non-output neuron with its connections (M_s, removal)."""
    n, L = net.n_neurons, net.n_inputs
    cand = np.setdiff1d(np.arange(L, n), net.outputs)
    if cand.size == 0:
        return net
    r = int(cand[rng.integers(cand.size)])
    keep = np.r_[np.arange(r), np.arange(r + 1, n)]
    return Network(
        n_inputs=L,
        types=net.types[keep],
        delays=net.delays[keep],
        outputs=np.where(net.outputs > r, net.outputs - 1, net.outputs),
        birth=net.birth[keep],
        weights=_squeeze(net.weights, r),
        mask=_squeeze(net.mask, r),
        tau_max=net.tau_max,
    )


def mutate_structure(
    net: Network,
    rng: np.random.Generator,
    rates: MutationRates = MutationRates(),
    generation: int = 0,
) -> Network:
    """M_s: with probability ``neuron_p`` add or remove one internal neuron (equal chance)."""
    if rng.random() >= rates.neuron_p:
        return net
    if rng.random() < 0.5:
        return add_neuron(net, rng, rates, generation)
    return remove_neuron(net, rng)


def mutate_delay(
    net: Network, rng: np.random.Generator, rates: MutationRates = MutationRates()
) -> Network:
    """With probability ``delay_p`` give one random non-input neuron a different delay."""
    if rng.random() >= rates.delay_p or net.tau_max == 0:
        return net
    a = _arrays(net, "delays")
    n = int(rng.integers(net.n_inputs, net.n_neurons))
    d = int(rng.integers(net.tau_max))  # one of the tau_max values other than the current
    a["delays"][n] = d if d < net.delays[n] else d + 1
    return _network(a)


def mutate(
    net: Network,
    rng: np.random.Generator,
    rates: MutationRates = MutationRates(),
    generation: int = 0,
) -> Network:
    """The child C' = M_s(M_c(M_w(C))) of eq 4.10, then the delay mutation.

    ``generation`` is recorded as the birth generation of any neuron added.
    """
    child = mutate_weights(net, rng, rates)
    child = mutate_connections(child, rng, rates)
    child = mutate_structure(child, rng, rates, generation)
    return mutate_delay(child, rng, rates)
