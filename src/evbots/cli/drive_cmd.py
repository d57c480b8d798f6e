"""``evbots drive CTRL --images DIR | --camera INDEX``: a controller on an image stream
(docs/vision.md; dissertation 4.3, 6.4).

Each frame is decoded into the 150 inputs (``evbots vision decode``), the controller is
stepped once with its own memory, and one JSON line of wheel commands is written per
frame: ``{"frame": i, "source": NAME, "left": L, "right": R}`` (clipped to [-1, 1]; the raw
outputs under ``"raw"`` when they were outside). This is the carry-over point to a real
robot. See :mod:`evbots.vision.drive`.
"""

from __future__ import annotations

import sys
from pathlib import Path

import typer

from evbots.cli.controller_help import CTRL_HELP, announce_network
from evbots.cli.errors import fail
from evbots.limits import MAX_SEED


def drive(ctrl: str = typer.Argument(..., help="Controller: " + CTRL_HELP),
          images: Path | None = typer.Option(None, "--images",
                                             help="Folder of frames, read in name order."),
          camera: int | None = typer.Option(None, "--camera",
                                            help="Camera index (needs OpenCV, the camera extra)."),
          frames: int | None = typer.Option(None, "--frames",
                                            help="Stop after this many frames."),
          team: str = typer.Option("red", "--team", help="The robot's team (red|green)."),
          out: Path | None = typer.Option(None, "--out",
                                          help="Write the JSON lines here (default stdout)."),
          seed: int = typer.Option(0, "--seed", min=0, max=MAX_SEED,
                                   help="Seed of the controller's random draws.")
          ) -> None:
    """Drive a controller from camera images: one JSON line of wheel commands per frame."""
    import itertools

    from evbots.controllers.errors import ControllerError
    from evbots.vision.decode import VisionError, team_code
    from evbots.vision.drive import camera_frames, drive_frames, file_frames, image_files

    if (images is None) == (camera is None):
        raise fail("give exactly one of --images DIR and --camera INDEX")
    if frames is not None and frames < 1:
        raise fail(f"--frames must be at least 1, got {frames}")
    try:
        team_code(team)
        if images is not None:
            image_files(images)  # a missing or empty folder fails before any output
            stream = file_frames(images)
            if frames is not None:
                stream = itertools.islice(stream, frames)
        elif camera is not None:  # one of the two, checked above
            stream = camera_frames(camera, frames)
    except VisionError as exc:
        raise fail(str(exc)) from None
    from evbots.vision.drive import resolve_controller

    try:
        controller = resolve_controller(ctrl, seed, announce=announce_network())
    except ControllerError as exc:
        raise fail(str(exc)) from None
    try:
        sink = open(out, "w", encoding="utf-8") if out is not None else sys.stdout  # noqa: SIM115
    except OSError as exc:
        raise fail(f"{out}: cannot write: {exc.strerror or exc}") from None
    try:
        drive_frames(controller, stream, team, sink)
    except (VisionError, ControllerError) as exc:  # a bad frame; a user controller failed
        raise fail(str(exc)) from None
    finally:
        if out is not None:
            sink.close()
