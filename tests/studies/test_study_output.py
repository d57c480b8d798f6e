"""What ``evbots study run`` leaves outside the study folder (issue 25): with ``--json``
stdout holds only the JSON document, whatever the executor's libraries print (Ray's retry
messages go to stderr); a local Ray starts with token authentication chosen, without its
notice (docs/studies.md). A killed chunk's ``evbots-chunk-*`` folder:
tests/studies/test_study_tmp.py."""

from __future__ import annotations

import json
import os

import pytest
from study_data import tiny_design_dict
from typer.testing import CliRunner

import evbots.studies.run as study_run
from evbots.cli.main import app
from evbots.studies.design import design_from_dict, design_toml
from evbots.studies.executors import ExecutorError, RayExecutor


def test_json_stdout_holds_only_the_document_whatever_the_executor_prints(
    tmp_path, monkeypatch, capfd
):
    d = design_from_dict(
        tiny_design_dict(
            conditions={"single": {"preset": "population1"}},
            seeds=[1],
            generations=2,
            evaluate_generations=[2],
        )
    )
    design = tmp_path / "design.toml"
    design.write_text(design_toml(d))
    real = study_run._write_run_files

    def noisy(run_dir, files, locks=None):  # as Ray's driver prints after a worker died
        os.write(1, b"(raylet) A worker died or was killed while executing a task\n")
        print("retrying the task")
        real(run_dir, files, locks)

    monkeypatch.setattr(study_run, "_write_run_files", noisy)
    res = CliRunner().invoke(
        app,
        [
            "study",
            "run",
            str(design),
            "--out",
            str(tmp_path / "s"),
            "--json",
            "--executor",
            "serial",
        ],
    )
    assert res.exit_code == 0, res.output
    assert json.loads(res.stdout)["complete"] is True
    fds = capfd.readouterr()
    assert "worker died" not in fds.out and "retrying" not in fds.out
    assert "worker died" in fds.err


def test_a_local_ray_starts_with_token_authentication_chosen(monkeypatch):
    ray = pytest.importorskip("ray")
    monkeypatch.delenv("RAY_AUTH_MODE", raising=False)
    seen = []

    def init(**kwargs):
        seen.append(os.environ.get("RAY_AUTH_MODE"))
        raise ConnectionError("stop here")

    monkeypatch.setattr(ray, "is_initialized", lambda: False)
    monkeypatch.setattr(ray, "init", init)
    with pytest.raises(ExecutorError):
        RayExecutor()
    assert seen == ["token"]  # set: Ray's "token authentication is enabled" notice is not
