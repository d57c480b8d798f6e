"""``fitness.displacement = "coverage"``: mode 1's d read as the ground the team covered,
d = D · min(1, cells / C) with C = max_steps · v_max · dt / 6 (docs/evolution.md, "Ground
covered as d"), in :func:`coverage_displacement`, in :func:`focal_outcomes` and as the run
uses it (ask/tell); with the default, "farthest", the cells change nothing."""

from __future__ import annotations

import json

import numpy as np
import pytest
from evo_fakes import FakeOps, fake_play, small_config
from typer.testing import CliRunner

from evbots.cli.main import app
from evbots.evolution.checkpoint import config_identity
from evbots.evolution.config import config_from_dict
from evbots.evolution.fitness import (
    DRAW,
    FitnessConstants,
    bimodal_fitness,
    coverage_displacement,
)
from evbots.evolution.run import Evolution
from evbots.evolution.run_dir import load_run_config
from evbots.evolution.tournament import build_tournament, focal_outcomes
from evbots.game.types import GameResults

#: C of the training games: 220 steps at 4 in a step, in 6-inch cells.
C_TRAINING = 220 * 4.0 * 1.0 / 6.0


def test_coverage_displacement_is_d_times_the_covered_share_of_a_straight_full_speed_drive():
    cells = np.array([[0, 73], [146, 147], [300, 2]])
    d = coverage_displacement(cells, 72.0, 220, 4.0, 1.0)
    np.testing.assert_allclose(d, 72.0 * np.minimum(1.0, cells / C_TRAINING))
    assert d[1, 1] == d[2, 0] == 72.0  # 147 > 146.67 cells: saturated


def test_mode1_with_the_coverage_reading_charges_one_minus_the_covered_share():
    cells = np.array([[22, 44], [110, 147]])
    d = coverage_displacement(cells, 72.0, 220, 4.0, 1.0)
    zeros = np.zeros((2, 2))
    f = bimodal_fitness(np.full((2, 2), DRAW), d, zeros, zeros, 72.0)
    np.testing.assert_allclose(f.f1, -(1.0 - np.minimum(1.0, cells / C_TRAINING)).mean(axis=1))
    assert f.fitness[1] > f.fitness[0]


def results_of(tour, cells_of, displacement=72.0):
    """Draws in which the focal team of individual i covered ``cells_of[i]`` cells and
    went ``displacement`` inches far; the opponents covered 1000 (never read)."""
    g = tour.n_games
    team = tour.focal_team.astype(int)
    cells = np.full((g, 2), 1000)
    cells[np.arange(g), team] = cells_of[tour.focal]
    return GameResults(winner=np.full(g, -1), steps=np.full(g, 220),
                       displacement=np.full((g, 2), displacement),
                       immobilised=np.zeros((g, 2), bool), out_of_range=np.zeros((g, 2)),
                       cells=cells)


def test_focal_outcomes_reads_the_focal_teams_cells_only_under_coverage():
    tour = build_tournament(3, "random", np.random.default_rng(0))
    res = results_of(tour, np.array([10, 73, 200]), displacement=30.0)
    cover = FitnessConstants(stuck="immobilised", displacement="coverage")
    d = focal_outcomes(tour, res, cover, half_dimension=72.0, max_steps=220)[1]
    np.testing.assert_allclose(d, 72.0 * np.array([[10, 10], [73, 73], [146.67, 146.67]])
                               / C_TRAINING, rtol=1e-4)
    far = focal_outcomes(tour, res, FitnessConstants(stuck="immobilised"))[1]
    assert far.tolist() == [[30.0, 30.0]] * 3


def test_the_coverage_reading_without_d_or_the_time_limit_is_refused():
    tour = build_tournament(2, "random", np.random.default_rng(0))
    with pytest.raises(ValueError, match="half_dimension and max_steps"):
        focal_outcomes(tour, results_of(tour, np.array([1, 2])),
                       FitnessConstants(displacement="coverage"))


