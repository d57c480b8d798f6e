"""Laser range-finder fan (dissertation 3.1.1, Fig 3.1).

``n`` range sensors (default 7) at fixed body angles evenly spaced from −90° (right) to
+90° (left) (:func:`~.fan.laser_angles`; one sensor points straight ahead). Each returns
the distance from the robot's centre to the nearest **solid cell** (wall cells, cells
outside the grid included) along its direction, up to ``max_range`` (60 in): the
"nearest solid element directly in line with the sensor's orientation" of 3.1.1.

**Walls only** (documented choice): the chapter-3 experiments that use this sensor run
single, non-interacting robots in the maze, aggregate and empty worlds, where matter is
the only thing to see, so other robots and goals are transparent to the laser. The ray
geometry is that of :mod:`evbots.simulation.sensors.raycast`.

Output layout: float64 ``(G, R, n)`` inches in the order of ``angles`` (right to left).
"""

from __future__ import annotations

import math

import numpy as np

from evbots._numba import kernel, parallel_kernel, prange
from evbots.simulation.params import SENSOR_RANGE
from evbots.simulation.sensors.fan import check_state, laser_angles, offsets_of
from evbots.simulation.sensors.raycast import body_directions, cast_rays, cast_rays_reference
from evbots.simulation.sensors.video_compiled import _index, make_scratch
from evbots.simulation.sensors.wall_index import WallIndex
from evbots.worlds.world import World

__all__ = ["laser", "laser_batch", "laser_reference", "laser_robot"]


@kernel
def laser_robot(rects: np.ndarray, tile_start: np.ndarray, n_tiles_x: int, n_tiles_y: int,
                tile_size: float, width: float, height: float, x: float, y: float,
                heading: float, cos_off: np.ndarray, sin_off: np.ndarray,
                max_range: float, out: np.ndarray, scratch: np.ndarray, kind: np.ndarray,
                obj: np.ndarray, obj_kind: np.ndarray) -> None:
    """Laser ranges of one robot at ``(x, y, heading)`` into ``out`` (float64 ``(n,)``).

    ``scratch``/``kind``/``obj``/``obj_kind`` from ``make_scratch(n, 0)``.
    """
    ch = math.cos(heading)
    sh = math.sin(heading)
    n = cos_off.shape[0]
    for k in range(n):
        scratch[0, k] = ch * cos_off[k] - sh * sin_off[k]
        scratch[1, k] = sh * cos_off[k] + ch * sin_off[k]
    cast_rays(rects, tile_start, n_tiles_x, n_tiles_y, tile_size, width, height, x, y,
              scratch[0], scratch[1], max_range, obj[0], obj[1], obj[2], obj_kind, 0,
              scratch[2], scratch[3], out, kind)


@parallel_kernel
def laser_batch(rects: np.ndarray, tile_start: np.ndarray, n_tiles_x: int, n_tiles_y: int,
                tile_size: float, width: float, height: float, poses: np.ndarray,
                active: np.ndarray, cos_off: np.ndarray, sin_off: np.ndarray,
                max_range: float, out: np.ndarray) -> None:
    """Laser ranges float64 ``(G, R, n)`` of all robots of all active games (prange)."""
    for g in prange(poses.shape[0]):
        if not active[g]:
            continue
        scratch, kind, obj, obj_kind = make_scratch(cos_off.shape[0], 0)
        for r in range(poses.shape[1]):
            laser_robot(rects, tile_start, n_tiles_x, n_tiles_y, tile_size, width, height,
                        poses[g, r, 0], poses[g, r, 1], poses[g, r, 2], cos_off, sin_off,
                        max_range, out[g, r], scratch, kind, obj, obj_kind)


def _prepare(poses: np.ndarray, active: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
    poses = np.asarray(poses, dtype=np.float64)
    if poses.ndim == 2:
        poses = poses[:, None, :]
    poses, _, active = check_state(poses, np.zeros((poses.shape[0], 0, 2)), active)
    return poses, active


def laser(world: World | WallIndex, poses: np.ndarray, active: np.ndarray | None = None,
          n: int = 7, max_range: float = SENSOR_RANGE) -> np.ndarray:
    """Compiled laser fan: ``poses`` ``(G, R, 3)`` (or ``(N, 3)``, read as ``N`` games of one
    robot) → float64 ``(G, R, n)``; inactive games read ``max_range``."""
    poses, active = _prepare(poses, active)
    idx = _index(world)
    cos_off, sin_off = offsets_of(laser_angles(n))
    out = np.full(poses.shape[:2] + (n,), float(max_range))
    laser_batch(*idx.kernel_args(), poses, active, cos_off, sin_off, float(max_range), out)
    return out


def laser_reference(world: World, poses: np.ndarray, active: np.ndarray | None = None,
                    n: int = 7, max_range: float = SENSOR_RANGE) -> np.ndarray:
    """Plain twin of :func:`laser`."""
    poses, active = _prepare(poses, active)
    cos_off, sin_off = offsets_of(laser_angles(n))
    out = np.full(poses.shape[:2] + (n,), float(max_range))
    empty = np.zeros(0)
    for g in range(poses.shape[0]):
        if not active[g]:
            continue
        for r in range(poses.shape[1]):
            x, y, h = poses[g, r]
            dx, dy = body_directions(h, cos_off, sin_off)
            out[g, r], _ = cast_rays_reference(world.walls, world.cell_size, x, y, dx, dy,
                                               float(max_range), empty, empty, empty,
                                               np.zeros(0, dtype=np.int64))
    return out
