"""Exact ray casting against wall cells and discs: the primitive under every sensor.

The rules are in docs/sensors.md.

A ray starts at the observer's centre ``o`` and points along the unit vector ``d``; its
points are ``o + t·d`` for ``t ≥ 0`` (``t`` in inches). The ray casting of one observer
returns, per ray, the distance ``t`` to the **first** solid thing it meets and that
thing's kind, or "nothing" when the first hit is farther than the range.

Geometry (docs/sensors.md; dissertation 4.3):

* **Walls.** Every wall cell is the *closed* square ``[i·c, (i+1)·c] × [j·c, (j+1)·c]``;
  cells outside the grid are wall (docs/worlds.md). The ray meets a square at the entry parameter
  of the slab test ``t_near = max(min(tx0, tx1), min(ty0, ty1), 0)``,
  ``t_far = min(max(tx0, tx1), max(ty0, ty1))``, hit iff ``t_near ≤ t_far``, where
  ``tx0 = (x0 − ox)·inv_x`` etc. and ``inv_x = 1/dx``. A ray grazing a corner therefore
  *touches* the wall (closed squares), and readings are continuous in the pose.
  A direction component exactly 0 (only hand-built directions have one) uses
  ``inv = 1e300`` instead of ``1/0``: no NaN can arise, and a ray exactly parallel to an
  axis is inside the slab ``[lo, hi]`` iff ``lo ≤ o < hi`` — the half-open cell convention
  of docs/worlds.md (a ray along the bottom/left face of a wall cell runs inside it, one along its
  top/right face runs in the free cell next to it).
* **Discs** (robots radius 3, goals radius 4): with ``f = o − c``, ``b = f·d``,
  ``q = f·f − r²``, the ray meets the closed disc iff ``b² − q ≥ 0`` and
  ``t_exit = −b + √(b² − q) ≥ 0``, at ``t = max(−b − √(b² − q), 0)``. Tangent rays touch.
* **Range.** A thing is seen iff its distance is ``≤ max_range`` (an object exactly at
  maximum range is seen, at distance ``max_range``); otherwise the ray reads
  ``max_range`` with kind ``−1``.
* **Ties.** When two things are met at exactly the same distance the lower kind wins:
  wall (0) < red robot (1) < green robot (2) < red goal (3) < green goal (4).
* The observer's own body is not an object: callers leave it out of the object list.

Kinds are the world-colour object types of :data:`evbots.simulation.params.OBJECT_TYPES`:
``-1`` none, ``0`` wall, ``1`` red robot, ``2`` green robot, ``3`` red goal, ``4`` green
goal; and ``5`` food, in the foraging task only (:data:`KIND_FOOD`, docs/tasks.md).

Ray directions are the rotation of fixed body-frame unit vectors ``(cos φ_k, sin φ_k)``
by the heading ``h``: ``dx = cos h·cos φ − sin h·sin φ``, ``dy = sin h·cos φ + cos h·sin φ``
(:func:`body_directions`). The compiled and reference casters use the same expressions
in the same order, so they agree to the last bit on the geometry of every primitive.

Two implementations:

* :func:`cast_rays_reference` — plain NumPy: every ray against every wall cell within
  range, against the outside of the grid as four rectangles beyond its edges, and
  against every disc.
* :func:`cast_rays` — compiled serial kernel using a :class:`WallIndex`: only the tiles
  overlapping the bounding box of the ray segments, only rectangles that survive a
  bounding-box and a distance cull, rays in the innermost loop (vectorised); the grid's
  outside is met analytically where the ray leaves ``[0, W] × [0, H]``.
"""

from __future__ import annotations

import math

import numpy as np

from evbots._numba import kernel
from evbots.simulation.sensors.fan_cast import cast_discs, cast_walls

__all__ = [
    "BIG_INV", "BBOX_EPS", "KIND_FOOD", "KIND_NONE", "KIND_WALL", "N_KINDS",
    "body_directions", "body_offsets",
    "cast_rays", "cast_rays_reference", "inverse_directions",
]

