"""Fixtures of the trust tests: the fake engine of the evolution tests (tiny, fast)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parents[1] / "evolution"))


@pytest.fixture
def fake_engine(monkeypatch):
    """The real command line with the fake game engine of tests/evolution/evo_fakes.py."""
    from evo_fakes import fake_play

    import evbots.game.engine

    monkeypatch.setattr(evbots.game.engine, "play_games", fake_play)
    return fake_play


@pytest.fixture
def tiny(tmp_path):
    """A tiny population-3 config file (6 individuals, 4 generations, small networks)."""
    path = tmp_path / "tiny.toml"
    path.write_text('preset = "population3"\npopulation_size = 6\ngenerations = 4\n'
                    "[network]\nn_internal = 4\n")
    return path


#: The child says "ready" once Python itself has started (its own SIGINT handling is in
#: place) and then runs ``python -m evbots.cli.main``: a signal before that would test the
#: interpreter's start-up, not evbots' (on a loaded CI machine a fixed delay from the fork
#: sometimes ended the process with -2 and no output).
READY_THEN_EVBOTS = ("import runpy, sys; print('ready', flush=True); "
                     "runpy.run_module('evbots.cli.main', run_name='__main__', alter_sys=True)")


def start_evbots(args: list[str]) -> subprocess.Popen:
    """``evbots ARGS`` in a child process (stdout and stderr piped, text), returned once
    its interpreter has started."""
    src = str(Path(__file__).parents[2] / "src")
    proc = subprocess.Popen([sys.executable, "-c", READY_THEN_EVBOTS, *args],
                            env={**os.environ, "PYTHONPATH": src}, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    assert proc.stdout.readline() == "ready\n"
    return proc

