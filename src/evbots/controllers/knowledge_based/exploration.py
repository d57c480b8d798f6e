"""Behaviours 7 and 8 of Table 6.1 ("avoid walls, follow corridors", "move forward in free
space"), the exploration part (package docstring, *Exploration*): the best opening of a
look-around view, the course held between look-arounds, and the dead reckoning of the
robot's heading from its own commands (eq 4.2). Plain Python and compiled (``_k_...``)
twins agree exactly.
"""

from __future__ import annotations

import math

import numpy as np

from evbots._numba import kernel
from evbots.controllers.knowledge_based.layout import (
    GROUP_BEARING,
    M_HEADING,
    M_SCAN_TARGET,
    N_GROUPS,
    _k_nearest,
    _k_wrap,
    _nearest,
    _wrap,
)
from evbots.controllers.knowledge_based.thresholds import (
    HOLD_CLEAR_IN,
    HOLD_MAX,
    OPENING_GROUPS,
    PREF_WEIGHT,
    RANGE_IN,
    SCAN_NOISE,
    STEP_IN,
    WHEEL_BASE_IN,
)
from evbots.controllers.steering import SEEN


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


def _turn_of(left: float, right: float) -> float:
    """Heading change of commands ``(left, right)`` in one unblocked step (eq 4.2)."""
    big_l, big_r = left * STEP_IN, right * STEP_IN
    alpha = math.asin(max(-1.0, min(1.0, (big_r - big_l) / WHEEL_BASE_IN)))
    big_m = big_r if abs(big_r) >= abs(big_l) else big_l
    beta = 0.0 if big_m == 0.0 else (0.5 * (big_r + big_l) / big_m) * alpha
    return alpha + beta


@kernel
def _k_turn_of(left: float, right: float) -> float:
    big_l = left * STEP_IN
    big_r = right * STEP_IN
    alpha = math.asin(max(-1.0, min(1.0, (big_r - big_l) / WHEEL_BASE_IN)))
    big_m = big_r if abs(big_r) >= abs(big_l) else big_l
    beta = 0.0 if big_m == 0.0 else (0.5 * (big_r + big_l) / big_m) * alpha
    return alpha + beta
