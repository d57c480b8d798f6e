"""Body-frame ray angles of the three sensors (docs/sensors.md) and batch-state validation."""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from evbots.simulation.params import HALF_FOV, N_RAYS

__all__ = [
    "LASER_SPAN", "WHISKER_ANGLES", "check_state", "fan_angles", "fan_offsets",
    "laser_angles", "offsets_of",
]

#: Whisker directions relative to the heading (dissertation 3.2), radians, in the order
#: −60°, −30°, 0°, 30°, 60° listed by dissertation 3.2 (right to left: angles are CCW).
WHISKER_ANGLES = tuple(math.radians(a) for a in (-60.0, -30.0, 0.0, 30.0, 60.0))
#: Laser fan half-span (dissertation 3.1.1): sensors from −90° to +90°.
LASER_SPAN = math.radians(90.0)


def fan_angles(n_rays: int = N_RAYS, half_fov: float = HALF_FOV) -> np.ndarray:
    """Video ray angles ``φ_k = half_fov − (k + ½)·2·half_fov/n_rays``, left to right."""
    if n_rays < 1:
        raise ValueError(f"n_rays must be >= 1, got {n_rays}")
    step = 2.0 * half_fov / n_rays
    return half_fov - (np.arange(n_rays, dtype=np.float64) + 0.5) * step


def laser_angles(n: int = 7) -> np.ndarray:
    """Laser sensor angles: ``n`` evenly spaced from −90° to +90° (``[0]`` if ``n == 1``)."""
    if n < 1:
        raise ValueError(f"the laser fan needs at least one sensor, got {n}")
    if n == 1:
        return np.zeros(1)
    return np.linspace(-LASER_SPAN, LASER_SPAN, n)


@lru_cache(maxsize=64)
def _offsets(key: tuple[float, ...]) -> tuple[np.ndarray, np.ndarray]:
    a = np.array(key, dtype=np.float64)
    c, s = np.ascontiguousarray(np.cos(a)), np.ascontiguousarray(np.sin(a))
    c.setflags(write=False)
    s.setflags(write=False)
    return c, s


def offsets_of(angles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Cached read-only ``(cos φ, sin φ)`` of body-frame angles."""
    return _offsets(tuple(float(a) for a in np.asarray(angles, dtype=np.float64)))


@lru_cache(maxsize=16)
def fan_offsets(n_rays: int = N_RAYS,
                half_fov: float = HALF_FOV) -> tuple[np.ndarray, np.ndarray]:
    """Cached read-only ``(cos φ_k, sin φ_k)`` of the video fan."""
    return offsets_of(fan_angles(n_rays, half_fov))


def check_state(poses: np.ndarray, goals: np.ndarray,
                active: np.ndarray | None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Validate and normalise a batch state ``poses (G, R, 3)``, ``goals (G, n_goals, 2)``,
    ``active (G,)`` (default all True). Raises ``ValueError`` with the offending shape."""
    poses = np.ascontiguousarray(poses, dtype=np.float64)
    goals = np.ascontiguousarray(goals, dtype=np.float64)
    if poses.ndim != 3 or poses.shape[2] != 3:
        raise ValueError(f"poses must be (G, R, 3), got {poses.shape}")
    g = poses.shape[0]
    if goals.ndim != 3 or goals.shape[0] != g or goals.shape[2] != 2:
        raise ValueError(f"goals must be ({g}, n_goals, 2), got {goals.shape}")
    if active is None:
        active = np.ones(g, dtype=np.bool_)
    active = np.ascontiguousarray(active, dtype=np.bool_)
    if active.shape != (g,):
        raise ValueError(f"active must be ({g},), got {active.shape}")
    if not (np.isfinite(poses).all() and np.isfinite(goals).all()):
        raise ValueError("poses and goals must be finite")
    return poses, goals, active
