"""What ``evbots study run`` leaves outside the study folder (issue 25): with ``--json``
stdout holds only the JSON document, whatever the executor's libraries print (Ray's retry
messages go to stderr), also in a real local Ray, as ``study run --executor ray`` starts
it, with a worker killed; that Ray runs with token authentication chosen, without its
notice (docs/studies.md). A killed chunk's ``evbots-chunk-*`` folder:
tests/studies/test_study_tmp.py."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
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
        tiny_design_dict(conditions={"single": {"preset": "population1"}}, seeds=[1, 2],
                         generations=8, evaluate_generations=[8])
    )
    path = tmp_path / "design.toml"
    path.write_text(design_toml(d))
    return d, path


def _kill_a_worker_in_a_chunk(units: Path, proc: subprocess.Popen, timeout: float = 300):
    """SIGKILL the first Ray worker seen running a run chunk (its process title is
    ``ray::_ray_call`` and its ``evbots-chunk-PID-*`` folder exists); its pid."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and proc.poll() is None:
        for entry in os.listdir("/proc"):
            try:
                title = Path(f"/proc/{entry}/cmdline").read_bytes()
            except OSError:
                continue
            if title.startswith(b"ray::_ray_call") and list(units.glob(f"evbots-chunk-{entry}-*")):
                os.kill(int(entry), signal.SIGKILL)
                return int(entry)
        time.sleep(0.05)
    proc.kill()
    pytest.fail("no Ray worker was seen running a chunk")


@pytest.mark.slow
@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_a_real_local_ray_study_with_a_worker_killed_prints_only_json(tmp_path):
    """``evbots study run --executor ray --workers 2 --json`` in a fresh process, as a user
    runs it, with one Ray worker killed (SIGKILL) in the middle of a chunk: a local
    ``ray.init(num_cpus=2)`` with token authentication chosen before Ray is imported (set
    after, the start failed: the cluster asked the driver for a token it did not send);
    stdout is the JSON document alone while Ray's worker-died and retry lines go to
    stderr, which holds no token notice; the killed chunk's folder is gone; the runs equal
    the serial study's."""
    pytest.importorskip("ray")
    d, design = _ray_design(tmp_path)
    units = tmp_path / "tmp"
    units.mkdir()
    env = {k: v for k, v in os.environ.items() if k != "RAY_AUTH_MODE"}
    env.update(PYTHONPATH=os.pathsep.join([SRC, env.get("PYTHONPATH", "")]),
               TMPDIR=str(units), RAY_TMPDIR="/tmp")  # Ray's sockets: a short path
    out = tmp_path / "ray"
    proc = subprocess.Popen(
        [sys.executable, "-m", "evbots.cli.main", "study", "run", str(design), "--out",
         str(out), "--executor", "ray", "--workers", "2", "--json"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env,
    )
    killed = _kill_a_worker_in_a_chunk(units, proc)
    stdout, stderr = proc.communicate(timeout=540)
    assert proc.returncode == 0, stderr
    summary = json.loads(stdout)  # the whole of stdout is one JSON document
    assert summary["complete"] is True and summary["units"] == 10
    assert f"Worker PID: {killed}" in stderr and "will be retried" in stderr
    assert "Token authentication" not in stderr and "InvalidAuthToken" not in stderr
    assert "Traceback" not in stderr
    assert list(units.glob("evbots-*")) == []
    run_study(d, tmp_path / "serial", SerialExecutor(), progress=False, report=False)
    ray_runs, serial_runs = (
        {k: v for k, v in run_dir_files(folder).items() if k.startswith("runs/")}
        for folder in (out, tmp_path / "serial"))
    assert ray_runs == serial_runs and len(ray_runs) >= 6  # config, snapshots, checkpoint
