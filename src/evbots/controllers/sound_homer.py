"""``sound-homer``: the hand-coded baseline of the sound task (dissertation 7.3.3;
docs/tasks.md, docs/controllers.md).

It acts on the sound task's 154 inputs (:mod:`evbots.simulation.sensors.sound`): the 30
wall groups of the video (inputs 0-29, range / 60 in, left to right) and the opponent
goal's two microphones (inputs 152 left, 153 right, louder = higher). Its rules, first
match wins:

=====  ==============================================================================
rule   what it does
=====  ==============================================================================
1      **cornered**: the 30 wall readings sum below ``CORNER`` (a mean range under 15
       in, the wanderer's rule 2, 3.1.2): spin on the spot towards the louder
       microphone (``(-SPIN, SPIN)`` if the left one is louder or as loud, else
       ``(SPIN, -SPIN)``).
2      **wall ahead**: a wall within ``WALL_NEAR`` x 60 in in the middle groups 12-17:
       creep forward turning towards the half of the view with more room (the larger
       sum of wall readings over groups 0-14, the left, or 15-29, the right):
       ``(CREEP, TURN)`` to the left, ``(TURN, CREEP)`` to the right.
3      **home**: drive forward steering towards the louder microphone of the opponent
       goal, ``b = (L - R) / (L + R)`` (0 when both are silent): ``left = SPEED - GAIN
       b``, ``right = SPEED + GAIN b``, each clipped to [-1, 1]. With the microphones
       turned +-45 degrees, ``b`` has the sign of the sine of the goal's bearing, so the
       robot turns towards the goal wherever it lies (straight behind is the one
       unstable balance).
=====  ==============================================================================

It keeps no memory and draws no random numbers. It ignores robots and its own goal (the
sound of its own goal is the two inputs 150-151). A plain Python reference and a compiled
kernel agree exactly (tests/controllers/test_sound_homer.py).
"""

from __future__ import annotations

import numpy as np

from evbots._numba import kernel, parallel_kernel, prange
from evbots.controllers.wall_rules import (
    CORNER,
    SPIN,
    room,
    room_reference,
    steer,
    steer_reference,
    turn_from_wall_ahead,
    wall_ahead_reference,
)

__all__ = ["N_INPUTS", "sound_homer_act", "sound_homer_act_batch", "sound_homer_reference"]

#: The inputs it needs: the sound task's (150 video + 4 sound).
N_INPUTS = 154
#: The opponent goal's left and right microphones.
OPP_LEFT, OPP_RIGHT = 152, 153


def sound_homer_reference(inputs: np.ndarray) -> tuple[float, float]:
    """The three rules for one robot (module docstring), in plain Python."""
    x = [float(v) for v in inputs[:N_INPUTS]]
    left_room, right_room = room_reference(x)
    loud_left, loud_right = x[OPP_LEFT], x[OPP_RIGHT]
    if left_room + right_room < CORNER:  # rule 1
        return (-SPIN, SPIN) if loud_left >= loud_right else (SPIN, -SPIN)
    turn = wall_ahead_reference(x, left_room, right_room)  # rule 2
    if turn is not None:
        return turn
    total = loud_left + loud_right  # rule 3
    return steer_reference((loud_left - loud_right) / total if total > 0.0 else 0.0)


@kernel
def sound_homer_act(inputs_row: np.ndarray, out_row: np.ndarray) -> None:
    """One robot, compiled: :func:`sound_homer_reference` written to ``out_row`` (2,)."""
    left_room, right_room = room(inputs_row)
    loud_left = inputs_row[OPP_LEFT]
    loud_right = inputs_row[OPP_RIGHT]
    if left_room + right_room < CORNER:
        s = SPIN if loud_left >= loud_right else -SPIN
        out_row[0] = -s
        out_row[1] = s
        return
    if turn_from_wall_ahead(inputs_row, left_room, right_room, out_row):  # rule 2
        return
    total = loud_left + loud_right
    steer((loud_left - loud_right) / total if total > 0.0 else 0.0, out_row)


@parallel_kernel
def sound_homer_act_batch(inputs: np.ndarray, mask: np.ndarray, out: np.ndarray) -> None:
    """Rows of ``inputs`` (N, >= 154) with ``mask`` (N,) to commands in ``out`` (N, 2)."""
    for i in prange(inputs.shape[0]):
        if mask[i]:
            sound_homer_act(inputs[i], out[i])
