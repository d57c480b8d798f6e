"""Free space is checked before the work (issue 25): ``evolve`` and ``resume`` refuse at the
start, and a run before each checkpoint write, when the run's folder has not room for the
next checkpoint; one line naming the folder, the bytes needed and free and how to go on,
exit 2, and no file changed (docs/limits.md)."""

from __future__ import annotations

import re
import shutil
from collections import namedtuple

import pytest
from test_one_line_errors import invoke, one_line

from evbots.evolution.checkpoint import CHECKPOINT_NAME, read_checkpoint
from evbots.fileio import SPACE_MARGIN, NotEnoughSpace, check_free_space

Usage = namedtuple("Usage", "total used free")


def _free(monkeypatch, free_of):
    """``shutil.disk_usage`` (as evbots.fileio calls it) reports ``free_of(folder)``."""
    monkeypatch.setattr(shutil, "disk_usage", lambda folder: Usage(10**12, 0, free_of(folder)))


def _files(folder):
    return {p: p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def test_check_free_space_names_the_folder_the_bytes_needed_and_free(tmp_path, monkeypatch):
    _free(monkeypatch, lambda folder: 5000)
    with pytest.raises(NotEnoughSpace) as info:
        check_free_space(tmp_path / "new" / "run" / "checkpoint.bin", 1234, "checkpoint.bin")
    assert info.value.strerror == (f"not enough free space in {tmp_path} for checkpoint.bin "
                                   f"(about {1234 + SPACE_MARGIN} bytes needed, 5000 free)")
    assert info.value.filename == str(tmp_path / "new" / "run" / "checkpoint.bin")
    _free(monkeypatch, lambda folder: 1234 + SPACE_MARGIN)
    check_free_space(tmp_path / "checkpoint.bin", 1234)  # exactly enough passes


def test_evolve_into_a_full_folder_is_refused_before_anything_is_written(
    tmp_path, tiny, fake_engine, monkeypatch
):
    before = _files(tmp_path)
    _free(monkeypatch, lambda folder: 4096)
    out = tmp_path / "run"
    line = one_line(invoke("evolve", "--config", tiny, "--out", out, "--quiet"))
    assert re.fullmatch(
        rf"error: {out}: not enough free space in {tmp_path} for checkpoint.bin \(about "
        r"\d+ bytes needed, 4096 free\); the run had not started. Free some space and run "
        r"the command again", line), line
    assert not out.exists() and _files(tmp_path) == before


def test_resume_with_no_room_for_the_next_checkpoint_is_refused_and_changes_nothing(
    tmp_path, tiny, fake_engine, monkeypatch
):
    out = tmp_path / "run"
    assert invoke("evolve", "--config", tiny, "--out", out, "--quiet",
                  "--generations", 2).exit_code == 0
    before = _files(out)
    size = (out / CHECKPOINT_NAME).stat().st_size
    _free(monkeypatch, lambda folder: size)
    line = one_line(invoke("resume", out, "--quiet", "--generations", 4))
    assert line == (f"error: {out}: not enough free space in {out} for checkpoint.bin "
                    f"(about {size + SPACE_MARGIN} bytes needed, {size} free); every "
                    "finished generation is saved. Free some space, then continue with: "
                    f"evbots resume {out}")
    assert _files(out) == before  # config.json keeps its 4 generations, no row deleted


def test_a_run_stops_before_a_checkpoint_it_has_no_room_for_and_resumes(
    tmp_path, tiny, fake_engine, monkeypatch
):
    out = tmp_path / "run"
    # room while the run has no checkpoint, then none: generation 1's checkpoint is the
    # first and last written, generation 2's is refused before its write
    _free(monkeypatch, lambda folder: 0 if (out / CHECKPOINT_NAME).exists() else 10**9)
    line = one_line(invoke("evolve", "--config", tiny, "--out", out, "--quiet"))
    assert re.fullmatch(
        rf"error: {out}: not enough free space in {out} for checkpoint.bin \(about \d+ "
        r"bytes needed, 0 free\); every finished generation is saved. Free some space, "
        rf"then continue with: evbots resume {out}", line), line
    from evbots.evolution.run import genome_ops_for
    from evbots.evolution.run_dir import load_run_config

    state = read_checkpoint(out, genome_ops_for(load_run_config(out)))
    assert state is not None and state.generation == 1
    assert not list(out.glob(".*.tmp-*"))
    _free(monkeypatch, lambda folder: 10**9)
    assert invoke("resume", out, "--quiet").exit_code == 0
    assert read_checkpoint(out, genome_ops_for(load_run_config(out))).generation == 4


def test_the_estimate_of_a_first_checkpoint_is_population_size_times_genome_bytes():
    from evbots.evolution.checkpoint import checkpoint_bytes, encode_checkpoint
    from evbots.evolution.config import preset
    from evbots.evolution.run import Evolution, genome_ops_for

    config = preset("population4")
    ops = genome_ops_for(config)
    state = Evolution.initial_state(config, ops)
    real = len(encode_checkpoint(state, ops))  # 40 genomes, no elite yet: 2.57 MB
    estimate = checkpoint_bytes(ops, state.population.genomes[0], config.population_size)
    assert real <= estimate <= 1.1 * real
