"""The foraging task's food (dissertation 7.3.3, group foraging; docs/tasks.md), apart from
the kernels that sense and eat it (:mod:`evbots.simulation.sensors.food`,
:mod:`evbots.simulation.eating`) so that the task registry reads it without loading Numba.

7.3.3: "food objects would be scattered randomly about an environment. Robots would start
in a group and move through their environment attempting to come in contact with as many
food objects as possible ... an end condition could be defined as the point at which one
or the other group has consumed 50% or more of the food objects."
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["FoodModel", "food_to_win"]


@dataclass(frozen=True)
class FoodModel:
    """The food of a foraging game; the defaults are evbots' choice (docs/tasks.md)."""

    n_food: int = 10
    """Food items per game, placed at random free positions (docs/tasks.md)."""
    radius: float = 1.0
    """Radius of a food item, inches (a small object: a third of a robot's radius)."""
    win_share: float = 0.5
    """A team wins when it has eaten at least this share of the food (7.3.3: 50 %)."""
    group_radius: float = 12.0
    """A team starts as a group: its second robot within this many inches of its first."""

    def __post_init__(self) -> None:
        if isinstance(self.n_food, bool) or not isinstance(self.n_food, int) \
                or not 1 <= self.n_food <= 1000:
            raise ValueError(f"food: n_food must be a whole number in 1 .. 1000, got "
                             f"{self.n_food!r}")
        if not (math.isfinite(self.radius) and self.radius > 0):
            raise ValueError(f"food: radius must be finite and > 0, got {self.radius!r}")
        if not 0.0 < self.win_share <= 1.0:
            raise ValueError(f"food: win_share must lie in (0, 1], got {self.win_share!r}")
        if not (math.isfinite(self.group_radius) and self.group_radius > 0):
            raise ValueError(f"food: group_radius must be finite and > 0, got "
                             f"{self.group_radius!r}")


def food_to_win(model: FoodModel) -> int:
    """Items a team must eat to win: the least whole number >= ``win_share * n_food``
    (5 of 10 with the defaults)."""
    return max(1, math.ceil(model.win_share * model.n_food - 1e-9))
