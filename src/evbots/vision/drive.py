"""Controllers on image streams: the carry-over point to a real robot (docs/vision.md; 4.3, 6.4).

In the dissertation a controller evolved in simulation was moved to a real EvBot
unchanged: each video frame was decoded into the range data the simulator produces, fed
to the network, and its two outputs sent to the wheels (4.2-4.3). :func:`drive_frames`
does the same here on a sequence of images:

1. decode the frame (:func:`evbots.vision.decode.decode_image`, the given team's view),
2. step the controller once on the 150 inputs with its own memory (a network keeps its
   activation history across frames, eq 4.8; the knowledge-based controller its memory),
3. write one JSON line ``{"frame": i, "source": NAME, "left": L, "right": R}``: the wheel
   commands clipped to [−1, 1] as the simulated motors clip them (docs/motion.md), with the raw
   outputs under ``"raw"`` when they were outside that range.

Frames come from the sorted image files of a folder (:func:`image_files`) or from a camera
through OpenCV (:func:`camera_frames`, the optional ``evbots[camera]`` extra): camera
frames are converted from BGR to RGB and resized to 160 × 120 (area interpolation).

Controllers (:func:`resolve_controller`, the one place a spec becomes a stepper): every
spec of :func:`evbots.evaluation.controller_spec.parse_controller` — a network file (JSON
controller, binary population ``FILE`` or ``FILE#K``), a run directory, a named controller
(``kb``, ``wanderer``, ``random``, ``idle``) or ``python:PATH.py:Class``. Networks are
stepped with the plain reference update (:func:`evbots.networks.reference.step`); the
named controllers with their reference step, their random draws (kb's uniform, random's
normals) from a generator seeded by ``seed``.
"""

from __future__ import annotations

import contextlib
import copy
import json
import math
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol, TextIO

import numpy as np

from evbots.controllers.errors import ControllerError
from evbots.controllers.registry import NamedController
from evbots.controllers.user import USER_FAULTS, user_code_failed
from evbots.evaluation.controller_spec import parse_controller
from evbots.networks.genome import Network
from evbots.networks.reference import new_history, step
from evbots.vision.camera import DEFAULT_CAMERA, CameraModel
from evbots.vision.decode import VisionError, decode_image, load_image, team_code

__all__ = [
    "IMAGE_SUFFIXES",
    "FrameController",
    "camera_frames",
    "clip_command",
    "drive_frames",
    "file_frames",
    "image_files",
    "resolve_controller",
]

#: File name endings read as images from a folder (case-insensitive).
IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp", ".ppm", ".pgm", ".tif", ".tiff", ".gif")


class FrameController(Protocol):
    """One robot's controller, stepped once per frame."""

    label: str

    def reset(self) -> None:
        """Start a new run: zero the memory (and restart the random draws)."""

    def step(self, inputs: np.ndarray) -> tuple[float, float]:
        """The raw ``(left, right)`` outputs for this frame's 150 inputs."""


@dataclass
class _NetworkController:
    net: Any
    label: str
    history: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        self.reset()

    def reset(self) -> None:
        self.history = new_history(self.net)

    def step(self, inputs: np.ndarray) -> tuple[float, float]:
        out = step(self.net, np.asarray(inputs, dtype=np.float64), self.history)
        return float(out[0]), float(out[1])


@dataclass
class _NamedController:
    ctrl: Any
    label: str
    seed: int
    memory: np.ndarray = field(init=False)
    rng: np.random.Generator = field(init=False)

    def __post_init__(self) -> None:
        self.reset()

    def reset(self) -> None:
        self.memory = np.zeros(self.ctrl.memory_size)
        self.rng = np.random.default_rng(self.seed)

    def step(self, inputs: np.ndarray) -> tuple[float, float]:
        if self.ctrl.draws == "uniform":
            draw: Any = self.rng.random()
        elif self.ctrl.draws == "normal":
            draw = self.rng.standard_normal(2)
        else:
            draw = np.zeros(0)
        left, right = self.ctrl.act_reference(
            np.asarray(inputs, dtype=np.float64), self.memory, draw
        )
        return float(left), float(right)


@dataclass
class _UserController:
    prototype: Any
    label: str
    seed: int
    live: Any = field(init=False)
    frame: int = field(init=False, default=0)

    def __post_init__(self) -> None:
        self.reset()

    def reset(self) -> None:
        self.frame = 0
        try:
            self.live = copy.deepcopy(self.prototype)
            self.live.reset(np.random.default_rng(self.seed))
        except USER_FAULTS as exc:  # the user's code failed (sys.exit too): one line
            raise user_code_failed(self.prototype, "reset", exc) from None

    def step(self, inputs: np.ndarray) -> tuple[float, float]:
        try:
            left, right = self.live.act(np.array(inputs, dtype=np.float64))
            out = float(left), float(right)
        except USER_FAULTS as exc:  # the user's code failed (sys.exit too): one line
            raise user_code_failed(self.live, f"act at frame {self.frame}", exc) from None
        self.frame += 1
        return out


