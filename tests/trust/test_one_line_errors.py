"""Faults of the machine or of the user's files are one line and a non-zero exit (issue
12): missing folders, a file in the way, a corrupt run.sqlite, a read-only run, a user
controller raising at run time, Pillow's bomb guard, Ctrl-C during start-up."""

from __future__ import annotations

import signal
import time
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from evbots.cli.main import app

runner = CliRunner()
SRC = str(Path(__file__).parents[2] / "src")


def invoke(*args):
    return runner.invoke(app, [str(a) for a in args])


def one_line(res, code=2):
    assert res.exit_code == code, res.output
    assert isinstance(res.exception, SystemExit), res.exception
    lines = res.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), res.output
    return lines[0]


def test_missing_output_folder_is_one_line(tmp_path):
    line = one_line(invoke("net", "new", "--out", tmp_path / "no" / "such" / "n.evb"))
    assert "n.evb" in line


def test_a_file_in_the_way_of_a_run_directory_is_one_line(tmp_path, tiny, fake_engine):
    (tmp_path / "afile").write_text("x")
    line = one_line(invoke("evolve", "--config", tiny, "--out", tmp_path / "afile" / "run",
                           "--quiet"))
    assert "afile" in line
    line = one_line(invoke("evolve", "--config", tiny, "--out", tmp_path / "afile",
                           "--quiet"))
    assert "a file is in the way" in line


def test_corrupt_run_database_is_one_line(tmp_path, tiny, fake_engine):
    run = tmp_path / "run"
    assert invoke("evolve", "--config", tiny, "--out", run, "--quiet",
                  "--generations", 1).exit_code == 0
    for p in run.glob("run.sqlite*"):
        p.unlink()
    (run / "run.sqlite").write_bytes(b"this is not a database" * 100)
    for cmd in (("runs", "show", run), ("play", "--red", run, "--green", "kb",
                                         "--max-steps", "3")):
        line = one_line(invoke(*cmd))
        assert "run.sqlite" in line


def test_a_full_disk_on_the_background_writer_is_one_line_and_the_run_resumes(
        tmp_path, tiny, fake_engine, monkeypatch):
    import errno

    from evbots.evolution.rundb import RunDB

    real = RunDB.write_generation
    run = tmp_path / "run"

    def full(self, row, individuals, best):  # runs on the run's writer thread
        if row["generation"] == 2:
            raise OSError(errno.ENOSPC, "No space left on device", str(self.path))
        real(self, row, individuals, best)

    monkeypatch.setattr(RunDB, "write_generation", full)
    line = one_line(invoke("evolve", "--config", tiny, "--out", run, "--quiet"))
    assert line == (f"error: {run}: no space left on device (writing {run / 'run.sqlite'}); "
                    "every finished generation is saved. Free some space, then continue "
                    f"with: evbots resume {run}")
    monkeypatch.setattr(RunDB, "write_generation", real)
    assert invoke("resume", run, "--quiet").exit_code == 0
    with RunDB(run / "run.sqlite") as db:
        assert [r["generation"] for r in db.generations()] == [0, 1, 2, 3]


def test_reading_a_run_writes_nothing_and_works_read_only(tmp_path, tiny, fake_engine,
                                                          monkeypatch):
    run = tmp_path / "run"
    assert invoke("evolve", "--config", tiny, "--out", run, "--quiet",
                  "--generations", 2).exit_code == 0
    before = sorted((p.name, p.stat().st_mtime_ns) for p in run.iterdir())
    import evbots.evolution.rundb as rundb

    # as if the folder were read-only for this process (root writes anywhere)
    monkeypatch.setattr(rundb, "_writable", lambda folder: Path(folder) != run)
    mode = run.stat().st_mode
    run.chmod(0o555)
    try:
        res = invoke("runs", "show", run, "--json")
        assert res.exit_code == 0, res.output
        res = invoke("play", "--red", run, "--green", "kb", "--max-steps", "3")
        assert res.exit_code == 0, res.output
    finally:
        run.chmod(mode)
    assert sorted((p.name, p.stat().st_mtime_ns) for p in run.iterdir()) == before


def test_user_controller_raising_at_run_time_is_one_line(tmp_path):
    path = tmp_path / "bad.py"
    path.write_text("from evbots.controllers.user import Controller\n"
                    "class Bad(Controller):\n"
                    "    def act(self, inputs):\n"
                    "        raise ZeroDivisionError('oops')\n")
    line = one_line(invoke("play", "--red", f"python:{path}:Bad", "--green", "kb",
                           "--max-steps", "3"))
    assert "user controller Bad" in line and "ZeroDivisionError: oops" in line


def test_pillow_bomb_guard_is_one_line(tmp_path, monkeypatch):
    from PIL import Image

    path = tmp_path / "bomb.png"
    Image.fromarray(np.zeros((120, 160, 3), np.uint8)).save(path)
    monkeypatch.setattr(Image, "MAX_IMAGE_PIXELS", 1000)
    line = one_line(invoke("vision", "decode", path, "--json"))
    assert "bomb.png: refused as a decompression bomb" in line


