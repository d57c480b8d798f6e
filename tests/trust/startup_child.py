"""A child ``evbots`` process that is past the interpreter's own start-up (for the Ctrl-C
tests of tests/trust)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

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

