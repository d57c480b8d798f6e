"""``kb-table-literal``: the first, most literal reading of Table 6.1 (dissertation 6.1).

Beside :mod:`~evbots.controllers.knowledge_based` (``kb``, which adds homing past corners,
a look-around, dead reckoning and other tactics beyond the table's words), this is the
closest literal reading of the dissertation's opponent, called ``kb-table`` until issue 23
and still the opponent of every ``kb-table`` result recorded before it (docs/controllers.md
says which). Its robots stand still on over half their steps (behaviour 6 spins at any
close wall, behaviour 7 crawls at the mean wall reading) and draw 70 % of their
self-play games in ``test3``, so ``kb-table`` is now the competent reading of the same
nine rules, :mod:`~evbots.controllers.knowledge_table_competent`, which reuses behaviours
1-5 and 9 of this module unchanged. This reading is: the nine behaviours of Table 6.1 in
their order of precedence, the first applicable one acting, **one plain threshold per
behaviour**, no look-around, no dead reckoning, and memory only for behaviour 9. It was
not tuned on any evaluation position: every constant below is a plain reading of a word
of the table, chosen before it was ever played.

It uses the same interface as an evolved network: the 150 inputs of one robot in (layout
in :mod:`~evbots.controllers.knowledge_based`: ``[wall, own robots, opponent robots, own
goal, opponent goal]`` x 30 groups, left to right, range / 60 in, 1.0 = nothing seen), two
wheel commands in [-1, 1] out, plus one pre-drawn uniform in [0, 1) per robot-step.

===  ==========================================  ==========================================
#    Table 6.1                                   applies when (threshold) / does
===  ==========================================  ==========================================
1    enemy goal detected: actively homes in      any opponent-goal reading < 1 (seen at
                                                 all): steer at its mean bearing, full
                                                 speed
2    turns away from own goal                    own goal nearer than ``OWN_GOAL_NEAR``
                                                 (24 in): steer ``AWAY_DEG`` past it, on
                                                 the side away from it
3    avoids teammates by passing on the right    teammate nearer than ``TEAMMATE_NEAR``
                                                 (24 in): steer ``PASS_DEG`` to the right
                                                 of it
4    blocks close enemy robots                   enemy nearer than ``ENEMY_CLOSE`` (15 in):
                                                 drive at it, full speed
5    avoids distant enemy robots                 enemy nearer than ``ENEMY_FAR`` (36 in):
                                                 steer ``AWAY_DEG`` past it, away from it
6    extracts from corners and close walls       a wall nearer than ``WALL_CLOSE`` (9 in
                                                 from the centre, 6 in from the body)
                                                 anywhere in view: spin in place towards
                                                 the more open half of the view
7    avoids walls and follows corridors          a wall seen (reading < 1): each wheel's
                                                 speed is the mean wall reading of the
                                                 opposite half of the view (the
                                                 knowledge-based rule 1 of 3.1.2: veer
                                                 away from near walls, keep to the middle
                                                 of corridors, slow down near walls)
8    moves forward in free space                 nothing of the above: full speed ahead
9    detects immobilisation on out-of-view       the static readings (walls and both
     objects, responds with rotations of         goals) are exactly unchanged, with
     random degree                               something static in view, for
                                                 ``IMMOBILE_STEPS`` steps in a row: rotate
                                                 in place by a random angle, uniform over
                                                 the circle (the step's uniform x 360 deg,
                                                 turned the short way, at most 90 deg per
                                                 step)
===  ==========================================  ==========================================

**Readings of the table's words (Decisions).**

* "If no other objects are detected" (7): an object that did not trigger its own
  behaviour (a teammate, enemy or own goal farther than its threshold) counts as not
  detected, so behaviour 7 still follows the walls; otherwise a far teammate would send
  the robot straight ahead into the next wall.
* Behaviour 9 comes last in the table, but a stuck robot's inputs never change, so
  whichever behaviour applied when it got stuck would apply for ever and 9 would never be
  reached. So its *detection* runs every step, and its rotation, once started, runs to
  completion (at most two steps) before the others are consulted again. Only walls and
  goals enter the test, because robots move on their own (a stuck robot watching a moving
  robot would never look stuck), and only when some wall or goal is in view: with nothing
  in view the readings stay 1.0 while the robot drives freely (behaviour 8).
* Behaviours 1-5 steer with the same rule: the wheel difference is ``TURN_GAIN`` times the
  bearing error (eq 4.2 turns a robot by about 1.6 x the wheel difference per step, so
  0.6 corrects a bearing in about one step), at most ``MAX_TURN_DIFF``, at the forward
  speed that keeps both wheels in [-1, 1].

Memory (``MEMORY_SIZE`` = 93 float64 per robot, zeros at game start), all of it for
behaviour 9: the last step's 90 static readings (walls, own goal, opponent goal), the
count of unchanged steps, the rotation steps still to do and the rotation's spin command.

Three implementations share this module and agree exactly (tests check it):
:func:`kb_table_act_reference` (plain Python), :func:`kb_table_act` (one robot, compiled)
and :func:`kb_table_act_batch` (many robots, compiled, parallel).
"""

