"""The run database ``run.sqlite`` (docs/evolution.md).

Tables (one transaction per generation, so a killed run never leaves half a generation):

``generations`` — one row per generation:
    ``generation, world, world_index, world_changed`` (this generation's result moved the
    population on), ``fitness_best, fitness_mean, fitness_worst``, ``wins`` (focal wins per
    tournament, mean over the generation's tournaments), ``wins_total``, ``wins_rolling``
    (the rolling mean of dissertation 5.3.1), ``mode2_share`` (share of
    individual-tournaments scored by mode 2), ``neurons_mean, connections_mean``,
    ``neuron_age_mean`` (mean over all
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
    (``GenomeOps.dumps([genome])``), for "best of generation g" controllers. A genome
    that was already the best of an earlier generation (the elite stayed or became the
    best again: the same ``best_id``, the same bytes) is stored once; later rows hold the
    reference ``b"EVBOTS-SAME" + u32 generation`` of its first row instead
    (:data:`SAME_AS`, resolved by :meth:`RunDB.best_genome`).
"""

from __future__ import annotations

import json
import os
import sqlite3
import struct
from pathlib import Path
from typing import Any

from evbots.sqlitedb import columns, connect, has_live_wal, immediate, is_disk_fault

__all__ = ["DB_NAME", "TIMING_COLUMNS", "RunDB", "RunDBError", "GENERATION_COLUMNS",
           "DIAGNOSTIC_COLUMNS", "SAME_AS"]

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
    ("protected_children", "INTEGER"),
    ("discarded_share", "REAL"),
    ("inactive_share", "REAL"),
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
#: Prefix of a ``best_genomes`` row that refers to an earlier row holding the same bytes.
SAME_AS = b"EVBOTS-SAME"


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
    """A read-only connection that creates nothing beside the database: ``mode=ro`` only
    while a writer's non-empty ``-wal`` is there to be joined (a live run, in a folder
    this process can write, where SQLite keeps the WAL index), else ``immutable`` (read
    as it is; a finished run has no WAL, and ``mode=ro`` would leave ``-wal`` and ``-shm``
    behind in its folder)."""
    if has_live_wal(path) and _writable(path.parent):
        try:
            return connect(path, "mode=ro")
        except sqlite3.OperationalError:
            pass
    return connect(path, "immutable=1")


