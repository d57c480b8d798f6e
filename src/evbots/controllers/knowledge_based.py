"""The hand-coded knowledge-based controller (dissertation 6.1, Table 6.1; docs/controllers.md).

It plays Capture the Flag through exactly the same interface as an evolved network: the
150 video range-finder inputs of one robot in, two wheel commands out (plus a few numbers
of its own memory). It never reads the world state. It is the fixed, known opponent of
the chapter-6 evaluation tournaments.

=======================  =================================================================
Interface                Value
=======================  =================================================================
inputs                   ``(150,)`` float64 in (0, 1]: ``[wall(30), own robots(30),
                         opponent robots(30), own goal(30), opponent goal(30)]``, each
                         left to right (group 0 at +24 deg, group 29 at -24 deg), range
                         divided by 60 in; 1.0 = nothing of that type in that direction
outputs                  ``(left, right)`` wheel commands in [-1, 1] (x 4 in/s)
memory                   ``(MEMORY_SIZE,)`` float64 per robot, all zeros at game start
                         (layout below); updated in place every step
randomness               one uniform in [0, 1) per robot per step, pre-drawn by the game
                         engine from the game's seed (the kernels never draw): the
                         angle and direction of an escape, the preferred exploration
                         direction, the noise that breaks ties between openings
=======================  =================================================================

Behaviours, in Table 6.1's order of precedence (the first applicable one acts):

===  ======================================  ============================================
#    Table 6.1                               applies when / does
===  ======================================  ============================================
1    enemy goal detected: home in on it      any opponent-goal group < 1: steer at the
                                             goal's mean bearing, shifted so that every
                                             nearer wall or robot point is passed by
                                             ``PASS_MARGIN_IN`` (the body clears corners
                                             that the rays to the goal slip past); full
                                             speed unless the path itself is blocked
2    turn away from own goal                 own goal nearer than ``OWN_GOAL_RANGE``:
                                             steer ``AWAY_ANGLE`` past it, away from it
3    avoid teammates, passing on the right   teammate nearer than ``TEAMMATE_RANGE``:
                                             steer ``PASS_ANGLE`` to the right of it
4    block close enemy robots                enemy nearer than ``ENEMY_CLOSE``: drive at
                                             it, at most ``BLOCK_STEPS`` steps, then
                                             ``BLOCK_COOLDOWN`` steps of treating it as 5
5    avoid distant enemy robots              enemy nearer than ``ENEMY_AVOID_RANGE``:
                                             steer ``AWAY_ANGLE`` past it, away from it
6    extract from corners and close walls    wall in the front sector nearer than
                                             ``WALL_CLOSE`` or anywhere nearer than
                                             ``WALL_VERY_CLOSE``: spin in place towards
                                             the more open side, keeping that direction
                                             until clear (no dithering in corners)
7    avoid walls, follow corridors           some wall seen: steer to the openness-
                                             weighted mean bearing (weights: the square
                                             of reading - nearest wall), speed by the
                                             front clearance; every ``RUN_STEPS`` steps
                                             a look-around (below)
8    move forward in free space              nothing seen: full speed ahead
9    immobilised on out-of-view objects:     static readings (walls and goals) unchanged
     rotations of random degree              for ``UNCHANGED_STEPS`` steps: back up
                                             ``ESCAPE_BACKUP_STEPS`` step(s), then spin a
                                             random angle in [``ESCAPE_MIN_DEG``,
                                             ``ESCAPE_MAX_DEG``], random direction
===  ======================================  ============================================

Every moving behaviour caps its forward speed so that a step ends ``CONTACT_IN`` from the
nearest wall, robot or own goal ahead; behaviours 2, 3 and 5 apply only when no wall is
close ahead (a close wall then falls through to behaviour 6).

**Exploration (part of behaviours 7 and 8; Decision).** Table 6.1 says only "follows
corridors" and "moves forward"; a purely reactive corridor follower with a 48-degree view
falls into closed loops inside one room of ``test3`` and misses the gaps that lead out
(measured: it found the goal in under half of the ``test3`` games against idle robots).
So every ``RUN_STEPS`` steps the robot looks around: five views 72 degrees apart (240 of
360 degrees with the 48-degree view, in five steps; spinning in place never collides).
In each view it finds the best *opening* (a window of ``OPENING_GROUPS`` groups, scored by
its depth, times a bonus for the robot's preferred direction, plus a little noise from
the step's uniform); then it turns to the best opening of all and holds that course while
it stays in view and clear (``HOLD_MAX``, ``HOLD_CLEAR_IN``), following the open space
otherwise. The preferred direction is drawn at random every ``PREF_STEPS`` steps, and the
robot keeps its heading by dead reckoning of its own commands (eq 4.2), so the two
teammates push out in different directions. Seeing the opponent goal ends a look-around
at once (behaviour 1 pre-empts it). All of this uses only the robot's own inputs, its own
past commands and the pre-drawn uniforms.

**Decision (behaviour 9).** Table 6.1 lists immobilisation last, but a blocked robot's
inputs never change, so whichever behaviour applied when it got stuck would apply for
ever (a robot homing on a goal past an out-of-view wall corner would press against the
corner until the time limit). So the *detection* of behaviour 9 runs every step and an
escape, once started, runs to completion before the others are consulted again. It is
"out-of-view" detection by construction: only the robot's own static readings are used.
Only walls and goals enter the test (robots move, so a stuck robot watching a moving one
would never look stuck), and only when some static object is in view (in open space the
readings stay at 1.0 while the robot moves freely).

Motion (docs/motion.md, eq 4.2): with commands ``l``, ``r`` the robot turns by roughly
``1.6 (r - l)`` radians per step at speed, so a heading error ``theta`` is corrected by the
wheel difference ``TURN_GAIN * theta`` (``TURN_GAIN`` = 0.6, slightly under 1 / 1.6 for a
stable approach). A pure spin ``(-c, c)`` turns ``asin(1.6 c)`` per step and never
collides, since the robot's disc does not move.

Memory layout (``MEMORY_SIZE`` = 19 float64 per robot, zeros at the start of a game):

=====  ====================  ==================================================
index  name                  meaning
=====  ====================  ==================================================
0      ``M_PREV_SUM``        sum of last step's static readings (walls, goals)
1      ``M_PREV_MOMENT``     sum of last step's wall readings times group index
2      ``M_UNCHANGED``       consecutive steps with unchanged static readings
3      ``M_BACKUP_LEFT``     back-up steps of the planned rotation still to do
4      ``M_SPIN_LEFT``       spin steps of the planned rotation still to do
5      ``M_ESCAPE_SPIN``     signed spin command of the rotation (+ = left)
6      ``M_SOFT``            1 if the rotation is exploration (pre-emptable)
7      ``M_SPIN_DIR``        behaviour 6's committed spin direction (+1, -1, 0)
8      ``M_BLOCK``           consecutive steps spent blocking (behaviour 4)
9      ``M_COOLDOWN``        steps left before blocking is allowed again
10     ``M_RUN_LEFT``        steps of moving left before the next look-around
11     ``M_SCAN_STEP``       index of the next look-around view (0 = none)
12     ``M_SCAN_BEST``       score of the best opening seen in this look-around
13     ``M_SCAN_TARGET``     its heading (dead-reckoned, radians)
14     ``M_HEADING``         dead-reckoned heading since the game start
15     ``M_PREF``            preferred exploration direction (radians)
16     ``M_PREF_LEFT``       steps until it is drawn again
17     ``M_LAST_LEFT``       last step's left command (for the dead reckoning)
18     ``M_LAST_RIGHT``      last step's right command
=====  ====================  ==================================================

Three implementations share this module and must agree exactly (tests check it):
:func:`kb_act_reference` (plain Python, readable), :func:`kb_act` (one robot, compiled)
and :func:`kb_act_batch` (many robots, compiled, parallel).
"""

