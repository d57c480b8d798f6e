"""Per-generation diagnostics (docs/diagnostics.md): what tell() computes from the results,
what the run database keeps, old databases without the columns, and the fittest network's
sensor dependence with the real engine."""

from __future__ import annotations

import sqlite3

import numpy as np
import pytest
from evo_fakes import FakeOps, fake_play, small_config
from typer.testing import CliRunner

from evbots.evolution import evolve, resume
from evbots.evolution.diagnostics import population_measures, sensor_probe_for
from evbots.evolution.fitness import FitnessConstants
from evbots.evolution.rundb import DIAGNOSTIC_COLUMNS, RunDB
from evbots.evolution.tournament import build_tournament
from evbots.game.types import GameResults

OPS = FakeOps()


def _results(oor, blocked, imm, max_cmd, graded=None) -> GameResults:
    g = len(oor)
    return GameResults(winner=np.full(g, -1), steps=np.full(g, 10),
                       displacement=np.zeros((g, 2)), immobilised=np.asarray(imm, bool),
                       out_of_range=np.asarray(oor, float),
                       out_of_range_graded=None if graded is None else np.asarray(graded),
                       blocked_share=np.asarray(blocked, float),
                       max_abs_command=np.asarray(max_cmd, float))


def test_measures_take_each_individuals_own_side_and_the_fitness_readings() -> None:
    tour = build_tournament(2, "random", np.random.default_rng(0))  # games: 0r 0g 1r 1g
    # per game (red, green); the focal side is red in games 0, 2 and green in 1, 3
    oor = [[0.2, 0.9], [0.9, 0.4], [0.0, 0.9], [0.9, 1.0]]
    blocked = [[0.1, 0.5], [0.5, 0.3], [0.0, 0.5], [0.5, 0.0]]
    imm = [[True, False], [False, False], [True, True], [True, True]]
    graded = [[0.1, 0.0], [0.0, 0.2], [0.0, 0.0], [0.0, 0.6]]
    res = _results(oor, blocked, imm, [[1.0, 7.0], [2.0, 3.0], [0.5, 1e9], [4.0, 2.0]], graded)
    m = population_measures([tour], [res], FitnessConstants(m=2.0, s=0.5, stuck="immobilised"))
    assert m["oor_share"] == pytest.approx(np.mean([0.2, 0.4, 0.0, 1.0]))
    assert m["blocked_share"] == pytest.approx(np.mean([0.1, 0.3, 0.0, 0.0]))
    assert m["max_abs_command"] == 1e9  # any game, either team
    np.testing.assert_allclose(m["m_term"], [2.0 * 0.3, 2.0 * 0.5])
    np.testing.assert_allclose(m["s_term"], [0.5 * 0.5, 0.5 * 1.0])
    alt = population_measures([tour], [res], FitnessConstants(out_of_range="graded",
                                                              stuck="blocked_share"))
    np.testing.assert_allclose(alt["m_term"], [0.15, 0.3])
    np.testing.assert_allclose(alt["s_term"], [0.2, 0.0])


def test_the_run_database_records_the_diagnostics_of_every_generation(tmp_path) -> None:
    cfg = small_config(generations=3)
    evolve(cfg, tmp_path / "r", fake_play, quiet=True, genome_ops=OPS)
    with RunDB(tmp_path / "r" / "run.sqlite") as db:
        gens, inds = db.generations(), db.individuals()
    for g in gens:
        mine = [i for i in inds if i["generation"] == g["generation"]]
        assert 0.0 <= g["oor_share"] <= 0.2  # the fake engine's out-of-range range
        assert g["blocked_share"] == 0.0 and g["max_abs_command"] == 0.0
        assert g["sensor_dependence"] is None  # the fake engine has no sensor probe
        assert g["m_term_min"] <= g["m_term_max"] and g["m_term_std"] >= 0.0
        assert g["s_term_min"] >= 0.0 and g["s_term_max"] <= 1.0
        best = [i for i in mine if i["id"] == g["best_id"]][0]
        assert (g["best_neurons"], g["best_connections"]) == (best["neurons"],
                                                               best["connections"])


