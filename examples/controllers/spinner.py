"""An example user controller: ``python:examples/controllers/spinner.py:Spinner``.

It drives towards the opponent goal when it sees it and otherwise wanders in arcs, turning
on the spot when a wall is close, with a random turn direction chosen at every game start.
Try: ``evbots evaluate python:examples/controllers/spinner.py:Spinner --against kb``.
"""

from __future__ import annotations

import numpy as np

from evbots.controllers.user import Controller

OPP_GOAL = slice(120, 150)
WALL = slice(0, 30)


class Spinner(Controller):
    """Arc-wandering, goal-seeking example controller (see the module docstring)."""

    def reset(self, rng: np.random.Generator) -> None:
        self.direction = 1.0 if rng.random() < 0.5 else -1.0

    def act(self, inputs: np.ndarray) -> tuple[float, float]:
        goal = inputs[OPP_GOAL]
        if goal.min() < 1.0:
            seen = np.flatnonzero(goal < 1.0)
            offset = (14.5 - seen.mean()) / 14.5  # + = goal on the left
            return 1.0 - max(0.0, offset), 1.0 + min(0.0, offset)
        if inputs[WALL].min() < 0.15:
            return -0.5 * self.direction, 0.5 * self.direction
        return (1.0, 0.8) if self.direction > 0 else (0.8, 1.0)
