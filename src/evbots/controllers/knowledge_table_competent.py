"""``kb-table``: Table 6.1's nine rules read as a robot that means to find the goal
(dissertation 6.1; docs/controllers.md).

The same nine behaviours as :mod:`~evbots.controllers.knowledge_table`
(``kb-table-literal``), in the table's order, the first applicable one acting; no rule is
added, no look-around, no dead reckoning, no map. Behaviours 1-5 and 9 are that module's,
unchanged (same thresholds, same kernels). Only the readings of rules 6-8, the ones that
move a robot through the maze, differ:

===  ==========================================  ==========================================
#    Table 6.1                                   applies when (threshold) / does
===  ==========================================  ==========================================
6    extracts from corners and close walls       a wall in the **front sector** (groups
                                                 ``FRONT_FIRST`` - ``FRONT_LAST``, about
                                                 +-11 deg) nearer than ``WALL_CLOSE`` (9 in
                                                 from the centre): spin in place towards
                                                 the more open half of the view, **keeping
                                                 that direction** while behaviour 6 goes on
7    avoids walls and follows corridors          a wall seen: steer at the **deepest
                                                 opening** (the window of
                                                 ``OPENING_GROUPS`` neighbouring groups
                                                 whose nearest wall is farthest; the
                                                 leftmost of equal ones), forward speed the
                                                 front sector's wall clearance /
                                                 ``CLEAR_SPEED_SCALE`` (at most 1)
8    moves forward in free space                 nothing of the above: full speed ahead
===  ==========================================  ==========================================

**Readings of the table's words (Decisions).**

* "Extracts from corners and close walls" (6): a wall that is close *ahead* is the one to
  extract from. The literal reading spins at a wall 9 in away anywhere in the 48-degree
  view, so a robot in a corridor 18 in wide spins instead of driving along it; here a wall
  beside the path is left to behaviour 7. Once a spin has begun it keeps its direction
  until the way ahead is clear (memory ``M_SPIN_DIR``): choosing afresh each step makes a
  robot in a corner dither left-right and never extract.
* "Avoids walls and follows corridors" (7): to follow a corridor is to drive along its
  open direction, so the robot steers at the deepest opening in view, at a speed that falls
  as the wall ahead comes nearer (it avoids the wall by turning and slowing, and behaviour
  6 takes over at 9 in). The literal reading drives each wheel at the mean wall reading of
  the other half, which crawls (a wall 20 in away on both sides gives speed 0.33) and
  centres the robot in whatever room it is in instead of taking it anywhere. Ties between
  equally deep openings go to the leftmost: a constant preference of side, the nearest a
  reactive rule comes to the left-hand mouse rule of 5.6.
* Behaviours 1-5, 8 and 9 and every reading of :mod:`~evbots.controllers.knowledge_table`
  ("if no other objects are detected" and behaviour 9's detection) are kept as they are.

Tuning, honestly: the three constants of rules 6-7 (``WALL_CLOSE`` kept at the literal 9
in, ``OPENING_GROUPS``, ``CLEAR_SPEED_SCALE``) and the front sector were chosen among a
handful of variants in self-play and against ``kb`` and ``kb-table-literal`` in ``test3``,
on seed-2 to seed-5 positions only (40 pairs each); the seed-1 (chapter-6) positions were
played only for the final measurement (docs/controllers.md, "Strength of both").

Memory (``MEMORY_SIZE`` = 94 float64 per robot, zeros at game start): the 93 of
:mod:`~evbots.controllers.knowledge_table` (behaviour 9), then behaviour 6's spin direction
(+1 left, -1 right, 0 none).

Three implementations share this module and agree exactly (tests check it):
:func:`kb_table_act_reference` (plain Python), :func:`kb_table_act` (one robot, compiled)
and :func:`kb_table_act_batch` (many robots, compiled, parallel).
"""

from __future__ import annotations

import numpy as np

