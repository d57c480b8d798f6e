"""The rules the task baselines share (``sound-homer``, ``forager``, ``flocker``;
docs/controllers.md), each as a plain Python reference and a compiled kernel that agree
exactly:

* **room** (:func:`room`): the sums of the wall readings over the left (groups 0-14) and
  right (15-29) halves of the view; below ``CORNER`` together the robot is cornered (a
  mean range under 15 in, the wanderer's rule 2, 3.1.2) and spins at ``SPIN``;
* **wall ahead** (:func:`turn_from_wall_ahead`): a wall within ``WALL_NEAR`` x 60 in in
  the middle video groups 12-17 makes the robot creep forward turning towards the half of
  the view with more room, ``(CREEP, TURN)`` to the left, ``(TURN, CREEP)`` to the right;
* **steer** (:func:`steer`): towards a bearing ``b`` (+1 far left, -1 far right),
  ``left = SPEED - GAIN b``, ``right = SPEED + GAIN b``, each clipped to [-1, 1];
  :func:`group_bearing` is the bearing of video group ``j``, ``(14.5 - j) / 14.5``.
"""

from __future__ import annotations

import numpy as np

from evbots._numba import kernel

__all__ = ["CORNER", "CREEP", "GAIN", "SPEED", "SPIN", "TURN", "WALL_NEAR", "group_bearing",
           "room", "room_reference", "steer", "steer_reference", "turn_from_wall_ahead",
           "wall_ahead_reference"]

#: Below this sum of the 30 wall readings the robot is cornered.
CORNER = 7.5
#: The cornered robot's wheel speed (a spin on the spot).
SPIN = 0.6
#: A wall reading below this in groups 12-17 (12 in) is a wall ahead.
WALL_NEAR = 0.2
#: The inner and outer wheel commands of the turn.
CREEP, TURN = 0.1, 0.6
#: Forward speed and steering gain of :func:`steer`.
SPEED, GAIN = 0.8, 0.6


def room_reference(x: list[float]) -> tuple[float, float]:
    """(left, right) room of :func:`room`, in plain Python."""
    return sum(x[0:15]), sum(x[15:30])


def wall_ahead_reference(x: list[float], left_room: float, right_room: float
                         ) -> tuple[float, float] | None:
    """:func:`turn_from_wall_ahead`'s turn, or None with no wall ahead, in plain Python."""
    if min(x[12:18]) >= WALL_NEAR:
        return None
    return (CREEP, TURN) if left_room >= right_room else (TURN, CREEP)


def steer_reference(b: float) -> tuple[float, float]:
    """:func:`steer`'s commands, in plain Python."""
    return min(1.0, max(-1.0, SPEED - GAIN * b)), min(1.0, max(-1.0, SPEED + GAIN * b))


@kernel
def group_bearing(j: int) -> float:
    """The bearing of video group ``j`` (+1 far left, -1 far right)."""
    return (14.5 - j) / 14.5


@kernel
def room(inputs_row: np.ndarray) -> tuple[float, float]:
    """The sums of the wall readings over groups 0-14 and 15-29, left to right."""
    left_room = 0.0
    for g in range(15):
        left_room += inputs_row[g]
    right_room = 0.0
    for g in range(15, 30):
        right_room += inputs_row[g]
    return left_room, right_room


@kernel
def steer(b: float, out_row: np.ndarray) -> None:
    """Writes the commands that steer towards bearing ``b`` to ``out_row`` (2,)."""
    out_row[0] = min(1.0, max(-1.0, SPEED - GAIN * b))
    out_row[1] = min(1.0, max(-1.0, SPEED + GAIN * b))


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
