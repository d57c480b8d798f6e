"""Every number of a league file is bounded where it is read (issue 25): a ``league.sqlite``
edited by hand or by another program, whose games, entrants or ratings rows hold a value
out of range or of the wrong type (a winner of 7, an entrant that does not exist, a seed
past 2^63 - 1, a text or a real where an integer belongs, infinity), is one line naming
the file, the table, the row, the field and the value; exit 2 through ``evbots league
table`` and ``play``, and the database is not changed (docs/league.md)."""

from __future__ import annotations

import sqlite3

import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from evbots.cli.main import app
from evbots.league import add_entrant
from evbots.league.db import (
    DB_NAME,
    ENTRANT_FIELDS,
    GAME_FIELDS,
    RATING_FIELDS,
    Game,
    LeagueError,
    open_league,
)
from evbots.league.ratings import compute_ratings
from evbots.league.table import league_table

SETTINGS = settings(max_examples=30, deadline=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture])
runner = CliRunner()
SQLITE_INT = (-(2**63), 2**63 - 1)


@pytest.fixture(scope="module")
def league_bytes(tmp_path_factory) -> bytes:
    """A league of three named entrants and four recorded games, with their ratings."""
    folder = tmp_path_factory.mktemp("league") / "league"
    for name in ("kb", "random", "idle"):
        add_entrant(folder, name, name)
    games = [Game(1, 1, 0, 1, 2, "test1", 5, 0, 40), Game(2, 1, 0, 2, 1, "test1", 5, -1, 400),
             Game(3, 1, 1, 1, 3, "test1", 5, 1, 12), Game(4, 1, 1, 3, 1, "test1", 5, 0, 9)]
    with open_league(folder) as league, league.transaction() as con:
        league.new_session(con, 5, ["test1"], 400, 4, 2)
        league.insert_games(con, games)
        league.write_ratings(con, compute_ratings(games).table([1, 2, 3]))
    with open_league(folder) as league:  # every row of it is read without a word
        assert len(league.games()) == 4 and len(league.stored_ratings()) == 3
    return (folder / DB_NAME).read_bytes()


def _league_with(tmp_path, league_bytes, table: str, field: str, value, row: int = 3):
    """The league with ``table``'s row ``row`` ``field`` set to ``value`` (without the
    foreign-key checks a hand edit need not make); the value SQLite stored, after its
    column's type affinity."""
    folder = tmp_path / "league"
    folder.mkdir(exist_ok=True)
    (folder / DB_NAME).write_bytes(league_bytes)
    key = "entrant" if table == "ratings" else "id"
    con = sqlite3.connect(folder / DB_NAME)
    with con:
        con.execute(f"UPDATE {table} SET {field} = ? WHERE {key} = ?", (value, row))
        (stored,) = con.execute(f"SELECT {field} FROM {table} WHERE {key} = ?",
                                (value if field == key else row,)).fetchone()
    con.close()
    return folder, stored


def _valid_game_value(field: str, value) -> bool:
    if field == "world":
        return type(value) is str
    lo, hi = GAME_FIELDS[field]
    if type(value) is not int or not lo <= value <= hi:
        return False
    if field == "red":  # games row 3: red 1, green 3; entrants 1, 2, 3
        return value in (1, 2)
    if field == "green":
        return value in (2, 3)
    return True


def _out_of(bounds):
    lo, hi = bounds
    parts = [st.integers(SQLITE_INT[0], lo - 1)]
    if hi < SQLITE_INT[1]:
        parts.append(st.integers(hi + 1, SQLITE_INT[1]))
    return st.one_of(*parts)


#: What a hand edit might leave: any integer, a text, a real (infinity included), a blob.
ANY_VALUE = st.one_of(st.integers(*SQLITE_INT), st.text(max_size=12),
                      st.floats(allow_nan=False), st.binary(max_size=6))


def _one_line(exc_info, where: str, field: str, value) -> None:
    line = str(exc_info.value)
    assert "\n" not in line and line.startswith(f"{where}: {field} "), line
    text = repr(value)
    assert (text if len(text) <= 40 else text[:20]) in line, line
    assert line.endswith("docs/league.md)")


@SETTINGS
@given(field=st.sampled_from([*GAME_FIELDS, "world"]), value=ANY_VALUE)
def test_any_value_of_a_games_field_is_read_or_named(tmp_path, league_bytes, field, value):
    # the id is SQLite's rowid (an integer) and unique
    assume(field != "id" or (type(value) is int and value not in (1, 2, 4)))
    folder, stored = _league_with(tmp_path, league_bytes, "games", field, value)
    row = stored if field == "id" else 3
    if _valid_game_value(field, stored):
        assert league_table(folder)["games"] == 4
        return
    with pytest.raises(LeagueError) as info:
        league_table(folder)
    _one_line(info, f"{folder / DB_NAME}: games row {row}", field, stored)


