"""The compiled pieces of mutation (:mod:`evbots.networks.mutation`; docs/speed.md).

Imported by the mutation functions when first used, so that importing
:mod:`evbots.networks` does not import Numba. Both give exactly what the NumPy
expressions in their docstrings give.
"""

from __future__ import annotations

import numpy as np

from evbots._numba import kernel

__all__ = ["entries_below", "kth_pair"]


@kernel
def entries_below(mask: np.ndarray, u: np.ndarray, p: float) -> np.ndarray:
    """``np.flatnonzero(mask)[u < p]`` (``u``: one number per entry of ``mask``, in
    row-major order), in two branch-free passes (the NumPy form costs twice as much)."""
    flat = mask.ravel()
    n = u.shape[0]
    idx = np.empty(n + 1, dtype=np.int64)
    k = 0
    for i in range(flat.shape[0]):
        idx[k] = i
        k += flat[i]
    out = np.empty(n + 1, dtype=np.int64)
    m = 0
    for j in range(n):
        out[m] = idx[j]
        m += u[j] < p
    return out[:m]


@kernel
def kth_pair(mask: np.ndarray, first_row: int, n: int, k: int, value: bool) -> tuple:
    """(row, column) of the k-th entry equal to ``value`` of ``mask[first_row:, :n]`` in
    row-major order, rows counted from 0: ``divmod(np.flatnonzero(mask[first_row:, :n]
    == value)[k], n)`` without making the index list; (-1, -1) if there is none."""
    for i in range(first_row, mask.shape[0]):
        c = 0
        for j in range(n):
            c += mask[i, j] == value
        if k < c:
            for j in range(n):
                if mask[i, j] == value:
                    if k == 0:
                        return i - first_row, j
                    k -= 1
        k -= c
    return -1, -1
