"""How the evolution run wires the network rules of Table 5.2 and eq 4.10 (issue 16, part 4).

The run's own genome operations (:func:`evbots.evolution.run.genome_ops_for` of the
preset's config) drive the ask/tell loop for many generations with a scripted engine;
every child is then compared with its parent, as the run bred it:

* M_s (4.5.3, Table 5.2): a child differs from its parent by one internal neuron with
  probability 0.7, added or removed with equal chance;
* a new neuron (4.5.3) is connected from and to the other neurons with the initial
  feedforward / feedback probabilities 0.6 / 0.2, its weights and bias U(-1, 1);
* the initial population (Table 5.2) has U(-1, 1) weights.

Rates are checked against exact binomial bounds at the 1e-5 level (scipy), and each test
also checks that its bounds are narrow enough to reject a rate 0.075 away, so a test that
passes is decisive. The seeds are fixed, so the outcome is too.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.stats import binom, kstest
from wiring_fakes import Recorder, step_run

from evbots.evolution.config import config_from_dict
from evbots.evolution.ga import GASizes
from evbots.evolution.run import genome_ops_for

#: Two-sided level of the binomial bounds.
LEVEL = 1e-5
#: Internal neurons of the initial networks (fewer than Table 5.2's 60, for speed; the
#: inputs and outputs are the table's, and no lineage comes near zero neurons).
N_INTERNAL = 30


def within(k, n, p, power=0.075):
    """``k`` successes in ``n`` lie in the central 1 - LEVEL binomial interval of ``p``,
    and that interval excludes ``p - power`` and ``p + power``."""
    lo, hi = binom.interval(1 - LEVEL, n, p)
    assert lo / n > p - power and hi / n < p + power, f"too few draws ({n}) to decide"
    return lo <= k <= hi


def run_config(**changes):
    data = {"preset": "population4", "population_size": 40, "seed": 12,
            "network": {"n_internal": N_INTERNAL}}
    data.update(changes)
    return config_from_dict(data, "wiring test")


def children(records):
    """(generation g, parent genome, child genome) of every offspring the run bred from
    generation g's population (the offspring block of generation g + 1)."""
    sizes = GASizes.for_population(len(records[0].population))
    out = []
    for before, after in zip(records, records[1:], strict=False):
        by_id = dict(zip(before.population.ids.tolist(), before.population.genomes,
                         strict=True))
        block = range(sizes.survivors, sizes.survivors + sizes.parents)
        for i in block:
            assert after.population.born[i] == before.generation + 1
            out.append((before.generation, by_id[int(after.population.parent[i])],
                        after.population.genomes[i]))
    return out


@pytest.fixture(scope="module")
def bred():
    """70 generations of the population-4 preset's run: 1,380 children."""
    cfg = run_config()
    records = step_run(cfg, 70, Recorder(), ops=genome_ops_for(cfg))
    return records, children(records)


def test_a_child_differs_by_one_neuron_with_probability_0_7_added_or_removed_equally(bred):
    records, kids = bred
    delta = np.array([c.n_neurons - p.n_neurons for _, p, c in kids])
    assert set(delta.tolist()) <= {-1, 0, 1}
    # removal was always possible (every parent had internal neurons)
    assert min(p.n_neurons - p.n_inputs - 2 for _, p, _ in kids) > 0
    changed, added = int(np.count_nonzero(delta)), int(np.count_nonzero(delta == 1))
    assert within(changed, delta.size, 0.7)
    assert within(added, changed, 0.5)
    # the run's records count the same mutations
    assert sum(r.mutations["neurons_added"] for r in records[:-1]) == added
    assert sum(r.mutations["neurons_removed"] for r in records[:-1]) == changed - added


def test_the_run_takes_the_neuron_mutation_rate_from_its_config():
    cfg = run_config(mutation={"neuron_p": 0.3})
    kids = children(step_run(cfg, 25, Recorder(), ops=genome_ops_for(cfg)))
    delta = np.array([c.n_neurons - p.n_neurons for _, p, c in kids])
    assert within(int(np.count_nonzero(delta)), delta.size, 0.3, power=0.1)


def new_neurons(kids):
    """(child, index of its new neuron) for every child that gained one."""
    out = []
    for g, parent, child in kids:
        if child.n_neurons == parent.n_neurons + 1:
            (p,) = np.flatnonzero(child.birth == g + 1)
            out.append((child, int(p)))
    return out


def test_a_new_neuron_is_connected_with_the_initial_feedforward_and_feedback_probabilities(
        bred):
    _, kids = bred
    born = new_neurons(kids)
    assert len(born) > 300
    # [connections, possible] of: incoming feedforward (from j < p), incoming feedback
    # (from j >= p, itself included), outgoing feedforward (to k > p), outgoing feedback
    # (to non-input k < p)
    counts = {name: [0, 0] for name in ("in_ff", "in_fb", "out_ff", "out_fb")}
    for net, p in born:
        n, inputs = net.n_neurons, net.n_inputs
        conn = net.mask[:, :n]
        for name, links in (("in_ff", conn[p, :p]), ("in_fb", conn[p, p:]),
                            ("out_ff", conn[p + 1:, p]), ("out_fb", conn[inputs:p, p])):
            counts[name][0] += int(links.sum())
            counts[name][1] += links.size
        assert net.mask[p, n]  # and a bias
    for name, p in (("in_ff", 0.6), ("in_fb", 0.2), ("out_ff", 0.6), ("out_fb", 0.2)):
        k, n = counts[name]
        assert within(k, n, p), (name, k / n)


def test_a_new_neurons_weights_and_bias_are_uniform_on_minus_one_to_one(bred):
    _, kids = bred
    weights = []
    for net, p in new_neurons(kids):
        weights += [net.weights[p][net.mask[p]], net.weights[:, p][net.mask[:, p]]]
    w = np.concatenate(weights)
    assert w.size > 20_000
    assert np.abs(w).max() <= 1.0 and w.min() < -0.999 and w.max() > 0.999
    assert kstest(w, "uniform", args=(-1.0, 2.0)).pvalue > LEVEL


def test_the_runs_initial_population_has_table_5_2_weights_uniform_on_minus_one_to_one(bred):
    records, _ = bred
    first = records[0].population
    assert records[0].generation == 0 and len(first) == 40
    w = np.concatenate([net.weights[net.mask] for net in first.genomes])
    assert w.size > 120_000
    assert np.abs(w).max() <= 1.0 and w.min() < -0.9999 and w.max() > 0.9999
    assert kstest(w, "uniform", args=(-1.0, 2.0)).pvalue > LEVEL
    assert all(net.n_biases == N_INTERNAL + 2 for net in first.genomes)


def test_the_run_takes_the_initial_weight_range_from_its_config():
    cfg = run_config(network={"n_internal": 4, "weight_range": 0.25})
    record = step_run(cfg, 1, Recorder(), ops=genome_ops_for(cfg))[0]
    w = np.concatenate([net.weights[net.mask] for net in record.population.genomes])
    assert np.abs(w).max() <= 0.25 and np.abs(w).max() > 0.249
    assert kstest(w, "uniform", args=(-0.25, 0.5)).pvalue > LEVEL
