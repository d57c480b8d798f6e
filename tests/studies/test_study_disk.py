"""A full disk under ``evbots study run`` (issue 25): one line naming the study folder and
how to continue, exit 2; the units already written are intact (docs/limits.md)."""

from __future__ import annotations

import errno

from study_data import tiny_design_dict
from typer.testing import CliRunner

import evbots.studies.run as study_run
from evbots.cli.main import app
from evbots.studies.design import design_from_dict, design_toml


def test_a_full_disk_while_a_study_writes_names_the_study_and_how_to_continue(
    tmp_path, monkeypatch
):
    d = design_from_dict(
        tiny_design_dict(conditions={"single": {"preset": "population1"}}, seeds=[1])
    )
    design = tmp_path / "design.toml"
    design.write_text(design_toml(d))
    out = tmp_path / "study"

    def full(run_dir, files, locks=None):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(study_run, "_write_run_files", full)
    res = CliRunner().invoke(
        app, ["study", "run", str(design), "--out", str(out), "--quiet", "--executor", "serial"]
    )
    assert res.exit_code == 2, res.output
    assert res.stderr.strip().splitlines() == [
        f"error: {out}: no space left on device; every finished unit is saved. Free some "
        f"space, then continue with: evbots study run {design} --out {out}"
    ]


def _study(tmp_path):
    d = design_from_dict(
        tiny_design_dict(conditions={"single": {"preset": "population1"}}, seeds=[1])
    )
    design = tmp_path / "design.toml"
    design.write_text(design_toml(d))
    return design, tmp_path / "study"


def _free(monkeypatch, free_of):
    import shutil
    from collections import namedtuple

    usage = namedtuple("Usage", "total used free")
    monkeypatch.setattr(shutil, "disk_usage", lambda folder: usage(10**12, 0, free_of(folder)))


def _files(folder):
    return {p: p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def test_a_study_with_no_room_for_a_first_checkpoint_is_refused_before_it_starts(
    tmp_path, monkeypatch
):
    import re

    design, out = _study(tmp_path)
    before = _files(tmp_path)
    _free(monkeypatch, lambda folder: 2048)
    res = CliRunner().invoke(
        app, ["study", "run", str(design), "--out", str(out), "--quiet", "--executor", "serial"]
    )
    assert res.exit_code == 2, res.output
    (line,) = res.stderr.strip().splitlines()
    assert re.fullmatch(
        rf"error: {out}: not enough free space in {tmp_path} for a run's run.sqlite and "
        r"checkpoint.bin \(about \d+ bytes needed, 2048 free\); every finished unit is "
        rf"saved. Free some space, then continue with: evbots study run {design} --out {out}",
        line), line
    assert not out.exists() and _files(tmp_path) == before


def test_a_chunk_with_no_room_for_its_files_is_refused_before_any_is_written(
    tmp_path, monkeypatch
):
    design, out = _study(tmp_path)
    run = out / "runs" / "single" / "seed_1"
    # room for the start (no run yet) and for the chunk's own run in its temporary
    # folder, none in the study once its first chunk is written
    _free(monkeypatch, lambda folder: 0 if out in folder.parents and (run / "checkpoint.bin")
          .exists() else 10**9)
    args = ["study", "run", str(design), "--out", str(out), "--quiet", "--executor", "serial"]
    res = CliRunner().invoke(app, args)
    assert res.exit_code == 2, res.output
    (line,) = res.stderr.strip().splitlines()
    assert line.startswith(f"error: {out}: not enough free space in {run} for a chunk's "
                           "run.sqlite, checkpoint.bin and snapshots (about ")
    assert line.endswith(f"0 free); every finished unit is saved. Free some space, then "
                         f"continue with: evbots study run {design} --out {out}")
    assert study_run.checkpoint_generation(run) == 2  # the first chunk's, intact
    _free(monkeypatch, lambda folder: 10**9)
    res = CliRunner().invoke(app, args)
    assert res.exit_code == 0, res.output
    assert study_run.checkpoint_generation(run) == 3


def test_a_chunk_with_no_room_in_its_temporary_folder_names_that_folder(tmp_path, monkeypatch):
    import re

    design, out = _study(tmp_path)
    units = tmp_path / "tmp"
    units.mkdir()
    monkeypatch.setenv("TMPDIR", str(units))
    monkeypatch.setattr("tempfile.tempdir", None)
    _free(monkeypatch, lambda folder: 0 if units in folder.parents else 10**9)
    res = CliRunner().invoke(
        app, ["study", "run", str(design), "--out", str(out), "--quiet", "--executor", "serial"]
    )
    assert res.exit_code == 2, res.output
    (line,) = res.stderr.strip().splitlines()
    assert re.fullmatch(
        rf"error: {out}: not enough free space in {units}/evbots-chunk-\d+-\w+ for "
        r"checkpoint.bin \(about \d+ bytes needed, 0 free\); every finished unit is saved. "
        rf"Free some space, then continue with: evbots study run {design} --out {out}",
        line), line
    assert not list(out.glob("runs/*/*/checkpoint.bin")) and list(units.iterdir()) == []