from __future__ import annotations

import math

import numpy as np

from evbots._numba import kernel, parallel_kernel, prange
from evbots.controllers.steering import SEEN, away, k_away, k_seen, k_steer, seen, steer

__all__ = [
    "MEMORY_SIZE",
    "N_INPUTS",
    "GROUP_BEARING",
    "new_memory",
    "kb_act_reference",
    "kb_act",
    "kb_act_batch",
]

# ---------------------------------------------------------------- input layout (docs/sensors.md)
#: Groups per object type and number of inputs.
N_GROUPS = 30
N_INPUTS = 5 * N_GROUPS
#: First input index of each object type, in the controller's (team) view.
WALL, OWN_ROBOT, OPP_ROBOT, OWN_GOAL, OPP_GOAL = 0, 30, 60, 90, 120


def _group_bearings() -> np.ndarray:
    """Bearing (radians, + = left) of the centre of each of the 30 groups (docs/sensors.md)."""
    out = np.empty(N_GROUPS)
    for g in range(N_GROUPS):
        first, last = (160 * g) // 30, (160 * (g + 1)) // 30 - 1
        a_first, a_last = 24.0 - (first + 0.5) * 0.3, 24.0 - (last + 0.5) * 0.3
        out[g] = math.radians(0.5 * (a_first + a_last))
    return out


#: Bearing of each group's centre, radians, + = left (group 0 about +23.2 deg).
GROUP_BEARING = _group_bearings()
GROUP_BEARING.flags.writeable = False
#: Writable copy that the compiled kernels freeze as a constant.
_BEARING = np.array(GROUP_BEARING)

