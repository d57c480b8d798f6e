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
2      **with a teammate**: the nearest teammate reading (the first smallest) is below
       ``NEAR`` (6 in between centres): stop, ``(0, 0)``, so the teammates that are
       still looking can join it.
3      **teammate seen**: some teammate reading is below 1.0: steer towards the group
       ``j`` of the nearest one, bearing ``b = (14.5 - j) / 14.5`` (+1 far left, -1 far
       right): ``left = SPEED - GAIN b``, ``right = SPEED + GAIN b``, each clipped to
       [-1, 1]. (Before the wall rule: the video sees no robot behind a wall.)
4      **wall ahead**: the shared turn (:func:`~evbots.controllers.wall_rules.
       turn_from_wall_ahead`): a wall within ``WALL_NEAR`` x 60 in in groups 12-17,
       creep forward turning towards the roomier half of the view.
5      **search**: drive a tight arc to the left, ``(ARC_OUT, ARC_IN)`` = ``(0.2,
       0.8)``, so the narrow view (about 50 degrees) turns round while the robot moves;
       rules 1 and 4 turn it off the walls.
=====  ==============================================================================

It keeps no memory, draws no random numbers and ignores the opponents. A plain Python
reference and a compiled kernel agree exactly (tests/controllers/test_flocker.py).
"""

from __future__ import annotations

import numpy as np

from evbots._numba import kernel, parallel_kernel, prange
from evbots.controllers.wall_rules import CREEP, TURN, WALL_NEAR, turn_from_wall_ahead

__all__ = ["N_INPUTS", "flocker_act", "flocker_act_batch", "flocker_reference"]

#: The inputs it reads: the 150 video inputs (it plays every task's robots).
N_INPUTS = 150
#: The first own-robot input (group 0, the far left).
OWN = 30
#: Rule 1: below this sum of the 30 wall readings the robot is cornered.
CORNER = 7.5
#: Rule 1's wheel speed.
SPIN = 0.6
#: Rule 2: a teammate reading below this (6 in / 60 in) is close enough to stop.
NEAR = 0.1
#: Rule 3: forward speed and the steering gain towards the teammate.
SPEED, GAIN = 0.8, 0.6
#: Rule 5's left and right wheel commands (a tight arc to the left).
ARC_OUT, ARC_IN = 0.2, 0.8


def _clip(v: float) -> float:
    return min(1.0, max(-1.0, v))


def flocker_reference(inputs: np.ndarray) -> tuple[float, float]:
    """The five rules for one robot (module docstring), in plain Python."""
    x = [float(v) for v in inputs[:N_INPUTS]]
    left_room = sum(x[0:15])
    right_room = sum(x[15:30])
    if left_room + right_room < CORNER:  # rule 1
        return -SPIN, SPIN
    own = x[OWN:OWN + 30]
    nearest = min(own)
    if nearest < NEAR:  # rule 2
        return 0.0, 0.0
    if nearest < 1.0:  # rule 3
        b = (14.5 - own.index(nearest)) / 14.5
        return _clip(SPEED - GAIN * b), _clip(SPEED + GAIN * b)
    if min(x[12:18]) < WALL_NEAR:  # rule 4
        return (CREEP, TURN) if left_room >= right_room else (TURN, CREEP)
    return ARC_OUT, ARC_IN  # rule 5


@kernel
def flocker_act(inputs_row: np.ndarray, out_row: np.ndarray) -> None:
    """One robot, compiled: :func:`flocker_reference` written to ``out_row`` (2,)."""
    left_room = 0.0
    for g in range(15):
        left_room += inputs_row[g]
    right_room = 0.0
    for g in range(15, 30):
        right_room += inputs_row[g]
    if left_room + right_room < CORNER:
        out_row[0] = -SPIN
        out_row[1] = SPIN
        return
    j = 0
    nearest = inputs_row[OWN]
    for g in range(1, 30):
        if inputs_row[OWN + g] < nearest:
            nearest = inputs_row[OWN + g]
            j = g
    if nearest < NEAR:
        out_row[0] = 0.0
        out_row[1] = 0.0
        return
    if nearest < 1.0:
        b = (14.5 - j) / 14.5
        out_row[0] = min(1.0, max(-1.0, SPEED - GAIN * b))
        out_row[1] = min(1.0, max(-1.0, SPEED + GAIN * b))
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
