"""Ray casting of the video fan with angular culling: the compiled path of the video range
finder (dissertation 4.2, 4.3; docs/sensors.md, docs/speed.md).

Same readings as :func:`~evbots.simulation.sensors.raycast.cast_rays` (and so as the
plain reference, bit for bit): every ray that can meet a wall rectangle or a disc is
tested with the very same floating-point expressions; what changes is *which* rays are
tested. The video fan's rays are evenly spaced in angle (ray k points at body angle
``phi0 - k * step``, left to right), so the rays that can meet a convex thing form one
contiguous run of ray indices, found from its two silhouette corners:

1. the corners that bound the thing's angular extent as seen from the observer follow
   from which of the nine regions around an axis-aligned rectangle the observer is in (a
   disc is bounded by its square);
2. each corner's body-frame direction ``(u, v)`` gives its fractional ray index
   ``(phi0 - atan(v / u)) / step`` when it lies in the wedge ``|v| <= u / 2`` (26.6
   degrees either side of the heading), with ``atan`` replaced by its Taylor polynomial
   to degree 7, whose error is below ``0.5**9 / 9 = 2.2e-4`` rad (0.04 of a 0.3 degree ray
   step); a corner outside the wedge only says on which side the extent leaves the fan;
3. the run is widened to whole rays and then by one more ray on each side. A ray outside
   it misses the thing by more than 0.8 of a ray step (over 4e-6 in at the closest
   distance culling allows, 1e-3 in), while rounding in the slab or disc test can only
   turn a miss into a hit within about 1e-13 in of the thing: it would have read "no hit"
   there anyway.

Culling is used only when it is exact by this argument: the fan fits the wedge with two
rays to spare (``fan_culling``), and the observer is at least 1e-3 in from the thing
(closer, or inside, every ray is tested). Minima over rectangles and discs are taken ray
by ray as before, so the order in which things are visited does not matter.

Other savings, exact for the same reasons: the bounding box of the ray segments is the
box of the arc through the two extreme rays (widened by 1e-6 in); where that box lies
inside the grid, no ray can leave the grid within range, so the grid's outside (a wall)
is not computed; the per-ray loops are branch-free and vectorised.
"""

from __future__ import annotations

import math

import numpy as np

from evbots._numba import inline_kernel

__all__ = ["cast_discs", "cast_fan", "cast_walls", "fan_culling", "fan_run"]

#: Tangent bound of the culling wedge (|v| <= WEDGE * u).
WEDGE = 0.5
#: The arc's bounding box is widened by this many inches.
BOX_EPS = 1e-6
#: Closer than this (inches) to a thing, every ray is tested against it.
NEAR = 1e-3
#: Bound on |atan(s) - (s - s^3/3 + s^5/5 - s^7/7)| for |s| <= WEDGE (radians).
ATAN_ERROR = WEDGE**9 / 9


def fan_culling(n_rays: int, half_fov: float) -> tuple[float, float]:
    """``(phi0, step)`` of an evenly spaced fan of ``n_rays`` rays over ``±half_fov``
    (ray k at body angle ``phi0 - k * step``, as :func:`~.fan.fan_angles`), or ``(0.0,
    0.0)`` when culling would not be exact by the module docstring's argument: the fan
    must fit the wedge with two rays to spare, and the polynomial's error must stay below
    a fifth of a ray step (then every ray is tested)."""
    if n_rays < 2 or not half_fov > 0.0:
        return 0.0, 0.0
    step = 2.0 * half_fov / n_rays
    if half_fov + 2.0 * step > math.atan(WEDGE) or ATAN_ERROR > 0.2 * step:
        return 0.0, 0.0
    return half_fov - 0.5 * step, step