from evbots._numba import kernel, parallel_kernel, prange
from evbots.controllers.knowledge_based import GROUP_BEARING, N_GROUPS, WALL
from evbots.controllers.knowledge_table import (
    B_EXTRACT,
    B_FOLLOW,
    B_FORWARD,
    B_ROTATE,
    MAX_TURN_DIFF,
    SPIN_CMD,
    TURN_GAIN,
    half_means,
    immobile_reference,
    k_half_means,
    k_immobile,
    k_objects,
    objects_reference,
)
from evbots.controllers.knowledge_table import MEMORY_SIZE as LITERAL_MEMORY
from evbots.controllers.steering import SEEN, k_seen, k_steer, seen, steer

__all__ = [
    "MEMORY_SIZE",
    "new_memory",
    "kb_table_behaviour_reference",
    "kb_table_act_reference",
    "kb_table_act",
    "kb_table_act_batch",
]

_BEARING = np.array(GROUP_BEARING)

#: Behaviour 6: groups ``FRONT_FIRST .. FRONT_LAST`` (about +-11 deg) are the way ahead.
FRONT_FIRST, FRONT_LAST = 8, 21
#: Behaviour 6: a wall ahead nearer than this (x 60 in = 9 in from the centre, 6 in from
#: the body: the literal reading's threshold) is extracted from.
WALL_CLOSE = 0.15
#: Behaviour 7: an opening is this many neighbouring groups (8 deg).
OPENING_GROUPS = 5
#: Behaviour 7: forward speed = the front sector's wall clearance / this, at most 1
#: (full speed from 24 in; 0.375 at behaviour 6's 9 in).
CLEAR_SPEED_SCALE = 0.4

#: Memory index of behaviour 6's spin direction, after the literal reading's 93.
M_SPIN_DIR = LITERAL_MEMORY
MEMORY_SIZE = LITERAL_MEMORY + 1


def new_memory(n: int) -> np.ndarray:
    """Fresh memory for ``n`` robots: ``(n, MEMORY_SIZE)`` zeros."""
    return np.zeros((n, MEMORY_SIZE))


# ================================================================ plain Python reference


def front_wall(x: np.ndarray) -> float:
    """Nearest wall reading in the front sector (1.0: none)."""
    return min(float(x[WALL + g]) for g in range(FRONT_FIRST, FRONT_LAST + 1))


def deepest_opening(x: np.ndarray) -> float:
    """Bearing (radians, + = left) of the centre of the deepest opening: the first window
    of ``OPENING_GROUPS`` groups, from the left, whose nearest wall is farthest."""
    best, target = -1.0, 0.0
    for w in range(N_GROUPS - OPENING_GROUPS + 1):
        depth = min(float(x[WALL + g]) for g in range(w, w + OPENING_GROUPS))
        if depth > best:
            best = depth
            target = 0.5 * (float(_BEARING[w]) + float(_BEARING[w + OPENING_GROUPS - 1]))
    return target


def kb_table_behaviour_reference(
    x: np.ndarray, m: np.ndarray, uniform: float
) -> tuple[float, float, int]:
    """One step for one robot, plain Python: ``(left, right, behaviour)`` (module table).

    Args:
        x: the robot's 150 inputs; m: its ``(MEMORY_SIZE,)`` memory, updated in place;
        uniform: this step's pre-drawn uniform in [0, 1) (the angle of a rotation).
    """
    rotation = immobile_reference(x, m, uniform)
    if rotation is not None:
        m[M_SPIN_DIR] = 0.0
        return (*rotation, B_ROTATE)
    acted = objects_reference(x)
    if acted is not None:
        m[M_SPIN_DIR] = 0.0
        return acted
    n, _, _ = seen(x, WALL, _BEARING)
    ahead = front_wall(x)
    if n and ahead < WALL_CLOSE:  # 6: spin towards the more open half, and keep at it
        if m[M_SPIN_DIR] == 0.0:
            left_mean, right_mean = half_means(x)
            m[M_SPIN_DIR] = 1.0 if left_mean >= right_mean else -1.0
        c = SPIN_CMD * float(m[M_SPIN_DIR])
        return -c, c, B_EXTRACT
    m[M_SPIN_DIR] = 0.0
    if n:  # 7: along the deepest opening, slower as the wall ahead nears
        speed = min(1.0, ahead / CLEAR_SPEED_SCALE)
        return (*steer(deepest_opening(x), speed, TURN_GAIN, MAX_TURN_DIFF), B_FOLLOW)
    return 1.0, 1.0, B_FORWARD  # 8


