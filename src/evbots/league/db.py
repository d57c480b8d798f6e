"""The league's SQLite store: entrants, play sessions, games and the ratings they give.

A league directory holds ``league.sqlite`` and ``entrants/`` (the frozen copies of network
entrants, :mod:`evbots.league.entrants`). Tables:

============  =================================================================================
table         rows
============  =================================================================================
``meta``      ``format = evbots-league``, ``version = 1``: what makes a directory a league;
              ``task = NAME`` when the league plays a task other than ``ctf`` (docs/tasks.md;
              no row: ``ctf``, so every Capture the Flag league file is what it was)
``entrants``  ``id, name, spec, kind, source, source_sha256, network, network_sha256,
              retired, added``; ``name`` unique, ``id`` in order of adding
``sessions``  one per ``evbots league play``: ``seed, worlds (JSON), max_steps, games,
              round_pairs, started, games_played``
``games``     ``id, session, round, red, green, world, seed, winner, steps``: ``red`` and
              ``green`` are entrant ids, ``winner`` 0 (red), 1 (green) or -1 (draw);
              ``id`` is the order in which ratings take the games
``ratings``   ``entrant, mu, sigma, ordinal, games`` after the last round; always equal to
              a recomputation from ``games`` (:func:`evbots.league.ratings.compute_ratings`)
============  =================================================================================

Every write happens in one transaction (an entrant; a round's games and ratings), so a
league stopped at any moment holds whole rounds only. Nothing here validates controllers:
that is :mod:`evbots.league.entrants`.

**Every number is checked as it is read** (:data:`GAME_FIELDS`, :data:`ENTRANT_FIELDS`,
:data:`RATING_FIELDS`): a database edited by hand or by another program whose row holds a
winner of 7, a red entrant that does not exist, a seed beyond 2^63 - 1, a text or a real
where an integer belongs, or a non-finite rating is a :class:`LeagueError` naming the
file, the table, the row, the field and the value (``league.sqlite: games row 12: winner
7 is out of range (-1, 0 or 1; docs/league.md)``), before anything is computed or written.
"""

from __future__ import annotations

import json
import math
import sqlite3
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from evbots.sqlitedb import connect, enforce_foreign_keys

__all__ = ["DB_NAME", "FORMAT", "VERSION", "LeagueError", "Entrant", "Game", "League",
           "create_league", "open_league", "is_league"]

DB_NAME = "league.sqlite"
FORMAT = "evbots-league"
VERSION = 1

_SCHEMA = """
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE entrants (
    id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE, spec TEXT NOT NULL,
    kind TEXT NOT NULL, source TEXT, source_sha256 TEXT, network TEXT, network_sha256 TEXT,
    retired INTEGER NOT NULL DEFAULT 0, added TEXT NOT NULL);
CREATE TABLE sessions (
    id INTEGER PRIMARY KEY, seed INTEGER NOT NULL, worlds TEXT NOT NULL,
    max_steps INTEGER NOT NULL, games INTEGER NOT NULL, round_pairs INTEGER NOT NULL,
    started TEXT NOT NULL, games_played INTEGER NOT NULL DEFAULT 0);
CREATE TABLE games (
    id INTEGER PRIMARY KEY, session INTEGER NOT NULL REFERENCES sessions(id),
    round INTEGER NOT NULL, red INTEGER NOT NULL REFERENCES entrants(id),
    green INTEGER NOT NULL REFERENCES entrants(id), world TEXT NOT NULL,
    seed INTEGER NOT NULL, winner INTEGER NOT NULL, steps INTEGER NOT NULL);
CREATE TABLE ratings (
    entrant INTEGER PRIMARY KEY REFERENCES entrants(id), mu REAL NOT NULL,
    sigma REAL NOT NULL, ordinal REAL NOT NULL, games INTEGER NOT NULL);
"""


class LeagueError(ValueError):
    """Bad league input (unknown entrant, duplicate name, not a league, bad controller);
    the message is one line for the user."""


#: Largest game, session, round or entrant id a league may hold: far beyond any league
#: (10 million games a play), and room below SQLite's 2^63 - 1 for the ids to come.
MAX_ID = 2**62
_MAX_SEED = 2**63 - 1  # evbots.limits.MAX_SEED (not imported: this module is imported light)
_MAX_STEPS = 10_000  # evbots.limits.MAX_STEPS
DEFAULT_TASK = "ctf"  # evbots.tasks.DEFAULT_TASK (not imported, as above)
#: Largest absolute rating value (mu, ordinal) or sigma a ``ratings`` row may hold: a
#: rating starts at mu 25, sigma 25/3 and moves by a few units a game.
MAX_RATING = 1e6

