"""Behaviours 7 and 8 of Table 6.1 ("avoid walls, follow corridors", "move forward in free
space"), the exploration part (package docstring, *Exploration*): the best opening of a
look-around view, the course held between look-arounds, and the dead reckoning of the
robot's heading from its own commands (eq 4.2). Plain Python and compiled (``_k_...``)
twins agree exactly.
"""

from __future__ import annotations

import math

import numpy as np

from evbots._numba import inline_kernel, kernel
from evbots.controllers.knowledge_based.layout import (
    B_FOLLOW,
    B_FORWARD,
    B_SCAN,
    B_TURN,
    GROUP_BEARING,
    M_BLOCK,
    M_HEADING,
    M_LAST_LEFT,
    M_LAST_RIGHT,
    M_PREF,
    M_PREF_LEFT,
    M_RUN_LEFT,
    M_SCAN_BEST,
    M_SCAN_STEP,
    M_SCAN_TARGET,
    M_SPIN_DIR,
    M_UNCHANGED,
    N_GROUPS,
    NO_RULE,
    WALL,
    _k_nearest,
    _k_wrap,
    _nearest,
    _wrap,
)
from evbots.controllers.knowledge_based.rotation import _k_plan_rotation, _k_rotation_step
from evbots.controllers.knowledge_based.thresholds import (
    CLEAR_SPEED_SCALE,
    DEG,
    HOLD_CLEAR_IN,
    HOLD_MAX,
    MAX_TURN_DIFF,
    MIN_SPEED,
    MIN_TURN,
    OPENING_GROUPS,
    PREF_STEPS,
    PREF_WEIGHT,
    RANGE_IN,
    RUN_STEPS,
    SCAN_NOISE,
    SCAN_STEP_DEG,
    SCAN_VIEWS,
    SPIN_PER_RADIAN_SIN,
    STEP_IN,
    TURN_GAIN,
    WHEEL_BASE_IN,
)
from evbots.controllers.steering import SEEN, k_steer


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


@inline_kernel
def _k_dead_reckon(mem: np.ndarray, uniform: float) -> None:
    """Exploration's memory, every step: the heading dead-reckoned from the last commands
    (eq 4.2; not while behaviour 9 sees the robot immobilised), and every ``PREF_STEPS``
    steps a new preferred direction drawn from ``uniform``."""
    if mem[M_UNCHANGED] == 0.0:
        mem[M_HEADING] += _k_turn_of(mem[M_LAST_LEFT], mem[M_LAST_RIGHT])
    mem[M_PREF_LEFT] -= 1.0
    if mem[M_PREF_LEFT] < 0.0:
        mem[M_PREF] = 2.0 * math.pi * uniform
        mem[M_PREF_LEFT] = float(PREF_STEPS)


@inline_kernel
def _k_explore(x: np.ndarray, mem: np.ndarray, uniform: float, out: np.ndarray,
               bearing: np.ndarray, rotating: bool) -> int:
    """Behaviour 7's exploration (package docstring, *Exploration*), compiled: play the turn
    to the chosen opening while ``rotating``; every ``RUN_STEPS`` steps look around in
    ``SCAN_VIEWS`` views, remembering the best opening, then turn to it. Returns
    ``B_TURN``, ``B_SCAN``, or ``NO_RULE`` (counting a step of the run) when neither."""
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
    return NO_RULE


@inline_kernel
def _k_follow(x: np.ndarray, mem: np.ndarray, out: np.ndarray, bearing: np.ndarray,
              wall_min: float, front_min: float, cap: float) -> int:
    """Behaviour 7 (Table 6.1, "avoid walls, follow corridors"), compiled: with some wall
    in view, steer to the openness-weighted mean bearing (or the held course), speed by
    the front clearance. Returns ``B_FOLLOW``, or ``NO_RULE`` with no wall in view."""
    if not wall_min < SEEN:
        return NO_RULE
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


@inline_kernel
def _k_forward(x: np.ndarray, mem: np.ndarray, out: np.ndarray, bearing: np.ndarray,
               cap: float) -> int:
    """Behaviour 8 (Table 6.1, "move forward in free space"), compiled: full speed ahead,
    or along the held course. Always applies: returns ``B_FORWARD``."""
    held, course = _k_course(x, mem, bearing)
    k_steer(course if held else 0.0, min(1.0, cap), out, TURN_GAIN, MAX_TURN_DIFF)
    return B_FORWARD
