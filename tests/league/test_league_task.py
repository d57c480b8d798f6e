"""A league plays one task (docs/tasks.md): the sound task's league, and ctf's unchanged."""

from __future__ import annotations

import json
import sqlite3
from pathlib import Path

import numpy as np
import pytest
from league_helpers import FAST
from typer.testing import CliRunner

from evbots.cli.main import app
from evbots.controllers.errors import ControllerError
from evbots.league import add_entrant, play_league
from evbots.league.db import LeagueError, open_league
from evbots.league.table import league_table
from evbots.networks.files import save_networks
from evbots.networks.initial import initial_network

runner = CliRunner()


@pytest.fixture
def sound_net(tmp_path: Path) -> Path:
    path = tmp_path / "sound.evb"
    save_networks(path, [initial_network(np.random.default_rng(3), n_inputs=154)])
    return path


def _meta(directory: Path) -> dict[str, str]:
    con = sqlite3.connect(directory / "league.sqlite")
    try:
        return dict(con.execute("SELECT key, value FROM meta").fetchall())
    finally:
        con.close()


def _sound_league(directory: Path, sound_net: Path) -> Path:
    add_entrant(directory, "homer", "sound-homer", task="sound")
    add_entrant(directory, "random", "random")
    add_entrant(directory, "net", str(sound_net))
    return directory


def test_a_sound_league_records_its_task_and_plays_sound_games(tmp_path, sound_net,
                                                                monkeypatch):
    league = _sound_league(tmp_path / "lg", sound_net)
    assert _meta(league)["task"] == "sound"
    seen = []
    import evbots.game.engine as engine
    real = engine.play_matches

    def spy(*args, **kwargs):
        seen.append(args[8].task)
        return real(*args, **kwargs)

    monkeypatch.setattr(engine, "play_matches", spy)
    summary = play_league(league, games=12, seed=4, **FAST)
    assert summary["games"] == 12 and summary["task"] == "sound"
    assert seen and set(seen) == {"sound"}
    table = league_table(league)
    assert table["task"] == "sound"
    assert sum(r["games"] for r in table["entrants"]) == 24
    assert all(np.isfinite(r["mu"]) for r in table["entrants"])
    assert {r["name"] for r in table["entrants"]} == {"homer", "random", "net"}


def test_a_ctf_league_records_no_task_and_passes_no_game_options(tmp_path, monkeypatch):
    league = tmp_path / "lg"
    add_entrant(league, "kb", "kb")
    add_entrant(league, "random", "random", task="ctf")
    assert "task" not in _meta(league)
    seen = []
    import evbots.game.engine as engine
    real = engine.play_matches

    def spy(*args, **kwargs):
        seen.append(args[8] if len(args) > 8 else kwargs.get("options"))
        return real(*args, **kwargs)

    monkeypatch.setattr(engine, "play_matches", spy)
    summary = play_league(league, games=4, **FAST)
    assert "task" not in summary and seen == [None]
    assert "task" not in league_table(league)


def test_entrants_that_cannot_play_the_task_are_refused_when_added(tmp_path, sound_net):
    ctf = tmp_path / "ctf"
    add_entrant(ctf, "kb", "kb")
    with pytest.raises(ControllerError, match="takes 154 inputs, a robot has 150"):
        add_entrant(ctf, "net", str(sound_net))
    with pytest.raises(ControllerError, match="takes 154 inputs, a robot has 150"):
        add_entrant(ctf, "homer", "sound-homer")
    sound = tmp_path / "sound"
    add_entrant(sound, "homer", "sound-homer", task="sound")
    plain = tmp_path / "plain.evb"
    save_networks(plain, [initial_network(np.random.default_rng(1))])
    with pytest.raises(ControllerError, match="takes 150 inputs, a robot has 154"):
        add_entrant(sound, "net", str(plain))
    with open_league(sound) as lg:
        assert [e.name for e in lg.entrants()] == ["homer"]


def test_another_task_than_the_leagues_is_refused(tmp_path, sound_net):
    league = _sound_league(tmp_path / "lg", sound_net)
    with pytest.raises(LeagueError, match="plays the task sound, not ctf"):
        add_entrant(league, "kb", "kb", task="ctf")
    with pytest.raises(LeagueError, match="plays the task sound, not ctf"):
        play_league(league, games=2, task="ctf", **FAST)
    with pytest.raises(LeagueError, match="unknown task 'swarm'"):  # flock is a task now
        add_entrant(tmp_path / "new", "kb", "kb", task="swarm")
    assert not (tmp_path / "new").exists()


