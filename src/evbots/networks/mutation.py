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
same generator state always gives the same child. Each stage is a *draw* (``draw_*``: every
random number of the stage, as an event) and an *apply* (``apply_*``: the event made on a
network, no randomness), so a caller may draw the full chain and apply only some events
(activity-based protection, :mod:`evbots.networks.protection`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from evbots.networks.genome import LINEAR, RADIAL, SIGMOID, STEP, Network
from evbots.networks.neuron_arrays import deleted, inserted, spread, squeeze

__all__ = [
    "MutationRates", "WEIGHT_READINGS", "COUNT_KEYS", "mutate", "mutate_counted", "mutate_weights",
    "mutate_connections", "mutate_structure", "mutate_delay", "add_neuron", "remove_neuron",
    "NewNeuron", "draw_weights", "apply_weights", "draw_connection", "apply_connection",
    "draw_neuron", "insert_neuron", "draw_removal", "delete_neuron", "draw_structure",
    "apply_structure", "draw_delay", "apply_delay",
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


def _arrays(net: Network, *changed: str) -> dict[str, Any]:
    """The fields of ``net`` with fresh copies of the ``changed`` arrays; the others are
    the parent's own (read-only, so safely shared by parent and child)."""
    a: dict[str, Any] = {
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


def _network(a: dict[str, Any]) -> Network:
    """``Network(**a)`` taking over the arrays of ``a`` (made read-only first, so the
    constructor need not copy them again)."""
    for v in a.values():
        if isinstance(v, np.ndarray):
            v.flags.writeable = False
    return Network(**a)


def draw_weights(net: Network, rng: np.random.Generator,
                 rates: MutationRates = MutationRates()) -> tuple[np.ndarray, np.ndarray]:
    """The draws of M_w: flat indices into ``weights`` of the entries perturbed, and their
    U(-w, w) perturbations (see :func:`mutate_weights`)."""
    if rates.weight_reading == "per_network":
        idx = np.flatnonzero(net.mask)
        hit = idx[:0]
        if rng.random() < rates.weight_p and idx.size:
            hit = idx[[rng.integers(idx.size)]]
    else:
        # local: it loads Numba (1 s), needed only here
        from evbots.networks.mutation_compiled import entries_below

        u = rng.random(np.count_nonzero(net.mask))
        hit = entries_below(net.mask, u, rates.weight_p)
    return hit, rng.uniform(-rates.weight_range, rates.weight_range, size=hit.size)


def apply_weights(net: Network, hit: np.ndarray, delta: np.ndarray) -> Network:
    """``net`` with ``delta`` added to the flat ``weights`` entries ``hit`` (a new network)."""
    a = _arrays(net, "weights")
    w = a["weights"].reshape(-1)
    w[hit] += delta
    return _network(a)


def mutate_weights(
    net: Network, rng: np.random.Generator, rates: MutationRates = MutationRates()
) -> Network:
    """M_w: perturb each existing weight and bias with probability ``weight_p`` by U(-1, 1)
    (or, ``per_network``, one drawn weight or bias with probability ``weight_p``).

    Draws, per_weight: one uniform per existing entry (row-major order), then one U(-w, w)
    per chosen. per_network: one uniform; if below ``weight_p`` (and the network has a
    weight), the entry's rank among the existing ones, then its U(-w, w).
    """
    return apply_weights(net, *draw_weights(net, rng, rates))


#: A drawn connection mutation: (added, row, col, weight); row receives from col.
ConnectionEvent = tuple[bool, int, int, float]


def draw_connection(net: Network, rng: np.random.Generator,
                    rates: MutationRates = MutationRates()) -> ConnectionEvent | None:
    """The draws of M_c (see :func:`mutate_connections`); None when nothing changes."""
    if rng.random() >= rates.connection_p:
        return None
    # local: it loads Numba (1 s), needed only here
    from evbots.networks.mutation_compiled import kth_pair

    n, L = net.n_neurons, net.n_inputs
    # the pairs (rows L.., sources 0..n-1) absent and present, row-major; nothing enters
    # an input, so every connection is in those rows
    if rng.random() < 0.5:
        n_absent = (n - L) * n - net.n_connections
        if n_absent == 0:
            return None
        row, col = kth_pair(net.mask, L, n, int(rng.integers(n_absent)), False)
        return True, L + row, col, float(rng.uniform(-rates.weight_range, rates.weight_range))
    if net.n_connections == 0:
        return None
    row, col = kth_pair(net.mask, 0, n, int(rng.integers(net.n_connections)), True)
    return False, row, col, 0.0


def apply_connection(net: Network, event: ConnectionEvent | None) -> Network:
    """``net`` with the connection of ``event`` added or removed (``net`` if None)."""
    if event is None:
        return net
    added, row, col, weight = event
    a = _arrays(net, "weights", "mask")
    a["mask"][row, col] = added
    a["weights"][row, col] = weight
    return _network(a)


def mutate_connections(
    net: Network, rng: np.random.Generator, rates: MutationRates = MutationRates()
) -> Network:
    """M_c: with probability ``connection_p`` add or remove one connection (equal chance)."""
    return apply_connection(net, draw_connection(net, rng, rates))


@dataclass(frozen=True, eq=False)
class NewNeuron:
    """A drawn neuron addition (M_s): its place ``p`` among the N + 1 neurons, type, the
    incoming mask and weights over all N + 1 neurons (itself included), the neurons
    (indices in the grown network) it feeds with their weights, and its bias."""

    p: int
    type: int
    incoming: np.ndarray
    in_weights: np.ndarray
    out: np.ndarray
    out_weights: np.ndarray
    bias: float


def draw_neuron(n: int, n_inputs: int, rng: np.random.Generator,
                rates: MutationRates = MutationRates()) -> NewNeuron:
    """The draws of :func:`add_neuron` for a network of ``n`` neurons: place, type, then one
    uniform per possible incoming and outgoing pair, then the U(-1, 1) weights of every
    incoming pair (used where connected), of the outgoing connections, and the bias."""
    L = n_inputs
    p = int(rng.integers(L, n + 1))  # new index; old neurons >= p move up by one
    tp = np.asarray(rates.new_type_p, dtype=float)
    new_type = int(_NEW_TYPES[rng.choice(4, p=tp / tp.sum())])
    m = n + 1
    # incoming j -> p for every neuron j (self included): ff if j < p, fb if j >= p
    j = np.arange(m)
    inc = rng.random(m) < np.where(j < p, rates.feedforward_p, rates.feedback_p)
    # outgoing p -> k for every non-input k other than p: ff if p < k, fb if p > k
    k = np.arange(L, m)
    k = k[k != p]
    out = k[rng.random(k.size) < np.where(p < k, rates.feedforward_p, rates.feedback_p)]
    wr = rates.weight_range
    in_w = np.where(inc, rng.uniform(-wr, wr, size=m), 0.0)
    out_w = rng.uniform(-wr, wr, size=out.size)
    return NewNeuron(p=p, type=new_type, incoming=inc, in_weights=in_w, out=out,
                     out_weights=out_w, bias=float(rng.uniform(-wr, wr)))


def insert_neuron(net: Network, new: NewNeuron, generation: int = 0) -> Network:
    """``net`` with the drawn neuron ``new`` inserted (birth ``generation``)."""
    p, m, L = new.p, net.n_neurons + 1, net.n_inputs
    mask = spread(net.mask, p)
    weights = spread(net.weights, p)
    mask[p, :m] = new.incoming
    weights[p, :m] = new.in_weights
    mask[new.out, p] = True
    weights[new.out, p] = new.out_weights
    mask[p, m] = True
    weights[p, m] = new.bias
    return Network(
        n_inputs=L,
        types=np.insert(net.types, p, new.type),
        delays=np.insert(net.delays, p, 0),
        outputs=np.where(net.outputs >= p, net.outputs + 1, net.outputs),
        birth=np.insert(net.birth, p, generation),
        weights=weights,
        mask=mask,
        tau_max=net.tau_max,
    )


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
    return insert_neuron(net, draw_neuron(net.n_neurons, net.n_inputs, rng, rates), generation)


def draw_removal(net: Network, rng: np.random.Generator) -> int | None:
    """The draw of :func:`remove_neuron`: the neuron removed, or None if there is none."""
    n, L = net.n_neurons, net.n_inputs
    cand = np.arange(L, n)  # ascending, as np.setdiff1d gave them (at a tenth the cost)
    cand = cand[(cand != net.outputs[0]) & (cand != net.outputs[1])]
    if cand.size == 0:
        return None
    return int(cand[rng.integers(cand.size)])


def delete_neuron(net: Network, r: int) -> Network:
    """``net`` without neuron ``r`` and its connections."""
    n, L = net.n_neurons, net.n_inputs
    keep = np.r_[np.arange(r), np.arange(r + 1, n)]
    return Network(
        n_inputs=L,
        types=net.types[keep],
        delays=net.delays[keep],
        outputs=np.where(net.outputs > r, net.outputs - 1, net.outputs),
        birth=net.birth[keep],
        weights=squeeze(net.weights, r),
        mask=squeeze(net.mask, r),
        tau_max=net.tau_max,
    )


def remove_neuron(net: Network, rng: np.random.Generator) -> Network:
    """Remove a random non-input, non-output neuron with its connections (M_s, removal)."""
    r = draw_removal(net, rng)
    return net if r is None else delete_neuron(net, r)


#: A drawn structural mutation: ("add", NewNeuron) or ("remove", neuron index).
StructureEvent = tuple[Literal["add"], "NewNeuron"] | tuple[Literal["remove"], int]


def draw_structure(net: Network, rng: np.random.Generator,
                   rates: MutationRates = MutationRates()) -> StructureEvent | None:
    """The draws of M_s (see :func:`mutate_structure`); None when nothing changes."""
    if rng.random() >= rates.neuron_p:
        return None
    if rng.random() < 0.5:
        return "add", draw_neuron(net.n_neurons, net.n_inputs, rng, rates)
    r = draw_removal(net, rng)
    return None if r is None else ("remove", r)


def apply_structure(net: Network, event: StructureEvent | None, generation: int = 0
                    ) -> Network:
    """``net`` with the neuron of ``event`` added or removed (``net`` if None)."""
    if event is None:
        return net
    if event[0] == "add":
        return insert_neuron(net, event[1], generation)
    return delete_neuron(net, int(event[1]))


def mutate_structure(
    net: Network,
    rng: np.random.Generator,
    rates: MutationRates = MutationRates(),
    generation: int = 0,
) -> Network:
    """M_s: with probability ``neuron_p`` add or remove one internal neuron (equal chance)."""
    return apply_structure(net, draw_structure(net, rng, rates), generation)


def draw_delay(n_inputs: int, delays: np.ndarray, tau_max: int, rng: np.random.Generator,
               rates: MutationRates = MutationRates()) -> tuple[int, int] | None:
    """The draws of :func:`mutate_delay` for a network with these ``delays``: (neuron,
    new delay), or None when nothing changes."""
    if rng.random() >= rates.delay_p or tau_max == 0:
        return None
    n = int(rng.integers(n_inputs, delays.shape[0]))
    d = int(rng.integers(tau_max))  # one of the tau_max values other than the current
    return n, d if d < delays[n] else d + 1


def apply_delay(net: Network, event: tuple[int, int] | None) -> Network:
    """``net`` with neuron ``event[0]``'s delay set to ``event[1]`` (``net`` if None)."""
    if event is None:
        return net
    a = _arrays(net, "delays")
    a["delays"][event[0]] = event[1]
    return _network(a)


def mutate_delay(
    net: Network, rng: np.random.Generator, rates: MutationRates = MutationRates()
) -> Network:
    """With probability ``delay_p`` give one random non-input neuron a different delay."""
    return apply_delay(net, draw_delay(net.n_inputs, net.delays, net.tau_max, rng, rates))


def mutate(
    net: Network,
    rng: np.random.Generator,
    rates: MutationRates = MutationRates(),
    generation: int = 0,
) -> Network:
    """The child C' = M_s(M_c(M_w(C))) of eq 4.10, then the delay mutation.

    ``generation`` is recorded as the birth generation of any neuron added. The same
    child as the four stages one after another (``mutate_delay(mutate_structure(
    mutate_connections(mutate_weights(net))))``, which define it; a test compares them),
    made by :func:`mutate_counted`.
    """
    return mutate_counted(net, rng, rates, generation)[0]


#: The keys of :func:`mutate_counted`'s counts.
COUNT_KEYS = ("weights", "connections_added", "connections_removed", "neurons_added",
              "neurons_removed", "delays_changed")


def mutate_counted(
    net: Network,
    rng: np.random.Generator,
    rates: MutationRates = MutationRates(),
    generation: int = 0,
) -> tuple[Network, dict[str, int]]:
    """:func:`mutate`'s child and what each stage did (:data:`COUNT_KEYS`): the weights
    and biases whose value changed, connections and neurons added or removed, delays
    changed.

    The four stages' draws come first, in the stages' order, each from what the stage
    before left: M_c's draws depend only on the mask, which M_w leaves alone; M_s's only
    on the neurons and outputs, which M_w and M_c leave alone; the delay mutation's on the
    delays after M_s. The events are then made on one new pair of arrays (M_s's grown or
    shrunk ones, else one copy of the parent's), M_w's and M_c's entries at their places
    after M_s; the stages one by one copy the weights three times and build four
    networks. The same numbers in the same places, so the same child bit for bit.
    """
    hit, delta = draw_weights(net, rng, rates)
    conn = draw_connection(net, rng, rates)
    struct = draw_structure(net, rng, rates)
    types, delays, outputs, birth = net.types, net.delays, net.outputs, net.birth
    if struct is not None and struct[0] == "add":
        new = struct[1]
        types = inserted(types, new.p, new.type)
        delays = inserted(delays, new.p, 0)
        outputs = np.where(outputs >= new.p, outputs + 1, outputs)
        birth = inserted(birth, new.p, generation)
    elif struct is not None:
        r = int(struct[1])
        types, delays, birth = deleted(types, r), deleted(delays, r), deleted(birth, r)
        outputs = np.where(outputs > r, outputs - 1, outputs)
    delay = draw_delay(net.n_inputs, delays, net.tau_max, rng, rates)

    # the structure first (a new array or a copy), then the M_w and M_c entries at their
    # places in it: no entry of the new neuron's row and column is an old one
    n = net.n_neurons
    before = net.weights.reshape(-1)[hit]
    after = before + delta
    changed = int(np.count_nonzero(after != before))
    rows: np.ndarray | None = None  # None: no neuron added or removed
    cols: np.ndarray | None = None
    c_row, c_col = (conn[1], conn[2]) if conn is not None else (0, 0)
    c_on = conn is not None  # the connection event is applied (M_s may take it away)
    if struct is not None and struct[0] == "add":
        rows, cols = np.divmod(hit, n + 1)
        weights, mask = spread(net.weights, new.p), spread(net.mask, new.p)
        rows += rows >= new.p
        cols += cols >= new.p
        c_row += c_row >= new.p
        c_col += c_col >= new.p
    elif struct is not None:
        rows, cols = np.divmod(hit, n + 1)
        weights, mask = squeeze(net.weights, r), squeeze(net.mask, r)
        kept = (rows != r) & (cols != r)
        rows, cols, after = rows[kept], cols[kept], after[kept]
        rows -= rows > r
        cols -= cols > r
        c_on = c_on and r not in (c_row, c_col)  # its connection went with the neuron
        c_row -= c_row > r
        c_col -= c_col > r
    else:
        weights = net.weights.copy() if hit.size or conn is not None else net.weights
        mask = net.mask.copy() if conn is not None else net.mask
    if rows is None:  # no neuron added or removed: the entries are where they were
        if hit.size:
            weights.reshape(-1)[hit] = after
    elif rows.size:
        weights[rows, cols] = after
    if c_on and conn is not None:  # c_on only with a connection event
        mask[c_row, c_col] = conn[0]
        weights[c_row, c_col] = conn[3]
    if struct is not None and struct[0] == "add":
        m = weights.shape[0]
        mask[new.p, :m] = new.incoming
        weights[new.p, :m] = new.in_weights
        mask[new.out, new.p] = True
        weights[new.out, new.p] = new.out_weights
        mask[new.p, m] = True
        weights[new.p, m] = new.bias
    if delay is not None:
        if delays is net.delays:
            delays = delays.copy()
        delays[delay[0]] = delay[1]
    counts = {
        "weights": changed,
        "connections_added": int(conn is not None and conn[0]),
        "connections_removed": int(conn is not None and not conn[0]),
        "neurons_added": int(struct is not None and struct[0] == "add"),
        "neurons_removed": int(struct is not None and struct[0] == "remove"),
        "delays_changed": int(delay is not None),
    }
    child = _network({"n_inputs": net.n_inputs, "types": types, "delays": delays,
                      "outputs": outputs, "birth": birth, "weights": weights, "mask": mask,
                      "tau_max": net.tau_max})
    return child, counts