# ---------------------------------------------------------------- thresholds (Table 6.1)
#: SEEN (a reading below it means the object type is seen) is the shared one of
#: :mod:`evbots.controllers.steering`.
#: Behaviour 1: wheel-difference gain on the heading error (see the module docstring).
TURN_GAIN = 0.6
#: Largest wheel-command difference used when steering while moving.
MAX_TURN_DIFF = 1.2
#: Behaviour 1: forward speed (command) when homing on the opponent goal.
HOME_SPEED = 1.0
#: Behaviour 1: obstacle points nearer than the goal are passed at least this far (in)
#: from the robot's centre line (robot radius 3 in + 1.5 in).
PASS_MARGIN_IN = 4.5
#: Behaviour 2: own goal nearer than this (x 60 in = 24 in) makes the robot turn away.
OWN_GOAL_RANGE = 0.4
#: Behaviours 2 and 5: aim this far (radians, 35 deg) past the object, on its far side.
AWAY_ANGLE = math.radians(35.0)
#: Behaviours 2, 3 and 5: forward speed while steering around an object.
AVOID_SPEED = 0.8
#: Behaviour 3: teammate nearer than this (24 in) is avoided.
TEAMMATE_RANGE = 0.4
#: Behaviour 3: aim this far (radians, 30 deg) to the right of the teammate.
PASS_ANGLE = math.radians(30.0)
#: Behaviour 4: enemy robot nearer than this (15 in) is blocked (driven at).
ENEMY_CLOSE = 0.25
#: Behaviour 4: at most this many consecutive blocking steps...
BLOCK_STEPS = 6
#: ...then this many steps during which close enemies are avoided instead (behaviour 5).
BLOCK_COOLDOWN = 25
#: Behaviour 5: enemy robot nearer than this (36 in) is avoided.
ENEMY_AVOID_RANGE = 0.6
#: Behaviour 6: groups ``FRONT_FIRST..FRONT_LAST`` (about +-11 deg) form the front sector.
FRONT_FIRST, FRONT_LAST = 8, 21
#: Behaviour 6: a wall in the front sector nearer than this (7.2 in from the centre,
#: 4.2 in from the body) triggers extraction...
WALL_CLOSE = 0.12
#: ...as does a wall anywhere in view nearer than this (4.8 in from the centre).
WALL_VERY_CLOSE = 0.08
#: Behaviour 6: spin command (turns asin(1.6 x 0.5) = 53 deg per step).
SPIN_CMD = 0.5
#: Behaviour 7: forward speed is the front clearance divided by this, capped at 1.
CLEAR_SPEED_SCALE = 0.4
#: Behaviour 7: slowest forward speed while following walls.
MIN_SPEED = 0.3
#: Every moving behaviour: the forward speed is capped so that one step ends at least
#: ``CONTACT_IN`` inches (robot radius 3 in plus a margin) from the nearest wall, robot or
#: own goal in the front sector: ``cap = (clearance x 60 in - CONTACT_IN) / 4 in``.
CONTACT_IN = 3.5
RANGE_IN = 60.0
STEP_IN = 4.0
#: Behaviour 9: static readings unchanged for this many steps means immobilised...
UNCHANGED_STEPS = 3
#: ...where "unchanged" means a change of the sums of at most this much.
UNCHANGED_TOL = 1e-6
#: Behaviour 9: steps backing up (command -1, -1) before the random rotation.
ESCAPE_BACKUP_STEPS = 1
#: Behaviour 9: the random rotation's angle range, degrees.
ESCAPE_MIN_DEG = 60.0
ESCAPE_MAX_DEG = 270.0
#: Behaviour 9: largest rotation per step (a spin of command 0.625 turns 90 deg).
ESCAPE_STEP_DEG = 90.0
#: Behaviours 7 and 8 (exploration): every ``RUN_STEPS`` steps of moving, the robot looks
#: around: ``SCAN_VIEWS`` views ``SCAN_STEP_DEG`` apart, spinning in place between them. A
#: quick look beats a complete one: against the 40 unevolved networks in ``test3`` (seed-2
#: positions, used for tuning only) 8 x 45 deg won 76.8 % of the games, 6 x 60 deg 75.9 %,
#: 5 x 72 deg 80.5 %. In each view every window of
#: ``OPENING_GROUPS`` neighbouring groups (8 deg) is an opening as deep as its nearest
#: wall, robot or own goal; the robot then turns to the best opening seen (score below)
#: and drives on through it.
RUN_STEPS = 15
SCAN_VIEWS = 5
SCAN_STEP_DEG = 72.0
OPENING_GROUPS = 5
#: Every opening scores up to ``SCAN_NOISE`` (x 60 in) more at random (the step's
#: uniform), so that equal openings are chosen at random.
SCAN_NOISE = 0.05
#: Between look-arounds the robot holds the course of the chosen opening (behaviours 7
#: and 8) while it is within ``HOLD_MAX`` (radians, 20 deg) of straight ahead and clear for
#: ``HOLD_CLEAR_IN`` inches; otherwise it follows the open space.
HOLD_MAX = 20.0 * math.pi / 180.0
HOLD_CLEAR_IN = 12.0
#: Turns to the chosen opening smaller than this (radians, 2 deg) are skipped.
MIN_TURN = 2.0 * math.pi / 180.0
#: Exploration heading: the robot keeps its own heading by dead reckoning (eq 4.2 on its
#: own last commands, skipped when its readings show it did not move), and a preferred
#: direction, drawn at random every ``PREF_STEPS`` steps. A view scores its depth plus
#: ``PREF_WEIGHT`` x cos(view heading - preferred direction), so each robot pushes on
#: through the maze in its own direction instead of bouncing inside one room.
PREF_STEPS = 80
PREF_WEIGHT = 0.5
#: Wheel base and wheel speed of eq 4.2 (docs/motion.md), for the dead reckoning.
WHEEL_BASE_IN = 5.0
#: Spin command turning ``phi`` radians in place: asin(8 c / 5) = phi (eq 4.2).
SPIN_PER_RADIAN_SIN = 5.0 / 8.0
#: Radians per degree (one multiplication, the same in Python and in the kernels).
DEG = math.pi / 180.0

# ---------------------------------------------------------------- memory layout
M_PREV_SUM, M_PREV_MOMENT, M_UNCHANGED = 0, 1, 2
M_BACKUP_LEFT, M_SPIN_LEFT, M_ESCAPE_SPIN, M_SOFT = 3, 4, 5, 6
M_SPIN_DIR, M_BLOCK, M_COOLDOWN = 7, 8, 9
M_RUN_LEFT, M_SCAN_STEP, M_SCAN_BEST, M_SCAN_TARGET = 10, 11, 12, 13
M_HEADING, M_PREF, M_PREF_LEFT, M_LAST_LEFT, M_LAST_RIGHT = 14, 15, 16, 17, 18
#: Numbers of memory per robot.
MEMORY_SIZE = 19

#: Behaviour codes (returned by :func:`kb_behaviour_reference` for tests and replays).
B_HOME, B_OWN_GOAL, B_TEAMMATE, B_BLOCK, B_AVOID_ENEMY = 1, 2, 3, 4, 5
B_EXTRACT, B_FOLLOW, B_FORWARD, B_ESCAPE = 6, 7, 8, 9
#: Sub-codes of behaviour 7 (exploration): a look-around view, a turn to the chosen view.
B_SCAN, B_TURN = 71, 72


def new_memory(n: int) -> np.ndarray:
    """Fresh memory for ``n`` robots: ``(n, MEMORY_SIZE)`` zeros."""
    return np.zeros((n, MEMORY_SIZE))


# ================================================================ plain Python reference


def _plan_rotation(memory: np.ndarray, angle: float, direction: float, backup_steps: int,
                   soft: bool) -> None:
    """Plan an in-place rotation of ``angle`` degrees (``direction`` +1 left, -1 right) in
    steps of at most ``ESCAPE_STEP_DEG``, after ``backup_steps`` steps backing up. A soft
    rotation (exploration) gives way to behaviour 1; an escape (behaviour 9) does not."""
    n_spin = math.ceil(angle / ESCAPE_STEP_DEG)
    memory[M_BACKUP_LEFT] = float(backup_steps)
    memory[M_SPIN_LEFT] = float(n_spin)
    memory[M_ESCAPE_SPIN] = direction * SPIN_PER_RADIAN_SIN * math.sin(angle / n_spin * DEG)
    memory[M_SOFT] = 1.0 if soft else 0.0


