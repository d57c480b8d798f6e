"""Reading and writing files safely: bounded reads and the one atomic write of evbots.

* :func:`read_bounded` reads at most ``limit`` bytes and refuses a larger file before
  reading it (``/dev/zero`` or a multi-gigabyte file is one line, not an exhausted memory).
* :func:`atomic_write` is how evbots writes every file it owns (network and population
  files, checkpoints, snapshots, run configurations): a temporary file in the same folder,
  written, flushed and fsync'ed, then ``os.replace`` and an fsync of the folder. A killed
  or failing write (a full disk) leaves the old file or the new one, never half of one,
  and never a temporary file. New files get the usual permissions (``0o666`` less the
  umask, like ``open``), not the ``0o600`` of :func:`tempfile.mkstemp`.
"""

from __future__ import annotations

import os
import stat
import time
from pathlib import Path

__all__ = ["FileTooLarge", "read_bounded", "atomic_write", "remove_temporaries", "PAUSE_ENV"]

#: Test hook: seconds to sleep inside every atomic write, between writing the temporary
#: file and replacing the target (lets tests SIGKILL a run in the middle of a write).
PAUSE_ENV = "EVBOTS_TEST_PAUSE_IN_WRITE"
_CHUNK = 1 << 20


class FileTooLarge(ValueError):
    """A file is larger than the limit of what reads it (the message names the file)."""


def read_bounded(path: str | os.PathLike[str], limit: int, what: str = "file") -> bytes:
    """The bytes of ``path``; :class:`FileTooLarge` if it has more than ``limit``.

    A regular file's size is checked before reading; other files (devices, pipes) are read
    in chunks and refused as soon as they pass the limit. ``OSError`` propagates.
    """
    with open(path, "rb") as f:
        st = os.fstat(f.fileno())
        if stat.S_ISREG(st.st_mode) and st.st_size > limit:
            raise FileTooLarge(f"{path}: larger than the {limit} bytes a {what} may have "
                               "(docs/limits.md)")
        chunks, total = [], 0
        while True:
            block = f.read(min(_CHUNK, limit + 1 - total))
            if not block:
                break
            total += len(block)
            if total > limit:
                raise FileTooLarge(f"{path}: larger than the {limit} bytes a {what} may "
                                   "have (docs/limits.md)")
            chunks.append(block)
    return b"".join(chunks)


def _temporary(path: Path) -> Path:
    return path.with_name(f".{path.name}.tmp-{os.getpid()}")


def atomic_write(path: str | os.PathLike[str], data: bytes) -> None:
    """Write ``data`` to ``path`` atomically and durably (module docstring).

    Raises:
        OSError: the folder is missing or read-only, the disk is full, ...; the temporary
            file is removed first.
    """
    path = Path(path)
    tmp = _temporary(path)
    try:
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o666)
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        pause = os.environ.get(PAUSE_ENV)
        if pause:
            time.sleep(float(pause))
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    fd = os.open(path.parent, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def remove_temporaries(directory: str | os.PathLike[str]) -> None:
    """Delete temporary files left by a killed atomic write in ``directory``."""
    for p in Path(directory).glob(".*.tmp-*"):
        p.unlink(missing_ok=True)
