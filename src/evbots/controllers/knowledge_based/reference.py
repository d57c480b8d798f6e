"""The knowledge-based controller's decision, plain Python (the readable twin): Table 6.1's
behaviours in their order of precedence (package docstring), the first applicable one
acting; behaviour 9's detection runs first every step (package docstring, *Decision*).
:mod:`~evbots.controllers.knowledge_based.kernels` is the same decision compiled.
"""

from __future__ import annotations

import math

import numpy as np

from evbots.controllers.knowledge_based.exploration import _best_opening, _course, _turn_of
from evbots.controllers.knowledge_based.homing import _home_path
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
    N_GROUPS,
    OPP_GOAL,
    OPP_ROBOT,
    OWN_GOAL,
    OWN_ROBOT,
    WALL,
    _nearest,
    _wrap,
)
from evbots.controllers.knowledge_based.rotation import (
    _plan_rotation,
    _random_rotation,
    _rotation_step,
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
    FRONT_FIRST,
    FRONT_LAST,
    HOME_SPEED,
    MAX_TURN_DIFF,
    MIN_SPEED,
    MIN_TURN,
    OWN_GOAL_RANGE,
    PASS_ANGLE,
    PREF_STEPS,
    RANGE_IN,
    RUN_STEPS,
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
)
from evbots.controllers.steering import SEEN, away, seen, steer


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
