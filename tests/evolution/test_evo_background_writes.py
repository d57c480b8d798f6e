"""Checkpoints written on a background thread: same files, same order, errors raised."""

from __future__ import annotations

import threading

import pytest
from evo_fakes import FakeOps, fake_play, small_config

from evbots.evolution import checkpoint, evolve
from evbots.evolution.reporters import CheckpointReporter


def test_background_checkpoints_equal_the_foreground_ones(tmp_path, monkeypatch):
    evolve(small_config(), tmp_path / "bg", fake_play, 6, quiet=True, genome_ops=FakeOps())
    monkeypatch.setattr(CheckpointReporter.__init__, "__defaults__", (False,))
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
    assert all(t == "evbots-checkpoint" for _, _, t in seen)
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
