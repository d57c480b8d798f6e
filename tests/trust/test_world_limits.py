"""World files (issue 12): sizes bounded before allocation, /dev/zero refused, BOM and
CRLF accepted, a world with no room refused in well under a second."""

from __future__ import annotations

import os
import time
import tracemalloc

import pytest

from evbots.worlds import WorldError, load_world
from evbots.worlds.format import MAX_WORLD_CELLS

ROWS = ["#" * 40] + ["#" + "." * 38 + "#"] * 38 + ["#" * 40]


def test_bom_and_crlf_world_file_is_read_like_the_plain_one(tmp_path):
    plain, odd = tmp_path / "plain.txt", tmp_path / "odd.txt"
    plain.write_text("name: w\n---\n" + "\n".join(ROWS) + "\n")
    odd.write_bytes(b"\xef\xbb\xbf" + ("name: w\r\n---\r\n" + "\r\n".join(ROWS)
                                      + "\r\n").encode())
    a, b = load_world(plain), load_world(odd)
    assert a.name == b.name == "w" and (a.walls == b.walls).all()


def test_scale_bomb_is_refused_before_allocating(tmp_path):
    path = tmp_path / "scale.txt"
    path.write_text("scale: 10000\n---\n" + "\n".join(ROWS[:4] + ROWS[-1:]) + "\n")
    assert path.stat().st_size < 300
    tracemalloc.start()
    with pytest.raises(WorldError, match=f"scale.txt:1: .*limit of {MAX_WORLD_CELLS}"):
        load_world(path)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert peak < 5_000_000


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="needs /dev/zero")
def test_dev_zero_as_a_world_is_refused_before_a_byte_is_read():
    with pytest.raises(WorldError, match="^/dev/zero: is a device, not a regular file"):
        load_world("/dev/zero")


def test_a_fifo_as_a_world_is_refused_at_once(tmp_path):
    fifo = tmp_path / "world.txt"
    os.mkfifo(fifo)
    with pytest.raises(WorldError, match="is a FIFO \\(named pipe\\), not a regular file"):
        load_world(fifo)


def test_unreadable_world_file_is_one_line(tmp_path):
    path = tmp_path / "locked.txt"
    path.write_text("---\n" + "\n".join(ROWS) + "\n")
    path.chmod(0)
    if os.access(path, os.R_OK):  # running as root: permissions do not apply
        pytest.skip("root reads any file")
    with pytest.raises(WorldError, match="locked.txt: cannot read"):
        load_world(path)


@pytest.mark.parametrize("n", [5, 16, 28, 36])
def test_world_with_no_room_is_refused_in_well_under_a_second(tmp_path, n):
    path = tmp_path / "small.txt"
    path.write_text("---\n" + "\n".join(["#" * n] + ["#" + "." * (n - 2) + "#"] * (n - 2)
                                        + ["#" * n]) + "\n")
    import scipy.ndimage  # noqa: F401 - imported before the clock starts
    t0 = time.perf_counter()
    with pytest.raises(WorldError, match="small.txt: no room"):
        load_world(path)
    assert time.perf_counter() - t0 < 0.8
