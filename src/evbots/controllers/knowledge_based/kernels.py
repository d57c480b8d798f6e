"""The knowledge-based controller's decision, compiled: :func:`kb_act` (one robot) and
:func:`kb_act_batch` (many robots, parallel), the same step as
:func:`~evbots.controllers.knowledge_based.reference.kb_act_reference` bit for bit
(tests/controllers/test_knowledge_based.py).
"""

from __future__ import annotations

import math

import numpy as np

from evbots._numba import kernel, parallel_kernel, prange
from evbots.controllers.knowledge_based.exploration import _k_best_opening, _k_course, _k_turn_of
from evbots.controllers.knowledge_based.homing import _k_home_path
from evbots.controllers.knowledge_based.layout import (
    _BEARING,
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
    _k_nearest,
    _k_wrap,
)
from evbots.controllers.knowledge_based.rotation import _k_plan_rotation, _k_rotation_step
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
from evbots.controllers.steering import SEEN, k_away, k_seen, k_steer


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
