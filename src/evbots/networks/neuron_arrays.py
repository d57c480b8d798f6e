"""A neuron's place put into or taken out of a network's arrays, by slices and block
copies: what :func:`evbots.networks.mutation.insert_neuron` and
:func:`~evbots.networks.mutation.delete_neuron` do to the weights, the masks and the
per-neuron arrays (M_s, 4.5.3; docs/networks.md)."""

from __future__ import annotations

import numpy as np

__all__ = ["deleted", "inserted", "spread", "squeeze"]


def spread(a: np.ndarray, p: int) -> np.ndarray:
    """An (n, n + 1) neuron array grown to (n + 1, n + 2) with a zero row and column at p
    (the bias column stays last), by block copies (fancy indexing
    with ``np.ix_`` cost most of a mutation)."""
    n = a.shape[0]
    out = np.zeros((n + 1, n + 2), dtype=a.dtype)
    out[:p, :p] = a[:p, :p]
    out[:p, p + 1:] = a[:p, p:]
    out[p + 1:, :p] = a[p:, :p]
    out[p + 1:, p + 1:] = a[p:, p:]
    return out


def squeeze(a: np.ndarray, r: int) -> np.ndarray:
    """An (n, n + 1) neuron array without row and column r (the bias column stays last)."""
    n = a.shape[0]
    out = np.empty((n - 1, n), dtype=a.dtype)
    out[:r, :r] = a[:r, :r]
    out[:r, r:] = a[:r, r + 1:]
    out[r:, :r] = a[r + 1:, :r]
    out[r:, r:] = a[r + 1:, r + 1:]
    return out


def inserted(a: np.ndarray, p: int, value: int) -> np.ndarray:
    """``np.insert(a, p, value)`` for a 1-d array (by slices: a fifth of the cost)."""
    return np.concatenate((a[:p], np.array([value], dtype=a.dtype), a[p:]))


def deleted(a: np.ndarray, r: int) -> np.ndarray:
    """``np.delete(a, r)`` for a 1-d array (by slices)."""
    return np.concatenate((a[:r], a[r + 1:]))
