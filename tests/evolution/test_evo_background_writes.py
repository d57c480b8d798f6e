"""Rows and checkpoints written on a background thread: same files, rows of g before the
checkpoint past g, at most one generation behind the run, errors raised."""

from __future__ import annotations

import threading

import pytest
from evo_fakes import FakeOps, fake_play, small_config

from evbots.evolution import checkpoint, evolve
from evbots.evolution.reporters import BackgroundWriter


def test_background_checkpoints_equal_the_foreground_ones(tmp_path, monkeypatch):
    evolve(small_config(), tmp_path / "bg", fake_play, 6, quiet=True, genome_ops=FakeOps())
    monkeypatch.setattr(BackgroundWriter.__init__, "__defaults__", (False,))
    evolve(small_config(), tmp_path / "fg", fake_play, 6, quiet=True, genome_ops=FakeOps())
    for name in ("checkpoint.bin", "populations/gen_0000.bin"):
        assert (tmp_path / "bg" / name).read_bytes() == (tmp_path / "fg" / name).read_bytes()


def test_checkpoint_of_generation_g_is_written_after_its_rows_and_off_the_run_thread(
        tmp_path, monkeypatch):
    from evbots.evolution.rundb import RunDB

    seen: list[tuple[int, int | None, str]] = []
    real = checkpoint.write_checkpoint

    def spy(run_dir, state, ops, packer=None, identity=None):
        with RunDB(run_dir / "run.sqlite") as db:  # what a resume would find now
            last = db.last_generation()
        seen.append((state.generation, last, threading.current_thread().name))
        real(run_dir, state, ops, packer, identity)

    import evbots.evolution.reporters as reporters

    monkeypatch.setattr(reporters, "write_checkpoint", spy)
    evolve(small_config(), tmp_path / "run", fake_play, 4, quiet=True, genome_ops=FakeOps())
    assert [g for g, _, _ in seen] == [1, 2, 3, 4]  # the state after each generation
    assert all(t == "evbots-writer" for _, _, t in seen)
    # the checkpoint moving past generation g starts after g's rows were committed
    assert all(last is not None and last >= g - 1 for g, last, _ in seen)
    state = checkpoint.read_checkpoint(tmp_path / "run", FakeOps())
    assert state is not None and state.generation == 4  # end waited for the last write


def test_an_error_in_a_background_write_is_raised_in_the_run(tmp_path, monkeypatch):
    import evbots.evolution.reporters as reporters

    def broken(*args, **kwargs):
        raise OSError("disk full")

    monkeypatch.setattr(reporters, "write_checkpoint", broken)
    with pytest.raises(OSError, match="disk full"):
        evolve(small_config(), tmp_path / "run", fake_play, 3, quiet=True,
               genome_ops=FakeOps())


def _spy_writes(monkeypatch, run_dir, events, row_delay=0.0):
    """Record every row and checkpoint write with what a resume would find on disk."""
    import time

    import evbots.evolution.reporters as reporters
    from evbots.evolution.rundb import RunDB

    real_rows = RunDB.write_generation
    real_ckpt = checkpoint.write_checkpoint

    def rows(self, row, individuals, best):
        time.sleep(row_delay)
        on_disk = checkpoint.read_checkpoint(run_dir, FakeOps())
        events.append(("rows", row["generation"], None if on_disk is None
                       else on_disk.generation, threading.current_thread().name))
        real_rows(self, row, individuals, best)

    def ckpt(run_dir_, state, ops, packer=None, identity=None):
        with RunDB(run_dir / "run.sqlite") as db:
            last = db.last_generation()
        events.append(("checkpoint", state.generation, last,
                       threading.current_thread().name))
        real_ckpt(run_dir_, state, ops, packer, identity)

    monkeypatch.setattr(RunDB, "write_generation", rows)
    monkeypatch.setattr(reporters, "write_checkpoint", ckpt)


