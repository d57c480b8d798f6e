"""Mutation in one copy (:func:`evbots.networks.mutation.mutate_counted`) and packing from
per-network parts (:func:`evbots.networks.packed.pack_population`) give exactly what the
stage-by-stage code gave (docs/speed.md, "Between generations").

The four stages one after another (``mutate_weights`` ... ``mutate_delay``) define a
child; the pinned digests were taken with the code before this change (children, counts,
generator states, packed arrays and population files of long mutation chains)."""

from __future__ import annotations

import hashlib
import json

import numpy as np
import pytest

from evbots.evolution.genomes import NetworkOps
from evbots.networks import initial_network, random_network
from evbots.networks import packed as pk
from evbots.networks.mutation import (
    COUNT_KEYS,
    MutationRates,
    mutate,
    mutate_connections,
    mutate_counted,
    mutate_delay,
    mutate_structure,
    mutate_weights,
)

RATES = {
    "table_5_2": MutationRates(),
    "busy": MutationRates(connection_p=0.9, neuron_p=0.9, delay_p=0.5),
    "always": MutationRates(weight_p=0.9, connection_p=1.0, neuron_p=1.0, delay_p=1.0),
    "per_network": MutationRates(weight_reading="per_network", connection_p=1.0,
                                 neuron_p=1.0),
    "never": MutationRates(weight_p=0.0, connection_p=0.0, neuron_p=0.0, delay_p=0.0),
}


def staged(net, rng, rates, generation):
    """The child of the four stages one by one and the counts read off the networks
    between them (what the evolution adapter did before)."""
    a = mutate_weights(net, rng, rates)
    b = mutate_connections(a, rng, rates)
    c = mutate_structure(b, rng, rates, generation)
    d = mutate_delay(c, rng, rates)
    dc = b.n_connections - a.n_connections
    dn = c.n_neurons - b.n_neurons
    return d, {"weights": int(np.count_nonzero(a.weights != net.weights)),
               "connections_added": int(dc > 0), "connections_removed": int(dc < 0),
               "neurons_added": int(dn > 0), "neurons_removed": int(dn < 0),
               "delays_changed": int(d is not c
                                     and not np.array_equal(d.delays, c.delays))}


@pytest.mark.parametrize("name", sorted(RATES))
def test_one_copy_mutation_is_the_four_stages_one_after_another(name):
    rates = RATES[name]
    seen = {key: 0 for key in COUNT_KEYS}
    for start, (n_in, n_internal, tau_max) in enumerate([(6, 0, 5), (6, 3, 5), (9, 8, 0)]):
        net = random_network(np.random.default_rng(start), n_in, n_internal,
                             tau_max=tau_max)
        for g in range(40):
            r1, r2 = np.random.default_rng([start, g]), np.random.default_rng([start, g])
            child, counts = mutate_counted(net, r1, rates, g + 1)
            want, want_counts = staged(net, r2, rates, g + 1)
            assert child.equals(want) and child is not net
            assert counts == want_counts
            assert r1.bytes(16) == r2.bytes(16)  # the same draws, no more, no fewer
            assert not any(a.flags.writeable for a in (child.weights, child.mask,
                                                       child.delays, child.types))
            for key in COUNT_KEYS:
                seen[key] += counts[key]
            net = child
    if name == "never":
        assert sum(seen.values()) == 0
    elif name != "table_5_2":
        assert all(seen[k] > 0 for k in COUNT_KEYS)


def test_a_table_5_2_child_is_the_staged_one_and_leaves_its_parent_alone():
    parent = initial_network(np.random.default_rng(3))
    before = parent.replace()
    for seed in range(6):
        child, counts = NetworkOps().mutate(parent, np.random.default_rng(seed), 4)
        want, want_counts = staged(parent, np.random.default_rng(seed), MutationRates(), 4)
        assert child.equals(want) and counts == want_counts
        assert mutate(parent, np.random.default_rng(seed), MutationRates(), 4).equals(child)
    assert parent.equals(before)


PACKED_FIELDS = ("neuron_ptr", "types", "delays", "bias", "conn_ptr", "conn_split",
                 "conn_src", "conn_w", "out_idx", "n_neurons")


def chain_digest(steps: int) -> str:
    """Long counted-mutation chains of five kinds, hashed with the packed populations and
    the population files made along the way."""
    h = hashlib.sha256()
    cases = [(150, 60, RATES["table_5_2"], 5), (12, 3, RATES["busy"], 5),
             (12, 0, MutationRates(neuron_p=1.0, delay_p=1.0, weight_p=0.9), 5),
             (12, 10, RATES["per_network"], 5), (12, 5, MutationRates(weight_range=3.0), 0)]
    for ci, (n_in, n_internal, rates, tau_max) in enumerate(cases):
        ops = NetworkOps(n_inputs=n_in, n_internal=n_internal, rates=rates, tau_max=tau_max)
        nets = [ops.initial(np.random.default_rng([ci, i])) for i in range(4)]
        for s in range(steps):
            rng = np.random.default_rng([ci, s, 7])
            k = s % len(nets)
            child, counts = ops.mutate(nets[k], rng, s + 1)
            h.update(ops.pack(child))
            h.update(json.dumps(counts, sort_keys=True).encode())
            h.update(rng.bytes(8))
            nets[k] = child
            if s % 7 == 0:
                p = pk.pack_population(nets + [nets[0]])
                for name in PACKED_FIELDS:
                    a = getattr(p, name)
                    if name == "out_idx":  # its third column (nearness inputs) came later
                        assert not a[:, 2].any()
                        a = np.ascontiguousarray(a[:, :2])
                    h.update(name.encode() + str(a.dtype).encode() + a.tobytes())
                h.update(repr((p.n_networks, p.n_inputs, p.rows, p.max_neurons)).encode())
            if s % 13 == 0:
                h.update(ops.dumps(nets[:2]))
    return h.hexdigest()


def test_mutation_chains_and_their_packing_are_those_of_the_code_before():
    assert chain_digest(30) == PINNED_30


def test_packing_from_cached_parts_is_the_packing_from_scratch():
    nets = [random_network(np.random.default_rng(s), 7, s % 5, tau_max=s % 6)
            for s in range(9)]
    fresh = pk.pack_population(nets)
    again = pk.pack_population(nets[::-1] + nets)  # every part now from the cache
    for name in PACKED_FIELDS:
        a, b = getattr(fresh, name), getattr(again, name)
        assert a.dtype == b.dtype
    assert np.array_equal(again.conn_w[-fresh.conn_w.size:], fresh.conn_w)
    assert np.array_equal(again.conn_src[-fresh.conn_src.size:], fresh.conn_src)
    assert np.array_equal(again.types[-fresh.types.size:], fresh.types)


def test_a_network_over_1023_neurons_widens_every_source_offset_to_32_bits():
    small = random_network(np.random.default_rng(1), 5, 3)
    big = random_network(np.random.default_rng(2), 5, 1030, feedforward_p=0.01,
                         feedback_p=0.01)
    assert pk.pack_population([small]).conn_src.dtype == np.uint16
    both = pk.pack_population([small, big])
    assert both.conn_src.dtype == np.uint32
    alone = pk.pack_population([small]).conn_src
    assert np.array_equal(both.conn_src[:alone.size], alone)
    j = both.conn_src[alone.size:].max() // 64
    assert 1023 < j < big.n_neurons


PINNED_30 = "ed7ebb1fd1e012edad8691ccb0ddb38b86e32890841d4e97afb55732454efeec"
