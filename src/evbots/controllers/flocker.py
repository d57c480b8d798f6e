"""``flocker``: the hand-coded baseline of the flocking task (dissertation 7.3.3;
docs/tasks.md, docs/controllers.md).

It acts on the 150 video inputs (4.2, team view 4.4): the 30 wall groups (inputs 0-29)
and the 30 own-robot groups (inputs 30-59: the nearest teammate per group, range / 60 in,
1.0 none seen, left to right across the view). Its rules, first match wins:

=====  ==============================================================================
rule   what it does
=====  ==============================================================================
1      **cornered**: the 30 wall readings sum below ``CORNER`` (a mean range under 15
       in, the wanderer's rule 2, 3.1.2): spin on the spot to the left,
       ``(-SPIN, SPIN)``.
2      **a teammate seen beyond** ``NEAR`` (12 in between centres): steer towards the
       group ``j`` of the nearest such teammate (the first smallest reading not below
       ``NEAR``), bearing ``b = (14.5 - j) / 14.5`` (+1 far left, -1 far right):
       ``left = SPEED - GAIN b``, ``right = SPEED + GAIN b``, each clipped to [-1, 1].
       (Before the wall rule: the video sees no robot behind a wall.)
3      **only teammates within** ``NEAR`` **seen**: turn slowly on the spot to the left,
       ``(-LOOK, LOOK)``, looking round for a teammate farther away (rule 2 then joins
       it); a gathered team turns on the spot.
4      **wall ahead**: the shared turn (:func:`~evbots.controllers.wall_rules.
       turn_from_wall_ahead`): a wall within ``WALL_NEAR`` x 60 in in groups 12-17,
       creep forward turning towards the roomier half of the view.
5      **search**: drive a tight arc to the left, ``(ARC_OUT, ARC_IN)`` = ``(0.2,
       0.8)``, so the narrow view (about 50 degrees) turns round while the robot moves;
       rules 1 and 4 turn it off the walls.
=====  ==============================================================================

Of the rule sets tried against ``idle`` (10 games of 400 steps in test1, the flocking
task, step loop), this one gathered most often (4 of 10): stopping beside the first
teammate met (0 of 10) leaves pairs that never meet; rule 3's look round lets a pair see
the rest of the team. It is a weak baseline, measured in docs/tasks.md.

It keeps no memory, draws no random numbers and ignores the opponents. A plain Python
reference and a compiled kernel agree exactly (tests/controllers/test_flocker.py).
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

__all__ = ["N_INPUTS", "flocker_act", "flocker_act_batch", "flocker_reference"]

#: The inputs it reads: the 150 video inputs (it plays every task's robots).
N_INPUTS = 150
#: The first own-robot input (group 0, the far left).
OWN = 30
#: Rules 2-3: a teammate reading below this (12 in / 60 in) is already beside the robot.
NEAR = 0.2
#: Rule 3's wheel speed (a slow turn on the spot).
LOOK = 0.3
#: Rule 5's left and right wheel commands (a tight arc to the left).
ARC_OUT, ARC_IN = 0.2, 0.8


def flocker_reference(inputs: np.ndarray) -> tuple[float, float]:
    """The five rules for one robot (module docstring), in plain Python."""
    x = [float(v) for v in inputs[:N_INPUTS]]
    left_room, right_room = room_reference(x)
    if left_room + right_room < CORNER:  # rule 1
        return -SPIN, SPIN
    own = x[OWN:OWN + 30]
    beyond = [r if r >= NEAR else 1.0 for r in own]
    target = min(beyond)
    if target < 1.0:  # rule 2
        return steer_reference((14.5 - beyond.index(target)) / 14.5)
    if min(own) < NEAR:  # rule 3
        return -LOOK, LOOK
    turn = wall_ahead_reference(x, left_room, right_room)  # rule 4
    return turn if turn is not None else (ARC_OUT, ARC_IN)  # rule 5


@kernel
def flocker_act(inputs_row: np.ndarray, out_row: np.ndarray) -> None:
    """One robot, compiled: :func:`flocker_reference` written to ``out_row`` (2,)."""
    left_room, right_room = room(inputs_row)
    if left_room + right_room < CORNER:
        out_row[0] = -SPIN
        out_row[1] = SPIN
        return
    j = 0
    target = 1.0
    close = False
    for g in range(30):
        r = inputs_row[OWN + g]
        if r < NEAR:
            close = True
        elif r < target:
            target = r
            j = g
    if target < 1.0:  # rule 2
        steer(group_bearing(j), out_row)
        return
    if close:  # rule 3
        out_row[0] = -LOOK
        out_row[1] = LOOK
        return
    if turn_from_wall_ahead(inputs_row, left_room, right_room, out_row):  # rule 4
        return
    out_row[0] = ARC_OUT
    out_row[1] = ARC_IN


@parallel_kernel
def flocker_act_batch(inputs: np.ndarray, mask: np.ndarray, out: np.ndarray) -> None:
    """Rows of ``inputs`` (N, >= 150) with ``mask`` (N,) to commands in ``out`` (N, 2)."""
    for i in prange(inputs.shape[0]):
        if mask[i]:
            flocker_act(inputs[i], out[i])
