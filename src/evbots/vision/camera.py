"""The synthetic robot-eye camera (docs/vision.md; dissertation 4.2, eq 4.1, Fig 4.3).

It renders the 120 × 160 RGB image that an EvBot's camera would see in a simulated
world, so that the vision pipeline (:mod:`evbots.vision.decode`) can be run, tested and
calibrated without a real robot.

Camera model
============

* **Cylindrical, columns uniform in angle.** Column ``k`` (0..159, left to right) looks
  along the body-frame angle ``φ_k = 24° − (k + ½)·0.3°``: exactly the direction of
  sensor ray ``k`` of the video range-finder emulation (docs/sensors.md). The optical centre is
  the robot's centre (the rays' origin) and the observer's own body is invisible, as for
  the simulated sensor. Each column is point-sampled along its central ray, so what
  the column shows first is exactly what ray ``k`` meets first.
* **Vertical perspective.** Within a column, a point at horizontal distance ``t`` along
  the ray and height ``z`` above the floor is imaged at the (continuous) row
  ``v = 60 − K·(z − h_c)/t``; rows are numbered from the top, the **horizon** is the
  line ``v = 60`` between rows 59 and 60, and a pixel row ``i`` shows whatever covers
  its centre ``v = i + ½``. An object of physical height ``H`` facing the camera at
  distance ``t`` therefore spans ``K·H/t`` pixels: **eq 4.1**, ``d = K·H/Σp``.
* ``K = 1/0.3° = 190.99`` pixels per unit of ``tan(elevation)``: square pixels at the
  horizon (the vertical pixel pitch there equals the 0.3° column pitch).
* **Heights** (inches, a scale model of the EvBot maze: the text gives no dimensions)::

      type          painted as                          z range          H
      wall          black, floor to top                 [0, 2·h_c]       1.88
      robot         red/green skirt below the horizon   [0, h_c]         0.94
                    grey upper body (ignored)           [h_c, 1.5·h_c]
      goal          white post (ignored)                [0, h_c]
                    red/green band above the horizon    [h_c, 2·h_c]     0.94

  with the camera height ``h_c = 0.94`` in. ``K·H/60 = 2.99`` px for robots and goals
  (6 px for walls) at the maximum range, and nothing saturates before the closest
  approach any valid state allows (3 in: a robot's radius, docs/motion.md): ``K·h_c/3 < 60``.
  Skirts always appear below the horizon and goal bands above it (4.2), and a wall
  (floor to ``2·h_c``) hides everything behind it.
* **Backdrop.** Above the horizon, anything not covered shows the blue backdrop of the
  real maze (4.1); below it, the floor (a light "other" colour).

Rendering is a z-buffer over layers: the walls (first wall cell of each column's ray at
any distance, from :func:`evbots.simulation.sensors.video_compiled.observe` with an
unlimited range) and each robot and goal (its first intersection with the column's ray
when no wall is in front). Objects beyond the 60-inch sensor range are drawn as well:
the camera sees them, the decoder discards them.

Noise
=====

:class:`CameraNoise` adds, in this order and from an explicit ``numpy`` generator:
Gaussian blur (``blur`` pixels, σ of the kernel), colour jitter (one gain per channel per
image, ``1 + N(0, jitter)``), and independent Gaussian pixel noise (``pixel`` σ in 0-255
units); the result is rounded and clipped to ``uint8``. :meth:`CameraNoise.from_level`
maps one scalar level to the three (level 1: ``pixel = 20``, ``blur = 1``,
``jitter = 0.08``).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from evbots.simulation.params import (
    GOAL_RADIUS,
    HALF_FOV,
    N_RAYS,
    ROBOT_RADIUS,
    SimParams,
)
from evbots.simulation.sensors.video_compiled import observe
from evbots.simulation.sensors.video_reference import observe_reference
from evbots.worlds.world import World

if TYPE_CHECKING:
    from evbots.simulation.scene import Scene

__all__ = [
    "COLOURS", "CameraModel", "CameraNoise", "DEFAULT_CAMERA", "IMAGE_COLS", "IMAGE_ROWS",
    "HORIZON", "K_DESIGN", "apply_noise", "column_depths", "placement_objects", "render",
    "render_layers", "render_scene",
]

#: Image size (4.2): 120 rows × 160 columns.
IMAGE_ROWS = 120
IMAGE_COLS = N_RAYS
#: Row index of the first row below the horizon (the horizon is the line v = 60).
HORIZON = IMAGE_ROWS // 2
#: Design value of K (eq 4.1): pixels per unit of tan(elevation), square pixels at the
#: horizon for a 0.3° column pitch.
K_DESIGN = 1.0 / (2.0 * HALF_FOV / N_RAYS)

#: The rendered colours (RGB, 0-255).
COLOURS: dict[str, tuple[int, int, int]] = {
    "backdrop": (55, 85, 195),
    "floor": (150, 150, 150),
    "wall": (22, 22, 26),
    "red": (205, 35, 35),
    "green": (35, 170, 60),
    "robot_body": (110, 110, 120),
    "goal_post": (228, 228, 222),
}


@dataclass(frozen=True)
class CameraModel:
    """Geometry of the synthetic camera (see the module docstring).

    Attributes:
        k: K of eq 4.1, pixels per unit of tan(elevation).
        camera_height: h_c, height of the optical centre above the floor (in); also the
            top of the robot skirts and the bottom of the goal bands.
        wall_height: height of every wall (in); must be at least the top of the goal bands.
        goal_band_height: height of the coloured band of a goal, above h_c (in).
        robot_body_height: height of a robot's grey upper body above h_c (in).
        rows, cols: image size; ``cols`` equals the number of sensor rays.
    """

    k: float = K_DESIGN
    camera_height: float = 0.94
    wall_height: float = 1.88
    goal_band_height: float = 0.94
    robot_body_height: float = 0.47
    rows: int = IMAGE_ROWS
    cols: int = IMAGE_COLS

    def __post_init__(self) -> None:
        if not (self.k > 0 and self.camera_height > 0 and self.goal_band_height > 0
                and self.robot_body_height >= 0):
            raise ValueError("camera constants must be positive")
        if self.wall_height < self.camera_height + self.goal_band_height:
            raise ValueError("walls must be at least as tall as the top of the goal bands")
        if self.rows % 2 or self.rows < 2 or self.cols < 1:
            raise ValueError("the image needs an even number of rows and at least one column")

    @property
    def horizon(self) -> int:
        """First row below the horizon line (60 for 120 rows)."""
        return self.rows // 2

    def heights(self) -> dict[str, float]:
        """H of eq 4.1 per object type (world colours), inches."""
        return {"wall": self.wall_height, "red_robot": self.camera_height,
                "green_robot": self.camera_height, "red_goal": self.goal_band_height,
                "green_goal": self.goal_band_height}

    def apparent_height(self, obj_type: str, distance: float) -> float:
        """K·H/d: the continuous number of pixels an object of a type spans (eq 4.1)."""
        return self.k * self.heights()[obj_type] / distance

    def to_json(self) -> dict:
        return {**dataclasses.asdict(self), "horizon": self.horizon, "H": self.heights()}


DEFAULT_CAMERA = CameraModel()


@dataclass(frozen=True)
class CameraNoise:
    """Camera noise levels (all 0: a perfect camera).

    Attributes:
        pixel: σ of independent Gaussian noise per pixel and channel (0-255 units).
        blur: σ of a Gaussian blur kernel, pixels.
        jitter: σ of the per-image, per-channel multiplicative colour gain.
    """

    pixel: float = 0.0
    blur: float = 0.0
    jitter: float = 0.0

    def __post_init__(self) -> None:
        for name in ("pixel", "blur", "jitter"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0):
                raise ValueError(f"noise {name} must be a finite number >= 0, got {v!r}")

    @classmethod
    def from_level(cls, level: float) -> CameraNoise:
        """The noise of one scalar level: ``pixel = 20·L``, ``blur = 1.0·L``,
        ``jitter = 0.08·L`` (level 0 is noiseless)."""
        if not (math.isfinite(level) and level >= 0):
            raise ValueError(f"noise level must be a finite number >= 0, got {level!r}")
        return cls(pixel=20.0 * level, blur=1.0 * level, jitter=0.08 * level)

    @property
    def is_zero(self) -> bool:
        return self.pixel == 0 and self.blur == 0 and self.jitter == 0


def column_depths(world: World, x: float, y: float, heading: float, obj_x: np.ndarray,
                  obj_y: np.ndarray, obj_r: np.ndarray, obj_kind: np.ndarray,
                  params: SimParams | None = None,
                  compiled: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """Per-layer visible depth along every column's ray.

    Returns:
        ``wall`` float64 ``(cols,)``: distance to the first wall cell (any distance), and
        ``obj`` float64 ``(m, cols)``: distance to object ``o`` along column ``k`` when the
        ray meets it before any wall, ``inf`` elsewhere. Uses the simulator's ray caster
        (:func:`~evbots.simulation.sensors.video_compiled.observe`; with
        ``compiled=False`` its plain twin ``observe_reference``).
    """
    cast = observe if compiled else observe_reference
    params = params or SimParams()
    far = math.hypot(world.width, world.height) + 4.0 * world.cell_size
    p = dataclasses.replace(params, sensor_range=far)
    empty = np.zeros(0)
    wall, _ = cast(world, x, y, heading, empty, empty, empty, np.zeros(0, np.int64), params=p)
    m = len(obj_x)
    obj = np.full((m, p.n_rays), np.inf)
    for o in range(m):
        d, kd = cast(world, x, y, heading, obj_x[o:o + 1], obj_y[o:o + 1], obj_r[o:o + 1],
                     np.asarray(obj_kind[o:o + 1], dtype=np.int64), params=p)
        hit = kd == int(obj_kind[o])
        obj[o, hit] = d[hit]
    return wall, obj


def _band_mask(rows: int, horizon: int, k: float, t: np.ndarray, h_c: float, z0: float,
               z1: float) -> np.ndarray:
    """bool ``(rows, cols)``: pixels whose centres lie in the image of ``z ∈ [z0, z1]``
    at per-column distance ``t`` (``inf`` = absent)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = np.where(np.isfinite(t), 1.0 / t, 0.0)
    top = horizon - k * (z1 - h_c) * inv  # continuous row of the top edge
    bot = horizon - k * (z0 - h_c) * inv
    centre = np.arange(rows, dtype=np.float64)[:, None] + 0.5
    present = np.isfinite(t)[None, :]
    return present & (centre >= top[None, :]) & (centre < bot[None, :])