def test_rows_of_g_then_the_checkpoint_past_g_in_order_on_one_writer_thread(
        tmp_path, monkeypatch):
    events: list[tuple[str, int, int | None, str]] = []
    _spy_writes(monkeypatch, tmp_path / "run", events)
    evolve(small_config(), tmp_path / "run", fake_play, 4, quiet=True, genome_ops=FakeOps())
    assert [(kind, g) for kind, g, _, _ in events] == [
        ("rows", 0), ("checkpoint", 1), ("rows", 1), ("checkpoint", 2),
        ("rows", 2), ("checkpoint", 3), ("rows", 3), ("checkpoint", 4)]
    assert {t for *_, t in events} == {"evbots-writer"}
    for kind, g, on_disk, _ in events:
        if kind == "rows":  # g's rows are written while the checkpoint continues from g
            assert on_disk == (None if g == 0 else g)
        else:  # the checkpoint continuing from g is written when rows end at g - 1
            assert on_disk == g - 1
    # so a run killed at any moment has rows up to the checkpoint's generation or the one
    # before it, both of which resume accepts


def test_the_run_is_never_more_than_one_generation_ahead_of_its_writes(
        tmp_path, monkeypatch):
    from evbots.evolution.rundb import RunDB

    run_dir = tmp_path / "run"
    events: list[tuple[str, int, int | None, str]] = []
    _spy_writes(monkeypatch, run_dir, events, row_delay=0.15)  # writes slower than games
    seen: list[tuple[int | None, int | None]] = []

    def play(*args, **kwargs):  # one tournament per generation: one call per generation
        on_disk = checkpoint.read_checkpoint(run_dir, FakeOps())
        with RunDB(run_dir / "run.sqlite") as db:
            seen.append((None if on_disk is None else on_disk.generation,
                         db.last_generation()))
        return fake_play(*args, **kwargs)

    evolve(small_config(), run_dir, play, 6, quiet=True, genome_ops=FakeOps())
    assert len(seen) == 6
    for g, (ckpt_gen, last_row) in enumerate(seen):
        # while g plays, the writer may still write g - 1 (rows, then the checkpoint of
        # g), never anything earlier
        if g >= 2:
            assert ckpt_gen is not None and ckpt_gen >= g - 1, (g, ckpt_gen)
            assert last_row is not None and last_row >= g - 2, (g, last_row)


def test_a_failed_row_write_stops_the_checkpoint_past_it_and_the_run_resumes_exactly(
        tmp_path, monkeypatch):
    import sqlite3

    from evbots.evolution import resume
    from evbots.evolution.rundb import RunDB

    evolve(small_config(), tmp_path / "ref", fake_play, 6, quiet=True, genome_ops=FakeOps())
    real = RunDB.write_generation

    def failing(self, row, individuals, best):
        if row["generation"] == 2:
            raise sqlite3.OperationalError("disk I/O error")
        real(self, row, individuals, best)

    monkeypatch.setattr(RunDB, "write_generation", failing)
    with pytest.raises(sqlite3.OperationalError, match="disk I/O error"):
        evolve(small_config(), tmp_path / "run", fake_play, 6, quiet=True,
               genome_ops=FakeOps())
    state = checkpoint.read_checkpoint(tmp_path / "run", FakeOps())
    assert state is not None and state.generation == 2  # not moved past the lost rows
    with RunDB(tmp_path / "run" / "run.sqlite") as db:
        assert db.last_generation() == 1
    monkeypatch.setattr(RunDB, "write_generation", real)
    resume(tmp_path / "run", fake_play, 6, quiet=True, genome_ops=FakeOps())
    for name in ("checkpoint.bin", "populations/gen_0000.bin", "populations/gen_0005.bin"):
        assert (tmp_path / "run" / name).read_bytes() == \
            (tmp_path / "ref" / name).read_bytes()
    with RunDB(tmp_path / "run" / "run.sqlite") as a, \
            RunDB(tmp_path / "ref" / "run.sqlite") as b:
        assert a.generations(include_timing=False) == b.generations(include_timing=False)
        assert a.individuals() == b.individuals()
