"""What ``evbots study run`` leaves outside the study folder (issue 25): with ``--json``
stdout holds only the JSON document, whatever the executor's libraries print (Ray's retry
messages go to stderr); a real local Ray, as ``study run --executor ray`` starts it, runs
with token authentication chosen, without its notice (docs/studies.md). A killed chunk's
``evbots-chunk-*`` folder: tests/studies/test_study_tmp.py."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from study_data import run_dir_files, tiny_design_dict
from typer.testing import CliRunner

import evbots
import evbots.studies.run as study_run
from evbots.cli.main import app
from evbots.studies.design import design_from_dict, design_toml
from evbots.studies.executors import SerialExecutor
from evbots.studies.run import run_study

SRC = str(Path(evbots.__file__).parents[1])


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


def _ray_design(tmp_path):
    d = design_from_dict(
        tiny_design_dict(conditions={"single": {"preset": "population1"}}, seeds=[1],
                         generations=2, evaluate_generations=[2])
    )
    path = tmp_path / "design.toml"
    path.write_text(design_toml(d))
    return d, path


@pytest.mark.slow
def test_a_real_local_ray_study_prints_only_json_and_no_token_notice(tmp_path):
    """``evbots study run --executor ray --workers 2 --json`` in a fresh process, as a user
    runs it: a local ``ray.init(num_cpus=2)`` with token authentication chosen before Ray
    is imported (set after, the start failed: the cluster asked the driver for a token it
    did not send); stdout is the JSON document alone, stderr holds no token notice, and
    the study equals the serial one."""
    pytest.importorskip("ray")
    d, design = _ray_design(tmp_path)
    env = {k: v for k, v in os.environ.items() if k != "RAY_AUTH_MODE"}
    env["PYTHONPATH"] = os.pathsep.join([SRC, env.get("PYTHONPATH", "")])
    out = tmp_path / "ray"
    proc = subprocess.run(
        [sys.executable, "-m", "evbots.cli.main", "study", "run", str(design), "--out",
         str(out), "--executor", "ray", "--workers", "2", "--json"],
        capture_output=True, text=True, timeout=540, env=env,
    )
    assert proc.returncode == 0, proc.stderr
    summary = json.loads(proc.stdout)  # the whole of stdout is one JSON document
    assert summary["complete"] is True and summary["units"] == 2
    assert "Token authentication" not in proc.stderr and "InvalidAuthToken" not in proc.stderr
    assert "Traceback" not in proc.stderr
    run_study(d, tmp_path / "serial", SerialExecutor(), progress=False, report=False)
    ray_runs, serial_runs = (
        {k: v for k, v in run_dir_files(folder).items() if k.startswith("runs/")}
        for folder in (out, tmp_path / "serial"))
    assert ray_runs == serial_runs and len(ray_runs) >= 3  # config, snapshot, checkpoint...
