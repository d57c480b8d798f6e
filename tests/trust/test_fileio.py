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
        with pytest.raises(fileio.FileTooLarge):
            fileio.read_bounded("/dev/zero", 3 * (1 << 20))