@inline_kernel
def fan_run(ox: float, oy: float, ch: float, sh: float, x0: float, y0: float, x1: float,
            y1: float, phi0: float, step: float, n: int) -> tuple:
    """``(lo, hi)``: the rays (``lo <= k <= hi``, empty if ``lo > hi``) of the fan at
    ``(ox, oy)`` with heading ``(cos, sin) = (ch, sh)`` that can meet the closed rectangle
    ``[x0, x1] x [y0, y1]`` (module docstring). ``step == 0``: every ray. Branch-free but
    for the result."""
    if step == 0.0:
        return 0, n - 1
    left = ox < x0
    right = ox > x1
    below = oy < y0
    above = oy > y1
    cx = max(x0 - ox, 0.0, ox - x1)
    cy = max(y0 - oy, 0.0, oy - y1)
    near = cx * cx + cy * cy < NEAR * NEAR
    # silhouette corners, clockwise-most (a) and counter-clockwise-most (b), from the
    # region of the observer around the rectangle
    ax = x1 if below else (x0 if above else (x0 if left else x1))
    bx = x0 if below else (x1 if above else (x0 if left else x1))
    ay = y0 if left else (y1 if right else (y0 if below else y1))
    by = y1 if left else (y0 if right else (y0 if below else y1))
    ax -= ox
    ay -= oy
    bx -= ox
    by -= oy
    u1 = ch * ax + sh * ay  # body frame: u forward, v to the left
    v1 = ch * ay - sh * ax
    u2 = ch * bx + sh * by
    v2 = ch * by - sh * bx
    in1 = (u1 > 0.0) & (abs(v1) <= WEDGE * u1)
    in2 = (u2 > 0.0) & (abs(v2) <= WEDGE * u2)
    s1 = v1 / u1 if in1 else 0.0
    s2 = v2 / u2 if in2 else 0.0
    q1 = s1 * s1
    q2 = s2 * s2
    inv = 1.0 / step
    # fractional ray indices (phi0 - atan(s)) / step, atan to degree 7
    f1 = (phi0 - s1 * (1.0 - q1 * (1.0 / 3.0 - q1 * (0.2 - q1 * (1.0 / 7.0))))) * inv
    f2 = (phi0 - s2 * (1.0 - q2 * (1.0 / 3.0 - q2 * (0.2 - q2 * (1.0 / 7.0))))) * inv
    # int() truncates: int(f) + 2 >= ceil(f) + 1 and int(f) - 2 <= floor(f) - 1
    hi = int(f1) + 2 if in1 else n - 1
    lo = int(f2) - 2 if in2 else 0
    # both corners outside the wedge: the extent covers the fan iff it enters on the
    # right and leaves on the left; otherwise it lies beside or behind it
    cover = in1 | in2 | ((v1 < 0.0) & (v2 > 0.0)) | near
    lo = 0 if near else max(lo, 0)
    hi = n - 1 if near else min(hi, n - 1)
    return (lo, hi) if cover else (0, -1)


