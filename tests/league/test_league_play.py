"""Playing a league: reciprocal pairs, recorded games, reproducible and continuable."""

from __future__ import annotations

import numpy as np
from league_helpers import FAST, make_league

from evbots.game.engine import play_matches
from evbots.league import add_entrant, league_table, open_league, play_league
from evbots.league.play import game_seed, pair_start
from evbots.league.ratings import compute_ratings
from evbots.worlds import load_world

TWO_WORLDS = {"worlds": ["test1", "test2"], "max_steps": 40}


def rows(league_dir):
    table = league_table(league_dir)
    return table["entrants"], table["bradley_terry"]


def test_same_seed_and_same_entrants_give_the_same_games_and_table(tmp_path, nets_file):
    a = make_league(tmp_path / "a", nets_file)
    b = make_league(tmp_path / "b", nets_file)
    c = make_league(tmp_path / "c", nets_file)
    play_league(a, games=40, seed=7, round_pairs=8, **FAST)
    play_league(b, games=40, seed=7, round_pairs=8, **FAST)
    play_league(c, games=40, seed=8, round_pairs=8, **FAST)
    with open_league(a) as la, open_league(b) as lb, open_league(c) as lc:
        assert la.games() == lb.games()
        assert [(g.red, g.green, g.winner, g.steps) for g in la.games()] != \
            [(g.red, g.green, g.winner, g.steps) for g in lc.games()]
    assert rows(a) == rows(b)


def test_games_come_in_reciprocal_pairs_from_one_start_with_worlds_in_rotation(tmp_path,
                                                                             nets_file):
    league_dir = make_league(tmp_path / "lg", nets_file)
    play_league(league_dir, games=12, seed=2, **TWO_WORLDS)
    with open_league(league_dir) as league:
        games = league.games()
    assert [g.id for g in games] == list(range(1, 13))
    for first, second in zip(games[::2], games[1::2], strict=True):
        assert (first.red, first.green) == (second.green, second.red)
        assert first.world == second.world
    assert [g.world for g in games[::2]] == ["test1", "test2"] * 3
    # The record replays: the pair's start and the game seeds are derived from (seed, id).
    world = load_world("test2")
    start = pair_start(world, 2, games[2].id)
    with open_league(league_dir) as league:
        from evbots.league.entrants import load_controllers

        ents = league.entrants()
        ctrls = load_controllers(league, ents)
    slot = {e.id: k for k, e in enumerate(ents)}
    pair = games[2:4]
    out = play_matches(world, np.stack([start.robots] * 2), np.stack([start.goals] * 2), ctrls,
                       np.array([slot[g.red] for g in pair]),
                       np.array([slot[g.green] for g in pair]), 40,
                       np.array([game_seed(2, g.id) for g in pair], dtype=np.uint64))
    assert out.results.winner.tolist() == [g.winner for g in pair]
    assert out.results.steps.tolist() == [g.steps for g in pair]


def test_a_game_does_not_depend_on_the_round_size(tmp_path, nets_file):
    a = make_league(tmp_path / "a", nets_file)
    b = make_league(tmp_path / "b", nets_file)
    play_league(a, games=20, seed=5, round_pairs=10, **FAST)
    play_league(b, games=20, seed=5, round_pairs=3, **FAST)
    with open_league(a) as la, open_league(b) as lb:
        ga = {(g.id, g.red, g.green): (g.winner, g.steps) for g in la.games()}
        gb = {(g.id, g.red, g.green): (g.winner, g.steps) for g in lb.games()}
        assert max(g.round for g in lb.games()) == 3
    shared = ga.keys() & gb.keys()
    assert shared and all(ga[k] == gb[k] for k in shared)


def test_playing_more_continues_the_league(tmp_path, nets_file):
    a = make_league(tmp_path / "a", nets_file)
    b = make_league(tmp_path / "b", nets_file)
    play_league(a, games=16, seed=3, **FAST)
    play_league(b, games=16, seed=3, **FAST)
    play_league(b, games=16, seed=3, **FAST)
    with open_league(a) as la, open_league(b) as lb:
        first, both = la.games(), lb.games()
        assert [g.id for g in both] == list(range(1, 33))
        assert both[:16] == first
        assert [g.session for g in both] == [1] * 16 + [2] * 16
        assert sum(r[3] for r in lb.stored_ratings().values()) == 2 * 32
    entrants, _ = rows(b)
    assert sum(r["games"] for r in entrants) == 64
    assert all(r["wins"] + r["losses"] + r["draws"] == r["games"] for r in entrants)


def test_an_entrant_added_later_joins_and_earlier_games_stay(tmp_path, nets_file):
    league_dir = make_league(tmp_path / "lg", nets_file)
    play_league(league_dir, games=20, seed=1, **FAST)
    with open_league(league_dir) as league:
        before = league.games()
    add_entrant(league_dir, "wanderer", "wanderer")
    play_league(league_dir, games=20, seed=1, **FAST)
    with open_league(league_dir) as league:
        after = league.games()
        new = league.entrant("wanderer").id
    assert after[:20] == before
    # A new entrant is the most uncertain: it plays in the next round.
    assert any(new in (g.red, g.green) for g in after[20:])
    table = {r["name"]: r for r in rows(league_dir)[0]}
    assert table["wanderer"]["games"] == sum(new in (g.red, g.green) for g in after)


def test_stored_ratings_equal_a_recomputation_from_the_games(tmp_path, nets_file):
    league_dir = make_league(tmp_path / "lg", nets_file)
    play_league(league_dir, games=30, seed=9, round_pairs=4, **FAST)
    with open_league(league_dir) as league:
        stored = league.stored_ratings()
        ids = [e.id for e in league.entrants()]
        again = compute_ratings(league.games()).table(ids)
    assert stored.keys() == again.keys()
    for k in ids:
        assert stored[k] == again[k]


def test_the_table_sorts_by_ordinal_and_compares_with_bradley_terry(tmp_path, nets_file):
    league_dir = make_league(tmp_path / "lg", nets_file)
    play_league(league_dir, games=120, seed=1, worlds=["test1"], max_steps=150)
    entrants, bt = rows(league_dir)
    ordinals = [r["ordinal"] for r in entrants]
    assert ordinals == sorted(ordinals, reverse=True)
    assert [r["rank"] for r in entrants] == [1, 2, 3, 4, 5]
    assert {r["name"] for r in entrants} == {"kb", "random", "idle", "net0", "net1"}
    assert entrants[0]["name"] == "kb" and entrants[0]["bt_rank"] == 1
    assert bt["compared"] == 5 and bt["converged"]
    assert -1.0 <= bt["kendall_tau"] <= 1.0 and 0.0 <= bt["p_value"] <= 1.0
    for r in entrants:
        assert r["ordinal"] == r["mu"] - 3 * r["sigma"]


def test_two_plays_of_one_league_at_once_are_refused(tmp_path, nets_file):
    import fcntl

    import pytest

    from evbots.league import LeagueError

    league_dir = make_league(tmp_path / "lg", nets_file)
    with open(league_dir / "play.lock", "a") as held:
        fcntl.flock(held, fcntl.LOCK_EX | fcntl.LOCK_NB)
        with pytest.raises(LeagueError, match="another 'evbots league play'"):
            play_league(league_dir, games=2, **FAST)
        fcntl.flock(held, fcntl.LOCK_UN)
    assert play_league(league_dir, games=2, **FAST)["games"] == 2
