"""The one home of evbots' SQLite plumbing: connections, transactions, table checks.

Three stores keep their tables in SQLite, each with its own schema and queries beside it:
the run database ``run.sqlite`` (:mod:`evbots.evolution.rundb`, docs/evolution.md), the
study database ``study.sqlite`` (:mod:`evbots.studies.studydb`, docs/studies.md) and the
league database ``league.sqlite`` (:mod:`evbots.league.db`, docs/league.md). How they
connect is written here once:

* the busy timeout (:data:`BUSY_TIMEOUT_S`, how long a connection waits for another
  process's lock before it reports ``database is locked``);
* read-only and read-write opening through a ``file:`` URI (``mode=ro``, ``mode=rw``,
  ``immutable=1``), so that a reader creates nothing in the folder it reads;
* the journal of a durable writer (:data:`DURABLE_WAL`: write-ahead log, one fsync per
  commit, every commit durable);
* foreign keys, which SQLite leaves off unless each connection turns them on;
* ``BEGIN IMMEDIATE`` transactions (:func:`immediate`) for connections in autocommit mode;
* the table and column checks that let a store read a file written before a column or
  table was added (:func:`columns`, :func:`has_table`), and SQLite's full-or-failing-disk
  errors (:func:`is_disk_fault`).
"""

from __future__ import annotations

import sqlite3
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

__all__ = ["BUSY_TIMEOUT_S", "DURABLE_WAL", "connect", "enforce_foreign_keys", "immediate",
           "columns", "has_table", "has_live_wal", "is_disk_fault"]

#: Seconds a connection waits for another's lock (sqlite3's own default, which every
#: store has always used).
BUSY_TIMEOUT_S = 5.0
#: A durable writer's journal (the run's writer): WAL needs one fsync per committed
#: generation where a rollback journal needs three; ``synchronous=FULL`` makes every
#: commit durable before the checkpoint written after it.
DURABLE_WAL = ("PRAGMA journal_mode=WAL", "PRAGMA synchronous=FULL")


def connect(path: str | Path, query: str | None = None, *, autocommit: bool = True,
            any_thread: bool = False, wal: bool = False,
            foreign_keys: bool = False) -> sqlite3.Connection:
    """A connection to the database file ``path``.

    Args:
        path: the database file.
        query: None to open ``path`` itself (creating it if it is not there), else the
            query of a ``file:`` URI such as ``"mode=ro"``, ``"mode=rw"`` or
            ``"immutable=1"`` (nothing is created).
        autocommit: True: no implicit transactions (``isolation_level=None``; the store
            writes with :func:`immediate`); False: Python's implicit transactions, ended
            by ``with con:``.
        any_thread: the connection may be used by a thread other than the one that
            opened it (never by two at once: the caller's promise).
        wal: set :data:`DURABLE_WAL` (a writer's connection).
        foreign_keys: enforce ``REFERENCES`` constraints.
    """
    target = str(path) if query is None else f"{Path(path).resolve().as_uri()}?{query}"
    # "" is Python's default (a plain BEGIN), which typeshed's Literal leaves out
    con = sqlite3.connect(target, timeout=BUSY_TIMEOUT_S, uri=query is not None,
                          isolation_level=None if autocommit else "",  # type: ignore[arg-type]
                          check_same_thread=not any_thread)
    for pragma in DURABLE_WAL if wal else ():
        con.execute(pragma)
    if foreign_keys:
        enforce_foreign_keys(con)
    return con


def enforce_foreign_keys(con: sqlite3.Connection) -> None:
    """Turn on the ``REFERENCES`` checks (SQLite leaves them off on every new connection;
    a store that checks what it opens before trusting it turns them on afterwards)."""
    con.execute("PRAGMA foreign_keys = ON")


@contextmanager
def immediate(con: sqlite3.Connection) -> Iterator[sqlite3.Connection]:
    """One ``BEGIN IMMEDIATE`` transaction on an autocommit connection: committed when
    the block ends, rolled back (and the error raised again) when it raises."""
    con.execute("BEGIN IMMEDIATE")
    try:
        yield con
    except BaseException:
        con.execute("ROLLBACK")
        raise
    con.execute("COMMIT")


def columns(con: sqlite3.Connection, table: str) -> set[str]:
    """The names of ``table``'s columns (none when there is no such table)."""
    return {r[1] for r in con.execute(f"PRAGMA table_info({table})")}


def has_table(con: sqlite3.Connection, table: str) -> bool:
    """Whether the database has a table called ``table``."""
    return con.execute("SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = ?",
                       (table,)).fetchone() is not None


def has_live_wal(path: str | Path) -> bool:
    """Whether a writer's non-empty ``-wal`` lies beside ``path`` (a live writer, whose
    latest commits a reader sees only by joining it)."""
    wal = Path(f"{path}-wal")
    return wal.is_file() and wal.stat().st_size > 0


def is_disk_fault(exc: BaseException) -> bool:
    """Whether SQLite error ``exc`` is the disk's (full, failing), not the file's."""
    name = getattr(exc, "sqlite_errorname", None) or ""
    return name.startswith(("SQLITE_FULL", "SQLITE_IOERR")) or str(exc) in (
        "disk I/O error", "database or disk is full")
