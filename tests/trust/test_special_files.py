"""Special files are refused, never waited on (issue 25): a FIFO with no writer where an
image, a user controller, a checkpoint or a league entrant is expected is one line naming
the path and what it is (docs/limits.md)."""

from __future__ import annotations

import os
import sys
import threading

import pytest

from evbots.controllers.errors import ControllerError
from evbots.controllers.user import load_user_controller
from evbots.evolution.checkpoint import CheckpointError, read_checkpoint
from evbots.vision.decode import VisionError, load_image

pytestmark = pytest.mark.skipif(sys.platform == "win32", reason="needs mkfifo")


def _raised_at_once(fn, *args) -> BaseException:
    """What ``fn(*args)`` raised, failing the test if it is still blocked after 5 s."""
    box: list[BaseException] = []

    def call() -> None:
        try:
            fn(*args)
        except BaseException as exc:  # noqa: BLE001 - handed to the test
            box.append(exc)

    t = threading.Thread(target=call, daemon=True)
    t.start()
    t.join(5)
    if t.is_alive():
        with open(args[0], "wb"):  # a writer releases the blocked open
            pass
        pytest.fail(f"{fn.__name__} waited on a FIFO")
    assert box, f"{fn.__name__} accepted a FIFO"
    return box[0]


def _fifo(path):
    os.mkfifo(path)
    return path


def test_a_fifo_as_an_image_is_refused_in_one_line(tmp_path):
    fifo = _fifo(tmp_path / "frame.png")
    exc = _raised_at_once(load_image, fifo)
    assert isinstance(exc, VisionError)
    assert str(exc).startswith(f"{fifo}: is a FIFO (named pipe), not a regular file")


def test_a_fifo_as_a_user_controller_is_refused_in_one_line(tmp_path):
    fifo = _fifo(tmp_path / "mine.py")
    exc = _raised_at_once(load_user_controller, f"python:{fifo}:Mine")
    assert isinstance(exc, ControllerError)
    assert str(exc).startswith(f"{fifo}: is a FIFO (named pipe), not a regular file")


def test_a_fifo_as_a_checkpoint_is_refused_in_one_line(tmp_path):
    fifo = _fifo(tmp_path / "checkpoint.bin")

    def read(path):
        read_checkpoint(path.parent, ops=None)

    exc = _raised_at_once(read, fifo)
    assert isinstance(exc, CheckpointError)
    assert str(exc).startswith(f"{fifo}: is a FIFO (named pipe), not a regular file")