@inline_kernel
def cast_fan(rects: np.ndarray, tile_start: np.ndarray, n_tiles_x: int, n_tiles_y: int,
             tile_size: float, width: float, height: float,
             ox: float, oy: float, heading: float, cos_off: np.ndarray, sin_off: np.ndarray,
             phi0: float, step: float, max_range: float,
             obj_x: np.ndarray, obj_y: np.ndarray, obj_r: np.ndarray, obj_kind: np.ndarray,
             n_obj: int, scratch: np.ndarray, kind: np.ndarray) -> None:
    """The fan's readings from ``(ox, oy, heading)``: distances into ``scratch[4]``, kinds
    into ``kind`` (as :func:`~evbots.simulation.sensors.raycast.cast_rays` with the fan's
    directions; ``scratch`` float64 ``(5, n_rays)`` work rows ``dir_x, dir_y, inv_x,
    inv_y, dist``). ``(phi0, step)`` from :func:`fan_culling` (``step == 0``: no culling);
    ``cos_off``/``sin_off`` must be the fan's ``cos``/``sin`` of ``phi0 - k * step`` when
    ``step > 0``."""
    n = cos_off.shape[0]
    big = 1e300
    ch = math.cos(heading)
    sh = math.sin(heading)
    dir_x = scratch[0]
    dir_y = scratch[1]
    inv_x = scratch[2]
    inv_y = scratch[3]
    dist = scratch[4]
    for k in range(n):  # branch-free: vectorised
        dx = ch * cos_off[k] - sh * sin_off[k]
        dy = sh * cos_off[k] + ch * sin_off[k]
        dir_x[k] = dx
        dir_y[k] = dy
        qx = 1.0 / dx
        qy = 1.0 / dy
        inv_x[k] = qx if dx != 0.0 else big
        inv_y[k] = qy if dy != 0.0 else big
    # bounding box of the ray segments
    if step > 0.0:
        # the arc from ray n - 1 counter-clockwise to ray 0 (less than half a turn)
        e0x = ox + max_range * dir_x[0]
        e0y = oy + max_range * dir_y[0]
        e1x = ox + max_range * dir_x[n - 1]
        e1y = oy + max_range * dir_y[n - 1]
        xmin = min(ox, e0x, e1x)
        xmax = max(ox, e0x, e1x)
        ymin = min(oy, e0y, e1y)
        ymax = max(oy, e0y, e1y)
        if dir_y[n - 1] <= 0.0 <= dir_y[0]:
            xmax = ox + max_range
        if dir_x[n - 1] >= 0.0 >= dir_x[0]:
            ymax = oy + max_range
        if dir_y[n - 1] >= 0.0 >= dir_y[0]:
            xmin = ox - max_range
        if dir_x[n - 1] <= 0.0 <= dir_x[0]:
            ymin = oy - max_range
    else:
        xmin = ox
        xmax = ox
        ymin = oy
        ymax = oy
        for k in range(n):
            ex = ox + max_range * dir_x[k]
            ey = oy + max_range * dir_y[k]
            xmin = min(xmin, ex)
            xmax = max(xmax, ex)
            ymin = min(ymin, ey)
            ymax = max(ymax, ey)
    xmin -= BOX_EPS
    ymin -= BOX_EPS
    xmax += BOX_EPS
    ymax += BOX_EPS
    inf = np.inf
    if xmin > 0.0 and ymin > 0.0 and xmax < width and ymax < height:
        for k in range(n):  # no ray leaves the grid within range
            dist[k] = inf
    else:
        for k in range(n):  # where the ray leaves the grid: the outside is wall
            ix = inv_x[k]
            iy = inv_y[k]
            dist[k] = min(max((0.0 - ox) * ix, (width - ox) * ix),
                          max((0.0 - oy) * iy, (height - oy) * iy))

    cast_walls(rects, tile_start, n_tiles_x, n_tiles_y, tile_size, ox, oy, ch, sh, phi0,
               step, max_range, xmin, xmax, ymin, ymax, inv_x, inv_y, dist, n)
    for k in range(n):
        seen = dist[k] <= max_range
        dist[k] = dist[k] if seen else max_range
        kind[k] = 0 if seen else -1
    cast_discs(ox, oy, ch, sh, phi0, step, max_range, xmin, xmax, ymin, ymax, obj_x, obj_y,
               obj_r, obj_kind, n_obj, dir_x, dir_y, dist, kind, n)


