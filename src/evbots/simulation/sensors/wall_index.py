"""Per-world acceleration structure for ray casting against wall cells.

See docs/sensors.md and docs/speed.md.

The wall cells of a world are merged, once per world, into axis-aligned rectangles and
bucketed into a coarse grid of square **tiles**:

1. the grid is cut into tiles of ``tile_cells × tile_cells`` cells;
2. inside each tile the wall cells are merged greedily into maximal rectangles (scan the
   tile's cells bottom row first, left to right; from each unclaimed wall cell extend
   right as far as possible, then up while the whole run is unclaimed wall);
3. the rectangles are stored tile by tile (CSR layout), so the rectangles of a run of
   tiles in one tile row are one contiguous slice.

Because every rectangle lies inside exactly one tile, a ray caster that tests the tiles
overlapping the bounding box of its rays sees each rectangle once (no de-duplication).
The union of the closed rectangles is exactly the union of the closed wall cells, so the
first point of a ray in the walls is the same whichever decomposition is used; the
rectangle faces are cell faces, so the ray parameters of the faces are computed from the
very same floating-point numbers as in the per-cell reference.

Cells outside the grid count as wall (docs/worlds.md): they are *not* stored; the ray caster
meets them analytically where a ray leaves the box ``[0, width] × [0, height]``.

Layout of :class:`WallIndex` (all arrays C-contiguous, read-only):

============== ======================= ==================================================
field          dtype, shape            meaning
============== ======================= ==================================================
``rects``      float64 ``(n, 4)``      ``x0, y0, x1, y1`` in inches (closed rectangle)
``tile_start`` int64 ``(ty*tx + 1,)``  rectangles of tile ``(a, b)`` (column ``a``, row
                                       ``b`` from the bottom) are
                                       ``rects[tile_start[b*tx + a] : tile_start[b*tx+a+1]]``
``n_tiles_x``  int                     ``tx``, tiles per row
``n_tiles_y``  int                     ``ty``, tile rows
``tile_size``  float                   tile edge in inches (``tile_cells * cell_size``)
``width``      float                   world width in inches
``height``     float                   world height in inches
============== ======================= ==================================================
"""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass, field

import numpy as np

from evbots.worlds.world import World

__all__ = ["DEFAULT_TILE_SIZE", "WallIndex", "build_wall_index", "merge_rectangles"]

#: Default tile edge in inches (rounded to whole cells). Chosen by benchmark (see
#: ``docs/sensors.md``): small enough that the tiles overlapping the bounding box of a
#: 60-inch, ±24° fan hold few rectangles, large enough that walls are not cut into
#: many pieces.
DEFAULT_TILE_SIZE = 16.0


@dataclass(frozen=True, eq=False)
class WallIndex:
    """Wall rectangles bucketed into tiles (see the module docstring for the layout)."""

    rects: np.ndarray = field(repr=False)
    tile_start: np.ndarray = field(repr=False)
    n_tiles_x: int
    n_tiles_y: int
    tile_size: float
    width: float
    height: float
    cell_size: float

    @property
    def n_rects(self) -> int:
        return int(self.rects.shape[0])

    def kernel_args(self) -> tuple:
        """The index as the leading arguments of every compiled ray-casting kernel:
        ``(rects, tile_start, n_tiles_x, n_tiles_y, tile_size, width, height)``."""
        return (self.rects, self.tile_start, self.n_tiles_x, self.n_tiles_y,
                self.tile_size, self.width, self.height)


def merge_rectangles(walls: np.ndarray) -> np.ndarray:
    """Greedy maximal-rectangle cover of the True cells of ``walls[j, i]``.

    Returns int64 ``(n, 4)`` rows ``i0, j0, i1, j1`` (half-open cell ranges
    ``[i0, i1) × [j0, j1)``); the rectangles are disjoint and cover exactly the True cells.
    """
    walls = np.asarray(walls, dtype=np.bool_)
    h, w = walls.shape
    free = walls.copy()  # True = wall cell not yet claimed by a rectangle
    out: list[tuple[int, int, int, int]] = []
    for j in range(h):
        row = free[j]
        i = 0
        while i < w:
            if not row[i]:
                i += 1
                continue
            i1 = i + 1
            while i1 < w and row[i1]:
                i1 += 1
            j1 = j + 1
            while j1 < h and free[j1, i:i1].all():
                j1 += 1
            free[j:j1, i:i1] = False
            out.append((i, j, i1, j1))
            i = i1
    return np.array(out, dtype=np.int64).reshape(-1, 4)


_CACHE: weakref.WeakKeyDictionary[World, dict[float, WallIndex]] = weakref.WeakKeyDictionary()


def build_wall_index(world: World, tile_size: float = DEFAULT_TILE_SIZE) -> WallIndex:
    """The :class:`WallIndex` of ``world`` (built once per world and tile size, cached).

    Args:
        world: the world (its ``walls[j, i]`` grid and cell size).
        tile_size: requested tile edge in inches, rounded to a whole number of cells
            (at least one).
    """
    per_world = _CACHE.setdefault(world, {})
    key = float(tile_size)
    if key not in per_world:
        per_world[key] = _build(world, key)
    return per_world[key]


def _build(world: World, tile_size: float) -> WallIndex:
    c = float(world.cell_size)
    tc = max(1, int(round(tile_size / c)))
    h, w = world.walls.shape
    tx = max(1, math.ceil(w / tc))
    ty = max(1, math.ceil(h / tc))
    rects: list[np.ndarray] = []
    start = np.zeros(tx * ty + 1, dtype=np.int64)
    n = 0
    for b in range(ty):
        for a in range(tx):
            block = world.walls[b * tc:(b + 1) * tc, a * tc:(a + 1) * tc]
            r = merge_rectangles(block)
            if len(r):
                r = r + np.array([a * tc, b * tc, a * tc, b * tc], dtype=np.int64)
                # Same expression as the per-cell reference: face = index * cell.
                rects.append(r.astype(np.float64) * c)
                n += len(r)
            start[b * tx + a + 1] = n
    arr = np.concatenate(rects) if rects else np.zeros((0, 4), dtype=np.float64)
    arr = np.ascontiguousarray(arr, dtype=np.float64)
    arr.setflags(write=False)
    start.setflags(write=False)
    return WallIndex(rects=arr, tile_start=start, n_tiles_x=tx, n_tiles_y=ty,
                     tile_size=tc * c, width=w * c, height=h * c, cell_size=c)
