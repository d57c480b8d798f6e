"""The run breeds with the configured reading of M_w (``mutation.weight_reading``): every
child of a per-network run differs from its parent in at most one weight, a share
weight_p of them in exactly one, and the run's mutation counts say so."""

from __future__ import annotations

import numpy as np
from scipy.stats import binom
from test_mutation_wiring import children, run_config
from wiring_fakes import Recorder, step_run

from evbots.evolution.run import genome_ops_for


def bred(reading: str, generations: int = 12):
    cfg = run_config(network={"n_internal": 8}, mutation={
        "weight_reading": reading, "weight_p": 0.4, "connection_p": 0.0, "neuron_p": 0.0,
        "delay_p": 0.0})
    records = step_run(cfg, generations, Recorder(), ops=genome_ops_for(cfg))
    return records, children(records)


def test_a_per_network_run_changes_at_most_one_weight_of_each_child_and_counts_it():
    records, kids = bred("per_network")
    changed = np.array([int((c.weights != p.weights).sum()) for _, p, c in kids])
    assert set(changed.tolist()) == {0, 1}
    lo, hi = binom.interval(1 - 1e-5, changed.size, 0.4)
    assert lo <= changed.sum() <= hi
    assert sum(r.mutations["weights"] for r in records[:-1]) == changed.sum()
    assert all(np.array_equal(c.mask, p.mask) for _, p, c in kids)


def test_a_per_weight_run_changes_a_share_weight_p_of_every_childs_weights():
    records, kids = bred("per_weight", generations=3)
    share = np.array([(c.weights != p.weights).sum() / p.mask.sum() for _, p, c in kids])
    assert share.min() > 0.3 and share.max() < 0.5
    assert sum(r.mutations["weights"] for r in records[:-1]) == sum(
        int((c.weights != p.weights).sum()) for _, p, c in kids)


def test_the_weight_reading_round_trips_through_config_json_and_resumes(tmp_path):
    from evo_fakes import small_config
    from wiring_fakes import scripted_play

    from evbots.evolution.run import evolve, resume
    from evbots.evolution.run_dir import load_run_config
    from evbots.evolution.rundb import RunDB

    cfg = small_config(network={"n_internal": 4},
                       mutation={"weight_reading": "per_network"})
    ops = genome_ops_for(cfg)
    assert ops.rates.weight_reading == "per_network"
    evolve(cfg, tmp_path / "whole", scripted_play, 4, quiet=True)
    evolve(cfg, tmp_path / "split", scripted_play, 2, quiet=True)
    assert load_run_config(tmp_path / "split").mutation.weight_reading == "per_network"
    resume(tmp_path / "split", scripted_play, 4, quiet=True)
    rows = []
    for d in ("whole", "split"):
        with RunDB(tmp_path / d / "run.sqlite") as db:
            rows.append((db.generations(include_timing=False), db.individuals()))
    assert rows[0] == rows[1]
