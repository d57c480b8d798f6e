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
