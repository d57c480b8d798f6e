"""The world: a 2-D grid of square cells, each free or wall (docs/worlds.md, dissertation 4.3).

Cell ``(i, j)`` is column ``i`` and row ``j`` counted from the **bottom**; it covers
``x ∈ [i·c, (i+1)·c)`` and ``y ∈ [j·c, (j+1)·c)`` with ``c`` the cell size in inches.
``World.walls[j, i]`` is True for a wall cell. The world is enclosed by walls.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True, eq=False)
class World:
    """An immutable maze world.

    Attributes:
        name: the world's name (file stem for built-in worlds).
        cell_size: edge of one cell in inches.
        walls: bool array ``(height_cells, width_cells)``; ``walls[j, i]`` is cell (i, j),
            row ``j`` counted from the bottom.
    """

    name: str
    cell_size: float
    walls: np.ndarray = field(repr=False)

    def __post_init__(self) -> None:
        walls = np.ascontiguousarray(self.walls, dtype=np.bool_)
        walls.setflags(write=False)
        object.__setattr__(self, "walls", walls)

    @property
    def width_cells(self) -> int:
        return int(self.walls.shape[1])

    @property
    def height_cells(self) -> int:
        return int(self.walls.shape[0])

    @property
    def width(self) -> float:
        """Width in inches."""
        return self.width_cells * self.cell_size

    @property
    def height(self) -> float:
        """Height in inches."""
        return self.height_cells * self.cell_size

    @property
    def greatest_dimension(self) -> float:
        """The larger of width and height in inches (D of eq 5.3 is half of it)."""
        return max(self.width, self.height)

    def rows(self) -> list[str]:
        """The grid as strings of ``#`` (wall) and ``.`` (free), ``rows()[0]`` the top row."""
        return ["".join("#" if w else "." for w in row) for row in self.walls[::-1]]

    def to_json(self) -> dict:
        """The JSON form printed by ``evbots world show --json``."""
        return {
            "name": self.name,
            "cell_size": self.cell_size,
            "width_cells": self.width_cells,
            "height_cells": self.height_cells,
            "rows": self.rows(),
        }

    def cell_of(self, x: float, y: float) -> tuple[int, int]:
        """The cell ``(i, j)`` containing point ``(x, y)``."""
        return int(np.floor(x / self.cell_size)), int(np.floor(y / self.cell_size))

    def is_wall(self, i: int, j: int) -> bool:
        """True for wall cells and for cells outside the grid."""
        if i < 0 or j < 0 or i >= self.width_cells or j >= self.height_cells:
            return True
        return bool(self.walls[j, i])