from __future__ import annotations

import math

import numpy as np

from evbots._numba import kernel, parallel_kernel, prange
from evbots.controllers.knowledge_based import (
    GROUP_BEARING,
    N_GROUPS,
    OPP_GOAL,
    OPP_ROBOT,
    OWN_GOAL,
    OWN_ROBOT,
    WALL,
)
from evbots.controllers.steering import SEEN, away, k_away, k_seen, k_steer, seen, steer

__all__ = [
    "MEMORY_SIZE",
    "new_memory",
    "kb_table_behaviour_reference",
    "immobile_reference",
    "objects_reference",
    "half_means",
    "k_immobile",
    "k_objects",
    "k_half_means",
    "kb_table_act_reference",
    "kb_table_act",
    "kb_table_act_batch",
]

_BEARING = np.array(GROUP_BEARING)

# ---------------------------------------------------------------- thresholds (Table 6.1)
#: SEEN (a reading below it means the object type is seen) is the shared one of
#: :mod:`evbots.controllers.steering`.
#: Behaviour 2: own goal nearer than this (x 60 in = 24 in).
OWN_GOAL_NEAR = 0.4
#: Behaviour 3: teammate nearer than this (24 in).
TEAMMATE_NEAR = 0.4
#: Behaviour 4: enemy robot nearer than this (15 in) is blocked (driven at).
ENEMY_CLOSE = 0.25
#: Behaviour 5: enemy robot nearer than this (36 in) is avoided.
ENEMY_FAR = 0.6
#: Behaviour 6: a wall reading below this anywhere in view (9 in from the robot's centre).
WALL_CLOSE = 0.15
#: Behaviour 9: static readings unchanged for this many steps in a row means immobilised.
IMMOBILE_STEPS = 3

# ---------------------------------------------------------------- responses
#: Behaviours 1-5: wheel difference per radian of bearing error, and its largest value.
TURN_GAIN = 0.6
MAX_TURN_DIFF = 1.2
#: Behaviours 2 and 5: aim this far (degrees) past the object, on the side away from it.
AWAY_DEG = 90.0
#: Behaviour 3: aim this far (degrees) to the right of the teammate.
PASS_DEG = 30.0
#: Behaviour 6: spin command (turns asin(1.6 x 0.5) = 53 deg per step, eq 4.2).
SPIN_CMD = 0.5
#: Behaviour 9: largest rotation per step (a spin of command 0.625 turns 90 deg).
ROTATION_STEP_DEG = 90.0
#: Spin command turning ``phi`` in place: asin(8 c / 5) = phi (eq 4.2, wheel base 5 in).
SPIN_PER_SIN = 5.0 / 8.0
DEG = math.pi / 180.0

