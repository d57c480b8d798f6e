"""All Numba flags in one place.

``fastmath`` is off everywhere: a last-bit difference in anything that decides a game
turns into a different evolutionary run. Serial and parallel kernels are *separate
Python functions*: ``njit(cache=True)`` and ``njit(cache=True, parallel=True)`` on the
same function collide in Numba's disk cache.
"""

from __future__ import annotations

from numba import njit, prange

__all__ = ["inline_kernel", "kernel", "parallel_kernel", "prange"]

#: Flags of every serial compiled kernel.
KERNEL_FLAGS = {"cache": True, "fastmath": False, "nogil": True, "error_model": "numpy"}
#: Flags of every parallel (``prange``) compiled kernel.
PARALLEL_FLAGS = {**KERNEL_FLAGS, "parallel": True}

kernel = njit(**KERNEL_FLAGS)
parallel_kernel = njit(**PARALLEL_FLAGS)
#: A serial kernel inlined into its compiled callers (at Numba IR level): small per-robot
#: functions called in hot loops, where a call's reference counting of every array
#: argument (atomic increments and decrements) would cost more than the work.
inline_kernel = njit(**KERNEL_FLAGS, inline="always")
