"""The adapter between evolution and the real networks (docs/networks.md, Table 5.2, eq 4.10)."""

from __future__ import annotations

import numpy as np
import pytest

from evbots.evolution import config_from_dict, evolve, resume
from evbots.evolution.config import preset
from evbots.evolution.genomes import GenomeFormatError, NetworkOps
from evbots.evolution.run import genome_ops_for
from evbots.evolution.rundb import RunDB
from evbots.networks.files import load_population
from evbots.networks.mutation import MutationRates, mutate


@pytest.fixture(scope="module")
def ops() -> NetworkOps:
    return NetworkOps()


@pytest.fixture(scope="module")
def parent(ops):
    return ops.initial(np.random.default_rng(0))


def test_initial_genome_is_a_table_5_2_network(parent):
    assert parent.n_inputs == 150 and parent.n_internal == 60
    assert 6500 < parent.n_connections < 7700
    assert np.all(parent.birth == 0)


@pytest.mark.parametrize("seed", range(12))
def test_counted_mutation_gives_exactly_the_networks_own_mutate(ops, parent, seed):
    child, counts = ops.mutate(parent, np.random.default_rng(seed), 7)
    assert child.equals(mutate(parent, np.random.default_rng(seed), MutationRates(), 7))
    dn = child.n_neurons - parent.n_neurons
    assert counts["neurons_added"] - counts["neurons_removed"] == dn
    assert counts["weights"] > 0.1 * parent.n_weights
    added = child.birth == 7
    assert added.sum() == counts["neurons_added"]


def test_config_rates_reach_the_mutation(parent):
    cfg = config_from_dict({"mutation": {"weight_p": 0.0, "connection_p": 0.0,
                                         "neuron_p": 0.0, "delay_p": 0.0}},
                           base="population4-sees")
    child, counts = genome_ops_for(cfg).mutate(parent, np.random.default_rng(1), 1)
    assert child.equals(parent) and sum(counts.values()) == 0


def test_config_network_parameters_reach_the_initial_network():
    cfg = config_from_dict({"network": {"n_internal": 5, "feedback_p": 0.0}},
                           base="population4-sees")
    net = genome_ops_for(cfg).initial(np.random.default_rng(0))
    assert net.n_internal == 5 and net.n_feedback == 0


def test_blobs_are_population_files_that_round_trip(ops, parent, tmp_path):
    nets = [parent, ops.mutate(parent, np.random.default_rng(3), 1)[0]]
    blob = ops.dumps(nets)
    back = ops.loads(blob)
    assert all(a.equals(b) for a, b in zip(nets, back, strict=True))
    (tmp_path / "p.evnet").write_bytes(blob)
    assert all(a.equals(b) for a, b in zip(nets, load_population(tmp_path / "p.evnet"),
                                           strict=True))
    with pytest.raises(GenomeFormatError):
        ops.loads(blob[: len(blob) // 2])


def test_pack_round_trips_exactly_and_refuses_damage(ops, parent):
    child = ops.mutate(parent, np.random.default_rng(5), 3)[0]
    for net in (parent, child):
        data = ops.pack(net)
        assert ops.unpack(data).equals(net)
        assert len(data) < 9 * net.n_weights + 8 * 1024
    data = ops.pack(child)
    for bad in (data[:-8], data + b"x", b"\x00" * 24, data[:30]):
        with pytest.raises(GenomeFormatError):
            ops.unpack(bad)


def test_checkpoint_packer_reuses_unchanged_genomes(ops, parent):
    from evbots.evolution.checkpoint import GenomePacker

    calls = []

    class Counting(NetworkOps):
        def pack(self, genome):
            calls.append(genome)
            return super().pack(genome)

    packer = GenomePacker(Counting())
    child = ops.mutate(parent, np.random.default_rng(1), 1)[0]
    first = packer.pack_all([parent, child])
    second = packer.pack_all([parent, child, parent])
    assert len(calls) == 2
    assert second[4:] == first[4:] + second[4 + len(first) - 4:]


@pytest.mark.slow
def test_real_engine_and_networks_resume_exactly(tmp_path):
    from evbots.game.engine import play_games

    cfg = config_from_dict({"population_size": 4, "max_steps": 25, "generations": 3},
                           base="population4-sees")
    evolve(cfg, tmp_path / "full", play_games, quiet=True)
    evolve(cfg, tmp_path / "split", play_games, 2, quiet=True)
    resume(tmp_path / "split", play_games, 3, quiet=True)  # evolve wrote 2 as its length
    with RunDB(tmp_path / "full" / "run.sqlite") as a, \
            RunDB(tmp_path / "split" / "run.sqlite") as b:
        assert a.generations(False) == b.generations(False)
        assert a.individuals() == b.individuals()
        assert len(a.generations(False)) == 3
    snap = load_population(tmp_path / "full" / "populations" / "gen_0000.bin")
    assert len(snap) == 4 and snap[0].n_inputs == 150
    assert preset("population4-sees").population_size == 40