def render_layers(wall: np.ndarray, obj: np.ndarray, obj_kind: np.ndarray,
                  camera: CameraModel = DEFAULT_CAMERA) -> np.ndarray:
    """The noiseless image, float64 ``(rows, cols, 3)`` in 0-255, from layer depths.

    ``obj_kind`` are the world-colour kinds (1 red robot, 2 green robot, 3 red goal,
    4 green goal) of the rows of ``obj``. A pixel shows the nearest surface covering it.
    """
    rows, cols, hz, k, h_c = camera.rows, camera.cols, camera.horizon, camera.k, \
        camera.camera_height
    img = np.empty((rows, cols, 3))
    img[:hz] = COLOURS["backdrop"]
    img[hz:] = COLOURS["floor"]
    zbuf = np.full((rows, cols), np.inf)

    def paint(t: np.ndarray, z0: float, z1: float, colour: str) -> None:
        m = _band_mask(rows, hz, k, t, h_c, z0, z1)
        m &= t[None, :] < zbuf
        img[m] = COLOURS[colour]
        zbuf[m] = np.broadcast_to(t[None, :], zbuf.shape)[m]

    paint(wall, 0.0, camera.wall_height, "wall")
    for o in range(obj.shape[0]):
        kd = int(obj_kind[o])
        colour = "red" if kd in (1, 3) else "green"
        if kd in (1, 2):  # robot: skirt below the horizon, grey body above
            paint(obj[o], 0.0, h_c, colour)
            if camera.robot_body_height > 0:
                paint(obj[o], h_c, h_c + camera.robot_body_height, "robot_body")
        else:  # goal: white post below the horizon, coloured band above
            paint(obj[o], 0.0, h_c, "goal_post")
            paint(obj[o], h_c, h_c + camera.goal_band_height, colour)
    return img


