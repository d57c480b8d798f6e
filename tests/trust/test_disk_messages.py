"""A full or failing disk is said as it is (issue 25): the line names the path, says what
happened and how to continue (``evbots resume DIR`` for a run), and never calls an intact
run database corrupt (docs/limits.md)."""

from __future__ import annotations

import errno
import sqlite3

import pytest
from test_one_line_errors import invoke, one_line

import evbots.evolution.rundb as rundb
from evbots.evolution.rundb import RunDB


@pytest.fixture
def run(tmp_path, tiny, fake_engine):
    out = tmp_path / "run"
    assert (
        invoke("evolve", "--config", tiny, "--out", out, "--quiet", "--generations", 2).exit_code
        == 0
    )
    return out


@pytest.mark.parametrize("message", ["disk I/O error", "database or disk is full"])
def test_an_io_fault_reading_an_intact_run_is_not_called_corrupt(run, monkeypatch, message):
    def failing(path):
        raise sqlite3.OperationalError(message)

    monkeypatch.setattr(rundb, "_connect_read_only", failing)
    line = one_line(invoke("runs", "show", run))
    assert line.startswith(f"error: {run / 'run.sqlite'}: ")
    assert message in line
    assert "corrupt" not in line and "not a readable evbots run database" not in line
    assert "free some space" in line


def test_a_foreign_file_is_still_called_not_an_evbots_run_database(run):
    for p in run.glob("run.sqlite*"):
        p.unlink()
    (run / "run.sqlite").write_bytes(b"this is not a database" * 100)
    line = one_line(invoke("runs", "show", run))
    assert line.startswith(f"error: {run / 'run.sqlite'}: not an evbots run database")


def test_a_full_disk_while_evolving_names_the_run_and_says_resume(
    tmp_path, tiny, fake_engine, monkeypatch
):
    real = RunDB.write_generation
    out = tmp_path / "run"

    def full(self, row, individuals, best):  # runs on the run's writer thread
        if row["generation"] == 2:
            raise OSError(errno.ENOSPC, "No space left on device")  # no file name
        real(self, row, individuals, best)

    monkeypatch.setattr(RunDB, "write_generation", full)
    line = one_line(invoke("evolve", "--config", tiny, "--out", out, "--quiet"))
    assert line == (
        f"error: {out}: no space left on device; every finished generation "
        f"is saved. Free some space, then continue with: evbots resume {out}"
    )
    assert one_line(invoke("resume", out, "--quiet")).endswith(f"evbots resume {out}")


def test_a_full_sqlite_database_while_evolving_says_resume_too(
    tmp_path, tiny, fake_engine, monkeypatch
):
    real = RunDB.write_generation
    out = tmp_path / "run"

    def full(self, row, individuals, best):
        if row["generation"] == 1:
            raise sqlite3.OperationalError("database or disk is full")
        real(self, row, individuals, best)

    monkeypatch.setattr(RunDB, "write_generation", full)
    line = one_line(invoke("evolve", "--config", tiny, "--out", out, "--quiet"))
    assert line.startswith(
        f"error: {out}: no space left on device (database or disk is "
        "full); every finished generation is saved."
    )
    assert "corrupt" not in line
