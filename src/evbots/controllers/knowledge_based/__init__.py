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

Three implementations share this package and must agree exactly (tests check it):
:func:`kb_act_reference` (plain Python, readable), :func:`kb_act` (one robot, compiled)
and :func:`kb_act_batch` (many robots, compiled, parallel).

The package, by behaviour (each module keeps a plain Python function beside its compiled
``_k_`` twin):

======================  ==============================================================
module                  what
======================  ==============================================================
``layout``              the inputs' layout and group bearings, the memory layout, the
                        behaviour codes, what could be collided with in a group
``thresholds``          every threshold and gain above, grouped by behaviour
``homing``              behaviour 1: the path to the opponent goal past near corners
``avoidance``           behaviours 2-6 compiled: own goal, teammates, enemies, corners
``exploration``         behaviours 7 and 8: openings, the held course, dead reckoning
``rotation``            behaviour 9's detection, escapes and exploration's turns in place
``reference``           the decision in Table 6.1's order, plain Python
``kernels``             the same decision compiled, the rules' order: ``kb_act``,
                        ``kb_act_batch``
======================  ==============================================================

Every name is imported here too, so ``evbots.controllers.knowledge_based.X`` is what it
was when the controller was one module.
"""

from evbots.controllers.knowledge_based.kernels import (
    kb_act,
    kb_act_batch,
)
from evbots.controllers.knowledge_based.layout import (
    B_AVOID_ENEMY,
    B_BLOCK,
    B_ESCAPE,
    B_EXTRACT,
    B_FOLLOW,
    B_FORWARD,
    B_HOME,
    B_OWN_GOAL,
    B_SCAN,
    B_TEAMMATE,
    B_TURN,
    GROUP_BEARING,
    M_BACKUP_LEFT,
    M_BLOCK,
    M_COOLDOWN,
    M_ESCAPE_SPIN,
    M_HEADING,
    M_LAST_LEFT,
    M_LAST_RIGHT,
    M_PREF,
    M_PREF_LEFT,
    M_PREV_MOMENT,
    M_PREV_SUM,
    M_RUN_LEFT,
    M_SCAN_BEST,
    M_SCAN_STEP,
    M_SCAN_TARGET,
    M_SOFT,
    M_SPIN_DIR,
    M_SPIN_LEFT,
    M_UNCHANGED,
    MEMORY_SIZE,
    N_GROUPS,
    N_INPUTS,
    OPP_GOAL,
    OPP_ROBOT,
    OWN_GOAL,
    OWN_ROBOT,
    WALL,
    new_memory,
)
from evbots.controllers.knowledge_based.reference import (
    kb_act_reference,
    kb_behaviour_reference,
)
from evbots.controllers.knowledge_based.thresholds import (
    AVOID_SPEED,
    AWAY_ANGLE,
    BLOCK_COOLDOWN,
    BLOCK_STEPS,
    CLEAR_SPEED_SCALE,
    CONTACT_IN,
    DEG,
    ENEMY_AVOID_RANGE,
    ENEMY_CLOSE,
    ESCAPE_BACKUP_STEPS,
    ESCAPE_MAX_DEG,
    ESCAPE_MIN_DEG,
    ESCAPE_STEP_DEG,
    FRONT_FIRST,
    FRONT_LAST,
    HOLD_CLEAR_IN,
    HOLD_MAX,
    HOME_SPEED,
    MAX_TURN_DIFF,
    MIN_SPEED,
    MIN_TURN,
    OPENING_GROUPS,
    OWN_GOAL_RANGE,
    PASS_ANGLE,
    PASS_MARGIN_IN,
    PREF_STEPS,
    PREF_WEIGHT,
    RANGE_IN,
    RUN_STEPS,
    SCAN_NOISE,
    SCAN_STEP_DEG,
    SCAN_VIEWS,
    SPIN_CMD,
    SPIN_PER_RADIAN_SIN,
    STEP_IN,
    TEAMMATE_RANGE,
    TURN_GAIN,
    UNCHANGED_STEPS,
    UNCHANGED_TOL,
    WALL_CLOSE,
    WALL_VERY_CLOSE,
    WHEEL_BASE_IN,
)

__all__ = [
    "MEMORY_SIZE", "N_INPUTS", "GROUP_BEARING", "new_memory", "kb_act_reference", "kb_act",
    "kb_act_batch",
    # the layout, thresholds, memory indices and behaviour codes (tests and the
    # kb-table controllers read them)
    "AVOID_SPEED", "AWAY_ANGLE", "BLOCK_COOLDOWN", "BLOCK_STEPS", "B_AVOID_ENEMY", "B_BLOCK",
    "B_ESCAPE", "B_EXTRACT", "B_FOLLOW", "B_FORWARD", "B_HOME", "B_OWN_GOAL", "B_SCAN",
    "B_TEAMMATE", "B_TURN", "CLEAR_SPEED_SCALE", "CONTACT_IN", "DEG", "ENEMY_AVOID_RANGE",
    "ENEMY_CLOSE", "ESCAPE_BACKUP_STEPS", "ESCAPE_MAX_DEG", "ESCAPE_MIN_DEG", "ESCAPE_STEP_DEG",
    "FRONT_FIRST", "FRONT_LAST", "HOLD_CLEAR_IN", "HOLD_MAX", "HOME_SPEED", "MAX_TURN_DIFF",
    "MIN_SPEED", "MIN_TURN", "M_BACKUP_LEFT", "M_BLOCK", "M_COOLDOWN", "M_ESCAPE_SPIN",
    "M_HEADING", "M_LAST_LEFT", "M_LAST_RIGHT", "M_PREF", "M_PREF_LEFT", "M_PREV_MOMENT",
    "M_PREV_SUM", "M_RUN_LEFT", "M_SCAN_BEST", "M_SCAN_STEP", "M_SCAN_TARGET", "M_SOFT",
    "M_SPIN_DIR", "M_SPIN_LEFT", "M_UNCHANGED", "N_GROUPS", "OPENING_GROUPS", "OPP_GOAL",
    "OPP_ROBOT", "OWN_GOAL", "OWN_GOAL_RANGE", "OWN_ROBOT", "PASS_ANGLE", "PASS_MARGIN_IN",
    "PREF_STEPS", "PREF_WEIGHT", "RANGE_IN", "RUN_STEPS", "SCAN_NOISE", "SCAN_STEP_DEG",
    "SCAN_VIEWS", "SPIN_CMD", "SPIN_PER_RADIAN_SIN", "STEP_IN", "TEAMMATE_RANGE", "TURN_GAIN",
    "UNCHANGED_STEPS", "UNCHANGED_TOL", "WALL", "WALL_CLOSE", "WALL_VERY_CLOSE",
    "WHEEL_BASE_IN", "kb_behaviour_reference",
]