def tell(cfg, cells_of, wins=False):
    """One generation in which nobody is stuck or out of range, every team goes D far
    (farthest saturated) and individual i's team covers ``cells_of[i]`` cells; all
    individuals draw (or, with ``wins``, win) both games."""
    ops = FakeOps()
    evo = Evolution(cfg, ops, Evolution.initial_state(cfg, ops))
    half = evo.world().greatest_dimension / 2.0
    results = []
    asked = evo.ask()
    for batch, tour in zip(asked, asked.tournaments, strict=True):
        res = results_of(tour, cells_of, displacement=half)
        if wins:
            res = GameResults(**{**res.__dict__, "winner": tour.focal_team})
        assert res.n_games == batch.n_games
        results.append(res)
    return evo.tell(asked, results)


@pytest.mark.parametrize("tournaments", [1, 3])
def test_under_coverage_the_run_ranks_non_winners_by_the_ground_they_covered(tournaments):
    p = 12
    cells = np.random.default_rng(2).permutation(np.linspace(5, 140, p).astype(int))
    cfg = small_config(fitness={"displacement": "coverage"},
                       tournaments_per_generation=tournaments)
    record = tell(cfg, cells)
    assert record.order.tolist() == np.argsort(-cells, kind="stable").tolist()
    full = cfg.max_steps * 4.0 / 6.0
    np.testing.assert_allclose(record.fitness, -(1.0 - np.minimum(1.0, cells / full)))


def test_under_farthest_the_cells_change_nothing_in_the_run():
    p = 12
    cells = np.random.default_rng(2).permutation(np.linspace(5, 140, p).astype(int))
    covered = tell(small_config(), cells)
    none = tell(small_config(), np.zeros(p, dtype=int))
    assert covered.order.tolist() == none.order.tolist()
    assert np.all(covered.fitness == 0.0) and np.all(none.fitness == 0.0)


def test_mode1_ties_among_winners_read_the_same_coverage_d():
    p = 12
    cells = np.random.default_rng(3).permutation(np.linspace(5, 140, p).astype(int))
    cfg = small_config(fitness={"displacement": "coverage", "ties": "mode1"})
    record = tell(cfg, cells, wins=True)
    assert np.all(record.fitness == 3.0)
    assert record.order.tolist() == np.argsort(-cells, kind="stable").tolist()


def test_the_reading_round_trips_through_config_json_and_only_coverage_changes_the_identity(
        tmp_path):
    (tmp_path / "config.json").write_text(json.dumps(
        small_config(fitness={"displacement": "coverage"}).to_json()))
    assert load_run_config(tmp_path).fitness.displacement == "coverage"
    assert small_config().fitness.displacement == "farthest"
    default = config_identity(small_config())
    assert config_identity(small_config(fitness={"displacement": "farthest"})) == default
    assert config_identity(small_config(fitness={"displacement": "coverage"})) != default


def test_an_unknown_reading_is_refused_naming_the_field():
    with pytest.raises(ValueError, match="displacement"):
        config_from_dict({"fitness": {"displacement": "widest"}}, "bad config")


def test_the_command_line_refuses_an_unknown_reading_in_one_line_with_exit_2(
        tmp_path, monkeypatch):
    import evbots.game.engine

    monkeypatch.setattr(evbots.game.engine, "play_games", fake_play)
    bad = tmp_path / "bad.toml"
    bad.write_text('population_size = 6\n[fitness]\ndisplacement = "widest"\n')
    r = CliRunner().invoke(app, ["evolve", "--config", str(bad), "--out",
                                 str(tmp_path / "x"), "--quiet"])
    lines = r.output.strip().splitlines()
    assert r.exit_code == 2 and len(lines) == 1
    assert lines[0].startswith("error: ") and "displacement" in lines[0]
    assert not (tmp_path / "x").exists()
