"""The run database ``run.sqlite`` (SPEC 9.6).

Tables (one transaction per generation, so a killed run never leaves half a generation):

``generations`` — one row per generation:
    ``generation, world, world_index, world_changed`` (this generation's result moved the
    population on), ``fitness_best, fitness_mean, fitness_worst``, ``wins`` (focal wins per
    tournament, mean over the generation's tournaments), ``wins_total``, ``wins_rolling``
    (the rolling mean of SPEC 9.4), ``mode2_share`` (share of individual-tournaments scored
    by mode 2), ``neurons_mean, connections_mean``, ``neuron_age_mean`` (mean over all
    evolvable neurons of generation − birth generation), ``distinct_lineages``,
    ``mutations_total`` and ``mutations`` (JSON counts by kind, of the offspring bred from
    this generation), ``best_id, best_lineage``, and ``seconds`` (wall clock; the only
    column that differs between identical runs, see :data:`TIMING_COLUMNS`); then the
    diagnostics of docs/diagnostics.md (7.3.1; :data:`DIAGNOSTIC_COLUMNS`, NULL where not
    measured): ``oor_share`` and ``blocked_share`` (population means over the individuals'
    own games), ``max_abs_command`` (largest |raw wheel command| of any game of the
    generation), ``sensor_dependence`` (of the fittest network, NULL when the engine has no
    probe), ``m_term_min, m_term_max, m_term_std`` and ``s_term_min, s_term_max,
    s_term_std`` (spread across the population of each individual's mean m and s terms of
    eq 5.2, as its fitness reading computes them), ``best_neurons, best_connections``
    (size of the fittest network).
``individuals`` — one row per individual and generation:
    ``generation, idx, id, lineage, parent, born, fitness, mode2_fraction, wins, neurons,
    connections``.
``best_genomes`` — ``generation, genome``: the fittest genome of every generation
    (``GenomeOps.dumps([genome])``), for "best of generation g" controllers.
"""

from __future__ import annotations

import json
import os
import sqlite3
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

__all__ = ["DB_NAME", "TIMING_COLUMNS", "RunDB", "RunDBError", "GENERATION_COLUMNS",
           "DIAGNOSTIC_COLUMNS"]

DB_NAME = "run.sqlite"
#: Columns that measure wall-clock time (excluded when comparing runs).
TIMING_COLUMNS = ("seconds",)

GENERATION_COLUMNS: tuple[tuple[str, str], ...] = (
    ("generation", "INTEGER PRIMARY KEY"),
    ("world", "TEXT NOT NULL"),
    ("world_index", "INTEGER NOT NULL"),
    ("world_changed", "INTEGER NOT NULL"),
    ("fitness_best", "REAL NOT NULL"),
    ("fitness_mean", "REAL NOT NULL"),
    ("fitness_worst", "REAL NOT NULL"),
    ("wins", "REAL NOT NULL"),
    ("wins_total", "INTEGER NOT NULL"),
    ("wins_rolling", "REAL NOT NULL"),
    ("mode2_share", "REAL NOT NULL"),
    ("neurons_mean", "REAL NOT NULL"),
    ("connections_mean", "REAL NOT NULL"),
    ("neuron_age_mean", "REAL NOT NULL"),
    ("distinct_lineages", "INTEGER NOT NULL"),
    ("mutations_total", "INTEGER NOT NULL"),
    ("mutations", "TEXT NOT NULL"),
    ("best_id", "INTEGER NOT NULL"),
    ("best_lineage", "INTEGER NOT NULL"),
    ("seconds", "REAL NOT NULL"),
)
#: Per-generation diagnostics (docs/diagnostics.md), added after the first schema: nullable,
#: so databases written before them still read (their values are None) and resume adds them.
DIAGNOSTIC_COLUMNS: tuple[tuple[str, str], ...] = (
    ("oor_share", "REAL"),
    ("blocked_share", "REAL"),
    ("max_abs_command", "REAL"),
    ("sensor_dependence", "REAL"),
    ("m_term_min", "REAL"),
    ("m_term_max", "REAL"),
    ("m_term_std", "REAL"),
    ("s_term_min", "REAL"),
    ("s_term_max", "REAL"),
    ("s_term_std", "REAL"),
    ("best_neurons", "INTEGER"),
    ("best_connections", "INTEGER"),
)
GENERATION_COLUMNS = GENERATION_COLUMNS + DIAGNOSTIC_COLUMNS
INDIVIDUAL_COLUMNS: tuple[tuple[str, str], ...] = (
    ("generation", "INTEGER NOT NULL"),
    ("idx", "INTEGER NOT NULL"),
    ("id", "INTEGER NOT NULL"),
    ("lineage", "INTEGER NOT NULL"),
    ("parent", "INTEGER NOT NULL"),
    ("born", "INTEGER NOT NULL"),
    ("fitness", "REAL NOT NULL"),
    ("mode2_fraction", "REAL NOT NULL"),
    ("wins", "INTEGER NOT NULL"),
    ("neurons", "INTEGER NOT NULL"),
    ("connections", "INTEGER NOT NULL"),
)
_TABLES = ("generations", "individuals", "best_genomes")