@SETTINGS
@given(field=st.sampled_from(["winner", "steps", "seed", "round", "session"]),
       data=st.data())
def test_integers_out_of_a_games_fields_range_are_named_with_the_range(
    tmp_path, league_bytes, field, data
):
    value = data.draw(_out_of(GAME_FIELDS[field]))
    folder, stored = _league_with(tmp_path, league_bytes, "games", field, value)
    with pytest.raises(LeagueError) as info:
        league_table(folder)
    lo, hi = GAME_FIELDS[field]
    words = "-1, 0 or 1" if field == "winner" else f"{lo} to {hi}"
    assert str(info.value) == (f"{folder / DB_NAME}: games row 3: {field} {value!r} is out "
                               f"of range ({words}; docs/league.md)")


@SETTINGS
@given(field=st.sampled_from(["retired", "name", "spec", "kind", "source"]), value=ANY_VALUE)
def test_any_value_of_an_entrants_field_is_read_or_named(tmp_path, league_bytes, field, value):
    assume(field != "name" or value not in ("kb", "random"))  # names are unique
    folder, stored = _league_with(tmp_path, league_bytes, "entrants", field, value)
    if field == "retired":
        valid = type(stored) is int and stored in (0, 1)
    else:
        valid = type(stored) is str or (field == "source" and stored is None)
    if valid:
        with open_league(folder) as league:
            assert len(league.entrants()) == 3
        return
    with pytest.raises(LeagueError) as info:
        league_table(folder)
    _one_line(info, f"{folder / DB_NAME}: entrants row 3", field, stored)


@SETTINGS
@given(field=st.sampled_from(["mu", "sigma", "ordinal", "games"]), value=ANY_VALUE)
def test_any_value_of_a_ratings_field_is_read_or_named(tmp_path, league_bytes, field, value):
    folder, stored = _league_with(tmp_path, league_bytes, "ratings", field, value)
    lo, hi = RATING_FIELDS[field]
    if field == "games":
        valid = type(stored) is int and lo <= stored <= hi
    else:
        valid = type(stored) in (int, float) and lo <= stored <= hi
    with open_league(folder) as league:
        if valid:
            assert len(league.stored_ratings()) == 3
            return
        with pytest.raises(LeagueError) as info:
            league.stored_ratings()
    _one_line(info, f"{folder / DB_NAME}: ratings row 3", field, stored)


def test_the_field_ranges_are_those_of_the_docs():
    assert GAME_FIELDS["winner"] == (-1, 1) and GAME_FIELDS["seed"] == (0, 2**63 - 1)
    assert GAME_FIELDS["steps"] == (0, 10_000) and ENTRANT_FIELDS["retired"] == (0, 1)


@pytest.mark.parametrize(
    ("table", "field", "value", "line"),
    [
        ("games", "winner", 7, "games row 3: winner 7 is out of range (-1, 0 or 1; "
                               "docs/league.md)"),
        ("games", "red", 99, "games row 3: red 99 is not the id of an entrant (the league "
                             "has 3; docs/league.md)"),
        ("games", "green", 1, "games row 3: green 1 is the red entrant too (an entrant "
                              "cannot play itself; docs/league.md)"),
        ("games", "steps", "many", "games row 3: steps 'many' is not an integer (a text; "
                                   "docs/league.md)"),
        ("entrants", "retired", 2.5, "entrants row 3: retired 2.5 is not an integer (a "
                                     "real; docs/league.md)"),
    ],
)
@pytest.mark.parametrize("command", ["table", "play"])
def test_a_bad_league_file_is_one_line_exit_2_and_is_not_changed(
    tmp_path, league_bytes, table, field, value, line, command
):
    folder, _ = _league_with(tmp_path, league_bytes, table, field, value)
    before = (folder / DB_NAME).read_bytes()
    args = ["league", command, "--league", str(folder)]
    if command == "play":
        args += ["--games", "2", "--worlds", "test1", "--max-steps", "10"]
    res = runner.invoke(app, args)
    assert res.exit_code == 2 and isinstance(res.exception, SystemExit), res.output
    assert res.output.strip().splitlines() == [f"error: {folder / DB_NAME}: {line}"]
    assert (folder / DB_NAME).read_bytes() == before
