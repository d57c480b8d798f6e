"""Behaviour 1 of Table 6.1, "enemy goal detected: home in on it": the bearing that aims
at the opponent goal but passes every nearer obstacle point by ``PASS_MARGIN_IN``, and
the clearance left on that path. Plain Python and compiled (``_k_home_path``) twins.
"""

from __future__ import annotations

import math

import numpy as np

from evbots._numba import kernel
from evbots.controllers.knowledge_based.layout import GROUP_BEARING, N_GROUPS, _k_nearest, _nearest
from evbots.controllers.knowledge_based.thresholds import PASS_MARGIN_IN, RANGE_IN
from evbots.controllers.steering import SEEN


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
