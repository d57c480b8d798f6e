"""Smoke tests of evbots evolve / resume / runs show with tiny budgets (fake engine)."""

from __future__ import annotations

import json

import pytest
from evo_fakes import fake_play
from typer.testing import CliRunner

# the real command line: its commands are guarded (one-line errors, exit 2) whichever tests
# ran before (a bare typer app of the same functions was not, when this file ran alone)
from evbots.cli.main import app

runner = CliRunner()


@pytest.fixture(autouse=True)
def fake_engine(monkeypatch):
    import evbots.game.engine

    monkeypatch.setattr(evbots.game.engine, "play_games", fake_play)


@pytest.fixture
def tiny(tmp_path):
    path = tmp_path / "tiny.toml"
    path.write_text('preset = "population3-sees"\npopulation_size = 6\ngenerations = 4\n'
                    "[network]\nn_internal = 4\n")
    return path


def invoke(*args):
    return runner.invoke(app, [str(a) for a in args])


def test_evolve_resume_and_show_json(tmp_path, tiny):
    out = tmp_path / "run"
    r = invoke("evolve", "--config", tiny, "--generations", 2, "--seed", 7, "--out", out,
               "--quiet")
    assert r.exit_code == 0, r.output
    saved = json.loads((out / "config.json").read_text())
    assert (saved["name"], saved["seed"], saved["population_size"]) == ("population3-sees", 7, 6)
    assert saved["generations"] == 2  # --generations is the run's length
    r = invoke("resume", out, "--quiet", "--generations", 4)
    assert r.exit_code == 0, r.output
    r = invoke("runs", "show", out, "--json")
    assert r.exit_code == 0, r.output
    records = json.loads(r.output)
    assert [x["generation"] for x in records] == [0, 1, 2, 3]
    need = {"generation", "world", "fitness_best", "fitness_mean", "fitness_worst", "wins",
            "wins_rolling", "mode2_share", "neurons_mean", "connections_mean"}
    assert need <= set(records[0])
    assert records[0]["world"] == "train1" and records[0]["neurons_mean"] == 156.0


def test_runs_show_table(tmp_path, tiny):
    out = tmp_path / "run"
    assert invoke("evolve", "--config", tiny, "--generations", 1, "--out", out,
                  "--quiet").exit_code == 0
    r = invoke("runs", "show", out)
    assert r.exit_code == 0 and "fitness_best" in r.output and "train1" in r.output


@pytest.mark.parametrize(("args", "message"), [
    (["evolve", "--preset", "population9", "--out", "{tmp}/x"], "unknown preset"),
    (["evolve", "--seed", "-1", "--out", "{tmp}/x"], "--seed: seed"),
    (["evolve", "--config", "{tmp}/nope.toml", "--out", "{tmp}/x"], "cannot read"),
    (["resume", "{tmp}"], "not an evbots run directory"),
    (["runs", "show", "{tmp}/missing", "--json"], "no such run directory"),
])
def test_user_errors_are_one_line_and_exit_2(tmp_path, args, message):
    r = invoke(*[a.format(tmp=tmp_path) for a in args])
    assert r.exit_code == 2
    lines = r.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and message in lines[0]
    assert not (tmp_path / "x").exists()


def test_evolve_refuses_to_overwrite_a_run(tmp_path, tiny):
    out = tmp_path / "run"
    assert invoke("evolve", "--config", tiny, "--generations", 1, "--out", out,
                  "--quiet").exit_code == 0
    before = (out / "run.sqlite").read_bytes()
    r = invoke("evolve", "--config", tiny, "--out", out, "--quiet")
    assert r.exit_code == 2 and "refusing" in r.output
    assert (out / "run.sqlite").read_bytes() == before
