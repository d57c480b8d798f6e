"""A league over a hand-made tiny study: every best of every condition, seed and generation."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from evbots.cli.main import app
from evbots.controllers.registry import CONTROLLERS
from evbots.evolution.config import preset
from evbots.evolution.run import evolve
from evbots.game.engine import play_games
from evbots.league import LeagueError, league_table, open_league
from evbots.league.study import HAND_CODED, league_for_study, study_bests

runner = CliRunner()
CONDITIONS = ("population1", "population4")


@pytest.fixture(scope="module")
def tiny_study(tmp_path_factory):
    """Two conditions x two seeds, generations 0 and 2 evaluated (by 'evbots best')."""
    root = tmp_path_factory.mktemp("study")
    (root / "design.toml").write_text("# hand-made for the league tests\n")
    for condition in CONDITIONS:
        for seed in (1, 2):
            run = root / "runs" / condition / f"seed_{seed}"
            cfg = preset(f"{condition}-sees").model_copy(update={
                "generations": 2, "population_size": 4, "max_steps": 20,
                "snapshot_interval": 1, "seed": seed})
            evolve(cfg, run, play_games, quiet=True)
            for gen in (0, 2):
                res = runner.invoke(app, ["best", str(run), "--generation", str(gen),
                                          "--tournaments", "1"])
                assert res.exit_code == 0, res.output
    return root


def test_the_study_layout_is_found(tiny_study):
    bests = study_bests(tiny_study)
    assert [(c, s, g) for c, s, g, _ in bests] == [
        (c, s, g) for c in CONDITIONS for s in (1, 2) for g in (0, 2)]
    assert bests[0][3] == tiny_study / "runs/population1/seed_1/best/best_0000.evb"


def test_a_run_at_a_generation_enters_as_its_frozen_best(tiny_study, tmp_path):
    from evbots.evolution.run import best_genome
    from evbots.league import add_entrant
    from evbots.networks.files import load_networks

    run = tiny_study / "runs" / "population4" / "seed_1"
    entrant = add_entrant(tmp_path / "lg", "p4s1@1", f"{run}@1")
    assert entrant.kind == "run" and entrant.network == "entrants/0001.evb"
    frozen = load_networks(tmp_path / "lg" / entrant.network)[0]
    assert np.array_equal(frozen.weights, best_genome(run, 1)[1].weights)


def test_every_best_and_kb_enter_play_and_give_rating_curves(tiny_study, tmp_path):
    lg = tmp_path / "lg"
    result = league_for_study(tiny_study, lg, games=48, worlds=["test1"], max_steps=60)
    names = {f"{c}/seed_{s}@{g}" for c in CONDITIONS for s in (1, 2) for g in (0, 2)}
    names |= {n for n in HAND_CODED if n in CONTROLLERS}  # kb-table where installed
    assert "kb" in names
    with open_league(lg) as league:
        assert {e.name for e in league.entrants()} == names
        assert league.game_count() == 48
    assert result["added"] == len(names) and result["play"]["games"] == 48
    table = {r["name"]: r["mu"] for r in league_table(lg)["entrants"]}
    curves = json.loads((lg / "study_league.json").read_text())
    for c in CONDITIONS:
        cur = curves["conditions"][c]
        assert cur["generations"] == [0, 2] and cur["seeds"] == 2
        for k, g in enumerate((0, 2)):
            seeds = [table[f"{c}/seed_{s}@{g}"] for s in (1, 2)]
            assert cur["per_seed"]["seed_1"][k] == seeds[0]
            assert cur["mean"][k] == pytest.approx(sum(seeds) / 2)
            assert (cur["low"][k], cur["high"][k]) == (min(seeds), max(seeds))
    assert curves["opponents"]["kb"] == table["kb"]
    png = lg / "figures" / "rating_by_generation.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000
    again = league_for_study(tiny_study, lg, games=16, worlds=["test1"], max_steps=60)
    assert again["added"] == 0
    with open_league(lg) as league:
        assert league.game_count() == 64


def test_league_study_command_and_a_directory_that_is_not_a_study(tiny_study, tmp_path):
    res = runner.invoke(app, ["study", "league", str(tiny_study), "--games", "8", "--worlds",
                              "test1", "--max-steps", "20", "--league", str(tmp_path / "lg"),
                              "--json"])
    assert res.exit_code == 0, res.output
    assert json.loads(res.stdout)["play"]["games"] == 8
    res = runner.invoke(app, ["study", "league", str(tmp_path / "lg")])
    assert res.exit_code == 2 and "not a study directory (no design.toml)" in res.stderr
    with pytest.raises(LeagueError, match="no runs/<condition>"):
        (tmp_path / "empty").mkdir()
        (tmp_path / "empty" / "design.toml").write_text("")
        study_bests(tmp_path / "empty")
