"""A killed study driver leaves nothing behind (issue 25): with real processes, ``kill -9``
of ``evbots study run`` ends its pool workers and multiprocessing's resource tracker within
seconds, its stdout and stderr close, and a second driver meanwhile is refused in one line;
SIGTERM stops it like Ctrl-C, with the line that says how to continue (docs/limits.md)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from study_data import tiny_design_dict

import evbots
from evbots.evolution.lock import is_locked
from evbots.studies.design import design_from_dict, design_toml

SRC = str(Path(evbots.__file__).parents[1])


def _session(sid: int) -> list[int]:
    """Live (not zombie) processes of session ``sid`` (the driver and its descendants,
    also once they are reparented)."""
    pids = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            stat = Path(f"/proc/{entry}/stat").read_text()
        except OSError:
            continue
        fields = stat[stat.rindex(")") + 2 :].split()
        if int(fields[3]) == sid and fields[0] != "Z":
            pids.append(int(entry))
    return pids


def _start(tmp_path: Path, out: Path) -> subprocess.Popen:
    # long enough that it is still running when it is killed
    d = design_from_dict(
        tiny_design_dict(generations=400, evaluate_generations=[400], chunk_generations=2)
    )
    design = tmp_path / "long.toml"
    design.write_text(design_toml(d))
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([SRC, os.environ.get("PYTHONPATH", "")])}
    return subprocess.Popen(
        [
            sys.executable,
            "-m",
            "evbots.cli.main",
            "study",
            "run",
            str(design),
            "--out",
            str(out),
            "--workers",
            "2",
            "--quiet",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        env=env,
        start_new_session=True,
    )


def _wait_for_workers(proc: subprocess.Popen, out: Path, timeout: float = 240) -> None:
    """Until the pool works: both workers and the tracker up, a run chunk written."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        assert proc.poll() is None, proc.communicate()[1].decode()
        if len(_session(proc.pid)) >= 4 and list(out.glob("runs/*/*/checkpoint.bin")):
            return
        time.sleep(0.2)
    proc.kill()
    pytest.fail("the study's pool never started")


@pytest.mark.slow
@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_sigkill_of_the_study_driver_leaves_no_process_and_closes_its_pipes(tmp_path):
    out = tmp_path / "study"
    proc = _start(tmp_path, out)
    _wait_for_workers(proc, out)
    assert is_locked(out)
    second = subprocess.run(
        [
            sys.executable,
            "-m",
            "evbots.cli.main",
            "study",
            "run",
            str(tmp_path / "long.toml"),
            "--out",
            str(out),
            "--quiet",
        ],
        capture_output=True,
        text=True,
        timeout=240,
        env={**os.environ, "PYTHONPATH": SRC},
    )
    assert second.returncode == 2
    assert second.stderr.strip().splitlines() == [
        f"error: {out}: another evbots process is writing this study (process {proc.pid}); "
        "wait for it to finish"
    ]
    children = [p for p in _session(proc.pid) if p != proc.pid]
    assert len(children) >= 3  # two workers and the resource tracker
    proc.send_signal(signal.SIGKILL)
    t0 = time.monotonic()
    while _session(proc.pid) and time.monotonic() - t0 < 5:
        time.sleep(0.05)
    left = _session(proc.pid)
    assert left == [], f"still alive {time.monotonic() - t0:.1f} s after the kill: {left}"
    # nobody holds the driver's stdout and stderr any more: reading them ends
    proc.communicate(timeout=5)
    assert not is_locked(out)


@pytest.mark.slow
@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_sigterm_stops_the_study_driver_and_its_workers_with_the_resume_line(tmp_path):
    out = tmp_path / "study"
    proc = _start(tmp_path, out)
    _wait_for_workers(proc, out)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 143
    assert err.decode().strip().splitlines()[-1] == (
        f"terminated; every finished unit is saved. Continue with: evbots study run "
        f"{tmp_path / 'long.toml'} --out {out}"
    )
    assert "Traceback" not in err.decode()
    t0 = time.monotonic()
    while _session(proc.pid) and time.monotonic() - t0 < 5:
        time.sleep(0.05)
    assert _session(proc.pid) == []
