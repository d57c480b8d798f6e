"""``SIGTERM`` is handled like Ctrl-C (issue 25): ``kill PID`` of ``evbots evolve`` is one
line, ``terminated; every finished generation is saved. Continue with: evbots resume
DIR``, exit 143 (128 + 15, as a shell reports it), and the run resumes (docs/limits.md)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from evbots.studies.layout import checkpoint_generation

CHILD = Path(__file__).with_name("fake_engine_child.py")
SRC = str(Path(__file__).parents[2] / "src")


def _evbots(args: list[str], sleep: str) -> subprocess.Popen:
    env = {**os.environ, "PYTHONPATH": SRC, "EVBOTS_FAKE_ENGINE_SLEEP": sleep}
    return subprocess.Popen(
        [sys.executable, str(CHILD), *args],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")
def test_sigterm_of_evolve_is_one_line_exit_143_and_the_run_resumes(tmp_path, tiny):
    out = tmp_path / "run"
    proc = _evbots(
        ["evolve", "--config", str(tiny), "--generations", "400", "--out", str(out), "--quiet"],
        sleep="0.02",
    )
    deadline = time.monotonic() + 120
    while not (out / "checkpoint.bin").is_file() and time.monotonic() < deadline:
        assert proc.poll() is None, proc.communicate()
        time.sleep(0.05)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert (proc.returncode, err.strip().splitlines()) == (
        143,
        [f"terminated; every finished generation is saved. Continue with: evbots resume {out}"],
    )
    saved = checkpoint_generation(out)
    done = _evbots(["resume", str(out), "--generations", str(saved + 2), "--quiet"], "0")
    _, err = done.communicate(timeout=120)
    assert done.returncode == 0, err
    assert checkpoint_generation(out) == saved + 2


def test_a_command_run_in_process_leaves_sigterm_as_it_found_it():
    """A command run inside another program (CliRunner here) restores SIGTERM's default
    when it ends, and leaves a handler the program installed (Ray's, say) in place, so
    that program, and the processes it forks later, are not changed."""
    import signal

    from typer.testing import CliRunner

    from evbots.cli.main import app

    def host_handler(signum, frame):  # pragma: no cover - never signalled
        pass

    previous = signal.signal(signal.SIGTERM, signal.SIG_DFL)
    try:
        assert CliRunner().invoke(app, ["worlds"]).exit_code in (0, 2)
        assert signal.getsignal(signal.SIGTERM) == signal.SIG_DFL
        signal.signal(signal.SIGTERM, host_handler)
        assert CliRunner().invoke(app, ["worlds"]).exit_code in (0, 2)
        assert signal.getsignal(signal.SIGTERM) is host_handler
    finally:
        signal.signal(signal.SIGTERM, previous)
