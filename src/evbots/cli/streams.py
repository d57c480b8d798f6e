"""Keeping ``--json`` stdout pure (issue 25): while a command works, whatever its libraries
write to stdout (Ray's driver prints its retry messages there, from C++ as well as from
Python) goes to stderr; the JSON document is printed after, alone on stdout."""

from __future__ import annotations

import contextlib
import os
import sys
from collections.abc import Iterator

__all__ = ["stdout_to_stderr"]


@contextlib.contextmanager
def stdout_to_stderr(active: bool = True) -> Iterator[None]:
    """Send file descriptor 1 and ``sys.stdout`` to stderr inside the block (when
    ``active``); both are put back however the block ends."""
    if not active:
        yield
        return
    sys.stdout.flush()
    try:
        saved = os.dup(1)
    except OSError:  # no stdout at all: nothing to keep pure
        yield
        return
    try:
        os.dup2(2, 1)
        with contextlib.redirect_stdout(sys.stderr):
            yield
    finally:
        with contextlib.suppress(OSError, ValueError):
            sys.stderr.flush()
        os.dup2(saved, 1)
        os.close(saved)