def _random_rotation(memory: np.ndarray, v: float) -> None:
    """Behaviour 9's rotation of random degree from ``v`` in [0, 1): its half picks the
    direction (left below 0.5), its place inside that half the angle."""
    direction = 1.0 if v < 0.5 else -1.0
    frac = 2.0 * v if v < 0.5 else 2.0 * v - 1.0
    angle = ESCAPE_MIN_DEG + (ESCAPE_MAX_DEG - ESCAPE_MIN_DEG) * frac
    _plan_rotation(memory, angle, direction, ESCAPE_BACKUP_STEPS, False)


def _rotation_step(memory: np.ndarray) -> tuple[float, float]:
    """One step of the planned rotation (backing up first)."""
    if memory[M_BACKUP_LEFT] > 0.0:
        memory[M_BACKUP_LEFT] -= 1.0
        return -1.0, -1.0
    memory[M_SPIN_LEFT] -= 1.0
    c = memory[M_ESCAPE_SPIN]
    return -c, c


def _nearest(x: np.ndarray, g: int) -> float:
    """Nearest wall, robot or own goal in group ``g`` (what the robot could collide with)."""
    return min(float(x[WALL + g]), float(x[OWN_ROBOT + g]), float(x[OPP_ROBOT + g]),
               float(x[OWN_GOAL + g]))


def _wrap(a: float) -> float:
    """Angle ``a`` (radians) wrapped into (-pi, pi]."""
    while a > math.pi:
        a -= 2.0 * math.pi
    while a <= -math.pi:
        a += 2.0 * math.pi
    return a


def _best_opening(x: np.ndarray, heading: float, pref: float,
                  uniform: float) -> tuple[float, float]:
    """The best opening of this view: (score, heading of its centre), see the constants."""
    best, target = -1.0e9, heading
    for w in range(N_GROUPS - OPENING_GROUPS + 1):
        depth = SEEN
        for g in range(w, w + OPENING_GROUPS):
            depth = min(depth, _nearest(x, g))
        centre = heading + 0.5 * (float(GROUP_BEARING[w])
                                  + float(GROUP_BEARING[w + OPENING_GROUPS - 1]))
        score = depth * (1.0 + PREF_WEIGHT * math.cos(centre - pref)) + SCAN_NOISE * uniform
        if score > best:
            best, target = score, centre
    return best, target


def _home_path(x: np.ndarray, theta: float, goal: float) -> tuple[float, float]:
    """Behaviour 1's bearing and clearance: aim at the goal (bearing ``theta``, reading
    ``goal``) but pass every nearer obstacle point (wall corner, robot) by
    ``PASS_MARGIN_IN`` on its side away from the goal line, so that the robot's body clears
    corners the rays to the goal slip past. Returns (bearing, reading of the nearest
    obstacle left on the chosen path)."""
    lo, hi = -math.pi, math.pi
    for g in range(N_GROUPS):
        v = _nearest(x, g)
        if v >= goal:
            continue
        b = float(GROUP_BEARING[g])
        r = v * RANGE_IN
        if r * abs(math.sin(b - theta)) >= PASS_MARGIN_IN:
            continue
        half = math.asin(min(1.0, PASS_MARGIN_IN / r))
        if b <= theta:
            lo = max(lo, b + half)
        else:
            hi = min(hi, b - half)
    target = theta if lo <= hi else 0.5 * (lo + hi)
    target = max(lo, min(hi, target)) if lo <= hi else target
    clear = SEEN
    for g in range(N_GROUPS):
        v = _nearest(x, g)
        if v * RANGE_IN * abs(math.sin(float(GROUP_BEARING[g]) - target)) < PASS_MARGIN_IN:
            clear = min(clear, v)
    return target, clear


def _course(x: np.ndarray, memory: np.ndarray) -> tuple[bool, float]:
    """The bearing of the opening chosen by the last look-around, if it is in view and
    clear for ``HOLD_CLEAR_IN``: (held, bearing)."""
    rel = _wrap(memory[M_SCAN_TARGET] - memory[M_HEADING])
    if abs(rel) > HOLD_MAX:
        return False, 0.0
    nearest_g, nearest_d = 0, 1.0e9
    for g in range(N_GROUPS):
        d = abs(float(GROUP_BEARING[g]) - rel)
        if d < nearest_d:
            nearest_g, nearest_d = g, d
    depth = SEEN
    for g in range(max(0, nearest_g - 2), min(N_GROUPS, nearest_g + 3)):
        depth = min(depth, _nearest(x, g))
    return (True, rel) if depth * RANGE_IN > HOLD_CLEAR_IN else (False, 0.0)


def _turn_of(left: float, right: float) -> float:
    """Heading change of commands ``(left, right)`` in one unblocked step (eq 4.2)."""
    big_l, big_r = left * STEP_IN, right * STEP_IN
    alpha = math.asin(max(-1.0, min(1.0, (big_r - big_l) / WHEEL_BASE_IN)))
    big_m = big_r if abs(big_r) >= abs(big_l) else big_l
    beta = 0.0 if big_m == 0.0 else (0.5 * (big_r + big_l) / big_m) * alpha
    return alpha + beta


def kb_behaviour_reference(inputs: np.ndarray, memory: np.ndarray,
                           uniform: float) -> tuple[float, float, int]:
    """:func:`kb_act_reference` that also returns the code of the behaviour that acted
    (1-9 of Table 6.1; 71 = a look-around view, 72 = the turn after it, both part of 7)."""
    left, right, code = _decide(inputs, memory, uniform)
    memory[M_LAST_LEFT] = left
    memory[M_LAST_RIGHT] = right
    return left, right, code


