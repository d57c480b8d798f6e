"""Activity-based protection from mutation (dissertation 7.3.4; not the dissertation's
algorithm, which it proposes as future research; docs/evolution.md).

"Neurons actively participating in the expression of a behavior will produce varying levels
of output over the course of a testing session. A metric can be formulated that will
distinguish active neurons from inactive ones. During training, this metric could be
applied to determine which mutations are accepted, and which are discarded in the best
performing networks" (7.3.4). Here the metric is the range max - min of a neuron's output
over the parent's robot-steps of its generation's games (recorded by the engine,
:mod:`evbots.networks.activity`); the caller (:mod:`evbots.evolution.generation`) says which
neurons were inactive and which parents are protected.

:func:`mutate_protected` draws the whole chain C' = M_s(M_c(M_w(C))) and the delay
mutation exactly as :func:`evbots.networks.mutation.mutate` does (the same random numbers
in the same order, whatever is discarded), then applies to the parent only the events that
touch no inactive neuron of the parent:

* a weight perturbation of a connection from or to an inactive neuron, or of an inactive
  neuron's bias, is discarded;
* adding or removing a connection with an inactive end is discarded;
* removing an inactive neuron is discarded (neuron additions are always kept, with all
  their connections);
* changing an inactive neuron's delay is discarded.

So the protected child is the unprotected one without the discarded events.
"""

from __future__ import annotations

import numpy as np

from evbots.networks import mutation as mu
from evbots.networks.genome import Network

__all__ = ["DISCARDED_KEYS", "mutate_protected"]

#: Keys of the discarded-mutation counts of :func:`mutate_protected`.
DISCARDED_KEYS = ("discarded_weights", "discarded_connections", "discarded_neurons",
                  "discarded_delays")


def mutate_protected(net: Network, rng: np.random.Generator, inactive: np.ndarray,
                     rates: mu.MutationRates = mu.MutationRates(), generation: int = 0
                     ) -> tuple[Network, dict[str, int]]:
    """The child of ``net`` with every mutation touching an ``inactive`` neuron discarded.

    Args:
        inactive: (N,) bool, the parent's neurons (inputs included) that were inactive.

    Returns:
        the child, and the counts of the mutations kept (the keys of
        :meth:`evbots.evolution.genomes.NetworkOps.mutate`) and discarded
        (:data:`DISCARDED_KEYS`).
    """
    inactive = np.asarray(inactive, dtype=np.bool_)
    n, L = net.n_neurons, net.n_inputs
    if inactive.shape != (n,):
        raise ValueError(f"inactive must have one entry per neuron ({n}), got "
                         f"{inactive.shape}")
    # M_w: drawn on the parent; kept where neither end (nor the biased neuron) is inactive
    hit, delta = mu.draw_weights(net, rng, rates)
    row, col = np.divmod(hit, n + 1)
    touches = inactive[row] | ((col < n) & inactive[np.minimum(col, n - 1)])
    a = mu.apply_weights(net, hit[~touches], delta[~touches])
    # M_c: its draws depend only on the mask, which M_w leaves alone
    conn = mu.draw_connection(a, rng, rates)
    conn_off = conn is not None and bool(inactive[conn[1]] or inactive[conn[2]])
    b = mu.apply_connection(a, None if conn_off else conn)
    # M_s: its draws depend only on the neurons, which M_w and M_c leave alone
    struct = mu.draw_structure(b, rng, rates)
    delays = net.delays  # the delays the unprotected chain draws the delay mutation from
    struct_off = False
    if struct is not None and struct[0] == "add":
        p = struct[1].p
        delays = np.insert(delays, p, 0)
    elif struct is not None:
        r = int(struct[1])
        struct_off = bool(inactive[r])
        delays = np.delete(delays, r)
    c = mu.apply_structure(b, None if struct_off else struct, generation)
    # delay: drawn on the unprotected chain's network, then mapped to the parent's neuron
    event = mu.draw_delay(L, delays, net.tau_max, rng, rates)
    delay_off = False
    if event is not None:
        k, value = event
        parent_k, child_k = _parent_neuron(k, struct, struct_off)
        delay_off = parent_k is not None and bool(inactive[parent_k])
        event = None if delay_off else (child_k, value)
    child = mu.apply_delay(c, event)
    # what was applied: True an added connection, False a removed one, None neither
    conn_added = None if conn is None or conn_off else bool(conn[0])
    struct_kind = None if struct is None or struct_off else struct[0]
    return child, {"weights": int(np.count_nonzero(a.weights != net.weights)),
                   "connections_added": int(conn_added is True),
                   "connections_removed": int(conn_added is False),
                   "neurons_added": int(struct_kind == "add"),
                   "neurons_removed": int(struct_kind == "remove"),
                   "delays_changed": int(event is not None),
                   "discarded_weights": int(touches.sum()),
                   "discarded_connections": int(conn_off),
                   "discarded_neurons": int(struct_off),
                   "discarded_delays": int(delay_off)}


def _parent_neuron(k: int, struct: mu.StructureEvent | None, struct_off: bool
                   ) -> tuple[int | None, int]:
    """Neuron ``k`` of the unprotected chain's network as (the parent's index, None for the
    new neuron; its index in the protected child)."""
    if struct is None:
        return k, k
    if struct[0] == "add":
        p = struct[1].p
        return (None if k == p else k - int(k > p)), k
    r = int(struct[1])
    parent = k + int(k >= r)
    return parent, (parent if struct_off else k)