#: Stand-in for ``1/0`` in the slab test (keeps ``0·inv`` finite, so no NaN).
BIG_INV = 1e300
#: Bounding boxes of ray segments are widened by this many inches before choosing tiles.
BBOX_EPS = 1e-7
KIND_NONE = -1
KIND_WALL = 0
#: Food, the foraging task's objects (docs/tasks.md); the highest kind.
KIND_FOOD = 5
#: Kinds of things a ray can meet (wall, two robots, two goals, food).
N_KINDS = KIND_FOOD + 1


def body_offsets(angles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(cos φ, sin φ)`` of body-frame ray angles ``φ`` (radians, float64 arrays)."""
    a = np.asarray(angles, dtype=np.float64)
    return np.ascontiguousarray(np.cos(a)), np.ascontiguousarray(np.sin(a))


def body_directions(heading: float, cos_off: np.ndarray,
                    sin_off: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World-frame unit directions of body-frame rays for a robot heading ``heading``."""
    ch = math.cos(heading)
    sh = math.sin(heading)
    return ch * cos_off - sh * sin_off, sh * cos_off + ch * sin_off


def inverse_directions(d: np.ndarray) -> np.ndarray:
    """``1/d`` with ``BIG_INV`` where ``d == 0`` (see the module docstring)."""
    d = np.asarray(d, dtype=np.float64)
    out = np.full_like(d, BIG_INV)
    nz = d != 0.0
    out[nz] = 1.0 / d[nz]
    return out


# --------------------------------------------------------------------------- reference
def cast_rays_reference(walls: np.ndarray, cell: float, ox: float, oy: float,
                        dir_x: np.ndarray, dir_y: np.ndarray, max_range: float,
                        obj_x: np.ndarray, obj_y: np.ndarray, obj_r: np.ndarray,
                        obj_kind: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Plain NumPy ray caster (the definition; see the module docstring).

    Args:
        walls: bool ``(h, w)`` grid ``walls[j, i]``; cells outside count as wall.
        cell: cell size in inches.
        ox, oy: ray origin (the observer's centre).
        dir_x, dir_y: float64 ``(n,)`` unit ray directions.
        max_range: sensor range in inches.
        obj_x, obj_y, obj_r: float64 ``(m,)`` disc centres and radii (observer excluded).
        obj_kind: int ``(m,)`` kinds 1..5 of the discs.

    Returns:
        ``dist`` float64 ``(n,)`` (``max_range`` when nothing is seen) and ``kind`` int8
        ``(n,)`` (``-1`` when nothing is seen).
    """
    dir_x = np.asarray(dir_x, dtype=np.float64)
    dir_y = np.asarray(dir_y, dtype=np.float64)
    n = dir_x.shape[0]
    h, w = walls.shape
    # Every wall cell of the grid whose square comes within range of the origin ...
    jj, ii = np.nonzero(walls)
    x0, y0 = ii * cell, jj * cell
    x1, y1 = (ii + 1) * cell, (jj + 1) * cell
    near_x = np.maximum(np.maximum(x0 - ox, 0.0), ox - x1)
    near_y = np.maximum(np.maximum(y0 - oy, 0.0), oy - y1)
    keep = near_x * near_x + near_y * near_y <= max_range * max_range
    x0, y0, x1, y1 = x0[keep], y0[keep], x1[keep], y1[keep]
    # ... and the outside of the grid, which is wall: four rectangles beyond its edges.
    far = 1e6
    width, height = w * cell, h * cell
    x0 = np.concatenate([x0, [-far, width, -far, -far]])
    x1 = np.concatenate([x1, [0.0, width + far, width + far, width + far]])
    y0 = np.concatenate([y0, [-far, -far, -far, height]])
    y1 = np.concatenate([y1, [height + far, height + far, 0.0, height + far]])
    ax0 = (x0 - ox)[None, :]
    ax1 = (x1 - ox)[None, :]
    ay0 = (y0 - oy)[None, :]
    ay1 = (y1 - oy)[None, :]
    inv_x = inverse_directions(dir_x)[:, None]
    inv_y = inverse_directions(dir_y)[:, None]

    per_type = np.full((N_KINDS, n), np.inf)
    t1, t2 = ax0 * inv_x, ax1 * inv_x
    t3, t4 = ay0 * inv_y, ay1 * inv_y
    t_near = np.maximum(np.maximum(np.minimum(t1, t2), np.minimum(t3, t4)), 0.0)
    t_far = np.minimum(np.maximum(t1, t2), np.maximum(t3, t4))
    per_type[0] = np.where(t_near <= t_far, t_near, np.inf).min(axis=1)

    for cx, cy, r, k in zip(np.asarray(obj_x, dtype=np.float64),
                            np.asarray(obj_y, dtype=np.float64),
                            np.asarray(obj_r, dtype=np.float64),
                            np.asarray(obj_kind), strict=True):
        fx = ox - cx
        fy = oy - cy
        q = fx * fx + fy * fy - r * r
        b = fx * dir_x + fy * dir_y
        disc = b * b - q
        with np.errstate(invalid="ignore"):
            sq = np.sqrt(disc)
        hit = (disc >= 0.0) & (-b + sq >= 0.0)
        t = np.where(hit, np.maximum(-b - sq, 0.0), np.inf)
        per_type[int(k)] = np.minimum(per_type[int(k)], t)

    best = np.argmin(per_type, axis=0)  # first minimum: ties go to the lower kind
    t_best = per_type[best, np.arange(n)]
    seen = t_best <= max_range
    dist = np.where(seen, t_best, max_range).astype(np.float64)
    kind = np.where(seen, best, KIND_NONE).astype(np.int8)
    return dist, kind


# --------------------------------------------------------------------------- compiled
@kernel
def cast_rays(rects: np.ndarray, tile_start: np.ndarray, n_tiles_x: int, n_tiles_y: int,
              tile_size: float, width: float, height: float,
              ox: float, oy: float, dir_x: np.ndarray, dir_y: np.ndarray, max_range: float,
              obj_x: np.ndarray, obj_y: np.ndarray, obj_r: np.ndarray, obj_kind: np.ndarray,
              n_obj: int, inv_x: np.ndarray, inv_y: np.ndarray,
              dist: np.ndarray, kind: np.ndarray) -> None:
    """Compiled twin of :func:`cast_rays_reference` for one observer (serial, nogil).

    Args:
        rects, tile_start, n_tiles_x, n_tiles_y, tile_size, width, height: the
            :class:`~evbots.simulation.sensors.wall_index.WallIndex` fields
            (``WallIndex.kernel_args()``).
        ox, oy: ray origin; dir_x, dir_y: float64 ``(n,)`` unit directions.
        max_range: range in inches.
        obj_x, obj_y, obj_r: float64 ``(≥ n_obj,)`` disc centres and radii; obj_kind:
            int64 ``(≥ n_obj,)`` kinds; only the first ``n_obj`` entries are used.
        inv_x, inv_y: float64 ``(n,)`` scratch.
        dist: float64 ``(n,)`` output distances; kind: int8 ``(n,)`` output kinds.
    """
    n = dir_x.shape[0]
    big = 1e300
    xmin = ox
    xmax = ox
    ymin = oy
    ymax = oy
    for k in range(n):
        dx = dir_x[k]
        dy = dir_y[k]
        ix = 1.0 / dx if dx != 0.0 else big
        iy = 1.0 / dy if dy != 0.0 else big
        inv_x[k] = ix
        inv_y[k] = iy
        ex = ox + max_range * dx
        ey = oy + max_range * dy
        xmin = min(xmin, ex)
        xmax = max(xmax, ex)
        ymin = min(ymin, ey)
        ymax = max(ymax, ey)
        # Where the ray leaves the grid: the outside is wall.
        dist[k] = min(max((0.0 - ox) * ix, (width - ox) * ix),
                      max((0.0 - oy) * iy, (height - oy) * iy))
    xmin -= 1e-7
    ymin -= 1e-7
    xmax += 1e-7
    ymax += 1e-7

    # the fan cast's walks with culling off (step 0: every ray, heading unused)
    cast_walls(rects, tile_start, n_tiles_x, n_tiles_y, tile_size, ox, oy, 1.0, 0.0, 0.0,
               0.0, max_range, xmin, xmax, ymin, ymax, inv_x, inv_y, dist, n)
    for k in range(n):
        if dist[k] <= max_range:
            kind[k] = 0
        else:
            dist[k] = max_range
            kind[k] = -1
    cast_discs(ox, oy, 1.0, 0.0, 0.0, 0.0, max_range, xmin, xmax, ymin, ymax, obj_x, obj_y,
               obj_r, obj_kind, n_obj, dir_x, dir_y, dist, kind, n)
