"""One writer per directory: an advisory write lock for run and study directories.

A run directory (``evbots evolve``, ``evbots resume``) or a study directory is written by
one process at a time. The writer holds an exclusive :func:`fcntl.flock` on the file
``DIR/.evbots.lock`` for as long as it writes; a second writer fails at once with one line
(:class:`LockError`) instead of mixing its files with the first one's. Readers (``runs
show``, ``play RUN``, ``plot``) never take the lock, so they keep working during a run.

The lock belongs to the open file, so it is released when the process ends, however it
ends (even ``kill -9``): a stale lock file never blocks the next writer. The file itself
stays (it holds the last writer's process id, for the message) and is the one file an
"empty" new directory may contain.

Use it around everything that writes::

    from evbots.evolution.lock import write_lock

    with write_lock(study_dir, what="study"):
        ...
"""

from __future__ import annotations

import contextlib
import fcntl
import os
from collections.abc import Iterator
from pathlib import Path

__all__ = ["LOCK_NAME", "LockError", "write_lock", "is_locked"]

#: The lock file inside a locked directory.
LOCK_NAME = ".evbots.lock"


class LockError(RuntimeError):
    """Another process holds the directory's write lock (or it cannot be taken)."""


def _holder(path: Path) -> str:
    try:
        pid = path.read_text().strip()
    except OSError:
        return ""
    return f" (process {pid})" if pid.isdigit() else ""


@contextlib.contextmanager
def write_lock(directory: str | os.PathLike[str], what: str = "run") -> Iterator[Path]:
    """Hold ``directory``'s write lock for the ``with`` block (the directory must exist).

    Raises:
        LockError: another process is writing the directory, or the lock file cannot be
            created (a read-only directory); the message names the directory.
    """
    directory = Path(directory)
    path = directory / LOCK_NAME
    try:
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    except OSError as exc:
        raise LockError(f"{directory}: cannot lock the {what} directory for writing "
                        f"({exc.strerror or exc})") from None
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise LockError(f"{directory}: another evbots process is writing this {what}"
                            f"{_holder(path)}; wait for it to finish") from None
        os.ftruncate(fd, 0)
        os.write(fd, f"{os.getpid()}\n".encode())
        yield path
    finally:
        os.close(fd)  # releases the lock


def is_locked(directory: str | os.PathLike[str]) -> bool:
    """Whether a process holds ``directory``'s write lock now (for status displays)."""
    path = Path(directory) / LOCK_NAME
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:
        return False
    try:
        fcntl.flock(fd, fcntl.LOCK_SH | fcntl.LOCK_NB)
    except BlockingIOError:
        return True
    finally:
        os.close(fd)
    return False
