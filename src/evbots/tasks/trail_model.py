"""The trail memory's constants (task ``ctf-trail``; the sensor:
:mod:`evbots.game.trail`, docs/tasks.md), apart from its kernel so that the
task registry (:mod:`evbots.tasks`) and the configuration read them without loading
Numba.

The trail memory is evbots' own, not the dissertation's: each team remembers the 6-inch
cells its robots' centres have occupied in the game (the ground-covered grid the engine
keeps for every task, :func:`~evbots.game.types.cell_code`), and each robot reads that map
at three probes ahead of it: one turned left of its heading, one straight ahead and one
turned right. A real
robot would keep such a map from its odometry and share it over the team's radio; the
readings get no sensor noise (they are memory, not a camera reading).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["NO_TRAIL", "N_TRAIL_INPUTS", "TrailModel", "trail_consts"]

#: Trail inputs per robot: the left probe, the one straight ahead, the right one.
N_TRAIL_INPUTS = 3


@dataclass(frozen=True)
class TrailModel:
    """Where the three probes lie (module docstring); the defaults are evbots' choice: two
    cells (12 inches) from the robot's centre, well ahead of its body (radius 3 inches),
    straight ahead and 45 degrees either side of its heading, so that the side probes
    fall about a cell and a half to either side of the line the robot drives (its own
    trail is one cell wide: the probe straight ahead finds it when the robot comes back
    along it)."""

    reach: float = 12.0
    """Distance in inches from the robot's centre to each probe."""
    angle: float = 45.0
    """Angle of the side probes from the heading, degrees (left +, right -)."""

    def __post_init__(self) -> None:
        if not (math.isfinite(self.reach) and self.reach >= 0.0):
            raise ValueError(f"trail: reach must be finite and >= 0, got {self.reach}")
        if not (0.0 <= self.angle <= 180.0):
            raise ValueError(f"trail: angle must lie in [0, 180], got {self.angle}")


#: :func:`trail_consts` of a task without the trail memory.
NO_TRAIL = (-1, 0.0, 1.0, 0.0)


def trail_consts(model: TrailModel | None, index: int) -> tuple:
    """The kernels' constants ``(index, reach, cos_angle, sin_angle)``: ``index`` the
    position of the left probe's input in a robot's row (the one ahead, then the right one
    follow), or -1 (no trail memory: the kernels do nothing) for None."""
    if model is None:
        return NO_TRAIL
    a = math.radians(model.angle)
    return (int(index), float(model.reach), math.cos(a), math.sin(a))
