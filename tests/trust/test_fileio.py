"""The one atomic write (issue 12): usual permissions, no temporary file left by a
failing write (a full disk), bounded reads."""

from __future__ import annotations

import errno
import os

import numpy as np
import pytest

from evbots import fileio
from evbots.networks.files import save_networks
from evbots.networks.initial import initial_network


def test_network_files_get_the_usual_permissions(tmp_path):
    old = os.umask(0o022)
    try:
        path = tmp_path / "net.evb"
        save_networks(path, [initial_network(np.random.default_rng(0), n_internal=2)])
        fileio.atomic_write(tmp_path / "x.bin", b"x")
    finally:
        os.umask(old)
    assert path.stat().st_mode & 0o777 == 0o644
    assert (tmp_path / "x.bin").stat().st_mode & 0o777 == 0o644


def test_disk_full_leaves_the_old_file_and_no_temporary(tmp_path, monkeypatch):
    target = tmp_path / "data.bin"
    target.write_bytes(b"old")

    def full(fd):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(fileio.os, "fsync", full)
    with pytest.raises(OSError, match="No space left"):
        fileio.atomic_write(target, b"new" * 1000)
    assert target.read_bytes() == b"old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["data.bin"]


def test_read_bounded_refuses_a_large_file_and_a_device(tmp_path):
    path = tmp_path / "big"
    path.write_bytes(b"x" * 101)
    with pytest.raises(fileio.FileTooLarge, match="big: larger than the 100 bytes"):
        fileio.read_bounded(path, 100)
    assert fileio.read_bounded(path, 101) == b"x" * 101
    if os.path.exists("/dev/zero"):
        with pytest.raises(fileio.NotRegularFile,
                           match="^/dev/zero: is a device, not a regular file"):
            fileio.read_bounded("/dev/zero", 3 * (1 << 20))


def test_a_fifo_with_no_writer_is_refused_at_once_not_waited_on(tmp_path):
    fifo = tmp_path / "world.txt"
    os.mkfifo(fifo)
    with pytest.raises(fileio.NotRegularFile) as info:
        fileio.read_bounded(fifo, 100, "world file")
    assert str(info.value) == (f"{fifo}: is a FIFO (named pipe), not a regular file; evbots "
                               "reads a world file only from a regular file (docs/limits.md)")


def test_a_socket_is_refused_and_a_directory_is_a_directory(tmp_path):
    import socket

    path = tmp_path / "s"
    with socket.socket(socket.AF_UNIX) as sock:
        sock.bind(str(path))
        with pytest.raises(fileio.NotRegularFile, match="is a socket"):
            fileio.read_bounded(path, 100)
    with pytest.raises(IsADirectoryError):
        fileio.read_bounded(tmp_path, 100)