def apply_noise(img: np.ndarray, noise: CameraNoise | None,
                rng: np.random.Generator | None) -> np.ndarray:
    """Blur, colour jitter and pixel noise (in that order) → ``uint8`` image."""
    out = np.asarray(img, dtype=np.float64)
    if noise is not None and not noise.is_zero:
        if rng is None:
            raise ValueError("camera noise needs an explicit numpy Generator (a seed)")
        if noise.blur > 0:
            # local: SciPy takes 1.5 s to import, needed only here
            from scipy.ndimage import gaussian_filter

            out = gaussian_filter(out, sigma=(noise.blur, noise.blur, 0.0), mode="nearest")
        if noise.jitter > 0:
            out = out * (1.0 + rng.normal(0.0, noise.jitter, size=3))[None, None, :]
        if noise.pixel > 0:
            out = out + rng.normal(0.0, noise.pixel, size=out.shape)
    return np.clip(np.rint(out), 0, 255).astype(np.uint8)


def render(world: World, x: float, y: float, heading: float, obj_x: np.ndarray,
           obj_y: np.ndarray, obj_r: np.ndarray, obj_kind: np.ndarray, *,
           camera: CameraModel = DEFAULT_CAMERA, noise: CameraNoise | None = None,
           rng: np.random.Generator | None = None,
           params: SimParams | None = None, compiled: bool = True) -> np.ndarray:
    """The ``uint8 (120, 160, 3)`` image the observer at ``(x, y, heading)`` sees (4.2).

    Args:
        world: the world.
        x, y: observer centre (in); heading: radians.
        obj_x, obj_y, obj_r, obj_kind: the other robots and the goals as discs (observer
            excluded), kinds 1..4 in world colours (1 red robot, 2 green robot, 3 red
            goal, 4 green goal), as for the simulator's ``observe``.
        camera: the camera geometry; noise: optional :class:`CameraNoise`;
        rng: the generator of the noise (required when noise is not zero).
        params: simulator parameters (ray count and field of view).
        compiled: cast with the compiled ray caster (default) or its plain twin.
    """
    params = params or SimParams()
    if params.n_rays != camera.cols:
        raise ValueError(f"the camera has {camera.cols} columns but the sensor {params.n_rays}"
                         " rays")
    obj_kind = np.asarray(obj_kind, dtype=np.int64).reshape(-1)
    if obj_kind.size and (obj_kind.min() < 1 or obj_kind.max() > 4):
        raise ValueError("object kinds must be 1..4 (red robot, green robot, red goal, "
                         "green goal)")
    wall, obj = column_depths(world, x, y, heading, np.asarray(obj_x, float).reshape(-1),
                              np.asarray(obj_y, float).reshape(-1),
                              np.asarray(obj_r, float).reshape(-1), obj_kind, params,
                              compiled)
    return apply_noise(render_layers(wall, obj, obj_kind, camera), noise, rng)


