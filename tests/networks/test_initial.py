"""Builders: Table 5.2 initial networks, the Fig 3.3 perceptron, 3.2.1 time-delay nets."""

from __future__ import annotations

import numpy as np
import pytest

from evbots.networks import (
    INPUT,
    LINEAR,
    SIGMOID,
    initial_network,
    perceptron,
    time_delay_network,
)
from evbots.networks import reference as ref
from evbots.networks.initial import possible_connections


def test_table_5_2_network_has_the_tables_sizes_types_and_connectivity():
    net = initial_network(np.random.default_rng(3))
    assert (net.n_inputs, net.n_internal, net.n_neurons) == (150, 60, 212)
    assert net.outputs.tolist() == [210, 211]
    assert np.all(net.types[:150] == INPUT)
    assert np.all(net.types[150:210] == SIGMOID) and np.all(net.types[210:] == LINEAR)
    assert np.all(net.delays == 0) and np.all(net.birth == 0)
    assert net.n_biases == 62
    ff, fb = possible_connections(212, 150)
    # binomial counts: 11191 * 0.6 = 6714.6 (sd 52), 1953 * 0.2 = 390.6 (sd 18)
    assert abs(net.n_feedforward - 6714.6) < 5 * 52
    assert abs(net.n_feedback - 390.6) < 5 * 18
    assert 6800 < net.n_weights < 7500  # "about 7,000 weights"
    conn = net.mask[:, :-1]
    assert not (conn & ~(ff | fb)).any()
    w = net.weights[net.mask]
    assert w.min() >= -1.0 and w.max() <= 1.0 and abs(w.mean()) < 0.05


def test_initial_networks_are_determined_by_the_generator_seed():
    a = initial_network(np.random.default_rng(5))
    b = initial_network(np.random.default_rng(5))
    c = initial_network(np.random.default_rng(6))
    assert a.equals(b) and not a.equals(c)


def test_perceptron_matches_eq_3_2_to_3_4():
    rng = np.random.default_rng(1)
    net = perceptron(rng, n_inputs=4, n_hidden=3, weight_range=0.1)
    assert net.n_neurons == 9 and net.n_connections == 4 * 3 + 3 * 2 and net.n_biases == 0
    assert net.n_feedback == 0
    hid, out = np.arange(4, 7), net.outputs
    assert np.all(net.types[hid] == SIGMOID) and np.all(net.types[out] == LINEAR)
    wh = net.weights[np.ix_(hid, np.arange(4))]
    wo = net.weights[np.ix_(out, hid)]
    assert np.abs(wh).max() <= 0.1
    x = rng.random(4)
    y = wo @ (1.0 / (1.0 + np.exp(-(wh @ x))))
    got = ref.step(net, x, ref.new_history(net))
    np.testing.assert_allclose(got, y, rtol=1e-13)


@pytest.mark.parametrize("hidden, T, S", [([3], 2, 0), ([3, 2], 3, 1), ([2, 2, 2], 1, 2)])
def test_time_delay_network_connections_see_their_sources_at_the_right_lag(hidden, T, S):
    rng = np.random.default_rng(2)
    tdn = time_delay_network(rng, n_inputs=3, hidden=hidden, n_delays=T, recurrence=S)
    net = tdn.network
    N = net.n_neurons
    lines = np.flatnonzero(tdn.layer == -1)
    assert np.all(net.types[lines] == LINEAR) and not tdn.evolvable[lines].any()
    # every evolvable connection of level (t, s) reads its layer source at lag t + (s > 0)
    steps = 12
    hist = ref.new_history(net)
    rows = []
    for _ in range(steps):
        ref.step(net, rng.random(3), hist)
        rows.append(hist[0].copy())
    acts = np.array(rows)  # acts[s, k]: activation of neuron k at step s
    layer_src = {}  # delay-line unit -> its source
    for d in lines:
        (src,) = net.sources(d)
        layer_src[d] = src
    checked = 0
    for n, j in zip(*np.nonzero(tdn.evolvable[:, :N]), strict=True):
        t, s = tdn.level_t[n, j], tdn.level_s[n, j]
        lag = t + (1 if s > 0 else 0)
        src = layer_src.get(j, j)
        # value the connection delivers at step k: j's value as seen by n under eq 4.8
        seen_row = (1 if j >= n else 0) + net.delays[n]
        for k in range(8, steps):
            delivered = acts[k - seen_row, j]
            assert delivered == acts[k - lag, src]
        assert tdn.layer[src] >= 0
        checked += 1
    sizes = [3, *hidden, 2]
    n_ff = sum(sizes[m - 1] * sizes[m] for m in range(1, len(sizes))) * (T + 1)
    n_rec = sum(
        sizes[m + s - 1] * sizes[m] * (T + 1)
        for m in range(1, len(sizes))
        for s in range(1, S + 1)
        if m + s - 1 < len(sizes)
    )
    assert checked == n_ff + n_rec
    assert (tdn.level_s[tdn.evolvable] > 0).sum() == n_rec


def test_time_delay_network_weights_follow_eq_3_11_scaling():
    rng = np.random.default_rng(4)
    tdn = time_delay_network(
        rng, 2, [4], n_delays=2, recurrence=1, weight_scale=lambda m, t, s: 0.5**t * 0.25**s
    )
    w = np.abs(tdn.network.weights)
    for t in range(3):
        for s in range(2):
            sel = tdn.evolvable & (tdn.level_t == t) & (tdn.level_s == s)
            assert sel.any() and w[sel].max() <= 0.5**t * 0.25**s