def test_an_unknown_task_in_the_league_file_is_one_line(tmp_path):
    league = tmp_path / "lg"
    add_entrant(league, "kb", "kb")
    con = sqlite3.connect(league / "league.sqlite")
    with con:
        con.execute("INSERT INTO meta (key, value) VALUES ('task', 'swarm')")
    con.close()
    with pytest.raises(LeagueError, match="meta task 'swarm' is not a task"):
        open_league(league)


def test_the_command_line_plays_a_sound_league_and_refuses_in_one_line(tmp_path, sound_net):
    lg = str(tmp_path / "lg")
    for args in (["homer", "sound-homer", "--task", "sound"], ["random", "random"],
                 ["net", str(sound_net)]):
        r = runner.invoke(app, ["league", "add", *args, "--league", lg])
        assert r.exit_code == 0, r.output
    r = runner.invoke(app, ["league", "add", "kb150", "kb", "--league", lg, "--task", "ctf"])
    assert r.exit_code == 2 and "plays the task sound, not ctf" in r.output
    assert len(r.output.strip().splitlines()) == 1
    plain = tmp_path / "plain.evb"
    save_networks(plain, [initial_network(np.random.default_rng(1))])
    r = runner.invoke(app, ["league", "add", "p", str(plain), "--league", lg])
    assert r.exit_code == 2 and "takes 150 inputs, a robot has 154" in r.output
    assert len(r.output.strip().splitlines()) == 1
    r = runner.invoke(app, ["league", "play", "--games", "6", "--worlds", "test1",
                            "--max-steps", "40", "--json", "--league", lg])
    assert r.exit_code == 0, r.output
    assert json.loads(r.output)["task"] == "sound"


def test_a_study_league_plays_the_designs_task_with_its_baseline(tmp_path):
    from evbots.league.study import study_opponents, study_task

    (tmp_path / "design.toml").write_text('task = "sound"\n')
    assert study_task(tmp_path) == "sound"
    assert study_opponents("sound", ("kb", "kb-table")) == ["kb", "kb-table", "sound-homer"]
    assert study_opponents("ctf", ("kb", "kb-table")) == ["kb", "kb-table"]
    (tmp_path / "design.toml").write_text("# no task\n")
    assert study_task(tmp_path) == "ctf"
    (tmp_path / "design.toml").write_text('task = "swarm"\n')
    with pytest.raises(LeagueError, match="design.toml: task: unknown task 'swarm'"):
        study_task(tmp_path)


def test_a_forage_league_plays_forage_games_and_refuses_the_sound_tasks_entrants(tmp_path):
    league = tmp_path / "forage"
    add_entrant(league, "forager", "forager", task="forage")
    add_entrant(league, "kb", "kb")
    net = tmp_path / "forage.evb"
    save_networks(net, [initial_network(np.random.default_rng(5), n_inputs=180)])
    add_entrant(league, "net", str(net))
    assert _meta(league)["task"] == "forage"
    with pytest.raises(ControllerError, match="takes 154 inputs, a robot has 180"):
        add_entrant(league, "homer", "sound-homer")
    summary = play_league(league, games=12, seed=4, **FAST)
    assert summary["games"] == 12 and summary["task"] == "forage"
    r = runner.invoke(app, ["league", "add", "f2", "forager", "--league", str(tmp_path / "c")])
    assert r.exit_code == 2 and "forager: takes 180 inputs, a robot has 150" in r.output


def test_a_flocking_league_plays_flocking_games_and_rates_them(tmp_path, monkeypatch):
    league = tmp_path / "lg"
    add_entrant(league, "flocker", "flocker", task="flock")
    add_entrant(league, "wanderer", "wanderer")
    seen = []
    import evbots.game.engine as engine
    real = engine.play_matches

    def spy(*args, **kwargs):
        out = real(*args, **kwargs)
        seen.append((args[8].task, out.results.winner.size))
        return out

    monkeypatch.setattr(engine, "play_matches", spy)
    summary = play_league(league, games=6, seed=2, **FAST)
    assert summary["games"] == 6 and summary["task"] == "flock"
    assert seen and {t for t, _ in seen} == {"flock"}
    table = league_table(league)
    assert table["task"] == "flock" and sum(r["games"] for r in table["entrants"]) == 12
