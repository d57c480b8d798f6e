"""Fitting K of eq 4.1 from rendered scenes at known distances (docs/vision.md; dissertation 4.2).

The real EvBot's K was "an empirically derived constant" (4.2). Here it is fitted the same
way, from images of objects at known distances:

* **Scenes.** For each of the five object types, ``n`` scenes in an open calibration world
  (a 240 × 240-inch room, walls only at its border): the observer looks at one object of
  the type at a distance drawn uniformly in ``[3.5, 58]`` inches (for walls: the room's
  east wall, with the heading turned by up to ±15° so the columns see a spread of
  distances). The known distance of every column is the simulator's reading of ray ``k``
  (:func:`~evbots.simulation.sensors.video_compiled.observe`); only columns whose ray meets
  the object, and whose Σp is positive, are used.
* **Fit.** eq 4.1 says ``d = K·H·u`` with ``u = 1/Σp``: a line through the origin
  relating ``1/Σp`` and ``d``. K is its least-squares slope with ``d`` as the response,
  ``K·H = Σ d·u / Σ u²``, i.e. the K that minimises the squared error of the *decoded
  range* in inches (regressing ``u`` on ``d`` instead would minimise errors in ``1/Σp``
  and, by Jensen's inequality on the pixel rounding, bias the decoded ranges long).
  One K per type, and a pooled K fitted over all types at once (``u·H`` against ``d``).
* **Residual.** With the fitted K, each column's decoded range is ``K·H/Σp``; the report
  gives the RMS of its error in inches and relative to ``d``.

With a noiseless camera the fitted K is about 2 % below the design value
:data:`~evbots.vision.camera.K_DESIGN` (the pixel rounding makes ``K_DESIGN·H/Σp``
slightly long on average); camera noise (``noise``) lowers it further (blur eats the
edges of thin bands).
"""

from __future__ import annotations

import math

import numpy as np

from evbots.simulation.params import GOAL_RADIUS, OBJECT_TYPES, ROBOT_RADIUS, SimParams
from evbots.simulation.sensors.video_compiled import observe
from evbots.vision.camera import DEFAULT_CAMERA, CameraModel, CameraNoise, render
from evbots.vision.decode import classify, column_sums
from evbots.worlds.world import World

__all__ = ["CALIBRATION_ROOM", "calibrate", "calibration_samples", "fit_k"]

#: Size of the calibration room, inches.
CALIBRATION_ROOM = 240
#: Distances of the calibration objects, inches.
DISTANCE_RANGE = (3.5, 58.0)


def _room() -> World:
    walls = np.zeros((CALIBRATION_ROOM, CALIBRATION_ROOM), dtype=bool)
    walls[0, :] = walls[-1, :] = walls[:, 0] = walls[:, -1] = True
    return World("calibration-room", 1.0, walls)


def calibration_samples(n: int, rng: np.random.Generator,
                        camera: CameraModel = DEFAULT_CAMERA,
                        noise: CameraNoise | None = None,
                        noise_rng: np.random.Generator | None = None,
                        params: SimParams | None = None) -> dict[str, tuple[np.ndarray,
                                                                            np.ndarray]]:
    """Per type, the known distances ``d`` and pixel sums ``Σp`` of every usable column of
    ``n`` rendered calibration scenes."""
    params = params or SimParams()
    world = _room()
    c = CALIBRATION_ROOM / 2.0
    out: dict[str, tuple[list[float], list[float]]] = {t: ([], []) for t in OBJECT_TYPES}
    for t, name in enumerate(OBJECT_TYPES):
        for _ in range(n):
            dist = rng.uniform(*DISTANCE_RANGE)
            if t == 0:
                east = CALIBRATION_ROOM - 1.0  # face of the east border wall
                x, y, h = east - dist, c + rng.uniform(-20, 20), math.radians(rng.uniform(-15, 15))
                obj = (np.zeros(0), np.zeros(0), np.zeros(0), np.zeros(0, np.int64))
            else:
                h = rng.uniform(-math.pi, math.pi)
                r = ROBOT_RADIUS if t in (1, 2) else GOAL_RADIUS
                x, y = c, c
                centre = dist + r
                bearing = h + math.radians(rng.uniform(-20, 20))
                obj = (np.array([x + centre * math.cos(bearing)]),
                       np.array([y + centre * math.sin(bearing)]), np.array([r]),
                       np.array([t], dtype=np.int64))
            img = render(world, x, y, h, *obj, camera=camera, noise=noise, rng=noise_rng,
                         params=params)
            sums = column_sums(classify(img), camera.horizon)[t]
            d_sim, kind = observe(world, x, y, h, *obj, params=params)
            use = (kind == t) & (sums > 0)
            out[name][0].extend(d_sim[use].tolist())
            out[name][1].extend(sums[use].tolist())
    return {name: (np.array(d), np.array(p, dtype=np.float64)) for name, (d, p) in out.items()}


