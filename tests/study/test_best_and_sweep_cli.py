"""``evbots best`` and ``evbots sweep`` on a tiny real run (docs/evaluation.md)."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from evbots.cli.main import app
from evbots.evolution.config import preset
from evbots.evolution.run import evolve
from evbots.game.engine import play_games
from evbots.networks.files import load_networks

runner = CliRunner()


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    run = tmp_path_factory.mktemp("runs") / "p4"
    cfg = preset("population4").model_copy(update={
        "generations": 4, "population_size": 6, "max_steps": 30, "snapshot_interval": 2})
    evolve(cfg, run, play_games, quiet=True)
    return run


def test_best_writes_the_winner_of_the_intra_population_tournaments(tiny_run):
    res = runner.invoke(app, ["best", str(tiny_run), "--tournaments", "2", "--json"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["generation"] == 4 and data["games"] == 4
    assert data["wins"] == max(data["wins_all"]) and len(data["wins_all"]) == 6
    assert data["wins_all"].index(data["wins"]) == data["index"]
    assert len(load_networks(data["genome"])) == 1
    again = runner.invoke(app, ["best", str(tiny_run), "--tournaments", "2", "--json"])
    assert json.loads(again.stdout)["wins_all"] == data["wins_all"]


def test_best_of_a_snapshot_generation_and_of_a_missing_one(tiny_run, tmp_path):
    res = runner.invoke(app, ["best", str(tiny_run), "--generation", "2", "--tournaments", "1",
                              "--out", str(tmp_path / "b.evb"), "--json"])
    assert res.exit_code == 0 and json.loads(res.stdout)["generation"] == 2
    res = runner.invoke(app, ["best", str(tiny_run), "--generation", "3"])
    assert res.exit_code == 2 and "no population of generation 3" in res.stderr


def test_sweep_writes_fig6_3_and_fig6_4_json(tiny_run):
    res = runner.invoke(app, ["sweep", str(tiny_run), "--pairs", "1", "--max-steps", "20",
                              "--tournaments", "1", "--json"])
    assert res.exit_code == 0, res.output
    fig63 = json.loads((tiny_run / "sweep" / "fig6_3.json").read_text())
    fig64 = json.loads((tiny_run / "sweep" / "fig6_4.json").read_text())
    # Snapshots 0, 2, 4 and the current population 4: generations 50, 150, ... do not
    # exist in so short a run, so only the last one is swept.
    assert fig63["generations"] == [4]
    assert all(len(v) == 1 and v[0]["games"] == 2 for v in fig63["worlds"].values())
    assert fig64["final_generation"] == 4 and fig64["generations"] == []


def test_best_and_sweep_refuse_a_directory_that_is_not_a_run(tmp_path):
    for cmd in ("best", "sweep"):
        res = runner.invoke(app, [cmd, str(tmp_path)])
        assert res.exit_code == 2 and "not a run directory" in res.stderr
