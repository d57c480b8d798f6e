"""The vision pipeline: a camera image → range vectors → controller inputs (docs/vision.md;
dissertation 4.2, eq 4.1, Fig 4.3).

The image is decomposed as in 4.2:

1. **Classify** every pixel as black, red, green or other (other is ignored), with these
   thresholds on the 0-255 RGB values (``m = max(R, G, B)``):

   ======= ==========================================================
   class   rule (tested in this order)
   ======= ==========================================================
   black   ``m < 80``
   red     ``R ≥ 110`` and ``R − max(G, B) ≥ 60`` and ``R ≥ 1.8·max(G, B)``
   green   ``G ≥ 100`` and ``G − max(R, B) ≥ 50`` and ``G ≥ 1.6·max(R, B)``
   other   anything else (the blue backdrop, the floor, grey, white)
   ======= ==========================================================

   The ratio conditions keep a grey floor whose colour balance has drifted (colour
   jitter) from turning red or green; a blurred edge between a red skirt and the grey
   floor still counts as red.

2. **Split at the horizon** (between rows 59 and 60 of 120): robot skirts are below it,
   goal bands above it (4.2).
3. **Sum per column** the pixels of each object type: wall = black pixels of the whole
   column; red/green robot = red/green pixels below the horizon; red/green goal =
   red/green pixels above it. This gives ``Σp`` ``(5, 160)``.
4. **Distance** ``d = K·H/Σp`` (**eq 4.1**) with the calibration constant ``K`` and the
   physical height ``H`` of the type (:meth:`CameraModel.heights
   <evbots.vision.camera.CameraModel.heights>`; fitted by :mod:`evbots.vision.calibrate`).
   ``Σp = 0`` or ``d ≥ 60`` is no detection.
5. **Occlusion**: per column only the closest detection is kept (ties go to the lower
   type, wall first, as in the simulator); every other type reads the maximum range 60.
   Nothing detected → all five read 60.

The result has the simulator's format exactly (docs/sensors.md): the ``rays`` ``(5, 160)`` in
world colours ``[wall, red_robot, green_robot, red_goal, green_goal]``, and the 150
``inputs`` in the observer's team view, reduced by the simulator's own
:func:`~evbots.simulation.sensors.reduction.inputs_from_rays` (min over 30 groups,
divided by 60). The observer's team must be given (red by default).

**Error bound of a noiseless image** (:data:`NOISELESS_RANGE_BOUND`). With the synthetic
camera every column shows first what ray ``k`` meets first, so the only error is pixel
rounding. A skirt or goal band spanning ``x = K·H/d`` pixels from the horizon covers
``n ∈ (x − ½, x + ½]`` pixel centres, so ``|d_cam − d| < d·½/(x − ½) = d²/(2K·H − d)``;
a wall spans ``x`` pixels on each side of the horizon, ``n ∈ (2x − 1, 2x + 1)`` and the
same bound holds with its ``H`` twice as large and ``x`` defined per half. At ``d = 60``
(the worst case, ``K·H = 179.5`` px·in) this is 12.04 in, i.e. 0.201 in input units
(readings beyond 60 are clipped, which only shrinks errors). Partly hidden objects lose
pixels and so decode *farther*, never nearer than the object in front of them.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from evbots.fileio import NotRegularFile, check_regular
from evbots.simulation.params import N_GROUPS, OBJECT_TYPES, SENSOR_RANGE
from evbots.simulation.sensors.reduction import inputs_from_rays
from evbots.vision.camera import DEFAULT_CAMERA, CameraModel

__all__ = [
    "BLACK", "BLACK_MAX", "CLASS_NAMES", "DecodeResult", "GREEN", "NOISELESS_RANGE_BOUND",
    "OTHER", "RED",
    "VisionError", "classify", "column_sums", "decode_image", "load_image", "rays_from_sums",
    "result_json", "team_code",
]

#: Largest |d_cam − d_sim| (inches) on any ray of a noiseless synthetic image, for the
#: default camera (module docstring); divided by 60, the bound on every input.
NOISELESS_RANGE_BOUND = 12.05

OTHER, BLACK, RED, GREEN = 0, 1, 2, 3
CLASS_NAMES = ("other", "black", "red", "green")
#: A pixel is black when its brightest channel is below this.
BLACK_MAX = 80
#: Red: R at least RED_MIN, at least RED_MARGIN above and RED_RATIO times max(G, B).
RED_MIN, RED_MARGIN, RED_RATIO = 110, 60, 1.8
#: Green: G at least GREEN_MIN, at least GREEN_MARGIN above and GREEN_RATIO times max(R, B).
GREEN_MIN, GREEN_MARGIN, GREEN_RATIO = 100, 50, 1.6


class VisionError(ValueError):
    """A bad image or vision input (wrong size, unreadable, not an image)."""


def team_code(team: str | int) -> int:
    """0 for ``red``, 1 for ``green``."""
    if team in (0, 1):
        return int(team)
    if isinstance(team, str) and team.lower() in ("red", "green"):
        return 0 if team.lower() == "red" else 1
    raise VisionError(f"team must be red or green, got {team!r}")


def check_image(img: np.ndarray, camera: CameraModel = DEFAULT_CAMERA,
                name: str = "image") -> np.ndarray:
    """Validate an image array: ``(rows, cols, 3)`` (an alpha channel is dropped), values
    0-255; returns it as ``uint8``. Raises :class:`VisionError`."""
    a = np.asarray(img)
    if a.ndim == 3 and a.shape[2] == 4:
        a = a[:, :, :3]
    if a.ndim != 3 or a.shape[2] != 3:
        raise VisionError(f"{name}: expected an RGB image, got an array of shape {a.shape}")
    if a.shape[:2] != (camera.rows, camera.cols):
        raise VisionError(f"{name}: expected {camera.cols} x {camera.rows} pixels "
                          f"(width x height), got {a.shape[1]} x {a.shape[0]}")
    if a.dtype != np.uint8:
        if not np.issubdtype(a.dtype, np.number) or not np.isfinite(a).all() \
                or a.min() < 0 or a.max() > 255:
            raise VisionError(f"{name}: pixel values must be numbers in 0..255")
        a = np.rint(a).astype(np.uint8)
    return a


#: Pillow modes whose samples are 8 bits, so 0..255 by construction. An image of another
#: mode (16-bit, 32-bit integer or floating-point samples: ``I;16``, ``I``, ``F``) is read
#: only if every sample is a number in 0..255, as the thresholds above assume; Pillow's
#: own conversion would clip the rest silently (NaN to black, 65535 to white).
EIGHT_BIT_MODES = frozenset({"1", "L", "LA", "La", "P", "PA", "RGB", "RGBA", "RGBa", "RGBX",
                             "CMYK", "YCbCr", "LAB", "HSV"})
_PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


#: The bit depths of each PNG colour type (the PNG specification, 11.2.2).
_PNG_DEPTHS = {0: (1, 2, 4, 8, 16), 2: (8, 16), 3: (1, 2, 4, 8), 4: (8, 16), 6: (8, 16)}
#: What Pillow's modes of more than 8 bits a sample hold, for the messages.
_MODE_WORDS = {"F": "32-bit floating-point", "I": "32-bit integer", "I;16": "16-bit"}


def _check_png_header(path: Path, want: tuple[int, int]) -> None:
    """A PNG file's ``IHDR`` (width, height, bit depth, colour type), read before Pillow
    opens it, so that a bad one is named field by field; other formats pass."""
    with open(path, "rb") as f:
        head = f.read(26)
    if len(head) < 26 or not head.startswith(_PNG_SIGNATURE) or head[12:16] != b"IHDR":
        return
    width, height = int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")
    if (width, height) != want:
        raise VisionError(f"{path}: expected {want[0]} x {want[1]} pixels (width x height), "
                          f"got {width} x {height} (PNG header)")
    depth, colour = head[24], head[25]
    if depth not in _PNG_DEPTHS.get(colour, ()):
        raise VisionError(f"{path}: PNG header: bit depth {depth} with colour type {colour} "
                          "is not a valid PNG combination")


def _check_samples(im: object, path: Path) -> None:
    """Refuse an image that is not 8-bit whose samples are not all numbers in 0..255."""
    mode = getattr(im, "mode", "")
    if mode in EIGHT_BIT_MODES:
        return
    try:
        a = np.asarray(im)
    except (TypeError, ValueError):
        raise VisionError(f"{path}: images of mode {mode} are not read (8-bit RGB, "
                          "grey or palette images are; docs/vision.md)") from None
    if not np.issubdtype(a.dtype, np.number):
        raise VisionError(f"{path}: images of mode {mode} are not read (docs/vision.md)")
    with np.errstate(invalid="ignore"):
        bad = ~((a >= 0) & (a <= 255))  # NaN fails both
    if bad.any():
        where = tuple(int(i) for i in np.argwhere(bad)[0])
        value = a[where]
        text = f"{float(value):.7g}" if np.issubdtype(a.dtype, np.floating) else str(int(value))
        kind = _MODE_WORDS.get(mode, "non-8-bit")
        raise VisionError(f"{path}: pixel (x {where[1]}, y {where[0]}) is {text}: the "
                          f"samples of a {kind} image (mode {mode}) must be numbers in "
                          "0..255 (docs/vision.md)")


def load_image(path: str | Path, camera: CameraModel = DEFAULT_CAMERA) -> np.ndarray:
    """Read an image file (PNG, JPEG, …) as ``uint8 (120, 160, 3)`` RGB.

    The size is checked from the header before the pixels are decoded (a PNG's own
    ``IHDR`` first, so that a width or height of 0 or 2^31, or a bit depth that is not
    PNG's, is named as such); the samples
    of an image that is not 8-bit must be numbers in 0..255 (:data:`EIGHT_BIT_MODES`).

    Raises:
        VisionError: missing or unreadable file, not an image, the wrong size, or a
            sample outside 0..255 (the message names the pixel and its value).
    """
    # local: Pillow takes 0.05 s to import, needed only here
    from PIL import Image, UnidentifiedImageError

    p = Path(path)
    try:
        check_regular(p, "image")  # a FIFO would block the read
    except NotRegularFile as exc:
        raise VisionError(str(exc)) from None
    if not p.is_file():
        raise VisionError(f"{p}: no such image file")
    want = (camera.cols, camera.rows)
    try:
        _check_png_header(p, want)
    except OSError as exc:
        raise VisionError(f"{p}: unreadable image ({exc.strerror or exc})") from None
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error", Image.DecompressionBombWarning)
            with Image.open(p) as im:  # reads the header only
                if im.size != want:  # refused before the pixels are decoded
                    raise VisionError(f"{p}: expected {want[0]} x {want[1]} pixels "
                                      f"(width x height), got {im.size[0]} x {im.size[1]}")
                im.load()
                _check_samples(im, p)
                rgb = im.convert("RGB")
    except VisionError:
        raise
    except (Image.DecompressionBombError, Image.DecompressionBombWarning) as exc:
        raise VisionError(f"{p}: refused as a decompression bomb ({exc})") from None
    except UnidentifiedImageError:
        raise VisionError(f"{p}: not an image (unknown or corrupt format)") from None
    except (OSError, ValueError, SyntaxError) as exc:
        raise VisionError(f"{p}: unreadable image ({exc})") from None
    return check_image(np.asarray(rgb), camera, str(p))


def classify(img: np.ndarray) -> np.ndarray:
    """int8 ``(rows, cols)`` class per pixel: 0 other, 1 black, 2 red, 3 green (step 1)."""
    a = np.asarray(img).astype(np.int16)
    r, g, b = a[..., 0], a[..., 1], a[..., 2]
    out = np.zeros(a.shape[:2], dtype=np.int8)
    black = np.maximum(np.maximum(r, g), b) < BLACK_MAX
    gb = np.maximum(g, b)
    rb = np.maximum(r, b)
    red = ~black & (r >= RED_MIN) & (r - gb >= RED_MARGIN) & (r >= RED_RATIO * gb)
    green = ~black & ~red & (g >= GREEN_MIN) & (g - rb >= GREEN_MARGIN) \
        & (g >= GREEN_RATIO * rb)
    out[black] = BLACK
    out[red] = RED
    out[green] = GREEN
    return out


def column_sums(classes: np.ndarray, horizon: int) -> np.ndarray:
    """int64 ``(5, cols)`` Σp per type and column (steps 2-3), world-colour order."""
    up, low = classes[:horizon], classes[horizon:]
    return np.stack([
        (classes == BLACK).sum(axis=0),
        (low == RED).sum(axis=0),
        (low == GREEN).sum(axis=0),
        (up == RED).sum(axis=0),
        (up == GREEN).sum(axis=0),
    ]).astype(np.int64)


def candidate_ranges(sums: np.ndarray, camera: CameraModel = DEFAULT_CAMERA,
                     k: float | dict[str, float] | None = None) -> np.ndarray:
    """float64 ``(5, cols)``: ``K·H/Σp`` per type (eq 4.1), ``inf`` where ``Σp = 0``.

    ``k`` overrides the camera's K: one value, or one per type (a calibration)."""
    heights = camera.heights()
    out = np.full(sums.shape, np.inf)
    for t, name in enumerate(OBJECT_TYPES):
        kt = camera.k if k is None else (k[name] if isinstance(k, dict) else float(k))
        nz = sums[t] > 0
        out[t, nz] = kt * heights[name] / sums[t, nz]
    return out


def rays_from_sums(sums: np.ndarray, camera: CameraModel = DEFAULT_CAMERA,
                   max_range: float = SENSOR_RANGE,
                   k: float | dict[str, float] | None = None) -> np.ndarray:
    """float64 ``(5, cols)`` range vectors: eq 4.1, then the closest detection per column
    (steps 4-5)."""
    cand = candidate_ranges(sums, camera, k)
    n = cand.shape[1]
    best = np.argmin(cand, axis=0)  # first minimum: ties go to the lower type
    d_best = cand[best, np.arange(n)]
    rays = np.full(cand.shape, float(max_range))
    seen = d_best < max_range
    rays[best[seen], np.arange(n)[seen]] = d_best[seen]
    return rays


@dataclass(frozen=True, eq=False)
class DecodeResult:
    """Every stage of the decomposition of one image (Fig 4.3).

    Attributes:
        image: uint8 ``(rows, cols, 3)``; classes: int8 ``(rows, cols)``;
        sums: int64 ``(5, cols)`` Σp; rays: float64 ``(5, cols)`` world colours;
        inputs: float64 ``(150,)`` team view; team: 0 red, 1 green.
    """

    image: np.ndarray
    classes: np.ndarray
    sums: np.ndarray
    rays: np.ndarray
    inputs: np.ndarray
    team: int

    def to_json(self) -> dict:
        return result_json(self.rays, self.inputs)


def result_json(rays: np.ndarray, inputs: np.ndarray) -> dict:
    """The ``evbots sense --json`` structure: ``{"rays": {type: [160]}, "inputs": [150]}``."""
    return {"rays": {name: [float(v) for v in rays[t]] for t, name in enumerate(OBJECT_TYPES)},
            "inputs": [float(v) for v in inputs]}


def decode_image(img: np.ndarray, team: str | int = "red", camera: CameraModel = DEFAULT_CAMERA,
           max_range: float = SENSOR_RANGE, n_groups: int = N_GROUPS,
           k: float | dict[str, float] | None = None, name: str = "image") -> DecodeResult:
    """Decode one camera image into range vectors and controller inputs (4.2, eq 4.1).

    Args:
        img: RGB image ``(120, 160, 3)`` (``uint8`` or numbers in 0..255).
        team: the observer's team (``"red"``/``"green"`` or 0/1), for the team view.
        camera: the camera geometry (H per type, K, horizon); k: optional calibrated K.
        max_range: sensor range; n_groups: groups of the reduction (30).
        name: used in error messages.

    Raises:
        VisionError: a bad image or team.
    """
    team_i = team_code(team)
    a = check_image(img, camera, name)
    classes = classify(a)
    sums = column_sums(classes, camera.horizon)
    rays = rays_from_sums(sums, camera, max_range, k)
    inputs = inputs_from_rays(rays, team_i, n_groups, max_range)
    return DecodeResult(image=a, classes=classes, sums=sums, rays=rays, inputs=inputs,
                        team=team_i)
