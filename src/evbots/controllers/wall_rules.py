"""The "wall ahead" rule the task baselines share (``sound-homer`` rule 2, ``forager``
rule 3; docs/controllers.md): a wall within ``WALL_NEAR`` x 60 in in the middle video
groups 12-17 makes the robot creep forward turning towards the half of the view with more
room, ``(CREEP, TURN)`` to the left, ``(TURN, CREEP)`` to the right."""

from __future__ import annotations

import numpy as np

from evbots._numba import kernel

__all__ = ["CREEP", "TURN", "WALL_NEAR", "turn_from_wall_ahead"]

#: A wall reading below this in groups 12-17 (12 in) is a wall ahead.
WALL_NEAR = 0.2
#: The inner and outer wheel commands of the turn.
CREEP, TURN = 0.1, 0.6


@kernel
def turn_from_wall_ahead(inputs_row: np.ndarray, left_room: float, right_room: float,
                         out_row: np.ndarray) -> bool:
    """Writes the turn to ``out_row`` (2,) and returns True when a wall is ahead;
    ``left_room``/``right_room``: the sums of wall readings over groups 0-14 and 15-29."""
    ahead = inputs_row[12]
    for g in range(13, 18):
        ahead = min(ahead, inputs_row[g])
    if ahead >= WALL_NEAR:
        return False
    if left_room >= right_room:
        out_row[0] = CREEP
        out_row[1] = TURN
    else:
        out_row[0] = TURN
        out_row[1] = CREEP
    return True
