"""Reading and writing files safely: bounded reads and the one atomic write of evbots.

* :func:`open_regular` opens a file for reading only if it is a regular file: a FIFO
  (which would block the open until some writer came), a device (``/dev/zero``) or a
  socket is refused in one line (:class:`NotRegularFile`), never a hang.
* :func:`read_bounded` reads at most ``limit`` bytes of a regular file and refuses a
  larger one before reading it (a multi-gigabyte file is one line, not an exhausted
  memory).
* :func:`atomic_write` is how evbots writes every file it owns (network and population
  files, checkpoints, snapshots, run configurations): a temporary file in the same folder,
  written, flushed and fsync'ed, then ``os.replace`` and an fsync of the folder. A killed
  or failing write (a full disk) leaves the old file or the new one, never half of one,
  and never a temporary file. New files get the usual permissions (``0o666`` less the
  umask, like ``open``), not the ``0o600`` of :func:`tempfile.mkstemp`.
* :func:`check_free_space` refuses a write before it starts when the folder has less free
  space than the write needs (:class:`NotEnoughSpace`, an ``ENOSPC`` error whose message
  names the folder and the bytes needed and free), so a run on a nearly full disk stops
  with its last checkpoint intact and a line that says so, not in the middle of a write.
"""

from __future__ import annotations

import errno
import os
import shutil
import stat
import time
from pathlib import Path
from typing import BinaryIO

__all__ = ["FileRefused", "FileTooLarge", "NotRegularFile", "check_regular", "open_regular",
           "read_bounded", "atomic_write", "remove_temporaries", "PAUSE_ENV", "NotEnoughSpace",
           "check_free_space", "SPACE_MARGIN"]

#: Test hook: seconds to sleep inside every atomic write, between writing the temporary
#: file and replacing the target (lets tests SIGKILL a run in the middle of a write).
PAUSE_ENV = "EVBOTS_TEST_PAUSE_IN_WRITE"
_CHUNK = 1 << 20


class FileRefused(ValueError):
    """A file evbots will not read (the message, one line, names the file and why)."""


class FileTooLarge(FileRefused):
    """A file is larger than the limit of what reads it (the message names the file)."""


class NotRegularFile(FileRefused):
    """A path names a FIFO, a device or a socket where a file is expected."""


def _kind(mode: int) -> str:
    if stat.S_ISFIFO(mode):
        return "a FIFO (named pipe)"
    if stat.S_ISSOCK(mode):
        return "a socket"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    return "not a regular file"


def _refuse(path: str | os.PathLike[str], mode: int, what: str) -> NotRegularFile:
    return NotRegularFile(f"{path}: is {_kind(mode)}, not a regular file; evbots reads a "
                          f"{what} only from a regular file (docs/limits.md)")


def check_regular(path: str | os.PathLike[str], what: str = "file") -> None:
    """Refuse ``path`` if it names a FIFO, a device or a socket (:class:`NotRegularFile`);
    a regular file, a directory or a missing path passes (the reader says what is wrong).
    For readers that open the file by another library (an image, a Python module)."""
    try:
        mode = os.stat(path).st_mode
    except (OSError, ValueError):
        return
    if not (stat.S_ISREG(mode) or stat.S_ISDIR(mode)):
        raise _refuse(path, mode, what)


def open_regular(path: str | os.PathLike[str], what: str = "file") -> BinaryIO:
    """``path`` opened for binary reading, if it is a regular file.

    The open never blocks: it is made non-blocking (a FIFO with no writer would otherwise
    wait for one forever) and the opened file is checked with ``fstat`` before a byte is
    read, then set back to blocking.

    Raises:
        NotRegularFile: a FIFO, a device or a socket.
        OSError: missing, unreadable; ``IsADirectoryError`` for a directory, as
            :func:`open` raises.
    """
    check_regular(path, what)  # a socket cannot be opened at all
    fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    try:
        mode = os.fstat(fd).st_mode  # what was opened (it may have changed since the stat)
        if stat.S_ISDIR(mode):
            raise IsADirectoryError(errno.EISDIR, os.strerror(errno.EISDIR), str(path))
        if not stat.S_ISREG(mode):
            raise _refuse(path, mode, what)
        os.set_blocking(fd, True)
        return os.fdopen(fd, "rb")
    except BaseException:
        os.close(fd)
        raise


def read_bounded(path: str | os.PathLike[str], limit: int, what: str = "file") -> bytes:
    """The bytes of regular file ``path``; :class:`FileTooLarge` if it has more than
    ``limit`` (checked before reading, and again while reading, should it grow).

    Raises:
        NotRegularFile: a FIFO, a device or a socket (:func:`open_regular`).
        OSError: missing, unreadable, a directory.
    """
    with open_regular(path, what) as f:
        st = os.fstat(f.fileno())
        if st.st_size > limit:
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


#: Bytes a folder must keep free beyond a write's own: the run database's rows of a
#: generation (about 10 KB for 40 individuals), the file system's own blocks.
SPACE_MARGIN = 1 << 20


class NotEnoughSpace(OSError):
    """A folder has less free space than a write needs (checked before the write):
    ``errno`` is ``ENOSPC``, ``filename`` the file to be written, ``strerror`` the line
    naming the folder and the bytes needed and free."""


def _existing_folder(path: Path) -> Path:
    """The folder ``path`` would be written into, or its nearest existing ancestor (a new
    run directory is created on the disk of its parent)."""
    folder = path.absolute().parent
    while not folder.exists() and folder != folder.parent:
        folder = folder.parent
    return folder


def check_free_space(path: str | os.PathLike[str], needed: int, what: str = "") -> None:
    """Refuse to write about ``needed`` bytes to ``path`` if its folder has less free space
    than that plus :data:`SPACE_MARGIN` (:func:`shutil.disk_usage`); nothing is written
    or removed either way.

    Raises:
        NotEnoughSpace: ``not enough free space in FOLDER for WHAT (about N bytes needed,
            M free)``.
    """
    path = Path(path)
    folder = _existing_folder(path)
    try:
        free = shutil.disk_usage(folder).free
    except OSError:  # the write itself says what is wrong with the folder
        return
    total = int(needed) + SPACE_MARGIN
    if free < total:
        raise NotEnoughSpace(errno.ENOSPC,
                             f"not enough free space in {folder} for {what or path.name} "
                             f"(about {total} bytes needed, {free} free)", str(path))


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