def resolve_controller(spec: str, seed: int = 0, announce: Any = None) -> FrameController:
    """The frame-by-frame controller a command-line spec names (module docstring);
    ``announce`` as in :meth:`evbots.evaluation.controller_spec.ControllerSpec.resolve`.

    Raises:
        evbots.controllers.errors.ControllerError: an unknown or unreadable spec.
    """
    parsed = parse_controller(spec)
    obj = parsed.resolve(announce=announce)
    if isinstance(obj, Network):  # its input count checked by resolve (ctf's 150)
        return _NetworkController(obj, parsed.label)
    if isinstance(obj, NamedController):
        return _NamedController(obj, parsed.label, seed)
    if hasattr(obj, "act") and hasattr(obj, "reset"):
        return _UserController(obj, parsed.label, seed)
    raise ControllerError(f"{spec}: cannot drive a {type(obj).__name__} from images")


def clip_command(v: float) -> float:
    """A wheel command as the motors take it: clipped to [−1, 1], NaN as 0 (docs/motion.md)."""
    if not math.isfinite(v):
        return 0.0 if math.isnan(v) else math.copysign(1.0, v)
    return min(1.0, max(-1.0, v))


def image_files(directory: str | Path) -> list[Path]:
    """The image files of a folder, sorted by name (raises :class:`VisionError`)."""
    d = Path(directory)
    if not d.is_dir():
        raise VisionError(f"{d}: no such image folder")
    files = sorted(p for p in d.iterdir() if p.is_file() and p.suffix.lower() in IMAGE_SUFFIXES)
    if not files:
        raise VisionError(f"{d}: no image files ({', '.join(IMAGE_SUFFIXES)})")
    return files


def file_frames(
    directory: str | Path, camera: CameraModel = DEFAULT_CAMERA
) -> Iterator[tuple[str, np.ndarray]]:
    """``(file name, image)`` for every image of a folder, in sorted order."""
    for p in image_files(directory):
        yield p.name, load_image(p, camera)


@contextlib.contextmanager
def _opencv_quiet(cv2: Any) -> Iterator[None]:
    """OpenCV's log level at ERROR for the block (a stand-in ``cv2`` without
    ``utils.logging`` is left alone)."""
    log = getattr(getattr(cv2, "utils", None), "logging", None)
    if log is None:
        yield
        return
    before = log.getLogLevel()
    log.setLogLevel(log.LOG_LEVEL_ERROR)
    try:
        yield
    finally:
        log.setLogLevel(before)


def camera_frames(
    index: int, max_frames: int | None = None, camera: CameraModel = DEFAULT_CAMERA
) -> Iterator[tuple[str, np.ndarray]]:
    """Frames of camera ``index`` through OpenCV (``pip install evbots[camera]``).

    Raises:
        VisionError: OpenCV missing, or the camera cannot be opened.
    """
    try:
        import cv2
    except ImportError:
        raise VisionError(
            "--camera needs OpenCV: pip install 'evbots[camera]' (opencv-python-headless)"
        ) from None
    with _opencv_quiet(cv2):  # OpenCV's own WARN lines would bury the one-line error
        cap = cv2.VideoCapture(int(index))
    if not cap.isOpened():
        raise VisionError(f"camera {index}: cannot be opened (no such camera, or it is in use)")
    try:
        n = 0
        while max_frames is None or n < max_frames:
            ok, bgr = cap.read()
            if not ok:
                break
            rgb = cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)
            if rgb.shape[:2] != (camera.rows, camera.cols):
                rgb = cv2.resize(rgb, (camera.cols, camera.rows), interpolation=cv2.INTER_AREA)
            yield f"camera{index}:{n}", rgb
            n += 1
    finally:
        cap.release()


def drive_frames(
    controller: FrameController,
    frames: Iterable[tuple[str, np.ndarray]],
    team: str | int = "red",
    out: TextIO | None = None,
    camera: CameraModel = DEFAULT_CAMERA,
) -> list[dict]:
    """Run ``controller`` over ``frames``; write one JSON line per frame to ``out``.

    Returns the records written. Raises :class:`VisionError` on a bad frame (the lines of
    the frames before it are already written).
    """
    team_i = team_code(team)
    records = []
    for i, (name, img) in enumerate(frames):
        res = decode_image(img, team_i, camera, name=name)
        raw_l, raw_r = controller.step(res.inputs)
        rec: dict[str, Any] = {
            "frame": i,
            "source": name,
            "left": clip_command(raw_l),
            "right": clip_command(raw_r),
        }
        if (rec["left"], rec["right"]) != (raw_l, raw_r):
            rec["raw"] = [v if math.isfinite(v) else str(v) for v in (raw_l, raw_r)]
        records.append(rec)
        if out is not None:
            out.write(json.dumps(rec) + "\n")
            out.flush()
    return records
