"""Behaviours 2-6 of Table 6.1, compiled: turning away from the own goal (2), passing
teammates on the right (3), blocking close enemy robots (4) and avoiding distant ones
(5), extracting from corners and close walls (6). Each returns its behaviour code, or
``NO_RULE`` when it does not apply; the plain Python twin of all of them is
:func:`~evbots.controllers.knowledge_based.reference._decide`.
"""

from __future__ import annotations

import numpy as np

from evbots._numba import inline_kernel
from evbots.controllers.knowledge_based.layout import (
    B_AVOID_ENEMY,
    B_BLOCK,
    B_EXTRACT,
    B_OWN_GOAL,
    B_TEAMMATE,
    M_BLOCK,
    M_COOLDOWN,
    M_SPIN_DIR,
    N_GROUPS,
    NO_RULE,
    OPP_ROBOT,
    OWN_GOAL,
    OWN_ROBOT,
    WALL,
)
from evbots.controllers.knowledge_based.thresholds import (
    AVOID_SPEED,
    AWAY_ANGLE,
    BLOCK_COOLDOWN,
    BLOCK_STEPS,
    ENEMY_AVOID_RANGE,
    ENEMY_CLOSE,
    MAX_TURN_DIFF,
    OWN_GOAL_RANGE,
    PASS_ANGLE,
    SPIN_CMD,
    TEAMMATE_RANGE,
    TURN_GAIN,
)
from evbots.controllers.steering import k_away, k_seen, k_steer


@inline_kernel
def _k_own_goal(x: np.ndarray, mem: np.ndarray, out: np.ndarray, bearing: np.ndarray,
                cap: float, wall_close: bool) -> int:
    """Behaviour 2 ("turn away from own goal"): own goal nearer than ``OWN_GOAL_RANGE``
    (and no wall close): steer ``AWAY_ANGLE`` past it. ``B_OWN_GOAL`` or ``NO_RULE``."""
    n, theta, near = k_seen(x, OWN_GOAL, bearing)
    if not (n > 0 and near < OWN_GOAL_RANGE and not wall_close):
        return NO_RULE
    mem[M_SPIN_DIR] = 0.0
    mem[M_BLOCK] = 0.0
    k_steer(k_away(theta, AWAY_ANGLE), min(AVOID_SPEED, cap), out, TURN_GAIN, MAX_TURN_DIFF)
    return B_OWN_GOAL


@inline_kernel
def _k_teammate(x: np.ndarray, mem: np.ndarray, out: np.ndarray, bearing: np.ndarray,
                cap: float, wall_close: bool) -> int:
    """Behaviour 3 ("avoid teammates, passing on the right"): a teammate nearer than
    ``TEAMMATE_RANGE`` (and no wall close): steer ``PASS_ANGLE`` to its right.
    ``B_TEAMMATE`` or ``NO_RULE``."""
    n, theta, near = k_seen(x, OWN_ROBOT, bearing)
    if not (n > 0 and near < TEAMMATE_RANGE and not wall_close):
        return NO_RULE
    mem[M_SPIN_DIR] = 0.0
    mem[M_BLOCK] = 0.0
    k_steer(theta - PASS_ANGLE, min(AVOID_SPEED, cap), out, TURN_GAIN, MAX_TURN_DIFF)
    return B_TEAMMATE


@inline_kernel
def _k_enemy(x: np.ndarray, mem: np.ndarray, out: np.ndarray, bearing: np.ndarray,
             cap: float, wall_close: bool) -> int:
    """Behaviours 4 ("block close enemy robots") and 5 ("avoid distant enemy robots"): an
    enemy nearer than ``ENEMY_CLOSE`` is driven at for at most ``BLOCK_STEPS`` steps, then
    treated as distant for ``BLOCK_COOLDOWN``; one nearer than ``ENEMY_AVOID_RANGE`` (and
    no wall close) is passed ``AWAY_ANGLE`` away. ``B_BLOCK``, ``B_AVOID_ENEMY`` or
    ``NO_RULE``."""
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
    return NO_RULE


@inline_kernel
def _k_extract(x: np.ndarray, mem: np.ndarray, out: np.ndarray, wall_close: bool) -> int:
    """Behaviour 6 ("extract from corners and close walls"): with a wall close, spin in
    place towards the more open half of the view, keeping the direction chosen first until
    clear (the direction is forgotten when not). ``B_EXTRACT`` or ``NO_RULE``."""
    if not wall_close:
        mem[M_SPIN_DIR] = 0.0
        return NO_RULE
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
