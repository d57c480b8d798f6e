"""What the knowledge-based controller (Table 6.1) reads and remembers: inputs and memory.

The 150 inputs' layout (docs/sensors.md: five object types, 30 groups each, left to
right) and the bearing of each group; the memory layout (package docstring) and the
behaviour codes; what a robot could collide with in a group, and angle wrapping. Each
function has a plain Python twin and a compiled one (``_k_...``) that agree exactly.
"""

from __future__ import annotations

import math

import numpy as np

from evbots._numba import inline_kernel, kernel
from evbots.controllers.knowledge_based.thresholds import CONTACT_IN, RANGE_IN, STEP_IN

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
#: What a compiled rule returns when it does not apply (the next rule in Table 6.1's order
#: is tried); no behaviour has this code.
NO_RULE = 0


def new_memory(n: int) -> np.ndarray:
    """Fresh memory for ``n`` robots: ``(n, MEMORY_SIZE)`` zeros."""
    return np.zeros((n, MEMORY_SIZE))


def _nearest(x: np.ndarray, g: int) -> float:
    """Nearest wall, robot or own goal in group ``g`` (what the robot could collide with)."""
    return min(float(x[WALL + g]), float(x[OWN_ROBOT + g]), float(x[OPP_ROBOT + g]),
               float(x[OWN_GOAL + g]))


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


def _wrap(a: float) -> float:
    """Angle ``a`` (radians) wrapped into (-pi, pi]."""
    while a > math.pi:
        a -= 2.0 * math.pi
    while a <= -math.pi:
        a += 2.0 * math.pi
    return a


@kernel
def _k_wrap(a: float) -> float:
    while a > math.pi:
        a -= 2.0 * math.pi
    while a <= -math.pi:
        a += 2.0 * math.pi
    return a


@inline_kernel
def _k_steps_to_contact(reading: float) -> float:
    """Full-speed steps before the body touches what lies at ``reading`` (0 if already in
    contact): the speed cap of every steering behaviour."""
    return max(0.0, (reading * RANGE_IN - CONTACT_IN) / STEP_IN)
