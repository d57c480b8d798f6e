"""Adding entrants: specs resolved at add time, networks frozen, plug-ins checked."""

from __future__ import annotations

import sqlite3

import numpy as np
import pytest
from league_helpers import FAST, digest, make_league

from evbots.controllers.errors import ControllerError
from evbots.league import LeagueError, add_entrant, open_league, play_league, retire_entrant
from evbots.league.entrants import load_controllers
from evbots.networks.files import load_networks, save_networks
from evbots.networks.initial import initial_network


def test_named_network_and_plugin_entrants_are_stored_with_their_specs(tmp_path, nets_file,
                                                                       plugin_file):
    league_dir = tmp_path / "lg"
    add_entrant(league_dir, "kb", "kb")
    add_entrant(league_dir, "net1", f"{nets_file}#1")
    add_entrant(league_dir, "fwd", f"python:{plugin_file}:Forward")
    with open_league(league_dir) as league:
        kb, net, fwd = league.entrants()
        assert (kb.kind, kb.spec, kb.network, kb.source) == ("named", "kb", None, None)
        assert net.kind == "genome" and net.network == "entrants/0002.evb"
        assert net.source == str(nets_file.resolve()) and net.source_sha256 == digest(nets_file)
        assert net.network_sha256 == digest(league_dir / net.network)
        assert fwd.spec == f"python:{plugin_file.resolve()}:Forward"
        assert fwd.source_sha256 == digest(plugin_file)
        ctrls = load_controllers(league, league.entrants())
    frozen = load_networks(league_dir / "entrants" / "0002.evb")[0]
    assert np.array_equal(frozen.weights, load_networks(nets_file)[1].weights)
    assert ctrls[0].name == "kb" and np.array_equal(ctrls[1].weights, frozen.weights)
    assert type(ctrls[2]).__name__ == "Forward"


def test_a_network_entrant_is_frozen_so_changing_its_source_changes_nothing(tmp_path,
                                                                           nets_file):
    copy = tmp_path / "copy.evb"
    copy.write_bytes(nets_file.read_bytes())
    a = make_league(tmp_path / "a", nets_file)
    b = make_league(tmp_path / "b", copy)
    save_networks(nets_file, [initial_network(np.random.default_rng(99))] * 2)
    for league_dir in (a, b):
        play_league(league_dir, games=8, seed=4, **FAST)
    with open_league(a) as la, open_league(b) as lb:
        assert la.games() == lb.games() and len(la.games()) == 8
        frozen = load_networks(a / la.entrant("net0").network)[0]
    assert not np.array_equal(frozen.weights, load_networks(nets_file)[0].weights)


def test_a_changed_plugin_stops_play_until_it_is_restored_or_retired(tmp_path, nets_file,
                                                                     plugin_file):
    league_dir = make_league(tmp_path / "lg", nets_file,
                             extra=(("fwd", f"python:{plugin_file}:Forward"),))
    original = plugin_file.read_text()
    plugin_file.write_text(original.replace("0.9", "0.5"))
    before = digest(league_dir / "league.sqlite")
    with pytest.raises(LeagueError, match="forward.py: plug-in of entrant 'fwd' is missing "
                                          "or changed"):
        play_league(league_dir, games=4, **FAST)
    assert digest(league_dir / "league.sqlite") == before
    retire_entrant(league_dir, "fwd")
    assert play_league(league_dir, games=4, **FAST)["games"] == 4
    plugin_file.write_text(original)
    retire_entrant(league_dir, "fwd", retired=False)
    assert play_league(league_dir, games=4, **FAST)["games"] == 4


def test_a_tampered_frozen_network_is_refused(tmp_path, nets_file):
    league_dir = make_league(tmp_path / "lg", nets_file)
    save_networks(league_dir / "entrants" / "0004.evb", [initial_network(
        np.random.default_rng(5))])
    with pytest.raises(LeagueError, match="frozen network of entrant 'net0'"):
        play_league(league_dir, games=2, **FAST)


def test_bad_entrants_leave_the_database_untouched(tmp_path, nets_file):
    league_dir = make_league(tmp_path / "lg", nets_file)
    before = digest(league_dir / "league.sqlite")
    files = sorted(p.name for p in (league_dir / "entrants").iterdir())
    with pytest.raises(LeagueError, match="an entrant named 'kb' exists already"):
        add_entrant(league_dir, "kb", "random")
    with pytest.raises(ControllerError, match="unknown controller 'nonsense'"):
        add_entrant(league_dir, "x", "nonsense")
    with pytest.raises(ControllerError, match="has 2 network"):
        add_entrant(league_dir, "x", f"{nets_file}#7")
    with pytest.raises(LeagueError, match="entrant name 'bad name'"):
        add_entrant(league_dir, "bad name", "kb")
    assert digest(league_dir / "league.sqlite") == before
    assert sorted(p.name for p in (league_dir / "entrants").iterdir()) == files


def test_a_bad_controller_does_not_create_a_league(tmp_path):
    with pytest.raises(ControllerError):
        add_entrant(tmp_path / "new", "x", "nowhere/net.evb")
    assert not (tmp_path / "new").exists()


def test_directories_that_are_not_leagues_are_refused(tmp_path):
    (tmp_path / "full").mkdir()
    (tmp_path / "full" / "notes.txt").write_text("mine")
    with pytest.raises(LeagueError, match="not a league directory"):
        add_entrant(tmp_path / "full", "kb", "kb")
    assert sorted(p.name for p in (tmp_path / "full").iterdir()) == ["notes.txt"]
    other = tmp_path / "other"
    other.mkdir()
    con = sqlite3.connect(other / "league.sqlite")
    con.execute("CREATE TABLE t (x)")
    con.commit()
    con.close()
    before = digest(other / "league.sqlite")
    with pytest.raises(LeagueError, match="not a league database"):
        open_league(other)
    with pytest.raises(LeagueError, match="not a league database"):
        add_entrant(other, "kb", "kb")
    assert digest(other / "league.sqlite") == before
    with pytest.raises(LeagueError, match="no such league directory"):
        open_league(tmp_path / "missing")


def test_play_needs_two_active_entrants(tmp_path):
    add_entrant(tmp_path / "lg", "kb", "kb")
    with pytest.raises(LeagueError, match="1 active entrant"):
        play_league(tmp_path / "lg", games=2, **FAST)
