"""All Numba flags in one place.

``fastmath`` is off everywhere: a last-bit difference in anything that decides a game
turns into a different evolutionary run. Serial and parallel kernels are *separate
Python functions*: ``njit(cache=True)`` and ``njit(cache=True, parallel=True)`` on the
same function collide in Numba's disk cache.
"""

from __future__ import annotations

import ctypes
import importlib.metadata
import sys
from typing import Any

from numba import njit, prange

__all__ = ["inline_kernel", "kernel", "parallel_kernel", "prange"]


def _load_pip_tbb() -> str | None:
    """Make the ``tbb`` wheel's library findable by Numba; the path loaded, or None.

    **Decision** (docs/rl.md, "Sharing the machine"): the parallel kernels run on Numba's
    TBB threading layer, not on its GNU OpenMP one. Beside a second OpenMP runtime (the one
    torch ships, imported first by every SB3 or CleanRL script) the two pools of spinning
    threads fought over the cores and the engine ran 6-20 times slower; and GNU OpenMP is
    not fork-safe, so fork-based vector environments crashed once the parent had stepped.
    TBB is thread- and fork-safe and shares cores politely. pip installs its library in
    ``<prefix>/lib``, where the dynamic loader does not look (numba/numba#6108), so it is
    loaded here by its full path before Numba starts a thread pool; Numba's own search
    then finds it already loaded. Numba's order (``tbb``, then ``omp``, then
    ``workqueue``) and ``NUMBA_THREADING_LAYER`` are left as they are.
    """
    if not sys.platform.startswith("linux"):
        return None
    try:
        files = importlib.metadata.files("tbb") or []
    except importlib.metadata.PackageNotFoundError:
        return None
    for f in files:
        if f.name.startswith("libtbb.so.12"):
            path = str(f.locate())
            try:
                ctypes.CDLL(path, mode=ctypes.RTLD_GLOBAL)
            except OSError:
                return None
            return path
    return None


TBB_LIBRARY = _load_pip_tbb()

#: Flags of every serial compiled kernel.
KERNEL_FLAGS: dict[str, Any] = {"cache": True, "fastmath": False, "nogil": True,
                                "error_model": "numpy"}
#: Flags of every parallel (``prange``) compiled kernel.
PARALLEL_FLAGS: dict[str, Any] = {**KERNEL_FLAGS, "parallel": True}

kernel = njit(**KERNEL_FLAGS)
parallel_kernel = njit(**PARALLEL_FLAGS)
#: A serial kernel inlined into its compiled callers (at Numba IR level): small per-robot
#: functions called in hot loops, where a call's reference counting of every array
#: argument (atomic increments and decrements) would cost more than the work.
inline_kernel = njit(**KERNEL_FLAGS, inline="always")
