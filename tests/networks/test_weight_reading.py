"""M_w's two readings (eq 4.10, 4.5.3): per weight (the dissertation's) and per network."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.stats import binom

from evbots.networks import MutationRates, initial_network
from evbots.networks.mutation import mutate_weights


def net():
    return initial_network(np.random.default_rng(3), n_inputs=12, n_internal=6)


def test_per_network_perturbs_one_weight_with_probability_weight_p_by_at_most_the_range():
    parent = net()
    rates = MutationRates(weight_p=0.3, weight_range=0.5, weight_reading="per_network")
    rng = np.random.default_rng(0)
    changed, hit = [], np.zeros(parent.weights.shape, dtype=np.int64)
    for _ in range(2000):
        child = mutate_weights(parent, rng, rates)
        diff = child.weights != parent.weights
        changed.append(int(diff.sum()))
        hit += diff
        assert np.array_equal(child.mask, parent.mask)
        assert np.abs(child.weights - parent.weights).max() <= 0.5
    changed = np.array(changed)
    assert set(changed.tolist()) == {0, 1}
    lo, hi = binom.interval(1 - 1e-5, 2000, 0.3)
    assert lo <= changed.sum() <= hi
    assert not hit[~parent.mask].any()  # only existing weights and biases
    assert hit[:, -1].sum() > 0  # biases too


def test_per_network_chooses_the_weight_uniformly_among_all_weights_and_biases():
    from scipy.stats import chisquare

    parent = net()
    rates = MutationRates(weight_p=1.0, weight_reading="per_network")
    rng = np.random.default_rng(1)
    where = np.flatnonzero(parent.mask)
    counts = np.zeros(where.size, dtype=np.int64)
    for _ in range(20 * where.size):
        child = mutate_weights(parent, rng, rates)
        (k,) = np.flatnonzero(child.weights.reshape(-1) != parent.weights.reshape(-1))
        counts[np.searchsorted(where, k)] += 1
    assert chisquare(counts).pvalue > 1e-5


def test_per_weight_is_the_default_and_perturbs_a_share_weight_p_of_the_weights():
    parent = net()
    assert MutationRates().weight_reading == "per_weight"
    child = mutate_weights(parent, np.random.default_rng(2), MutationRates(weight_p=0.25))
    share = (child.weights != parent.weights).sum() / parent.mask.sum()
    assert 0.15 < share < 0.35


def test_an_unknown_weight_reading_is_refused():
    with pytest.raises(ValueError, match="weight_reading"):
        MutationRates(weight_reading="per_neuron")
