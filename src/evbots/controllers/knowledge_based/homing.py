"""Behaviour 1 of Table 6.1, "enemy goal detected: home in on it": the bearing that aims
at the opponent goal but passes every nearer obstacle point by ``PASS_MARGIN_IN``, and
the clearance left on that path. Plain Python and compiled (``_k_home_path``) twins.
"""

from __future__ import annotations

import math

import numpy as np

from evbots._numba import inline_kernel, kernel
from evbots.controllers.knowledge_based.layout import (
    B_HOME,
    GROUP_BEARING,
    M_BLOCK,
    M_SCAN_STEP,
    M_SPIN_DIR,
    M_SPIN_LEFT,
    N_GROUPS,
    NO_RULE,
    OPP_GOAL,
    _k_nearest,
    _k_steps_to_contact,
    _nearest,
)
from evbots.controllers.knowledge_based.thresholds import (
    HOME_SPEED,
    MAX_TURN_DIFF,
    PASS_MARGIN_IN,
    RANGE_IN,
    TURN_GAIN,
)
from evbots.controllers.steering import SEEN, k_seen, k_steer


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


@inline_kernel
def _k_home(x: np.ndarray, mem: np.ndarray, out: np.ndarray, bearing: np.ndarray) -> int:
    """Behaviour 1 (Table 6.1, "enemy goal detected: home in on it"), compiled: with any
    opponent-goal group in view, steer along :func:`_k_home_path`'s bearing, as fast as
    its clearance allows, dropping any look-around or exploration turn. Returns ``B_HOME``,
    or ``NO_RULE`` with no goal in view."""
    n, theta, near = k_seen(x, OPP_GOAL, bearing)
    if n <= 0:
        return NO_RULE
    mem[M_SPIN_DIR] = 0.0
    mem[M_BLOCK] = 0.0
    mem[M_SCAN_STEP] = 0.0
    mem[M_SPIN_LEFT] = 0.0
    target, path_clear = _k_home_path(x, theta, near, bearing)
    path_cap = _k_steps_to_contact(path_clear)
    k_steer(target, min(HOME_SPEED, path_cap), out, TURN_GAIN, MAX_TURN_DIFF)
    return B_HOME