# ---------------------------------------------------------------- memory layout
#: Memory indices: the last 90 static readings, then the behaviour-9 counters.
N_STATIC = 3 * N_GROUPS
M_UNCHANGED, M_SPIN_LEFT, M_SPIN_CMD = N_STATIC, N_STATIC + 1, N_STATIC + 2
MEMORY_SIZE = N_STATIC + 3

#: Behaviour codes (Table 6.1's numbers) returned by :func:`kb_table_behaviour_reference`.
B_HOME, B_OWN_GOAL, B_TEAMMATE, B_BLOCK, B_AVOID_ENEMY = 1, 2, 3, 4, 5
B_EXTRACT, B_FOLLOW, B_FORWARD, B_ROTATE = 6, 7, 8, 9


def new_memory(n: int) -> np.ndarray:
    """Fresh memory for ``n`` robots: ``(n, MEMORY_SIZE)`` zeros."""
    return np.zeros((n, MEMORY_SIZE))


def _static_index(k: int) -> int:
    """Input index of static reading ``k`` (0-29 walls, 30-59 own goal, 60-89 opp goal)."""
    return WALL + k if k < N_GROUPS else OWN_GOAL + (k - N_GROUPS)


# ================================================================ plain Python reference


def _plan_rotation(m: np.ndarray, uniform: float) -> None:
    """Behaviour 9: a rotation of ``360 x uniform`` degrees, turned the short way."""
    angle = 360.0 * uniform
    turn = angle if angle <= 180.0 else angle - 360.0
    n = max(1, math.ceil(abs(turn) / ROTATION_STEP_DEG))
    sign = 1.0 if turn >= 0.0 else -1.0
    m[M_SPIN_LEFT] = float(n)
    m[M_SPIN_CMD] = sign * SPIN_PER_SIN * math.sin(abs(turn) / n * DEG)


def immobile_reference(x: np.ndarray, m: np.ndarray, uniform: float) -> tuple[float, float] | None:
    """Behaviour 9 (module table): detection every step, then the rotation's next step
    ``(left, right)`` while one runs, else ``None`` (``m`` updated in place)."""
    unchanged, static_seen = True, False
    for k in range(N_STATIC):  # exact comparison of the static readings with the last step's
        v = float(x[_static_index(k)])
        if v != m[k]:
            unchanged = False
        if v < SEEN:
            static_seen = True
        m[k] = v
    m[M_UNCHANGED] = m[M_UNCHANGED] + 1.0 if unchanged and static_seen else 0.0
    if m[M_SPIN_LEFT] <= 0.0 and m[M_UNCHANGED] >= IMMOBILE_STEPS:
        _plan_rotation(m, uniform)
        m[M_UNCHANGED] = 0.0
    if m[M_SPIN_LEFT] > 0.0:  # the rotation runs to completion
        m[M_SPIN_LEFT] -= 1.0
        c = float(m[M_SPIN_CMD])
        return -c, c
    return None


def objects_reference(x: np.ndarray) -> tuple[float, float, int] | None:
    """Behaviours 1-5 (module table): ``(left, right, behaviour)`` of the first that
    applies, ``None`` when none does."""
    n, theta, _ = seen(x, OPP_GOAL, _BEARING)
    if n:  # 1
        return (*steer(theta, 1.0, TURN_GAIN, MAX_TURN_DIFF), B_HOME)
    n, theta, near = seen(x, OWN_GOAL, _BEARING)
    if n and near < OWN_GOAL_NEAR:  # 2
        return (*steer(away(theta, AWAY_DEG * DEG), 1.0, TURN_GAIN, MAX_TURN_DIFF), B_OWN_GOAL)
    n, theta, near = seen(x, OWN_ROBOT, _BEARING)
    if n and near < TEAMMATE_NEAR:  # 3
        return (*steer(theta - PASS_DEG * DEG, 1.0, TURN_GAIN, MAX_TURN_DIFF), B_TEAMMATE)
    n, theta, near = seen(x, OPP_ROBOT, _BEARING)
    if n and near < ENEMY_CLOSE:  # 4
        return (*steer(theta, 1.0, TURN_GAIN, MAX_TURN_DIFF), B_BLOCK)
    if n and near < ENEMY_FAR:  # 5
        return (*steer(away(theta, AWAY_DEG * DEG), 1.0, TURN_GAIN, MAX_TURN_DIFF), B_AVOID_ENEMY)
    return None


