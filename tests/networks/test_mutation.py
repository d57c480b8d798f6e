"""Mutation C' = M_s(M_c(M_w(C))) (eq 4.10) and the delay mutation keep networks valid."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from evbots.networks import (
    INPUT,
    MutationRates,
    Network,
    initial_network,
    mutate,
    random_network,
)
from evbots.networks import reference as ref
from evbots.networks.initial import possible_connections
from evbots.networks.mutation import (
    add_neuron,
    mutate_connections,
    mutate_delay,
    mutate_weights,
    remove_neuron,
)


def assert_valid(net: Network) -> None:
    """Every invariant a mutated network must keep, checked independently of validate()."""
    N, L = net.n_neurons, net.n_inputs
    assert net.types.shape == net.delays.shape == net.birth.shape == (N,)
    assert net.weights.shape == net.mask.shape == (N, N + 1)
    assert np.all(np.isfinite(net.weights))
    assert np.all(net.weights[~net.mask] == 0.0)
    assert not net.mask[:L].any()  # no dangling connections into inputs
    assert np.all(net.types[:L] == INPUT) and np.all(net.types[L:] != INPUT)
    assert len(set(net.outputs.tolist())) == 2 and net.outputs.min() >= L
    assert net.outputs.max() < N
    assert np.all((net.delays >= 0) & (net.delays <= net.tau_max))
    ff, fb = possible_connections(N, L)
    assert not (net.mask[:, :N] & ~(ff | fb)).any()
    out = ref.step(net, np.linspace(0.1, 1.0, L), ref.new_history(net))
    assert np.all(np.isfinite(out))


def test_rates_are_the_dissertations_and_frozen():
    r = MutationRates()
    assert (r.weight_p, r.connection_p, r.neuron_p, r.delay_p) == (0.25, 0.7, 0.7, 0.1)
    assert r.new_type_p == (0.7, 0.1, 0.1, 0.1)
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.weight_p = 0.5  # type: ignore[misc]


@settings(deadline=None, max_examples=25)
@given(seed=st.integers(0, 2**32 - 1), n_internal=st.integers(0, 6), steps=st.integers(1, 60))
def test_long_random_mutation_chains_give_valid_networks(seed, n_internal, steps):
    rng = np.random.default_rng(seed)
    net = random_network(rng, 4, n_internal)
    rates = MutationRates(delay_p=0.5)
    for g in range(steps):
        net = mutate(net, rng, rates, generation=g + 1)
        assert_valid(net)
    assert net.birth.max() <= steps


@settings(deadline=None, max_examples=5)
@given(seed=st.integers(0, 2**32 - 1))
def test_table_5_2_networks_stay_valid_over_many_generations(seed):
    rng = np.random.default_rng(seed)
    net = initial_network(rng)
    for g in range(30):
        net = mutate(net, rng, generation=g + 1)
    assert_valid(net)
    assert net.n_inputs == 150 and 40 < net.n_neurons - 150 < 100


def test_mutation_never_changes_the_parent_and_is_determined_by_the_generator():
    net = initial_network(np.random.default_rng(0), n_inputs=10, n_internal=10)
    before = net.replace()
    a = mutate(net, np.random.default_rng(9), generation=1)
    b = mutate(net, np.random.default_rng(9), generation=1)
    assert a.equals(b) and net.equals(before)


def test_weight_mutation_perturbs_about_a_quarter_of_weights_by_at_most_one():
    net = initial_network(np.random.default_rng(0))
    child = mutate_weights(net, np.random.default_rng(1))
    diff = child.weights - net.weights
    changed = diff[net.mask] != 0
    assert np.array_equal(child.mask, net.mask)
    assert abs(changed.mean() - 0.25) < 0.02
    assert np.abs(diff).max() <= 1.0 and np.all(diff[~net.mask] == 0)


def test_connection_mutation_adds_or_removes_exactly_one_connection():
    net = initial_network(np.random.default_rng(0), n_inputs=8, n_internal=6)
    always = MutationRates(connection_p=1.0)
    seen = set()
    for s in range(40):
        child = mutate_connections(net, np.random.default_rng(s), always)
        delta = child.n_connections - net.n_connections
        assert delta in (-1, 1)
        assert (child.mask != net.mask).sum() == 1
        assert np.array_equal(child.mask[:, -1], net.mask[:, -1])  # biases untouched
        seen.add(delta)
    assert seen == {-1, 1}
    never = MutationRates(connection_p=0.0)
    assert mutate_connections(net, np.random.default_rng(0), never) is net


def test_added_neuron_keeps_the_old_network_and_records_its_birth():
    rng = np.random.default_rng(3)
    net = random_network(rng, 5, 7)
    for s in range(20):
        child = add_neuron(net, np.random.default_rng(s), generation=42)
        assert child.n_neurons == net.n_neurons + 1
        (p,) = np.flatnonzero(child.birth == 42)
        assert p >= net.n_inputs and child.delays[p] == 0 and child.mask[p, -1]
        keep = np.r_[np.arange(p), np.arange(p + 1, child.n_neurons)]
        cols = np.r_[keep, child.n_neurons]
        assert np.array_equal(child.weights[np.ix_(keep, cols)], net.weights)
        assert np.array_equal(child.types[keep], net.types)
        assert np.array_equal(keep[net.outputs], child.outputs)


def test_removed_neuron_is_never_an_input_or_output():
    net = random_network(np.random.default_rng(4), 5, 3)
    for s in range(20):
        child = remove_neuron(net, np.random.default_rng(s))
        assert child.n_neurons == net.n_neurons - 1
        assert np.array_equal(child.types[child.outputs], net.types[net.outputs])
    bare = random_network(np.random.default_rng(5), 5, 0)  # only the two outputs
    assert remove_neuron(bare, np.random.default_rng(0)) is bare


def test_delay_mutation_changes_exactly_one_non_input_delay():
    net = random_network(np.random.default_rng(6), 5, 5)
    always = MutationRates(delay_p=1.0)
    for s in range(30):
        child = mutate_delay(net, np.random.default_rng(s), always)
        (changed,) = np.flatnonzero(child.delays != net.delays)
        assert changed >= net.n_inputs and 0 <= child.delays[changed] <= 5


def test_new_neuron_types_follow_the_spec_probabilities():
    net = random_network(np.random.default_rng(7), 3, 2)
    rng = np.random.default_rng(8)
    types = []
    for _ in range(600):
        child = add_neuron(net, rng, generation=1)
        types.append(int(child.types[child.birth == 1][0]))
    freq = np.bincount(types, minlength=5)[1:] / len(types)
    np.testing.assert_allclose(freq, [0.7, 0.1, 0.1, 0.1], atol=0.05)
