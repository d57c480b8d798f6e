"""Overlap tests between discs and wall cells (docs/motion.md collisions, docs/worlds.md placement).

A disc of radius ``r`` at ``(x, y)`` overlaps wall cell ``(i, j)`` when the closest point
of the cell's square ``[i·c, (i+1)·c) × [j·c, (j+1)·c)`` lies strictly closer than ``r``
to the centre. Touching (distance exactly ``r``) is not an overlap. Cells outside the
grid count as walls.
"""

from __future__ import annotations

import math

import numpy as np

from evbots._numba import kernel


@kernel
def disc_overlaps_walls(walls: np.ndarray, cell: float, x: float, y: float, r: float) -> bool:
    """True if the disc ``(x, y, r)`` overlaps any wall cell of ``walls[j, i]``."""
    h, w = walls.shape
    i0 = int(math.floor((x - r) / cell))
    i1 = int(math.floor((x + r) / cell))
    j0 = int(math.floor((y - r) / cell))
    j1 = int(math.floor((y + r) / cell))
    r2 = r * r
    for j in range(j0, j1 + 1):
        y_lo = j * cell
        dy = max(y_lo - y, 0.0, y - (y_lo + cell))
        for i in range(i0, i1 + 1):
            if 0 <= i < w and 0 <= j < h and not walls[j, i]:
                continue
            x_lo = i * cell
            dx = max(x_lo - x, 0.0, x - (x_lo + cell))
            if dx * dx + dy * dy < r2:
                return True
    return False


def disc_overlaps_walls_reference(walls: np.ndarray, cell: float, x: float, y: float,
                                  r: float) -> bool:
    """Plain NumPy twin of :func:`disc_overlaps_walls` (all cells, no bounding box)."""
    h, w = walls.shape
    pad = int(math.ceil(r / cell)) + 2
    padded = np.ones((h + 2 * pad, w + 2 * pad), dtype=bool)
    padded[pad:pad + h, pad:pad + w] = walls
    jj, ii = np.nonzero(padded)
    x_lo = (ii - pad) * cell
    y_lo = (jj - pad) * cell
    dx = np.maximum.reduce([x_lo - x, np.zeros_like(x_lo, dtype=float), x - (x_lo + cell)])
    dy = np.maximum.reduce([y_lo - y, np.zeros_like(y_lo, dtype=float), y - (y_lo + cell)])
    return bool(np.any(dx * dx + dy * dy < r * r))
