"""The 6-inch cell of a point, compiled: the kernels' twin of
:func:`evbots.game.types.cell_code`, shared by the ground-covered marks
(:func:`evbots.game.step_rules.mark_game_cells`, rule 5) and the trail memory's probes
(:func:`evbots.game.trail.sense_robot_trail`, rule 9)."""

from __future__ import annotations

import numpy as np

from evbots._numba import inline_kernel
from evbots.game.types import COVERAGE_CELL

__all__ = ["cell_index"]


@inline_kernel
def cell_index(x, y, nx, ny):  # pragma: no cover - compiled
    """``i * ny + j`` of the cell ``(floor(x / 6), floor(y / 6))`` clipped to the ``nx`` x
    ``ny`` grid, as :func:`~evbots.game.types.cell_code` gives it for arrays."""
    i = min(max(np.int64(np.floor(x / COVERAGE_CELL)), 0), nx - 1)
    j = min(max(np.int64(np.floor(y / COVERAGE_CELL)), 0), ny - 1)
    return i * ny + j
