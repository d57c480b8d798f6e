"""A killed unit's temporary folder does not outlive it for long (issue 25): with real
processes killed by ``SIGKILL``, the ``evbots-chunk-PID-*`` folder a unit leaves in
``TMPDIR`` is removed by the next unit and by the study driver when it starts and when it
ends; a live unit's folder is never removed (docs/studies.md)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest
from study_data import tiny_design_dict

import evbots
import evbots.studies.run as study_run
from evbots.studies.design import design_from_dict
from evbots.studies.executors import SerialExecutor
from evbots.studies.units import chunk_folder, remove_killed_units

SRC = str(Path(evbots.__file__).parents[1])

#: A unit that takes its folder, says where, and works until it is killed.
UNIT = (
    "import sys, time\n"
    "from evbots.studies.units import chunk_folder\n"
    "with chunk_folder(sys.argv[1]) as tmp:\n"
    "    (tmp / 'run').mkdir()\n"
    "    (tmp / 'run' / 'checkpoint.bin').write_bytes(b'x' * 1000)\n"
    "    print(tmp, flush=True)\n"
    "    time.sleep(120)\n"
)


def _unit(tmpdir: Path, kind: str = "chunk") -> tuple[subprocess.Popen, Path]:
    env = {**os.environ, "TMPDIR": str(tmpdir), "PYTHONPATH": SRC}
    proc = subprocess.Popen([sys.executable, "-c", UNIT, kind], stdout=subprocess.PIPE,
                            text=True, env=env)
    folder = Path(proc.stdout.readline().strip())
    assert folder.parent == tmpdir and folder.name.startswith(f"evbots-{kind}-{proc.pid}-")
    return proc, folder


def _kill(proc: subprocess.Popen, folder: Path) -> Path:
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    proc.stdout.close()
    assert (folder / "run" / "checkpoint.bin").is_file()  # SIGKILL: nothing cleaned up
    return folder


def _killed_unit(tmpdir: Path, kind: str = "chunk") -> Path:
    return _kill(*_unit(tmpdir, kind))


@pytest.fixture
def tmpdir_of_units(tmp_path, monkeypatch):
    folder = tmp_path / "tmp"
    folder.mkdir()
    monkeypatch.setenv("TMPDIR", str(folder))
    monkeypatch.setattr("tempfile.tempdir", None)
    return folder


@pytest.fixture
def live_unit(tmpdir_of_units):
    proc, folder = _unit(tmpdir_of_units)
    yield folder
    proc.kill()
    proc.wait()
    proc.stdout.close()


def test_only_the_folders_of_killed_units_are_removed(tmpdir_of_units, live_unit):
    # all started before any is killed (a unit starting removes the folders of killed ones)
    units = [_unit(tmpdir_of_units, kind) for kind in ("chunk", "eval", "fig64")]
    killed = [_kill(*unit) for unit in units]
    other = tmpdir_of_units / "evbots-chunk-notapid-x"
    other.mkdir()
    assert remove_killed_units(tmpdir_of_units) == sorted(killed)
    assert sorted(p.name for p in tmpdir_of_units.iterdir()) == sorted(
        [live_unit.name, other.name])
    assert (live_unit / "run" / "checkpoint.bin").is_file()


def test_the_next_unit_removes_a_killed_units_folder(tmpdir_of_units, live_unit):
    killed = _killed_unit(tmpdir_of_units)
    with chunk_folder() as tmp:
        assert not killed.exists() and live_unit.is_dir()
        assert tmp.name.startswith(f"evbots-chunk-{os.getpid()}-")
    assert sorted(tmpdir_of_units.iterdir()) == [live_unit]


def test_the_study_driver_removes_killed_units_folders_when_it_starts(
    tmp_path, tmpdir_of_units, live_unit
):
    design = design_from_dict(tiny_design_dict(conditions={"single": {"preset": "population1"}},
                                               seeds=[1]))
    out = tmp_path / "study"
    assert study_run.run_study(design, out, SerialExecutor(), progress=False).complete
    killed = _killed_unit(tmpdir_of_units)
    status = study_run.run_study(design, out, SerialExecutor(), progress=False)
    assert status.units == 0  # no unit ran: the driver removed it
    assert not killed.exists() and sorted(tmpdir_of_units.iterdir()) == [live_unit]


def test_the_study_driver_removes_a_unit_folder_killed_while_it_ran(
    tmp_path, tmpdir_of_units, live_unit, monkeypatch
):
    design = design_from_dict(tiny_design_dict(conditions={"single": {"preset": "population1"}},
                                               seeds=[1]))
    killed: list[Path] = []
    real = study_run._drive

    def drive(*args):  # a worker killed in the middle of a unit, the study goes on
        killed.append(_killed_unit(tmpdir_of_units))
        return real(*args)

    monkeypatch.setattr(study_run, "_drive", drive)
    # killed after the driver's first look; the units (here in this process) do not look,
    # so only the driver's look at its end can remove it
    monkeypatch.setattr(study_run, "remove_killed_units", _count(study_run.remove_killed_units))
    import evbots.studies.units as units

    monkeypatch.setattr(units, "remove_killed_units", lambda folder=None: [])
    assert study_run.run_study(design, tmp_path / "study", SerialExecutor(),
                               progress=False).complete
    assert not killed[0].exists() and sorted(tmpdir_of_units.iterdir()) == [live_unit]
    assert study_run.remove_killed_units.calls == 2  # at the start and at the end


def _count(fn):
    def counted(*args):
        counted.calls += 1
        return fn(*args)

    counted.calls = 0
    return counted