def _create_sql() -> list[str]:
    gen = ", ".join(f"{n} {t}" for n, t in GENERATION_COLUMNS)
    ind = ", ".join(f"{n} {t}" for n, t in INDIVIDUAL_COLUMNS)
    return [
        f"CREATE TABLE IF NOT EXISTS generations ({gen})",
        f"CREATE TABLE IF NOT EXISTS individuals ({ind}, PRIMARY KEY (generation, idx))",
        "CREATE TABLE IF NOT EXISTS best_genomes (generation INTEGER PRIMARY KEY, "
        "genome BLOB NOT NULL)",
        "CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL)",
        "INSERT OR IGNORE INTO meta VALUES ('schema', '1')",
    ]


def _writable(folder: Path) -> bool:
    return os.access(folder, os.W_OK)


def _connect_read_only(path: Path) -> sqlite3.Connection:
    """A read-only connection. In a folder this process cannot write, SQLite cannot create
    the WAL index a WAL database needs, so the file is opened as immutable (read as it is,
    no -shm or -wal created)."""
    uri = path.resolve().as_uri()
    if _writable(path.parent):
        try:
            return sqlite3.connect(f"{uri}?mode=ro", uri=True, isolation_level=None)
        except sqlite3.OperationalError:
            pass
    return sqlite3.connect(f"{uri}?immutable=1", uri=True, isolation_level=None)


class RunDBError(RuntimeError):
    """A run database is corrupt, unreadable or not an evbots database (one line)."""


