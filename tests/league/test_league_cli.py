"""``evbots league``: every command on a tiny league, and bad input (one line, exit 2)."""

from __future__ import annotations

import json

import pytest
from league_helpers import digest
from typer.testing import CliRunner

from evbots.cli.main import app

runner = CliRunner()


def league(*args):
    return runner.invoke(app, ["league", *map(str, args)])


def test_add_play_table_and_retire_from_the_command_line(tmp_path, nets_file, plugin_file):
    lg = tmp_path / "lg"
    for name, spec in (("kb", "kb"), ("idle", "idle"), ("net", f"{nets_file}#0"),
                       ("fwd", f"python:{plugin_file}:Forward")):
        res = league("add", name, spec, "--league", lg)
        assert res.exit_code == 0, res.output
        assert f"added {name}" in res.stdout
    res = league("play", "--games", 24, "--worlds", "test1", "--max-steps", 40, "--seed", 2,
                 "--json", "--league", lg)
    assert res.exit_code == 0, res.output
    summary = json.loads(res.stdout)
    assert summary["games"] == 24 and summary["rounds"] == 1 and summary["session"] == 1
    res = league("table", "--json", "--league", lg)
    assert res.exit_code == 0, res.output
    table = json.loads(res.stdout)
    assert table["games"] == 24
    assert [set(r) >= {"name", "mu", "sigma", "ordinal", "games", "wins", "losses", "draws",
                       "bt_strength", "bt_rank"} for r in table["entrants"]] == [True] * 4
    assert sum(r["games"] for r in table["entrants"]) == 48
    res = league("table", "--league", lg)
    assert res.exit_code == 0 and "Kendall tau" in res.stdout and "kb" in res.stdout
    fwd_games = next(r["games"] for r in table["entrants"] if r["name"] == "fwd")
    res = league("retire", "fwd", "--league", lg)
    assert res.exit_code == 0 and "fwd: retired" in res.stdout
    res = league("play", "--games", 8, "--worlds", "test1", "--max-steps", 20, "--json",
                 "--league", lg)
    assert res.exit_code == 0, res.output
    table = json.loads(league("table", "--json", "--league", lg).stdout)
    fwd = next(r for r in table["entrants"] if r["name"] == "fwd")
    # A retired entrant keeps its record and plays no more.
    assert fwd["retired"] and table["games"] == 32 and fwd["games"] == fwd_games > 0


def test_the_default_league_directory_is_league_in_the_working_directory(tmp_path,
                                                                        monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert league("add", "kb", "kb").exit_code == 0
    assert league("add", "random", "random").exit_code == 0
    assert (tmp_path / "league" / "league.sqlite").is_file()
    res = league("play", "--games", 2, "--worlds", "test1", "--max-steps", 10)
    assert res.exit_code == 0, res.output
    assert json.loads(league("table", "--json").stdout)["games"] == 2


def test_bad_input_is_one_line_exit_2_and_leaves_the_database_untouched(tmp_path):
    lg = tmp_path / "lg"
    assert league("add", "kb", "kb", "--league", lg).exit_code == 0
    assert league("add", "idle", "idle", "--league", lg).exit_code == 0
    db = lg / "league.sqlite"
    before = digest(db)
    cases = [
        (("add", "kb", "random"), "an entrant named 'kb' exists already"),
        (("add", "x", "nonsense"), "unknown controller 'nonsense'"),
        (("add", "x", tmp_path / "missing.evb"), "no such file"),
        (("add", "a b", "kb"), "entrant name 'a b'"),
        (("retire", "nobody"), "no entrant named 'nobody'"),
        (("play", "--games", 3), "--games 3: must be an even number"),
        (("play", "--games", 0), "--games 0"),
        (("play", "--worlds", "atlantis"), "atlantis"),
        (("play", "--round-pairs", 0), "--round-pairs 0"),
        (("play", "--round-pairs", 10**9), "must be from 1 to 4096"),
    ]
    for args, message in cases:
        res = league(*args, "--league", lg)
        assert res.exit_code == 2, (args, res.output)
        assert message in res.stderr and len(res.stderr.strip().splitlines()) == 1, res.stderr
        assert "Traceback" not in res.output
    assert digest(db) == before
    (tmp_path / "plain").mkdir()
    (tmp_path / "plain" / "x.txt").write_text("x")
    for args in (("table",), ("play",), ("add", "kb", "kb")):
        res = league(*args, "--league", tmp_path / "plain")
        assert res.exit_code == 2 and "not a league directory" in res.stderr, res.output
    assert [p.name for p in (tmp_path / "plain").iterdir()] == ["x.txt"]
    res = league("table", "--league", tmp_path / "none")
    assert res.exit_code == 2 and "no such league directory" in res.stderr
    assert not (tmp_path / "none").exists()


def test_the_bench_league_section_reports_games_per_minute():
    from rich.console import Console

    from evbots.bench import SECTIONS, bench_league
    from evbots.cli.summary import print_bench

    assert SECTIONS["league"] is bench_league
    report = bench_league(games=8, max_steps=10)
    assert report["games"] == 8 and report["entrants"] == 8 and report["rounds"] == 1
    assert report["games_per_minute"] == pytest.approx(60 * 8 / report["seconds"])
    console = Console(record=True, width=200)
    print_bench({"league": report}, console=console)
    assert "league play (games/min)" in console.export_text()