#: ``games``' integer fields and their ranges (inclusive); ``red`` and ``green`` must also
#: be entrants of the league, ``world`` a text.
GAME_FIELDS = {"id": (1, MAX_ID), "session": (1, MAX_ID), "round": (0, MAX_ID),
               "red": (1, MAX_ID), "green": (1, MAX_ID), "seed": (0, _MAX_SEED),
               "winner": (-1, 1), "steps": (0, _MAX_STEPS)}
#: ``entrants``' integer fields and their ranges; the other fields are texts.
ENTRANT_FIELDS = {"id": (1, MAX_ID), "retired": (0, 1)}
#: ``ratings``' fields and their ranges.
_RATING_INTS = {"entrant": (1, MAX_ID), "games": (0, MAX_ID)}
RATING_FIELDS: dict[str, tuple[float, float]] = {
    "entrant": _RATING_INTS["entrant"], "mu": (-MAX_RATING, MAX_RATING),
    "sigma": (0.0, MAX_RATING), "ordinal": (-MAX_RATING, MAX_RATING),
    "games": _RATING_INTS["games"]}
_RANGE_WORDS = {(-1, 1): "-1, 0 or 1", (0, 1): "0 or 1"}
_GAME_COLUMNS = ("id", "session", "round", "red", "green", "world", "seed", "winner", "steps")


def _show(value: Any) -> str:
    """A field's value for a message: short, whatever it is."""
    text = repr(value)
    return text if len(text) <= 40 else f"{text[:20]}...{text[-8:]} ({len(text)} characters)"


def _bad(where: str, field: str, value: Any, why: str) -> LeagueError:
    return LeagueError(f"{where}: {field} {_show(value)} {why}; docs/league.md)")


_TYPE_WORDS = {str: "a text", float: "a real", bytes: "a blob", type(None): "NULL"}


def _inserted_id(cur: sqlite3.Cursor) -> int:
    """The id of the row an ``INSERT`` just wrote."""
    rowid = cur.lastrowid
    assert rowid is not None  # set by every INSERT; None only before one
    return int(rowid)


def _checked_int(where: str, field: str, value: Any, bounds: tuple[int, int]) -> int:
    """``value`` if it is an integer within ``bounds``; else :class:`LeagueError`."""
    lo, hi = bounds
    if type(value) is not int:  # SQLite hands back what was stored, whatever the column
        kind = _TYPE_WORDS.get(type(value), type(value).__name__)
        raise _bad(where, field, value, f"is not an integer ({kind}")
    if not lo <= value <= hi:
        raise _bad(where, field, value,
                   f"is out of range ({_RANGE_WORDS.get(bounds, f'{lo} to {hi}')}")
    return value


def _checked_real(where: str, field: str, value: Any, bounds: tuple[float, float]) -> float:
    """``value`` as a float if it is a finite number within ``bounds``."""
    lo, hi = bounds
    if type(value) not in (int, float) or not math.isfinite(value):
        raise _bad(where, field, value, f"is not a finite number ({lo:g} to {hi:g}")
    if not lo <= value <= hi:
        raise _bad(where, field, value, f"is out of range ({lo:g} to {hi:g}")
    return float(value)


def _checked_text(where: str, field: str, value: Any, optional: bool = False) -> Any:
    """``value`` if it is a text (or None, if ``optional``)."""
    if (value is None and optional) or type(value) is str:
        return value
    raise _bad(where, field, value, f"is not a text ({_TYPE_WORDS.get(type(value), '?')}")


@dataclass(frozen=True)
class Entrant:
    """One row of ``entrants`` (module docstring)."""

    id: int
    name: str
    spec: str
    kind: str
    source: str | None
    source_sha256: str | None
    network: str | None
    network_sha256: str | None
    retired: bool


@dataclass(frozen=True)
class Game:
    """One row of ``games``: entrant ids, the world, the session seed, the result."""

    id: int
    session: int
    round: int
    red: int
    green: int
    world: str
    seed: int
    winner: int
    steps: int


def _now() -> str:
    return datetime.now(UTC).isoformat(timespec="seconds")


def is_league(directory: str | Path) -> bool:
    """Whether ``directory`` holds a league database."""
    return (Path(directory) / DB_NAME).is_file()


