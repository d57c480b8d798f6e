"""``forager``: the hand-coded baseline of the foraging task (dissertation 7.3.3;
docs/tasks.md, docs/controllers.md).

It acts on the foraging task's 180 inputs (:mod:`evbots.simulation.sensors.food`): the 30
wall groups of the video (inputs 0-29, range / 60 in, left to right across the view) and
the 30 food groups (inputs 150-179, the nearest uneaten item per group / 60 in, 1.0 none
seen). Its rules, first match wins:

=====  ==============================================================================
rule   what it does
=====  ==============================================================================
1      **cornered**: the 30 wall readings sum below ``CORNER`` (a mean range under 15
       in, the wanderer's rule 2, 3.1.2): spin on the spot to the left,
       ``(-SPIN, SPIN)``.
2      **food seen**: some food reading is below 1.0: steer towards the group ``j`` of
       the nearest item (the first smallest reading), bearing ``b = (14.5 - j) / 14.5``
       (+1 far left, -1 far right): ``left = SPEED - GAIN b``, ``right = SPEED + GAIN
       b``, each clipped to [-1, 1]. (It comes before the wall rule: an item lies in the
       open, and the video sees no item behind a wall.)
3      **wall ahead**: a wall within ``WALL_NEAR`` x 60 in in the middle groups 12-17:
       creep forward turning towards the half of the view with more room (the larger
       sum of wall readings over groups 0-14, the left, or 15-29, the right):
       ``(CREEP, TURN)`` to the left, ``(TURN, CREEP)`` to the right.
4      **sweep**: drive a gentle arc to the left, ``(ARC_OUT, ARC_IN)`` = ``(0.5,
       0.8)``, so the narrow view (about 50 degrees) sweeps the ground for food; rules
       1 and 3 turn it off the walls. (Of four wander rules tried against ``wanderer`` in
       test1-3, 10 games each, this one ate the most: 37 items, steering towards the
       roomier half 22, straight ahead 11.)
=====  ==============================================================================

It keeps no memory and draws no random numbers. It ignores robots (its own team's
included). A plain Python reference and a compiled kernel agree exactly
(tests/controllers/test_forager.py).
"""

from __future__ import annotations

import numpy as np

from evbots._numba import kernel, parallel_kernel, prange
from evbots.controllers.wall_rules import (
    CORNER,
    SPIN,
    group_bearing,
    room,
    room_reference,
    steer,
    steer_reference,
    turn_from_wall_ahead,
    wall_ahead_reference,
)

__all__ = ["N_INPUTS", "forager_act", "forager_act_batch", "forager_reference"]

#: The inputs it needs: the foraging task's (150 video + 30 food).
N_INPUTS = 180
#: The first food input (group 0, the far left).
FOOD = 150
#: Rule 4's left and right wheel commands (a gentle arc to the left).
ARC_OUT, ARC_IN = 0.5, 0.8


def forager_reference(inputs: np.ndarray) -> tuple[float, float]:
    """The four rules for one robot (module docstring), in plain Python."""
    x = [float(v) for v in inputs[:N_INPUTS]]
    left_room, right_room = room_reference(x)
    if left_room + right_room < CORNER:  # rule 1
        return -SPIN, SPIN
    food = x[FOOD:FOOD + 30]
    nearest = min(food)
    if nearest < 1.0:  # rule 2
        return steer_reference((14.5 - food.index(nearest)) / 14.5)
    turn = wall_ahead_reference(x, left_room, right_room)  # rule 3
    return turn if turn is not None else (ARC_OUT, ARC_IN)  # rule 4


@kernel
def forager_act(inputs_row: np.ndarray, out_row: np.ndarray) -> None:
    """One robot, compiled: :func:`forager_reference` written to ``out_row`` (2,)."""
    left_room, right_room = room(inputs_row)
    if left_room + right_room < CORNER:
        out_row[0] = -SPIN
        out_row[1] = SPIN
        return
    j = 0
    nearest = inputs_row[FOOD]
    for g in range(1, 30):
        if inputs_row[FOOD + g] < nearest:
            nearest = inputs_row[FOOD + g]
            j = g
    if nearest < 1.0:
        steer(group_bearing(j), out_row)
        return
    if turn_from_wall_ahead(inputs_row, left_room, right_room, out_row):  # rule 3
        return
    out_row[0] = ARC_OUT
    out_row[1] = ARC_IN


@parallel_kernel
def forager_act_batch(inputs: np.ndarray, mask: np.ndarray, out: np.ndarray) -> None:
    """Rows of ``inputs`` (N, >= 180) with ``mask`` (N,) to commands in ``out`` (N, 2)."""
    for i in prange(inputs.shape[0]):
        if mask[i]:
            forager_act(inputs[i], out[i])