def half_means(x: np.ndarray) -> tuple[float, float]:
    """Mean wall reading of the left half (groups 0-14) and of the right half (15-29)."""
    half = N_GROUPS // 2
    left_mean = sum(float(x[WALL + g]) for g in range(half)) / half
    right_mean = sum(float(x[WALL + g]) for g in range(half, N_GROUPS)) / half
    return left_mean, right_mean


def kb_table_behaviour_reference(x: np.ndarray, m: np.ndarray,
                                 uniform: float) -> tuple[float, float, int]:
    """One step for one robot, plain Python: ``(left, right, behaviour)`` (module table).

    Args:
        x: the robot's 150 inputs; m: its ``(MEMORY_SIZE,)`` memory, updated in place;
        uniform: this step's pre-drawn uniform in [0, 1) (the angle of a rotation).
    """
    rotation = immobile_reference(x, m, uniform)
    if rotation is not None:
        return (*rotation, B_ROTATE)
    acted = objects_reference(x)
    if acted is not None:
        return acted
    n, _, near = seen(x, WALL, _BEARING)
    left_mean, right_mean = half_means(x)
    if n and near < WALL_CLOSE:  # 6: spin towards the more open half
        c = SPIN_CMD if left_mean >= right_mean else -SPIN_CMD
        return -c, c, B_EXTRACT
    if n:  # 7: each wheel from the opposite half (3.1.2, rule 1)
        return right_mean, left_mean, B_FOLLOW
    return 1.0, 1.0, B_FORWARD  # 8


def kb_table_act_reference(x: np.ndarray, m: np.ndarray, uniform: float) -> tuple[float, float]:
    """One step of ``kb-table-literal`` for one robot (plain Python): ``(left, right)``."""
    left, right, _ = kb_table_behaviour_reference(x, m, uniform)
    return left, right


# ================================================================ compiled kernels


@kernel
def k_immobile(x: np.ndarray, m: np.ndarray, uniform: float, out: np.ndarray) -> bool:
    """Compiled :func:`immobile_reference`: True (and ``out`` written) while rotating."""
    unchanged = True
    static_seen = False
    for k in range(N_STATIC):
        i = WALL + k if k < N_GROUPS else OWN_GOAL + (k - N_GROUPS)
        v = x[i]
        if v != m[k]:
            unchanged = False
        if v < SEEN:
            static_seen = True
        m[k] = v
    if unchanged and static_seen:
        m[M_UNCHANGED] = m[M_UNCHANGED] + 1.0
    else:
        m[M_UNCHANGED] = 0.0
    if m[M_SPIN_LEFT] <= 0.0 and m[M_UNCHANGED] >= IMMOBILE_STEPS:
        angle = 360.0 * uniform
        turn = angle if angle <= 180.0 else angle - 360.0
        n = max(1, math.ceil(abs(turn) / ROTATION_STEP_DEG))
        sign = 1.0 if turn >= 0.0 else -1.0
        m[M_SPIN_LEFT] = float(n)
        m[M_SPIN_CMD] = sign * SPIN_PER_SIN * math.sin(abs(turn) / n * DEG)
        m[M_UNCHANGED] = 0.0
    if m[M_SPIN_LEFT] > 0.0:
        m[M_SPIN_LEFT] -= 1.0
        c = m[M_SPIN_CMD]
        out[0] = -c
        out[1] = c
        return True
    return False