class League:
    """An open league directory (use as a context manager; closes the connection)."""

    def __init__(self, directory: Path, con: sqlite3.Connection,
                 task: str = DEFAULT_TASK) -> None:
        self.directory = directory
        self.con = con
        self.task = task
        """The task every game of the league plays (docs/tasks.md; ``meta``)."""

    def __enter__(self) -> League:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def close(self) -> None:
        self.con.close()

    @contextmanager
    def transaction(self) -> Iterator[sqlite3.Connection]:
        """All writes inside are committed together or not at all."""
        with self.con:
            yield self.con

    # ------------------------------------------------------------------ reading
    @property
    def path(self) -> Path:
        """The league's database file (what the messages name)."""
        return self.directory / DB_NAME

    def entrants(self) -> list[Entrant]:
        """Every entrant, in order of adding; each row checked (module docstring).

        Raises:
            LeagueError: a row holds a value out of its field's range or type.
        """
        rows = self.con.execute(
            "SELECT id, name, spec, kind, source, source_sha256, network, network_sha256, "
            "retired FROM entrants ORDER BY id").fetchall()
        return [self._entrant(r) for r in rows]

    def _entrant(self, row: tuple[Any, ...]) -> Entrant:
        where = f"{self.path}: entrants row {_show(row[0])}"
        _checked_int(where, "id", row[0], ENTRANT_FIELDS["id"])
        for name, value in zip(("name", "spec", "kind"), row[1:4], strict=True):
            _checked_text(where, name, value)
        for name, value in zip(("source", "source_sha256", "network", "network_sha256"),
                               row[4:8], strict=True):
            _checked_text(where, name, value, optional=True)
        retired = _checked_int(where, "retired", row[8], ENTRANT_FIELDS["retired"])
        return Entrant(*(row[:8] + (bool(retired),)))

    def entrant(self, name: str) -> Entrant:
        """The entrant called ``name``.

        Raises:
            LeagueError: no such entrant.
        """
        for e in self.entrants():
            if e.name == name:
                return e
        raise LeagueError(f"{self.directory}: no entrant named {name!r}")

    def games(self) -> list[Game]:
        """Every recorded game, in the order ratings take them (by id); each row checked
        (module docstring).

        Raises:
            LeagueError: a row holds a value out of its field's range or type, or an
                entrant id the league does not have.
        """
        entrants = {r[0] for r in self.con.execute("SELECT id FROM entrants")}
        rows = self.con.execute("SELECT id, session, round, red, green, world, seed, winner, "
                                "steps FROM games ORDER BY id").fetchall()
        return [self._game(r, entrants) for r in rows]

    def _game(self, row: tuple[Any, ...], entrants: set[int]) -> Game:
        where = f"{self.path}: games row {_show(row[0])}"
        values = dict(zip(_GAME_COLUMNS, row, strict=True))
        for name, bounds in GAME_FIELDS.items():
            _checked_int(where, name, values[name], bounds)
        _checked_text(where, "world", values["world"])
        for side in ("red", "green"):
            if values[side] not in entrants:
                raise _bad(where, side, values[side], "is not the id of an entrant (the "
                           f"league has {len(entrants)}")
        if values["red"] == values["green"]:
            raise _bad(where, "green", values["green"], "is the red entrant too (an "
                       "entrant cannot play itself")
        return Game(**values)

    def game_count(self) -> int:
        return int(self.con.execute("SELECT COUNT(*) FROM games").fetchone()[0])

    def next_game_id(self) -> int:
        row = self.con.execute("SELECT MAX(id) FROM games").fetchone()
        return int(row[0] or 0) + 1

    def stored_ratings(self) -> dict[int, tuple[float, float, float, int]]:
        """``{entrant id: (mu, sigma, ordinal, games)}`` as written after the last round.

        Raises:
            LeagueError: a row holds a value out of its field's range or type.
        """
        out = {}
        for row in self.con.execute("SELECT entrant, mu, sigma, ordinal, games FROM ratings"):
            where = f"{self.path}: ratings row {_show(row[0])}"
            values = dict(zip(RATING_FIELDS, row, strict=True))
            entrant = _checked_int(where, "entrant", values["entrant"], _RATING_INTS["entrant"])
            mu, sigma, ordinal = (_checked_real(where, k, values[k], RATING_FIELDS[k])
                                  for k in ("mu", "sigma", "ordinal"))
            out[entrant] = (mu, sigma, ordinal,
                            _checked_int(where, "games", values["games"], _RATING_INTS["games"]))
        return out

    # ------------------------------------------------------------------ writing
    def insert_entrant(self, con: sqlite3.Connection, name: str, spec: str, kind: str,
                       source: str | None, source_sha256: str | None) -> int:
        cur = con.execute("INSERT INTO entrants (name, spec, kind, source, source_sha256, "
                          "added) VALUES (?, ?, ?, ?, ?, ?)",
                          (name, spec, kind, source, source_sha256, _now()))
        return _inserted_id(cur)

    def set_network(self, con: sqlite3.Connection, entrant: int, network: str,
                    sha256: str) -> None:
        con.execute("UPDATE entrants SET network = ?, network_sha256 = ? WHERE id = ?",
                    (network, sha256, entrant))

    def set_retired(self, con: sqlite3.Connection, entrant: int, retired: bool) -> None:
        con.execute("UPDATE entrants SET retired = ? WHERE id = ?", (int(retired), entrant))

    def new_session(self, con: sqlite3.Connection, seed: int, worlds: Sequence[str],
                    max_steps: int, games: int, round_pairs: int) -> int:
        cur = con.execute("INSERT INTO sessions (seed, worlds, max_steps, games, round_pairs, "
                          "started) VALUES (?, ?, ?, ?, ?, ?)",
                          (seed, json.dumps(list(worlds)), max_steps, games, round_pairs,
                           _now()))
        return _inserted_id(cur)

    def insert_games(self, con: sqlite3.Connection, games: Sequence[Game]) -> None:
        con.executemany("INSERT INTO games (id, session, round, red, green, world, seed, "
                        "winner, steps) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)",
                        [(g.id, g.session, g.round, g.red, g.green, g.world, g.seed, g.winner,
                          g.steps) for g in games])
        con.execute("UPDATE sessions SET games_played = games_played + ? WHERE id = ?",
                    (len(games), games[0].session) if games else (0, 0))

    def write_ratings(self, con: sqlite3.Connection,
                      ratings: dict[int, tuple[float, float, float, int]]) -> None:
        con.execute("DELETE FROM ratings")
        con.executemany("INSERT INTO ratings (entrant, mu, sigma, ordinal, games) "
                        "VALUES (?, ?, ?, ?, ?)",
                        [(k, *v) for k, v in sorted(ratings.items())])


