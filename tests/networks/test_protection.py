"""The discard rule of activity-based protection (7.3.4, :mod:`evbots.networks.protection`):
the protected child is the unprotected child (same draws) without the mutations that touch
an inactive neuron of the parent; the parent's inactive part is left exactly as it was."""

from __future__ import annotations

import numpy as np
import pytest

from evbots.evolution.genomes import NetworkOps
from evbots.networks import MutationRates, Network, initial_network, mutate
from evbots.networks.protection import mutate_protected

#: Birth tag of a neuron added by mutation (the parent's neurons are tagged 0..N-1).
NEW = 10_000
RATES = MutationRates(weight_p=0.2, connection_p=0.9, neuron_p=0.9, delay_p=0.9)


def tagged(seed: int) -> Network:
    net = initial_network(np.random.default_rng(seed), n_inputs=10, n_internal=6, tau_max=3)
    return Network(n_inputs=net.n_inputs, types=net.types, delays=net.delays,
                   outputs=net.outputs, birth=np.arange(net.n_neurons), weights=net.weights,
                   mask=net.mask, tau_max=net.tau_max)


def index(net: Network) -> dict[int, int]:
    return {int(t): i for i, t in enumerate(net.birth)}


def both(seed: int, inactive: np.ndarray, parent: Network):
    rng_u, rng_p = np.random.default_rng(seed), np.random.default_rng(seed)
    unprotected = mutate(parent, rng_u, RATES, NEW)
    protected, counts = mutate_protected(parent, rng_p, inactive, RATES, NEW)
    assert rng_u.random() == rng_p.random()  # the same draws, whatever was discarded
    return unprotected, protected, counts


def entry(net: Network, at: dict[int, int], a: int, b: int | None):
    """(mask, weight) of the connection b -> a (b None: a's bias)."""
    col = net.n_neurons if b is None else at[b]
    return bool(net.mask[at[a], col]), float(net.weights[at[a], col])


@pytest.mark.parametrize("seed", range(60))
def test_the_protected_child_is_the_unprotected_child_on_the_active_part_and_the_parent_on_the_rest(
        seed):
    parent = tagged(seed % 7)
    inactive = np.random.default_rng(seed + 99).random(parent.n_neurons) < 0.4
    inactive[:3] = True
    u, c, counts = both(seed, inactive, parent)
    at_p, at_u, at_c = index(parent), index(u), index(c)
    off = {t for t in at_p if inactive[t]}
    assert off <= set(at_c)  # an inactive neuron is never removed
    assert set(at_c) - off == set(at_u) - off  # active neurons: as in the unprotected child
    tags = list(at_c)
    for a in tags:
        for b in [*tags, None]:
            touches = a in off or (b in off)
            if touches and a != NEW and b != NEW:
                assert entry(c, at_c, a, b) == entry(parent, at_p, a, b), (a, b)
            elif not touches:
                assert entry(c, at_c, a, b) == entry(u, at_u, a, b), (a, b)
        if a in off:
            assert c.delays[at_c[a]] == parent.delays[at_p[a]]
        else:
            assert c.delays[at_c[a]] == u.delays[at_u[a]]
    if NEW in at_c:  # an addition is kept whole, connections to inactive neurons included
        for b in tags:
            assert entry(c, at_c, NEW, b) == entry(u, at_u, NEW, b)
            if b != NEW:
                assert entry(c, at_c, b, NEW) == entry(u, at_u, b, NEW)
    assert counts["neurons_added"] == int(NEW in at_c)


def test_with_nothing_inactive_protection_changes_nothing():
    ops = NetworkOps(rates=RATES)
    for seed in range(20):
        parent = tagged(seed)
        none = np.zeros(parent.n_neurons, dtype=bool)
        a, counts_a = ops.mutate(parent, np.random.default_rng(seed), NEW)
        b, counts_b = ops.mutate(parent, np.random.default_rng(seed), NEW, inactive=none)
        assert a.equals(b)
        assert counts_a == {k: v for k, v in counts_b.items() if not k.startswith("discarded")}
        assert sum(v for k, v in counts_b.items() if k.startswith("discarded")) == 0


def test_discarded_and_kept_counts_add_up_to_what_was_drawn():
    ops = NetworkOps(rates=RATES)
    kinds = {"weights": ["weights"], "connections": ["connections_added",
                                                     "connections_removed"],
             "neurons": ["neurons_added", "neurons_removed"], "delays": ["delays_changed"]}
    totals = dict.fromkeys(kinds, 0)
    for seed in range(40):
        parent = tagged(seed % 5)
        none = np.zeros(parent.n_neurons, dtype=bool)
        inactive = np.random.default_rng(seed).random(parent.n_neurons) < 0.5
        _, drawn = ops.mutate(parent, np.random.default_rng(seed), NEW, inactive=none)
        _, kept = ops.mutate(parent, np.random.default_rng(seed), NEW, inactive=inactive)
        for kind, keys in kinds.items():
            assert sum(drawn[k] for k in keys) == sum(kept[k] for k in keys) + \
                kept[f"discarded_{kind}"], (seed, kind)
            totals[kind] += kept[f"discarded_{kind}"]
    assert all(v > 0 for v in totals.values())  # every kind of discard happened


def test_all_inactive_keeps_only_a_neuron_addition():
    for seed in range(30):
        parent = tagged(seed % 5)
        _, c, counts = both(seed, np.ones(parent.n_neurons, dtype=bool), parent)
        if counts["neurons_added"]:
            keep = c.birth != NEW
            assert np.array_equal(c.types[keep], parent.types)
        else:
            assert c.equals(parent)
        assert counts["weights"] == counts["connections_added"] == 0
        assert counts["connections_removed"] == counts["neurons_removed"] == 0


def test_a_wrong_sized_inactive_array_is_refused():
    parent = tagged(0)
    with pytest.raises(ValueError, match="one entry per neuron"):
        mutate_protected(parent, np.random.default_rng(0), np.zeros(3, dtype=bool))