@inline_kernel
def cast_walls(rects: np.ndarray, tile_start: np.ndarray, n_tiles_x: int, n_tiles_y: int,
               tile_size: float, ox: float, oy: float, ch: float, sh: float, phi0: float,
               step: float, max_range: float, xmin: float, xmax: float, ymin: float,
               ymax: float, inv_x: np.ndarray, inv_y: np.ndarray, dist: np.ndarray,
               n: int) -> None:
    """Lower ``dist[k]`` to ray k's distance to each wall rectangle it meets (slab test),
    for the ``n`` rays from ``(ox, oy)`` with inverse directions ``inv_x``, ``inv_y``.

    The walk over the wall index (:class:`~.wall_index.WallIndex` fields): the tiles the
    box ``[xmin, xmax] x [ymin, ymax]`` of the ray segments covers, each of their
    rectangles unless it lies outside that box or farther than ``max_range``; then the
    rays of its :func:`fan_run` (every ray when ``step == 0``, as
    :func:`~.raycast.cast_rays` asks for). Shared by :func:`cast_fan` and
    :func:`~.raycast.cast_rays`."""
    a0 = max(int(math.floor(xmin / tile_size)), 0)
    a1 = min(int(math.floor(xmax / tile_size)), n_tiles_x - 1)
    b0 = max(int(math.floor(ymin / tile_size)), 0)
    b1 = min(int(math.floor(ymax / tile_size)), n_tiles_y - 1)
    r2 = max_range * max_range
    inf = np.inf
    if a0 <= a1:
        for b in range(b0, b1 + 1):
            q0 = tile_start[b * n_tiles_x + a0]
            q1 = tile_start[b * n_tiles_x + a1 + 1]
            for q in range(q0, q1):
                x0 = rects[q, 0]
                y0 = rects[q, 1]
                x1 = rects[q, 2]
                y1 = rects[q, 3]
                if x0 > xmax or x1 < xmin or y0 > ymax or y1 < ymin:
                    continue
                cx = max(x0 - ox, 0.0, ox - x1)
                cy = max(y0 - oy, 0.0, oy - y1)
                if cx * cx + cy * cy > r2:
                    continue
                lo, hi = fan_run(ox, oy, ch, sh, x0, y0, x1, y1, phi0, step, n)
                ax0 = x0 - ox
                ax1 = x1 - ox
                ay0 = y0 - oy
                ay1 = y1 - oy
                # unsigned indices: no negative-index wraparound, so the loop vectorises
                for k in range(np.uint64(lo), np.uint64(hi + 1)):
                    t1 = ax0 * inv_x[k]
                    t2 = ax1 * inv_x[k]
                    t3 = ay0 * inv_y[k]
                    t4 = ay1 * inv_y[k]
                    t_near = max(max(min(t1, t2), min(t3, t4)), 0.0)
                    t_far = min(max(t1, t2), max(t3, t4))
                    v = t_near if t_near <= t_far else inf
                    dist[k] = min(dist[k], v)


@inline_kernel
def cast_discs(ox: float, oy: float, ch: float, sh: float, phi0: float, step: float,
               max_range: float, xmin: float, xmax: float, ymin: float, ymax: float,
               obj_x: np.ndarray, obj_y: np.ndarray, obj_r: np.ndarray,
               obj_kind: np.ndarray, n_obj: int, dir_x: np.ndarray, dir_y: np.ndarray,
               dist: np.ndarray, kind: np.ndarray, n: int) -> None:
    """Lower ``dist[k]`` (and set ``kind[k]``) where ray k meets one of the first ``n_obj``
    discs nearer (a tie: the lower kind wins), for the ``n`` rays from ``(ox, oy)`` with
    directions ``dir_x``, ``dir_y``: every disc in reach of ``max_range`` and of the box
    ``[xmin, xmax] x [ymin, ymax]`` of the ray segments, tested on the rays of its
    :func:`fan_run` (every ray when ``step == 0``). Shared by :func:`cast_fan` and
    :func:`~.raycast.cast_rays`."""
    for o in range(n_obj):
        px = obj_x[o]
        py = obj_y[o]
        fx = ox - px
        fy = oy - py
        r = obj_r[o]
        reach = max_range + r
        if fx * fx + fy * fy > reach * reach:
            continue
        # Discs clear of the bounding box of the ray segments cannot be met in range.
        bx = max(xmin - px, 0.0, px - xmax)
        by = max(ymin - py, 0.0, py - ymax)
        if bx * bx + by * by > r * r:
            continue
        lo, hi = fan_run(ox, oy, ch, sh, px - r, py - r, px + r, py + r, phi0, step, n)
        qq = fx * fx + fy * fy - r * r
        kk = np.int8(obj_kind[o])
        # branch-free over the rays (selects, so the loop vectorises); the same values as
        # the tests "disc >= 0, then exit >= 0, then nearer (or tie and lower kind)"
        for k in range(np.uint64(lo), np.uint64(hi + 1)):
            b = fx * dir_x[k] + fy * dir_y[k]
            disc = b * b - qq
            ok = disc >= 0.0
            sq = math.sqrt(disc if ok else 0.0)
            t = max(-b - sq, 0.0)
            d = dist[k]
            kd = kind[k]
            upd = ok & (-b + sq >= 0.0) & ((t < d) | ((t == d) & ((kd < 0) | (kk < kd))))
            dist[k] = t if upd else d
            kind[k] = kk if upd else kd