def fit_k(d: np.ndarray, sums: np.ndarray, height: float | np.ndarray) -> float:
    """Least-squares K of ``d = K·H/Σp`` (eq 4.1): ``K = Σ d·u / Σ u²`` with ``u = H/Σp``."""
    u = np.asarray(height, dtype=np.float64) / np.asarray(sums, dtype=np.float64)
    d = np.asarray(d, dtype=np.float64)
    return float(np.sum(d * u) / np.sum(u * u))


def _residuals(d: np.ndarray, sums: np.ndarray, kh: float) -> tuple[float, float]:
    pred = kh / sums
    return float(np.sqrt(np.mean((pred - d) ** 2))), float(np.sqrt(np.mean(((pred - d) / d) ** 2)))


def calibrate(n_scenes: int = 20, seed: int = 0, camera: CameraModel = DEFAULT_CAMERA,
              noise: CameraNoise | None = None) -> dict:
    """Fit K per type and pooled from ``n_scenes`` scenes per type (module docstring).

    Returns the JSON report ``{"scenes", "design_k", "k", "rms_residual_in",
    "rms_relative_residual", "per_type": {type: {"k", "H", "columns", "rms_residual_in",
    "rms_relative_residual"}}}``.
    """
    if n_scenes < 1:
        raise ValueError(f"need at least one calibration scene per type, got {n_scenes}")
    seq = np.random.SeedSequence(seed)
    place_seq, noise_seq = seq.spawn(2)
    samples = calibration_samples(n_scenes, np.random.default_rng(place_seq), camera, noise,
                                  np.random.default_rng(noise_seq))
    heights = camera.heights()
    per_type = {}
    for name in OBJECT_TYPES:
        d, p = samples[name]
        h = heights[name]
        if d.size == 0:
            per_type[name] = {"k": None, "H": h, "columns": 0}
            continue
        k = fit_k(d, p, h)
        rms, rel = _residuals(d, p, k * h)
        per_type[name] = {"k": k, "H": h, "columns": int(d.size), "rms_residual_in": rms,
                          "rms_relative_residual": rel}
    p = np.concatenate([samples[n][1] for n in OBJECT_TYPES if samples[n][0].size])
    d_all = np.concatenate([samples[n][0] for n in OBJECT_TYPES if samples[n][0].size])
    h_all = np.concatenate([np.full(samples[n][0].size, heights[n]) for n in OBJECT_TYPES
                            if samples[n][0].size])
    k_all = fit_k(d_all, p, h_all)
    pred = k_all * h_all / p
    return {
        "scenes": n_scenes,
        "noise": None if noise is None else {"pixel": noise.pixel, "blur": noise.blur,
                                             "jitter": noise.jitter},
        "design_k": camera.k,
        "k": k_all,
        "rms_residual_in": float(np.sqrt(np.mean((pred - d_all) ** 2))),
        "rms_relative_residual": float(np.sqrt(np.mean(((pred - d_all) / d_all) ** 2))),
        "per_type": per_type,
    }