def placement_objects(robots: np.ndarray, goals: np.ndarray, observer: int,
                      robot_radius: float = ROBOT_RADIUS,
                      goal_radius: float = GOAL_RADIUS
                      ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Discs ``(obj_x, obj_y, obj_r, obj_kind)`` seen by robot ``observer`` of a placement
    (robots ``(R, 3)`` in move order, team ``r % 2``; goals ``(n, 2)``, team ``q % 2``)."""
    robots = np.asarray(robots, dtype=np.float64)
    goals = np.asarray(goals, dtype=np.float64)
    others = [j for j in range(robots.shape[0]) if j != observer]
    obj_x = np.concatenate([robots[others, 0], goals[:, 0]])
    obj_y = np.concatenate([robots[others, 1], goals[:, 1]])
    obj_r = np.concatenate([np.full(len(others), robot_radius),
                            np.full(goals.shape[0], goal_radius)])
    obj_kind = np.concatenate([1 + np.array(others, dtype=np.int64) % 2,
                               3 + np.arange(goals.shape[0], dtype=np.int64) % 2])
    return obj_x, obj_y, obj_r, obj_kind



def render_scene(scene: Scene, *, observer: int | None = None,
                 camera: CameraModel = DEFAULT_CAMERA, noise: CameraNoise | None = None,
                 rng: np.random.Generator | None = None) -> np.ndarray:
    """The image the observer of a scene file sees (the scene of ``evbots sense``)."""
    o = scene.observer if observer is None else observer
    r = scene.robots[o]
    return render(scene.world, r.x, r.y, r.heading, *scene.objects(o), camera=camera,
                  noise=noise, rng=rng, params=scene.params)