def _known_task(name: str) -> bool:
    from evbots.tasks import TASKS  # local: only a league that names a task needs it

    return name in TASKS


def open_league(directory: str | Path, read_only: bool = False) -> League:
    """Open an existing league directory (``read_only``: SQLite ``mode=ro``, for viewers
    such as ``evbots serve``, which must never write into it).

    Raises:
        LeagueError: the directory does not exist, holds no ``league.sqlite``, or that file
            is not a league database (another SQLite file, a damaged file, a newer version).
    """
    directory = Path(directory)
    path = directory / DB_NAME
    if not directory.is_dir():
        raise LeagueError(f"{directory}: no such league directory (create one with "
                          "'evbots league add')")
    if not path.is_file():
        raise LeagueError(f"{directory}: not a league directory (no {DB_NAME})")
    try:
        mode = "ro" if read_only else "rw"
        con = connect(path, f"mode={mode}", autocommit=False)
        rows = dict(con.execute("SELECT key, value FROM meta").fetchall())
    except sqlite3.DatabaseError as exc:
        raise LeagueError(f"{path}: not a league database ({exc})") from None
    if rows.get("format") != FORMAT:
        con.close()
        raise LeagueError(f"{path}: not a league database (format {rows.get('format')!r})")
    if rows.get("version") != str(VERSION):
        con.close()
        raise LeagueError(f"{path}: league version {rows.get('version')}, this evbots reads "
                          f"version {VERSION}")
    enforce_foreign_keys(con)
    task = rows.get("task", DEFAULT_TASK)
    if task != DEFAULT_TASK and not _known_task(task):
        con.close()
        raise LeagueError(f"{path}: meta task {_show(task)} is not a task of this evbots "
                          "(evbots tasks; docs/tasks.md)")
    return League(directory, con, task)


def create_league(directory: str | Path, task: str = DEFAULT_TASK) -> League:
    """Create a league in ``directory`` (new, or existing and empty) and open it; it plays
    ``task`` (recorded in ``meta`` only when it is not ``ctf``).

    Raises:
        LeagueError: ``directory`` is a file, or a non-empty directory that is not a league
            (nothing is written there).
    """
    directory = Path(directory)
    if directory.exists() and not directory.is_dir():
        raise LeagueError(f"{directory}: is a file, not a league directory")
    if directory.is_dir() and any(directory.iterdir()):
        raise LeagueError(f"{directory}: not a league directory (no {DB_NAME}) and not "
                          "empty; choose another --league")
    directory.mkdir(parents=True, exist_ok=True)
    con = connect(directory / DB_NAME, autocommit=False, foreign_keys=True)
    with con:
        con.executescript(_SCHEMA)
        con.executemany("INSERT INTO meta (key, value) VALUES (?, ?)",
                        [("format", FORMAT), ("version", str(VERSION)), ("created", _now())])
        if task != DEFAULT_TASK:
            con.execute("INSERT INTO meta (key, value) VALUES ('task', ?)", (task,))
    return League(directory, con, task)