class RunDB:
    """A connection to a run's database (a context manager)."""

    def __init__(self, path: Path, create: bool = False) -> None:
        """Open for writing (``create``: the run's writer) or read-only (everyone else).

        Readers open the file read-only (SQLite ``mode=ro``), so a run can be read from a
        read-only directory or while its writer runs. A file that is not a readable
        evbots database is a :class:`RunDBError` naming it.
        """
        path = Path(path)
        if not create and not path.exists():
            raise FileNotFoundError(f"{path}: no run database")
        self.path = path
        try:
            if create:
                self.conn = sqlite3.connect(path, isolation_level=None)
                # WAL: one fsync per committed generation (a rollback journal needs
                # three); FULL keeps every commit durable before the checkpoint after it
                self.conn.execute("PRAGMA journal_mode=WAL")
                self.conn.execute("PRAGMA synchronous=FULL")
                with self._transaction():
                    for sql in _create_sql():
                        self.conn.execute(sql)
                    have = self._generation_columns()
                    for name, kind in DIAGNOSTIC_COLUMNS:  # an older run being resumed
                        if name not in have:
                            self.conn.execute(
                                f"ALTER TABLE generations ADD COLUMN {name} {kind}")
            else:
                self.conn = _connect_read_only(path)
            self.conn.execute("SELECT COUNT(*) FROM generations").fetchone()
        except sqlite3.Error as exc:
            raise RunDBError(f"{path}: not a readable evbots run database ({exc})") from None

    def _generation_columns(self) -> set[str]:
        return {r[1] for r in self.conn.execute("PRAGMA table_info(generations)")}

    def __enter__(self) -> RunDB:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        self.conn.close()

    @contextmanager
    def _transaction(self) -> Iterator[None]:
        self.conn.execute("BEGIN IMMEDIATE")
        try:
            yield
        except BaseException:
            self.conn.execute("ROLLBACK")
            raise
        self.conn.execute("COMMIT")

    def write_generation(self, row: dict[str, Any], individuals: list[dict[str, Any]],
                         best_genome: bytes) -> None:
        """Insert one generation's rows in one transaction."""
        gcols = [n for n, _ in GENERATION_COLUMNS]
        icols = [n for n, _ in INDIVIDUAL_COLUMNS]
        with self._transaction():
            self.conn.execute(
                f"INSERT INTO generations ({', '.join(gcols)}) VALUES "
                f"({', '.join('?' * len(gcols))})", [row[c] for c in gcols])
            self.conn.executemany(
                f"INSERT INTO individuals ({', '.join(icols)}) VALUES "
                f"({', '.join('?' * len(icols))})",
                [[ind[c] for c in icols] for ind in individuals])
            self.conn.execute("INSERT INTO best_genomes VALUES (?, ?)",
                              (row["generation"], best_genome))

    def truncate(self, generation: int) -> int:
        """Delete every row of ``generation`` and later; return how many generations."""
        with self._transaction():
            n = self.conn.execute("SELECT COUNT(*) FROM generations WHERE generation >= ?",
                                  (generation,)).fetchone()[0]
            for t in _TABLES:
                self.conn.execute(f"DELETE FROM {t} WHERE generation >= ?", (generation,))
        return int(n)

    def last_generation(self) -> int | None:
        v = self.conn.execute("SELECT MAX(generation) FROM generations").fetchone()[0]
        return None if v is None else int(v)

    def generations(self, include_timing: bool = True) -> list[dict[str, Any]]:
        """Every generation row, in order, ``mutations`` decoded; diagnostic columns a
        database written before them lacks are None."""
        have = self._generation_columns()
        cols = [n for n, _ in GENERATION_COLUMNS
                if (include_timing or n not in TIMING_COLUMNS) and n in have]
        missing = [n for n, _ in GENERATION_COLUMNS
                   if (include_timing or n not in TIMING_COLUMNS) and n not in have]
        cur = self.conn.execute(f"SELECT {', '.join(cols)} FROM generations "
                                "ORDER BY generation")
        out = []
        for values in cur:
            rec = dict(zip(cols, values, strict=True))
            rec.update(dict.fromkeys(missing))
            rec["mutations"] = json.loads(rec["mutations"])
            rec["world_changed"] = bool(rec["world_changed"])
            out.append(rec)
        return out

    def individuals(self, generation: int | None = None) -> list[dict[str, Any]]:
        cols = [n for n, _ in INDIVIDUAL_COLUMNS]
        sql = f"SELECT {', '.join(cols)} FROM individuals"
        args: tuple[Any, ...] = ()
        if generation is not None:
            sql += " WHERE generation = ?"
            args = (generation,)
        cur = self.conn.execute(sql + " ORDER BY generation, idx", args)
        return [dict(zip(cols, v, strict=True)) for v in cur]

    def best_genome(self, generation: int | None = None) -> tuple[int, bytes] | None:
        """(generation, serialised genome) of the given or the last generation."""
        if generation is None:
            row = self.conn.execute("SELECT generation, genome FROM best_genomes "
                                    "ORDER BY generation DESC LIMIT 1").fetchone()
        else:
            row = self.conn.execute("SELECT generation, genome FROM best_genomes "
                                    "WHERE generation = ?", (generation,)).fetchone()
        return None if row is None else (int(row[0]), bytes(row[1]))