def _strip_diagnostics(db_path) -> None:
    """Make a database look like one written before the diagnostic columns existed."""
    con = sqlite3.connect(db_path)
    for name, _ in DIAGNOSTIC_COLUMNS:
        con.execute(f"ALTER TABLE generations DROP COLUMN {name}")
    con.commit()
    con.close()


def test_an_old_database_without_diagnostics_still_reads_shows_plots_and_resumes(tmp_path):
    from evbots.cli.main import app

    cfg = small_config(generations=4)
    d = tmp_path / "old"
    evolve(cfg, d, fake_play, generations=2, quiet=True, genome_ops=OPS)
    _strip_diagnostics(d / "run.sqlite")
    with RunDB(d / "run.sqlite") as db:
        rows = db.generations()
    assert len(rows) == 2 and all(r["sensor_dependence"] is None and r["oor_share"] is None
                                  for r in rows)
    r = CliRunner().invoke(app, ["runs", "show", str(d)])
    assert r.exit_code == 0, r.output
    r = CliRunner().invoke(app, ["plot", str(d), "--out", str(tmp_path / "f"), "--only",
                                 "training,diagnostics"])
    assert r.exit_code == 0, r.output
    assert (tmp_path / "f" / "diagnostics.png").is_file()
    resume(d, fake_play, 4, quiet=True, genome_ops=OPS)  # adds the columns, fills new rows
    with RunDB(d / "run.sqlite") as db:
        rows = db.generations()
    assert [r["oor_share"] is None for r in rows] == [True, True, False, False]


def test_the_engines_probe_is_found_and_fakes_have_none() -> None:
    from evbots.game.engine import play_games
    from evbots.game.replay import probe_batch

    assert sensor_probe_for(play_games) is probe_batch
    assert sensor_probe_for(fake_play) is None


def test_an_injected_engine_declares_its_probe_in_its_capabilities() -> None:
    from evbots.game.types import EngineCapabilities

    def probe(networks, batch, games, focal_team):
        return 0, 1

    class Mine:
        capabilities = EngineCapabilities(sensor_probe=probe)

        def __call__(self, *args, **kwargs):
            return fake_play(*args, **kwargs)

    assert sensor_probe_for(Mine()) is probe


def test_real_engine_runs_record_the_fittests_sensor_dependence(tmp_path) -> None:
    from evbots.evolution.config import preset
    from evbots.evolution.run import Evolution, genome_ops_for
    from evbots.game.engine import play_games
    from evbots.game.replay import sensor_dependence_counts

    cfg = preset("population4-sees").model_copy(update={
        "generations": 1, "population_size": 4, "max_steps": 30, "seed": 3})
    ops = genome_ops_for(cfg)
    evo = Evolution(cfg, ops, Evolution.initial_state(cfg, ops))
    genomes = evo.state.population.genomes
    rec = evo.step(play_games)
    fresh = Evolution(cfg, ops, Evolution.initial_state(cfg, ops))
    (batch,) = fresh.ask()
    b = rec.best_index
    games = np.array([2 * b, 2 * b + 1])
    n = 2
    changed, total = sensor_dependence_counts(
        batch.world, np.broadcast_to(batch.placement.robots, (n, 4, 3)),
        np.broadcast_to(batch.placement.goals, (n, 2, 2)), genomes, batch.red_net[games],
        batch.green_net[games], batch.max_steps, batch.seeds[games], np.array([0, 1]))
    assert rec.sensor_dependence == changed / total  # read from the tournament's commands
    assert 0.0 <= rec.sensor_dependence <= 1.0 and total > 0
    assert rec.max_abs_command > 0.0 and 0.0 <= rec.oor_share <= 1.0
    row = rec.row()
    assert row["sensor_dependence"] == rec.sensor_dependence
