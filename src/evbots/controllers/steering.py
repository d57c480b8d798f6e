"""Steering shared by the hand-coded controllers ``kb`` and ``kb-table`` (Table 6.1).

Both read the 150 video inputs the same way (docs/sensors.md: per object type 30 groups,
left to right, a reading below 1.0 meaning the type is seen in that group) and turn
towards a bearing the same way; each passes its own gain and limits. Every function has a
plain Python twin (the reference) and a compiled one (``k_...``) that agree exactly.
"""

from __future__ import annotations

import numpy as np

from evbots._numba import kernel

__all__ = ["SEEN", "seen", "steer", "away", "k_seen", "k_steer", "k_away"]

#: Readings are range / 60 in: a reading below 1.0 means the object type is seen.
SEEN = 1.0


def seen(x: np.ndarray, start: int, bearing: np.ndarray) -> tuple[int, float, float]:
    """Groups of one object type (inputs ``start .. start + len(bearing)``) that see it:
    (count, mean bearing of those groups, nearest reading)."""
    count, bearing_sum, nearest = 0, 0.0, SEEN
    for g in range(bearing.shape[0]):
        v = float(x[start + g])
        if v < SEEN:
            count += 1
            bearing_sum += float(bearing[g])
            nearest = min(nearest, v)
    return count, (bearing_sum / count if count else 0.0), nearest


def steer(theta: float, speed: float, gain: float, limit: float) -> tuple[float, float]:
    """Wheel commands turning towards bearing ``theta`` (radians, + = left) at forward
    ``speed``: wheel difference ``gain * theta`` clipped to ``±limit``, forward part
    lowered so that neither wheel leaves [-1, 1]."""
    d = max(-limit, min(limit, gain * theta))
    m = min(speed, 1.0 - 0.5 * abs(d))
    return m - 0.5 * d, m + 0.5 * d


def away(theta: float, angle: float) -> float:
    """The bearing ``angle`` past an object at bearing ``theta``, on the side away from it."""
    return theta - angle if theta >= 0.0 else theta + angle


@kernel
def k_seen(x: np.ndarray, start: int, bearing: np.ndarray) -> tuple[int, float, float]:
    count = 0
    bearing_sum = 0.0
    nearest = SEEN
    for g in range(bearing.shape[0]):
        v = x[start + g]
        if v < SEEN:
            count += 1
            bearing_sum += bearing[g]
            if v < nearest:
                nearest = v
    mean = bearing_sum / count if count > 0 else 0.0
    return count, mean, nearest


@kernel
def k_steer(theta: float, speed: float, out: np.ndarray, gain: float, limit: float) -> None:
    d = gain * theta
    if d > limit:
        d = limit
    elif d < -limit:
        d = -limit
    m = 1.0 - 0.5 * abs(d)
    if speed < m:
        m = speed
    out[0] = m - 0.5 * d
    out[1] = m + 0.5 * d


@kernel
def k_away(theta: float, angle: float) -> float:
    return theta - angle if theta >= 0.0 else theta + angle
