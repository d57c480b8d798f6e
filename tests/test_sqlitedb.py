"""The one home of SQLite plumbing (evbots.sqlitedb, issue 28): what each way of
connecting sets, and the transactions the run and study databases write with."""

from __future__ import annotations

import sqlite3

import pytest

from evbots.sqlitedb import (
    BUSY_TIMEOUT_S,
    columns,
    connect,
    has_live_wal,
    has_table,
    immediate,
    is_disk_fault,
)


def _pragma(con: sqlite3.Connection, name: str):
    return con.execute(f"PRAGMA {name}").fetchone()[0]


def test_a_writer_with_wal_journals_ahead_and_syncs_every_commit(tmp_path):
    con = connect(tmp_path / "a.sqlite", any_thread=True, wal=True)
    assert _pragma(con, "journal_mode") == "wal"
    assert _pragma(con, "synchronous") == 2  # FULL
    assert con.isolation_level is None and _pragma(con, "foreign_keys") == 0
    con.close()


def test_the_busy_timeout_is_sqlite3s_default_of_five_seconds(tmp_path):
    assert BUSY_TIMEOUT_S == 5.0
    con = connect(tmp_path / "a.sqlite")
    assert _pragma(con, "busy_timeout") == 5000
    con.close()


def test_implicit_transactions_and_foreign_keys_when_asked(tmp_path):
    con = connect(tmp_path / "a.sqlite", autocommit=False, foreign_keys=True)
    assert con.isolation_level == "" and _pragma(con, "foreign_keys") == 1
    assert _pragma(con, "journal_mode") == "delete"
    con.close()


def test_a_read_only_uri_creates_nothing_and_refuses_writes(tmp_path):
    with pytest.raises(sqlite3.OperationalError):
        connect(tmp_path / "none.sqlite", "mode=ro").execute("SELECT 1")
    assert list(tmp_path.iterdir()) == []
    path = tmp_path / "a.sqlite"
    connect(path).execute("CREATE TABLE t (x INTEGER)")
    con = connect(path, "mode=ro")
    with pytest.raises(sqlite3.OperationalError, match="readonly"):
        con.execute("INSERT INTO t VALUES (1)")
    con.close()


def test_immediate_commits_the_block_or_rolls_all_of_it_back(tmp_path):
    con = connect(tmp_path / "a.sqlite")
    con.execute("CREATE TABLE t (x INTEGER PRIMARY KEY)")
    with immediate(con):
        con.execute("INSERT INTO t VALUES (1)")
    with pytest.raises(sqlite3.IntegrityError), immediate(con):
        con.execute("INSERT INTO t VALUES (2)")
        con.execute("INSERT INTO t VALUES (1)")
    assert con.execute("SELECT x FROM t").fetchall() == [(1,)]
    assert not con.in_transaction


def test_columns_and_tables_of_a_database(tmp_path):
    con = connect(tmp_path / "a.sqlite")
    con.execute("CREATE TABLE t (x INTEGER, y TEXT)")
    assert columns(con, "t") == {"x", "y"} and columns(con, "u") == set()
    assert has_table(con, "t") and not has_table(con, "u")


def test_a_live_wal_is_a_non_empty_one(tmp_path):
    path = tmp_path / "a.sqlite"
    assert not has_live_wal(path)
    (tmp_path / "a.sqlite-wal").write_bytes(b"")
    assert not has_live_wal(path)
    (tmp_path / "a.sqlite-wal").write_bytes(b"x")
    assert has_live_wal(path)


def test_disk_faults_are_a_full_or_failing_disk_only():
    assert is_disk_fault(sqlite3.OperationalError("database or disk is full"))
    assert is_disk_fault(sqlite3.OperationalError("disk I/O error"))
    assert not is_disk_fault(sqlite3.DatabaseError("file is not a database"))
