"""Path distances in a world: how far a robot must drive, around the walls, to reach a
point (docs/worlds.md, "Path distances").

A robot's centre can stand on a 1-inch cell when the cell's centre is at least the robot's
radius plus the placement's wall clearance from every wall cell (SciPy's exact Euclidean
distance transform); two such cells are neighbours in eight directions (steps of 1 and
√2 cells). The path distance from a point to every cell is the shortest such path from
the cell under the point (Dijkstra, ``scipy.sparse.csgraph``), in inches; a cell that
cannot be reached, or on which a robot does not fit, is ``inf``. Built on the world's
cells, not on the cell size's multiples, so it is exact to about a cell.

Used by ``fitness.displacement = "path"`` (docs/evolution.md, "Progress around the walls
as d") and the diagnostics of docs/results/sees-scripts; the engine does not read it.
"""

from __future__ import annotations

import functools

import numpy as np

from evbots.simulation.params import ROBOT_RADIUS
from evbots.worlds.placement import WALL_CLEARANCE
from evbots.worlds.world import World

__all__ = ["free_cells", "path_distances", "path_distance"]


def free_cells(world: World, radius: float = ROBOT_RADIUS + WALL_CLEARANCE) -> np.ndarray:
    """bool ``(height_cells, width_cells)``: a disc of ``radius`` centred on the cell's
    centre is clear of the walls (and of the world's edge)."""
    # local: SciPy takes 1.5 s to import, needed only here
    from scipy.ndimage import distance_transform_edt

    padded = np.pad(~world.walls, 1, constant_values=False)  # outside the map is wall
    # distance from a free cell's centre to the nearest wall cell's nearest edge: the
    # centre-to-centre distance less half a cell (a lower bound, exact along the axes)
    clear = (distance_transform_edt(padded)[1:-1, 1:-1] - 0.5) * world.cell_size
    return (clear >= radius) & ~world.walls


@functools.lru_cache(maxsize=16)
def _graph(world: World) -> tuple[object, np.ndarray]:
    """The eight-neighbour graph of the free cells (a CSR matrix, weights in inches) and
    the index of each cell in it (-1: not a node)."""
    from scipy.sparse import coo_matrix

    free = free_cells(world)
    index = np.full(free.shape, -1, dtype=np.int64)
    index[free] = np.arange(int(free.sum()))
    rows, cols, weights = [], [], []
    h, w = free.shape
    for dj, di in ((0, 1), (1, 0), (1, 1), (1, -1)):
        # cells (j, i) in rows ja, columns ia; their neighbours (j + dj, i + di) in jb, ib
        ja, jb = slice(0, h - dj), slice(dj, h)
        ia, ib = slice(max(0, -di), w - max(0, di)), slice(max(0, di), w - max(0, -di))
        both = free[ja, ia] & free[jb, ib]
        if dj and di:  # a diagonal step needs both cells beside it free (no corner cut)
            both &= free[jb, ia] & free[ja, ib]
        a, b = index[ja, ia][both], index[jb, ib][both]
        step = np.hypot(dj, di) * world.cell_size
        rows += [a, b]
        cols += [b, a]
        weights += [np.full(a.size, step)] * 2
    n = int(free.sum())
    graph = coo_matrix((np.concatenate(weights), (np.concatenate(rows), np.concatenate(cols))),
                       shape=(n, n)).tocsr()
    return graph, index


def _cell(world: World, x: float, y: float) -> tuple[int, int]:
    i = min(max(int(x / world.cell_size), 0), world.width_cells - 1)
    j = min(max(int(y / world.cell_size), 0), world.height_cells - 1)
    return j, i


def path_distances(world: World, x: float, y: float) -> np.ndarray:
    """float ``(height_cells, width_cells)``: the path distance in inches from the point
    ``(x, y)`` to every cell (module docstring); ``inf`` where no path leads or no robot
    fits. A point whose own cell holds no robot starts from the nearest free cell."""
    from scipy.sparse.csgraph import dijkstra

    graph, index = _graph(world)
    j, i = _cell(world, x, y)
    out = np.full(index.shape, np.inf)
    if not (index >= 0).any():
        return out
    source = index[j, i]
    if source < 0:  # the nearest cell a robot fits on (a goal may lie near a wall)
        jj, ii = np.nonzero(index >= 0)
        k = int(np.argmin((jj - j) ** 2 + (ii - i) ** 2))
        source = index[jj[k], ii[k]]
    dist = dijkstra(graph, directed=False, indices=int(source))
    out[index >= 0] = dist
    return out


def path_distance(world: World, a: tuple[float, float], b: tuple[float, float]) -> float:
    """The path distance in inches from point ``a`` to point ``b`` (``inf``: none)."""
    j, i = _cell(world, *b)
    return float(path_distances(world, *a)[j, i])