def describe_sqlite_error(path: Path, exc: sqlite3.Error) -> str:
    """One line for a database ``path`` SQLite could not read: a full or failing disk is
    said as such (the file is intact: never "corrupt"), a foreign or damaged file too."""
    text = str(exc)
    name = getattr(exc, "sqlite_errorname", None) or ""
    if is_disk_fault(exc):
        return (f"{path}: cannot be read ({text}): the disk is full or failing, the file "
                "was not changed; free some space and run the command again")
    if name in ("SQLITE_NOTADB", "SQLITE_CORRUPT") or "not a database" in text \
            or "malformed" in text or "no such table" in text:
        return f"{path}: not an evbots run database, or a damaged one ({text})"
    return f"{path}: cannot be opened ({text})"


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
                # the run hands the connection to its writer thread and does not use it
                # until that thread is done (reporters.BackgroundWriter): never at once
                # WAL: one fsync per committed generation (sqlitedb.DURABLE_WAL)
                self.conn = connect(path, any_thread=True, wal=True)
                with immediate(self.conn):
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
            if create and is_disk_fault(exc):  # the writer: the caller says how to go on
                raise
            raise RunDBError(describe_sqlite_error(path, exc)) from None

    def _generation_columns(self) -> set[str]:
        return columns(self.conn, "generations")

    @classmethod
    def open_read_only(cls, path: Path) -> RunDB:
        """A connection that never writes into the run's folder (for viewers such as
        ``evbots serve``).

        A live run's writer keeps ``run.sqlite-wal`` and ``-shm`` beside the database,
        with the generations not yet checkpointed in the WAL: a read-only connection joins
        them (it must, to see those generations; it touches only the shared ``-shm``
        index). Every other database is opened ``immutable``, which creates and changes
        nothing: a finished run has neither file (closing the writer checkpoints and
        removes them), and a 0-byte ``-wal`` (left by a plain read-only reader such as
        ``evbots play`` after its writer had finished) holds nothing to see.

        Raises:
            FileNotFoundError: no database; RunDBError: not a readable run database.
        """
        path = Path(path)
        if not path.is_file():
            raise FileNotFoundError(f"{path}: no run database")
        mode = "ro" if has_live_wal(path) else "ro&immutable=1"
        obj = cls.__new__(cls)
        obj.path = path
        try:
            obj.conn = connect(path, f"mode={mode}")
            obj.conn.execute("SELECT COUNT(*) FROM generations").fetchone()
        except sqlite3.Error as exc:
            if getattr(obj, "conn", None) is not None:
                obj.conn.close()
            raise RunDBError(f"{path}: not a readable evbots run database ({exc})") from None
        return obj

    def __enter__(self) -> RunDB:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        self.conn.close()

    def write_generation(self, row: dict[str, Any], individuals: list[dict[str, Any]],
                         best_genome: bytes) -> None:
        """Insert one generation's rows in one transaction."""
        gcols = [n for n, _ in GENERATION_COLUMNS]
        icols = [n for n, _ in INDIVIDUAL_COLUMNS]
        first = self._first_row_of(int(row["best_id"]), int(row["generation"]), best_genome)
        stored = best_genome if first is None else SAME_AS + struct.pack("<I", first)
        with immediate(self.conn):
            self.conn.execute(
                f"INSERT INTO generations ({', '.join(gcols)}) VALUES "
                f"({', '.join('?' * len(gcols))})", [row[c] for c in gcols])
            self.conn.executemany(
                f"INSERT INTO individuals ({', '.join(icols)}) VALUES "
                f"({', '.join('?' * len(icols))})",
                [[ind[c] for c in icols] for ind in individuals])
            self.conn.execute("INSERT INTO best_genomes VALUES (?, ?)",
                              (row["generation"], stored))

    def truncate(self, generation: int) -> int:
        """Delete every row of ``generation`` and later; return how many generations."""
        with immediate(self.conn):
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

    def _first_row_of(self, best_id: int, generation: int, genome: bytes) -> int | None:
        """The earlier generation whose best had this id and holds these very bytes."""
        row = self.conn.execute(
            "SELECT b.generation, b.genome FROM generations g JOIN best_genomes b "
            "ON b.generation = g.generation WHERE g.best_id = ? AND g.generation < ? "
            "AND length(b.genome) > 0 AND substr(b.genome, 1, ?) != ? "
            "ORDER BY b.generation LIMIT 1",
            (best_id, generation, len(SAME_AS), SAME_AS)).fetchone()
        return int(row[0]) if row is not None and bytes(row[1]) == genome else None

    def best_genome(self, generation: int | None = None) -> tuple[int, bytes] | None:
        """(generation, serialised genome) of the given or the last generation."""
        if generation is None:
            row = self.conn.execute("SELECT generation, genome FROM best_genomes "
                                    "ORDER BY generation DESC LIMIT 1").fetchone()
        else:
            row = self.conn.execute("SELECT generation, genome FROM best_genomes "
                                    "WHERE generation = ?", (generation,)).fetchone()
        if row is None:
            return None
        data = bytes(row[1])
        if not data:  # written by an earlier evbots: "as the generation before"
            prev = self.conn.execute("SELECT genome FROM best_genomes WHERE generation < ? "
                                     "AND length(genome) > 0 ORDER BY generation DESC "
                                     "LIMIT 1", (row[0],)).fetchone()
            data = b"" if prev is None else bytes(prev[0])
        if data.startswith(SAME_AS):
            (first,) = struct.unpack_from("<I", data, len(SAME_AS))
            ref = self.conn.execute("SELECT genome FROM best_genomes WHERE generation = ?",
                                    (first,)).fetchone()
            if ref is None:
                raise ValueError(f"{self.path}: best genome of generation {row[0]} refers "
                                 f"to generation {first}, which has none")
            data = bytes(ref[0])
        return int(row[0]), data