def _decide(inputs: np.ndarray, memory: np.ndarray, uniform: float) -> tuple[float, float, int]:
    x = inputs
    walls = [float(v) for v in x[WALL:WALL + N_GROUPS]]

    # --- behaviour 9, detection: are the static readings (walls, goals) unchanged?
    static_sum = 0.0
    for i in range(WALL, WALL + N_GROUPS):
        static_sum += float(x[i])
    for i in range(OWN_GOAL, OPP_GOAL + N_GROUPS):
        static_sum += float(x[i])
    moment = 0.0
    for g in range(N_GROUPS):
        moment += g * walls[g]
    static_seen = static_sum < 3.0 * N_GROUPS
    unchanged = (abs(static_sum - memory[M_PREV_SUM]) <= UNCHANGED_TOL
                 and abs(moment - memory[M_PREV_MOMENT]) <= UNCHANGED_TOL)
    memory[M_UNCHANGED] = memory[M_UNCHANGED] + 1.0 if (unchanged and static_seen) else 0.0
    memory[M_PREV_SUM] = static_sum
    memory[M_PREV_MOMENT] = moment
    memory[M_COOLDOWN] = max(0.0, memory[M_COOLDOWN] - 1.0)
    # dead reckoning of the heading, and the preferred exploration direction
    if memory[M_UNCHANGED] == 0.0:
        memory[M_HEADING] += _turn_of(memory[M_LAST_LEFT], memory[M_LAST_RIGHT])
    memory[M_PREF_LEFT] -= 1.0
    if memory[M_PREF_LEFT] < 0.0:
        memory[M_PREF] = 2.0 * math.pi * uniform
        memory[M_PREF_LEFT] = float(PREF_STEPS)

    # --- behaviour 9, response: start an escape, or continue one (not pre-empted).
    rotating = memory[M_BACKUP_LEFT] > 0.0 or memory[M_SPIN_LEFT] > 0.0
    if memory[M_UNCHANGED] >= UNCHANGED_STEPS and not (rotating and memory[M_SOFT] == 0.0):
        _random_rotation(memory, uniform)
        memory[M_UNCHANGED] = 0.0
        memory[M_SCAN_STEP] = 0.0
        rotating = True
    if rotating and memory[M_SOFT] == 0.0:
        memory[M_SPIN_DIR] = 0.0
        memory[M_BLOCK] = 0.0
        left, right = _rotation_step(memory)
        return left, right, B_ESCAPE

    front_min = min(walls[FRONT_FIRST:FRONT_LAST + 1])
    wall_min = min(walls)
    clear = SEEN
    for g in range(FRONT_FIRST, FRONT_LAST + 1):
        clear = min(clear, _nearest(x, g))
    cap = max(0.0, (clear * RANGE_IN - CONTACT_IN) / STEP_IN)
    wall_close = front_min < WALL_CLOSE or wall_min < WALL_VERY_CLOSE

    # --- 1: the opponent goal is seen: home in on it (ends any look-around).
    n, theta, near = seen(x, OPP_GOAL, GROUP_BEARING)
    if n:
        memory[M_SPIN_DIR] = 0.0
        memory[M_BLOCK] = 0.0
        memory[M_SCAN_STEP] = 0.0
        memory[M_SPIN_LEFT] = 0.0
        target, path_clear = _home_path(x, theta, near)
        path_cap = max(0.0, (path_clear * RANGE_IN - CONTACT_IN) / STEP_IN)
        left, right = steer(target, min(HOME_SPEED, path_cap), TURN_GAIN, MAX_TURN_DIFF)
        return left, right, B_HOME

    # --- 7 (exploration, continued): a turn to the chosen view, or the look-around itself.
    if rotating:
        left, right = _rotation_step(memory)
        return left, right, B_TURN
    if memory[M_SCAN_STEP] > 0.0 or memory[M_RUN_LEFT] <= 0.0:
        memory[M_SPIN_DIR] = 0.0
        memory[M_BLOCK] = 0.0
        k = memory[M_SCAN_STEP]  # the view index 0..SCAN_VIEWS-1
        best, target = _best_opening(x, memory[M_HEADING], memory[M_PREF], uniform)
        if k == 0.0 or best > memory[M_SCAN_BEST]:
            memory[M_SCAN_BEST] = best
            memory[M_SCAN_TARGET] = target
        if k < SCAN_VIEWS - 1:
            memory[M_SCAN_STEP] = k + 1.0
            c = SPIN_PER_RADIAN_SIN * math.sin(SCAN_STEP_DEG * DEG)
            return -c, c, B_SCAN
        memory[M_SCAN_STEP] = 0.0
        memory[M_RUN_LEFT] = float(RUN_STEPS)
        delta = _wrap(memory[M_SCAN_TARGET] - memory[M_HEADING])
        if abs(delta) > MIN_TURN:
            _plan_rotation(memory, abs(delta) / DEG, 1.0 if delta > 0.0 else -1.0, 0, True)
            left, right = _rotation_step(memory)
            return left, right, B_TURN
    memory[M_RUN_LEFT] -= 1.0

    # --- 2: turn away from the own goal.
    n, theta, near = seen(x, OWN_GOAL, GROUP_BEARING)
    if n and near < OWN_GOAL_RANGE and not wall_close:
        memory[M_SPIN_DIR] = 0.0
        memory[M_BLOCK] = 0.0
        left, right = steer(away(theta, AWAY_ANGLE), min(AVOID_SPEED, cap), TURN_GAIN,
                            MAX_TURN_DIFF)
        return left, right, B_OWN_GOAL

    # --- 3: avoid teammates by passing on the right.
    n, theta, near = seen(x, OWN_ROBOT, GROUP_BEARING)
    if n and near < TEAMMATE_RANGE and not wall_close:
        memory[M_SPIN_DIR] = 0.0
        memory[M_BLOCK] = 0.0
        left, right = steer(theta - PASS_ANGLE, min(AVOID_SPEED, cap), TURN_GAIN, MAX_TURN_DIFF)
        return left, right, B_TEAMMATE

    # --- 4: block close enemy robots (for a while); 5: avoid distant ones.
    n, theta, near = seen(x, OPP_ROBOT, GROUP_BEARING)
    if n and near < ENEMY_CLOSE and memory[M_COOLDOWN] <= 0.0:
        memory[M_SPIN_DIR] = 0.0
        memory[M_BLOCK] += 1.0
        if memory[M_BLOCK] >= BLOCK_STEPS:
            memory[M_BLOCK] = 0.0
            memory[M_COOLDOWN] = float(BLOCK_COOLDOWN)
        left, right = steer(theta, min(1.0, cap), TURN_GAIN, MAX_TURN_DIFF)
        return left, right, B_BLOCK
    memory[M_BLOCK] = 0.0
    if n and near < ENEMY_AVOID_RANGE and not wall_close:
        memory[M_SPIN_DIR] = 0.0
        left, right = steer(away(theta, AWAY_ANGLE), min(AVOID_SPEED, cap), TURN_GAIN,
                            MAX_TURN_DIFF)
        return left, right, B_AVOID_ENEMY

    # --- 6: extract from corners and close walls: spin towards the open side.
    if wall_close:
        if memory[M_SPIN_DIR] == 0.0:
            left_room = sum(walls[:N_GROUPS // 2])
            right_room = sum(walls[N_GROUPS // 2:])
            memory[M_SPIN_DIR] = 1.0 if left_room >= right_room else -1.0
        c = SPIN_CMD * memory[M_SPIN_DIR]
        return -c, c, B_EXTRACT
    memory[M_SPIN_DIR] = 0.0

    # --- 7: walls seen: steer to the open space (corridor following), speed by clearance.
    if wall_min < SEEN:
        weight_sum, bearing_sum = 0.0, 0.0
        for g in range(N_GROUPS):
            w = (walls[g] - wall_min) * (walls[g] - wall_min)
            weight_sum += w
            bearing_sum += w * float(GROUP_BEARING[g])
        theta = bearing_sum / weight_sum if weight_sum > 0.0 else 0.0
        held, course = _course(x, memory)
        if held:
            theta = course
        speed = max(MIN_SPEED, min(1.0, front_min / CLEAR_SPEED_SCALE))
        left, right = steer(theta, min(speed, cap), TURN_GAIN, MAX_TURN_DIFF)
        return left, right, B_FOLLOW

    # --- 8: free space: full speed ahead (on the chosen course, if any).
    held, course = _course(x, memory)
    left, right = steer(course if held else 0.0, min(1.0, cap), TURN_GAIN, MAX_TURN_DIFF)
    return left, right, B_FORWARD


def kb_act_reference(inputs: np.ndarray, memory: np.ndarray,
                     uniform: float) -> tuple[float, float]:
    """One step of the knowledge-based controller for one robot (Table 6.1), plain Python.

    Args:
        inputs: the robot's 150 inputs (module docstring).
        memory: its ``(MEMORY_SIZE,)`` memory, zeros at game start; updated in place.
        uniform: this step's pre-drawn uniform in [0, 1) (used only to start an escape).

    Returns:
        ``(left, right)`` wheel commands in [-1, 1].
    """
    left, right, _ = kb_behaviour_reference(inputs, memory, uniform)
    return left, right


# ================================================================ compiled kernels


@kernel
def _k_plan_rotation(mem: np.ndarray, angle: float, direction: float, backup_steps: int,
                     soft: bool) -> None:
    n_spin = math.ceil(angle / ESCAPE_STEP_DEG)
    mem[M_BACKUP_LEFT] = float(backup_steps)
    mem[M_SPIN_LEFT] = float(n_spin)
    mem[M_ESCAPE_SPIN] = direction * SPIN_PER_RADIAN_SIN * math.sin(angle / n_spin * DEG)
    mem[M_SOFT] = 1.0 if soft else 0.0


@kernel
def _k_rotation_step(mem: np.ndarray, out: np.ndarray) -> None:
    if mem[M_BACKUP_LEFT] > 0.0:
        mem[M_BACKUP_LEFT] -= 1.0
        out[0] = -1.0
        out[1] = -1.0
        return
    mem[M_SPIN_LEFT] -= 1.0
    c = mem[M_ESCAPE_SPIN]
    out[0] = -c
    out[1] = c


@kernel
def _k_nearest(x: np.ndarray, g: int) -> float:
    v = x[WALL + g]
    if x[OWN_ROBOT + g] < v:
        v = x[OWN_ROBOT + g]
    if x[OPP_ROBOT + g] < v:
        v = x[OPP_ROBOT + g]
    if x[OWN_GOAL + g] < v:
        v = x[OWN_GOAL + g]
    return v


@kernel
def _k_wrap(a: float) -> float:
    while a > math.pi:
        a -= 2.0 * math.pi
    while a <= -math.pi:
        a += 2.0 * math.pi
    return a


@kernel
def _k_best_opening(x: np.ndarray, heading: float, pref: float, uniform: float,
                    bearing: np.ndarray) -> tuple[float, float]:
    best = -1.0e9
    target = heading
    for w in range(N_GROUPS - OPENING_GROUPS + 1):
        depth = SEEN
        for g in range(w, w + OPENING_GROUPS):
            v = _k_nearest(x, g)
            if v < depth:
                depth = v
        centre = heading + 0.5 * (bearing[w] + bearing[w + OPENING_GROUPS - 1])
        score = depth * (1.0 + PREF_WEIGHT * math.cos(centre - pref)) + SCAN_NOISE * uniform
        if score > best:
            best = score
            target = centre
    return best, target


@kernel
def _k_home_path(x: np.ndarray, theta: float, goal: float,
                 bearing: np.ndarray) -> tuple[float, float]:
    lo = -math.pi
    hi = math.pi
    for g in range(N_GROUPS):
        v = _k_nearest(x, g)
        if v >= goal:
            continue
        b = bearing[g]
        r = v * RANGE_IN
        if r * abs(math.sin(b - theta)) >= PASS_MARGIN_IN:
            continue
        half = math.asin(min(1.0, PASS_MARGIN_IN / r))
        if b <= theta:
            lo = max(lo, b + half)
        else:
            hi = min(hi, b - half)
    target = theta if lo <= hi else 0.5 * (lo + hi)
    if lo <= hi:
        target = max(lo, min(hi, target))
    clear = SEEN
    for g in range(N_GROUPS):
        v = _k_nearest(x, g)
        if v * RANGE_IN * abs(math.sin(bearing[g] - target)) < PASS_MARGIN_IN:
            if v < clear:
                clear = v
    return target, clear


@kernel
def _k_course(x: np.ndarray, mem: np.ndarray, bearing: np.ndarray) -> tuple[bool, float]:
    rel = _k_wrap(mem[M_SCAN_TARGET] - mem[M_HEADING])
    if abs(rel) > HOLD_MAX:
        return False, 0.0
    nearest_g = 0
    nearest_d = 1.0e9
    for g in range(N_GROUPS):
        d = abs(bearing[g] - rel)
        if d < nearest_d:
            nearest_g = g
            nearest_d = d
    depth = SEEN
    for g in range(max(0, nearest_g - 2), min(N_GROUPS, nearest_g + 3)):
        v = _k_nearest(x, g)
        if v < depth:
            depth = v
    if depth * RANGE_IN > HOLD_CLEAR_IN:
        return True, rel
    return False, 0.0


@kernel
def _k_turn_of(left: float, right: float) -> float:
    big_l = left * STEP_IN
    big_r = right * STEP_IN
    alpha = math.asin(max(-1.0, min(1.0, (big_r - big_l) / WHEEL_BASE_IN)))
    big_m = big_r if abs(big_r) >= abs(big_l) else big_l
    beta = 0.0 if big_m == 0.0 else (0.5 * (big_r + big_l) / big_m) * alpha
    return alpha + beta


@kernel
def _k_act(x: np.ndarray, mem: np.ndarray, uniform: float, out: np.ndarray,
           bearing: np.ndarray) -> int:
    code = _k_decide(x, mem, uniform, out, bearing)
    mem[M_LAST_LEFT] = out[0]
    mem[M_LAST_RIGHT] = out[1]
    return code


@kernel
def _k_decide(x: np.ndarray, mem: np.ndarray, uniform: float, out: np.ndarray,
              bearing: np.ndarray) -> int:
    # behaviour 9, detection
    static_sum = 0.0
    for i in range(WALL, WALL + N_GROUPS):
        static_sum += x[i]
    for i in range(OWN_GOAL, OPP_GOAL + N_GROUPS):
        static_sum += x[i]
    moment = 0.0
    wall_min = SEEN
    front_min = SEEN
    for g in range(N_GROUPS):
        v = x[WALL + g]
        moment += g * v
        if v < wall_min:
            wall_min = v
        if FRONT_FIRST <= g <= FRONT_LAST and v < front_min:
            front_min = v
    static_seen = static_sum < 3.0 * N_GROUPS
    unchanged = (abs(static_sum - mem[M_PREV_SUM]) <= UNCHANGED_TOL
                 and abs(moment - mem[M_PREV_MOMENT]) <= UNCHANGED_TOL)
    if unchanged and static_seen:
        mem[M_UNCHANGED] = mem[M_UNCHANGED] + 1.0
    else:
        mem[M_UNCHANGED] = 0.0
    mem[M_PREV_SUM] = static_sum
    mem[M_PREV_MOMENT] = moment
    mem[M_COOLDOWN] = max(0.0, mem[M_COOLDOWN] - 1.0)
    if mem[M_UNCHANGED] == 0.0:
        mem[M_HEADING] += _k_turn_of(mem[M_LAST_LEFT], mem[M_LAST_RIGHT])
    mem[M_PREF_LEFT] -= 1.0
    if mem[M_PREF_LEFT] < 0.0:
        mem[M_PREF] = 2.0 * math.pi * uniform
        mem[M_PREF_LEFT] = float(PREF_STEPS)

    # behaviour 9, response
    rotating = mem[M_BACKUP_LEFT] > 0.0 or mem[M_SPIN_LEFT] > 0.0
    if mem[M_UNCHANGED] >= UNCHANGED_STEPS and not (rotating and mem[M_SOFT] == 0.0):
        direction = 1.0 if uniform < 0.5 else -1.0
        frac = 2.0 * uniform if uniform < 0.5 else 2.0 * uniform - 1.0
        angle = ESCAPE_MIN_DEG + (ESCAPE_MAX_DEG - ESCAPE_MIN_DEG) * frac
        _k_plan_rotation(mem, angle, direction, ESCAPE_BACKUP_STEPS, False)
        mem[M_UNCHANGED] = 0.0
        mem[M_SCAN_STEP] = 0.0
        rotating = True
    if rotating and mem[M_SOFT] == 0.0:
        mem[M_SPIN_DIR] = 0.0
        mem[M_BLOCK] = 0.0
        _k_rotation_step(mem, out)
        return B_ESCAPE

    clear = SEEN
    for g in range(FRONT_FIRST, FRONT_LAST + 1):
        v = _k_nearest(x, g)
        if v < clear:
            clear = v
    cap = max(0.0, (clear * RANGE_IN - CONTACT_IN) / STEP_IN)
    wall_close = front_min < WALL_CLOSE or wall_min < WALL_VERY_CLOSE

    # 1: home on the opponent goal
    n, theta, near = k_seen(x, OPP_GOAL, bearing)
    if n > 0:
        mem[M_SPIN_DIR] = 0.0
        mem[M_BLOCK] = 0.0
        mem[M_SCAN_STEP] = 0.0
        mem[M_SPIN_LEFT] = 0.0
        target, path_clear = _k_home_path(x, theta, near, bearing)
        path_cap = max(0.0, (path_clear * RANGE_IN - CONTACT_IN) / STEP_IN)
        k_steer(target, min(HOME_SPEED, path_cap), out, TURN_GAIN, MAX_TURN_DIFF)
        return B_HOME

    # 7 (exploration): turn to the chosen view, or look around
    if rotating:
        _k_rotation_step(mem, out)
        return B_TURN
    if mem[M_SCAN_STEP] > 0.0 or mem[M_RUN_LEFT] <= 0.0:
        mem[M_SPIN_DIR] = 0.0
        mem[M_BLOCK] = 0.0
        k = mem[M_SCAN_STEP]
        best, target = _k_best_opening(x, mem[M_HEADING], mem[M_PREF], uniform, bearing)
        if k == 0.0 or best > mem[M_SCAN_BEST]:
            mem[M_SCAN_BEST] = best
            mem[M_SCAN_TARGET] = target
        if k < SCAN_VIEWS - 1:
            mem[M_SCAN_STEP] = k + 1.0
            c = SPIN_PER_RADIAN_SIN * math.sin(SCAN_STEP_DEG * DEG)
            out[0] = -c
            out[1] = c
            return B_SCAN
        mem[M_SCAN_STEP] = 0.0
        mem[M_RUN_LEFT] = float(RUN_STEPS)
        delta = _k_wrap(mem[M_SCAN_TARGET] - mem[M_HEADING])
        if abs(delta) > MIN_TURN:
            _k_plan_rotation(mem, abs(delta) / DEG, 1.0 if delta > 0.0 else -1.0, 0, True)
            _k_rotation_step(mem, out)
            return B_TURN
    mem[M_RUN_LEFT] -= 1.0

    # 2: turn away from the own goal
    n, theta, near = k_seen(x, OWN_GOAL, bearing)
    if n > 0 and near < OWN_GOAL_RANGE and not wall_close:
        mem[M_SPIN_DIR] = 0.0
        mem[M_BLOCK] = 0.0
        k_steer(k_away(theta, AWAY_ANGLE), min(AVOID_SPEED, cap), out, TURN_GAIN, MAX_TURN_DIFF)
        return B_OWN_GOAL

    # 3: pass teammates on the right
    n, theta, near = k_seen(x, OWN_ROBOT, bearing)
    if n > 0 and near < TEAMMATE_RANGE and not wall_close:
        mem[M_SPIN_DIR] = 0.0
        mem[M_BLOCK] = 0.0
        k_steer(theta - PASS_ANGLE, min(AVOID_SPEED, cap), out, TURN_GAIN, MAX_TURN_DIFF)
        return B_TEAMMATE

    # 4: block close enemies; 5: avoid distant ones
    n, theta, near = k_seen(x, OPP_ROBOT, bearing)
    if n > 0 and near < ENEMY_CLOSE and mem[M_COOLDOWN] <= 0.0:
        mem[M_SPIN_DIR] = 0.0
        mem[M_BLOCK] += 1.0
        if mem[M_BLOCK] >= BLOCK_STEPS:
            mem[M_BLOCK] = 0.0
            mem[M_COOLDOWN] = float(BLOCK_COOLDOWN)
        k_steer(theta, min(1.0, cap), out, TURN_GAIN, MAX_TURN_DIFF)
        return B_BLOCK
    mem[M_BLOCK] = 0.0
    if n > 0 and near < ENEMY_AVOID_RANGE and not wall_close:
        mem[M_SPIN_DIR] = 0.0
        k_steer(k_away(theta, AWAY_ANGLE), min(AVOID_SPEED, cap), out, TURN_GAIN, MAX_TURN_DIFF)
        return B_AVOID_ENEMY

    # 6: extract from corners and close walls
    if wall_close:
        if mem[M_SPIN_DIR] == 0.0:
            left_room = 0.0
            for g in range(N_GROUPS // 2):
                left_room += x[WALL + g]
            right_room = 0.0
            for g in range(N_GROUPS // 2, N_GROUPS):
                right_room += x[WALL + g]
            mem[M_SPIN_DIR] = 1.0 if left_room >= right_room else -1.0
        c = SPIN_CMD * mem[M_SPIN_DIR]
        out[0] = -c
        out[1] = c
        return B_EXTRACT
    mem[M_SPIN_DIR] = 0.0

    # 7: follow corridors / avoid walls
    if wall_min < SEEN:
        weight_sum = 0.0
        bearing_sum = 0.0
        for g in range(N_GROUPS):
            w = (x[WALL + g] - wall_min) * (x[WALL + g] - wall_min)
            weight_sum += w
            bearing_sum += w * bearing[g]
        theta = bearing_sum / weight_sum if weight_sum > 0.0 else 0.0
        held, course = _k_course(x, mem, bearing)
        if held:
            theta = course
        speed = max(MIN_SPEED, min(1.0, front_min / CLEAR_SPEED_SCALE))
        k_steer(theta, min(speed, cap), out, TURN_GAIN, MAX_TURN_DIFF)
        return B_FOLLOW

    # 8: free space
    held, course = _k_course(x, mem, bearing)
    k_steer(course if held else 0.0, min(1.0, cap), out, TURN_GAIN, MAX_TURN_DIFF)
    return B_FORWARD


@kernel
def kb_act(inputs_row: np.ndarray, memory_row: np.ndarray, uniform: float,
           out_row: np.ndarray) -> None:
    """One robot, compiled: the same step as :func:`kb_act_reference`, written to ``out_row``.

    Args:
        inputs_row: ``(150,)`` float64 inputs.
        memory_row: ``(MEMORY_SIZE,)`` float64 memory, updated in place.
        uniform: this step's pre-drawn uniform in [0, 1).
        out_row: ``(2,)`` float64, receives ``(left, right)``.
    """
    _k_act(inputs_row, memory_row, uniform, out_row, _BEARING)


@parallel_kernel
def kb_act_batch(inputs: np.ndarray, memory: np.ndarray, uniforms: np.ndarray,
                 mask: np.ndarray, out: np.ndarray) -> None:
    """Many robots at once (parallel over robots): :func:`kb_act` on every row with ``mask``.

    Args:
        inputs: ``(N, 150)`` float64.
        memory: ``(N, MEMORY_SIZE)`` float64, rows with ``mask`` updated in place.
        uniforms: ``(N,)`` float64 in [0, 1), one per robot for this step.
        mask: ``(N,)`` bool, which rows this controller drives this step.
        out: ``(N, 2)`` float64, rows with ``mask`` receive the commands; others untouched.
    """
    for i in prange(inputs.shape[0]):
        if mask[i]:
            _k_act(inputs[i], memory[i], uniforms[i], out[i], _BEARING)

