"""The readings under experiment change nothing when off: a run of the `bounded` reading
(`population4-bounded`, the default design until round 3) with every later option at its
off value writes exactly what the code wrote before the options existed (digests pinned
from that code, the same RNG draws in the same order).

Pinned: the generation rows of the columns that existed then (timing left out), every
individual row, the best genomes and the final population (genomes and bookkeeping)."""

from __future__ import annotations

import hashlib
import sqlite3

import pytest
from wiring_fakes import scripted_play

from evbots.evolution.checkpoint import read_checkpoint
from evbots.evolution.config import config_from_dict
from evbots.evolution.run import evolve, genome_ops_for

#: The generation columns of the schema the digests were taken with.
PINNED_COLUMNS = (
    "generation", "world", "world_index", "world_changed", "fitness_best", "fitness_mean",
    "fitness_worst", "wins", "wins_total", "wins_rolling", "mode2_share", "neurons_mean",
    "connections_mean", "neuron_age_mean", "distinct_lineages", "mutations_total",
    "mutations", "best_id", "best_lineage", "oor_share", "blocked_share",
    "max_abs_command", "sensor_dependence", "m_term_min", "m_term_max", "m_term_std",
    "s_term_min", "s_term_max", "s_term_std", "best_neurons", "best_connections")

#: Every option under experiment spelt out at its default.
DEFAULTS = {"fitness": {"ties": "random"},
            "mutation": {"weight_reading": "per_weight", "protect_inactive": False,
                         "activity_threshold": 0.01}}


def digest(run_dir, config) -> str:
    h = hashlib.sha256()
    con = sqlite3.connect(run_dir / "run.sqlite")
    for q in (f"SELECT {', '.join(PINNED_COLUMNS)} FROM generations ORDER BY generation",
              "SELECT * FROM individuals ORDER BY generation, idx",
              "SELECT * FROM best_genomes ORDER BY generation"):
        h.update(repr(con.execute(q).fetchall()).encode())
    con.close()
    ops = genome_ops_for(config)
    state = read_checkpoint(run_dir, ops)
    h.update(repr((state.generation, state.next_id, state.population.meta(),
                   state.elite.meta())).encode())
    for genome in state.population.genomes + state.elite.genomes:
        h.update(ops.pack(genome))
    return h.hexdigest()


def config(spelt_out: bool, **changes):
    data = {"preset": "population4-bounded", "population_size": 8, "max_steps": 40, "seed": 5,
            "network": {"n_internal": 12}, **changes}
    if spelt_out:
        for table, values in DEFAULTS.items():
            data[table] = {**data.get(table, {}), **values}
    return config_from_dict(data, "pinned run")


@pytest.mark.parametrize("spelt_out", [False, True])
def test_a_default_run_of_real_networks_is_bit_identical_to_the_code_before_the_options(
        tmp_path, spelt_out):
    cfg = config(spelt_out, generations=6)
    evolve(cfg, tmp_path / "r", scripted_play, quiet=True)
    assert digest(tmp_path / "r", cfg) == SCRIPTED


@pytest.mark.slow
def test_a_default_run_with_the_real_engine_is_bit_identical_to_the_code_before_the_options(
        tmp_path):
    from evbots.game.engine import play_games

    cfg = config(True, generations=3, network={})
    evolve(cfg, tmp_path / "r", play_games, quiet=True)
    assert digest(tmp_path / "r", cfg) == ENGINE


SCRIPTED = "8d0a47cf1c79306eca474036cca42ed813d02aa4e4b434dfa9357a56c47a5f16"
ENGINE = "ced952cb0dc35fdcf095a6538f0bc9392d3f845f4fd240948b3806a58aab8aeb"