def test_ctrl_c_during_start_up_is_one_line_and_exit_130(tmp_path):
    # a command that runs for minutes, so the signal never lands in interpreter shutdown
    # (where no handler of ours runs); whether it lands in the imports or in the command,
    # the answer is one line and exit 130
    from startup_child import start_evbots

    proc = start_evbots(["evolve", "--preset", "population4", "--out", str(tmp_path / "run"),
                         "--quiet"])
    time.sleep(1.5)  # past interpreter start-up: in the imports of evbots or in the command
    if proc.poll() is not None:
        pytest.skip("start-up finished before the signal")
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=300)
    assert "Traceback" not in err, err
    assert proc.returncode == 130 and "interrupted" in err, (proc.returncode, err)


_SWALLOWED = """
import signal, sys, time, weakref
# Ctrl-C raises KeyboardInterrupt, as in an evbots command (a child of a test runner may
# inherit SIGINT ignored, where nothing is delivered again)
signal.signal(signal.SIGINT, signal.default_int_handler)
if sys.argv[1] == "hook":
    from evbots.cli.errors import stops_not_lost
    sys.unraisablehook = stops_not_lost(sys.unraisablehook)
class Thing:
    pass
def callback(ref):
    raise {exc}
thing = Thing()
ref = weakref.ref(thing, callback)
try:
    del thing  # the callback runs here; Python cannot raise from it, and swallows it
    for _ in range(400):  # 2 s: the stop is delivered again 0.05 s after the callback
        time.sleep(0.005)
    print("ran on")
except KeyboardInterrupt as exc:
    print("stopped", type(exc).__name__)
"""


@pytest.mark.parametrize(("exc", "stopped"), [("KeyboardInterrupt", "KeyboardInterrupt"),
                                               ("Terminated", "Terminated")])
def test_a_stop_swallowed_in_a_callback_is_delivered_again_not_lost(exc, stopped):
    # Ctrl-C that lands in a weakref callback of the import system (a command importing
    # NumPy or Numba) is swallowed by Python, "Exception ignored ..." and a traceback, and
    # the command ran on (seen once in CI); the evbots process's hook delivers it again
    import subprocess
    import sys

    head = "from evbots.cli.errors import Terminated\n" if exc == "Terminated" else ""
    code = head + _SWALLOWED.format(exc=exc + "()")
    if exc == "Terminated":  # SIGTERM's handler, as guard() installs it for a command
        code = code.replace("class Thing:", "import signal\nfrom evbots.cli.errors import "
                            "_terminated\nsignal.signal(signal.SIGTERM, _terminated)\n"
                            "class Thing:")
    plain = subprocess.run([sys.executable, "-c", code, "plain"], capture_output=True,
                           text=True, timeout=120)
    hooked = subprocess.run([sys.executable, "-c", code, "hook"], capture_output=True,
                            text=True, timeout=120)
    assert plain.stdout.strip() == "ran on" and "Exception ignored" in plain.stderr
    assert hooked.stdout.strip() == f"stopped {stopped}", (hooked.stdout, hooked.stderr)
    assert "Traceback" not in hooked.stderr and "Exception ignored" not in hooked.stderr


def test_the_stop_hook_passes_every_other_unraisable_on():
    import types

    from evbots.cli.errors import stops_not_lost

    seen: list = []
    event = types.SimpleNamespace(exc_type=ValueError, exc_value=ValueError("x"),
                                  exc_traceback=None, err_msg=None, object=None)
    stops_not_lost(seen.append)(event)
    assert seen == [event]


def _kernel_load_interrupted(stop):
    """What Ctrl-C inside Numba's ``_numba_unpickle`` looks like to the command (seen in
    CI): a SystemError whose cause is the stop."""
    def load():
        try:
            raise stop
        except KeyboardInterrupt as exc:
            raise SystemError("<built-in function _numba_unpickle> returned a result with "
                              "an exception set") from exc
    return load


@pytest.mark.parametrize(("stop", "code", "word"), [
    ("KeyboardInterrupt", 130, "interrupted"), ("Terminated", 143, "terminated")])
def test_a_stop_wrapped_by_c_code_is_one_line_not_a_traceback(stop, code, word, capsys):
    import typer

    from evbots.cli.errors import Terminated, guard

    exc = Terminated() if stop == "Terminated" else KeyboardInterrupt()
    with pytest.raises(typer.Exit) as out:
        guard(_kernel_load_interrupted(exc))()
    assert out.value.exit_code == code
    assert capsys.readouterr().err.strip() == word


def test_a_bug_whose_context_holds_no_stop_keeps_its_traceback():
    from evbots.cli.errors import guard

    def buggy():
        try:
            raise ValueError("inner")
        except ValueError as exc:
            raise SystemError("outer") from exc

    with pytest.raises(SystemError, match="outer"):
        guard(buggy)()