def kb_table_act_reference(x: np.ndarray, m: np.ndarray, uniform: float) -> tuple[float, float]:
    """One step of ``kb-table`` for one robot (plain Python): ``(left, right)``."""
    left, right, _ = kb_table_behaviour_reference(x, m, uniform)
    return left, right


# ================================================================ compiled kernels


@kernel
def _k_front_wall(x: np.ndarray) -> float:
    ahead = SEEN
    for g in range(FRONT_FIRST, FRONT_LAST + 1):
        if x[WALL + g] < ahead:
            ahead = x[WALL + g]
    return ahead


@kernel
def _k_deepest_opening(x: np.ndarray, bearing: np.ndarray) -> float:
    best = -1.0
    target = 0.0
    for w in range(N_GROUPS - OPENING_GROUPS + 1):
        depth = x[WALL + w]
        for g in range(w + 1, w + OPENING_GROUPS):
            if x[WALL + g] < depth:
                depth = x[WALL + g]
        if depth > best:
            best = depth
            target = 0.5 * (bearing[w] + bearing[w + OPENING_GROUPS - 1])
    return target


@kernel
def _k_act(
    x: np.ndarray, m: np.ndarray, uniform: float, out: np.ndarray, bearing: np.ndarray
) -> int:
    if k_immobile(x, m, uniform, out):
        m[M_SPIN_DIR] = 0.0
        return B_ROTATE
    code = k_objects(x, out, bearing)
    if code > 0:
        m[M_SPIN_DIR] = 0.0
        return code
    n, theta, near = k_seen(x, WALL, bearing)
    ahead = _k_front_wall(x)
    if n > 0 and ahead < WALL_CLOSE:
        if m[M_SPIN_DIR] == 0.0:
            left_mean, right_mean = k_half_means(x)
            m[M_SPIN_DIR] = 1.0 if left_mean >= right_mean else -1.0
        c = SPIN_CMD * m[M_SPIN_DIR]
        out[0] = -c
        out[1] = c
        return B_EXTRACT
    m[M_SPIN_DIR] = 0.0
    if n > 0:
        speed = min(1.0, ahead / CLEAR_SPEED_SCALE)
        k_steer(_k_deepest_opening(x, bearing), speed, out, TURN_GAIN, MAX_TURN_DIFF)
        return B_FOLLOW
    out[0] = 1.0
    out[1] = 1.0
    return B_FORWARD


@kernel
def kb_table_act(
    inputs_row: np.ndarray, memory_row: np.ndarray, uniform: float, out_row: np.ndarray
) -> int:
    """One robot, compiled: the step of :func:`kb_table_act_reference`, written to
    ``out_row`` (``(2,)``); returns the behaviour code."""
    return _k_act(inputs_row, memory_row, uniform, out_row, _BEARING)


@parallel_kernel
def kb_table_act_batch(
    inputs: np.ndarray, memory: np.ndarray, uniforms: np.ndarray, mask: np.ndarray, out: np.ndarray
) -> None:
    """Many robots at once (parallel over robots): :func:`kb_table_act` on every row with
    ``mask``; ``inputs (N, 150)``, ``memory (N, MEMORY_SIZE)``, ``uniforms (N,)``,
    ``out (N, 2)`` (rows without ``mask`` untouched)."""
    for i in prange(inputs.shape[0]):
        if mask[i]:
            _k_act(inputs[i], memory[i], uniforms[i], out[i], _BEARING)