@kernel
def k_objects(x: np.ndarray, out: np.ndarray, bearing: np.ndarray) -> int:
    """Compiled :func:`objects_reference`: the behaviour (1-5) written to ``out``, or 0."""
    n, theta, near = k_seen(x, OPP_GOAL, bearing)
    if n > 0:
        k_steer(theta, 1.0, out, TURN_GAIN, MAX_TURN_DIFF)
        return B_HOME
    n, theta, near = k_seen(x, OWN_GOAL, bearing)
    if n > 0 and near < OWN_GOAL_NEAR:
        k_steer(k_away(theta, AWAY_DEG * DEG), 1.0, out, TURN_GAIN, MAX_TURN_DIFF)
        return B_OWN_GOAL
    n, theta, near = k_seen(x, OWN_ROBOT, bearing)
    if n > 0 and near < TEAMMATE_NEAR:
        k_steer(theta - PASS_DEG * DEG, 1.0, out, TURN_GAIN, MAX_TURN_DIFF)
        return B_TEAMMATE
    n, theta, near = k_seen(x, OPP_ROBOT, bearing)
    if n > 0 and near < ENEMY_CLOSE:
        k_steer(theta, 1.0, out, TURN_GAIN, MAX_TURN_DIFF)
        return B_BLOCK
    if n > 0 and near < ENEMY_FAR:
        k_steer(k_away(theta, AWAY_DEG * DEG), 1.0, out, TURN_GAIN, MAX_TURN_DIFF)
        return B_AVOID_ENEMY
    return 0


@kernel
def k_half_means(x: np.ndarray) -> tuple[float, float]:
    """Compiled :func:`half_means`."""
    half = N_GROUPS // 2
    left_sum = 0.0
    for g in range(half):
        left_sum += x[WALL + g]
    right_sum = 0.0
    for g in range(half, N_GROUPS):
        right_sum += x[WALL + g]
    return left_sum / half, right_sum / half


@kernel
def _k_act(x: np.ndarray, m: np.ndarray, uniform: float, out: np.ndarray,
           bearing: np.ndarray) -> int:
    if k_immobile(x, m, uniform, out):
        return B_ROTATE
    code = k_objects(x, out, bearing)
    if code > 0:
        return code
    n, theta, near = k_seen(x, WALL, bearing)
    left_mean, right_mean = k_half_means(x)
    if n > 0 and near < WALL_CLOSE:
        c = SPIN_CMD if left_mean >= right_mean else -SPIN_CMD
        out[0] = -c
        out[1] = c
        return B_EXTRACT
    if n > 0:
        out[0] = right_mean
        out[1] = left_mean
        return B_FOLLOW
    out[0] = 1.0
    out[1] = 1.0
    return B_FORWARD


@kernel
def kb_table_act(inputs_row: np.ndarray, memory_row: np.ndarray, uniform: float,
                 out_row: np.ndarray) -> int:
    """One robot, compiled: the step of :func:`kb_table_act_reference`, written to
    ``out_row`` (``(2,)``); returns the behaviour code."""
    return _k_act(inputs_row, memory_row, uniform, out_row, _BEARING)


@parallel_kernel
def kb_table_act_batch(inputs: np.ndarray, memory: np.ndarray, uniforms: np.ndarray,
                       mask: np.ndarray, out: np.ndarray) -> None:
    """Many robots at once (parallel over robots): :func:`kb_table_act` on every row with
    ``mask``; ``inputs (N, 150)``, ``memory (N, MEMORY_SIZE)``, ``uniforms (N,)``,
    ``out (N, 2)`` (rows without ``mask`` untouched)."""
    for i in prange(inputs.shape[0]):
        if mask[i]:
            _k_act(inputs[i], memory[i], uniforms[i], out[i], _BEARING)
