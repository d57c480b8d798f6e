"""Statistics of the chapter-6 evaluation tournaments (6.1, Fig 6.2-6.4; docs/evaluation.md).

The dissertation reports wins, losses and draws of 240-game tournaments with 95 %
confidence intervals; evbots uses the Wilson score interval (Newcombe 1998, method 3), which
behaves well at 0 and n, where the normal approximation collapses to a point.

A per-world record, from the evaluated controller's (CTRL's) side:

================  =============  ===========================================
key               type           meaning
================  =============  ===========================================
``games``         int            games played (240 in a standard tournament)
``wins``          int            games CTRL's team won
``losses``        int            games the opponent won
``draws``         int            games that reached the time limit
``wins_ci95``     [low, high]    Wilson 95 % interval on wins / games
``losses_ci95``   [low, high]    the same for losses
``draws_ci95``    [low, high]    the same for draws
================  =============  ===========================================
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = ["Z95", "wilson_interval", "outcome_record", "WIN", "LOSS", "DRAW"]

#: Two-sided 95 % standard-normal quantile, Phi^-1(0.975).
Z95 = 1.959963984540054
#: Outcome codes from the evaluated controller's side.
WIN, LOSS, DRAW = 1, -1, 0


def wilson_interval(k: int, n: int, z: float = Z95) -> tuple[float, float]:
    """Wilson score interval on the proportion ``k / n`` (95 % by default).

    The same formula as ``scipy.stats.binomtest(k, n).proportion_ci(method="wilson")``
    (Newcombe 1998): centre ``(k + z^2/2) / (n + z^2)``, half-width
    ``z / (n + z^2) * sqrt(k (n - k) / n + z^2 / 4)``; the low end is exactly 0 when
    ``k = 0`` and the high end exactly 1 when ``k = n``. With ``n = 0`` nothing is known:
    ``(0, 1)``.

    Raises:
        ValueError: ``n < 0`` or ``k`` outside ``0..n``.
    """
    k, n = int(k), int(n)
    if n < 0 or not 0 <= k <= n:
        raise ValueError(f"need 0 <= k <= n, got k={k}, n={n}")
    if n == 0:
        return 0.0, 1.0
    p = k / n
    q = 1.0 - p
    denom = 2.0 * (n + z * z)
    center = (2.0 * n * p + z * z) / denom
    delta = z / denom * math.sqrt(4.0 * n * p * q + z * z)
    lo = 0.0 if k == 0 else center - delta
    hi = 1.0 if k == n else center + delta
    return max(0.0, lo), min(1.0, hi)


def outcome_record(outcomes: np.ndarray | list[int]) -> dict[str, Any]:
    """The per-world record (module table) of outcomes ``WIN`` / ``LOSS`` / ``DRAW``."""
    o = np.asarray(outcomes, dtype=np.int64).reshape(-1)
    if np.any((o < LOSS) | (o > WIN)):
        raise ValueError("outcomes must be 1 (win), -1 (loss) or 0 (draw)")
    n = int(o.size)
    wins, losses, draws = int((o == WIN).sum()), int((o == LOSS).sum()), int((o == DRAW).sum())
    return {
        "games": n, "wins": wins, "losses": losses, "draws": draws,
        "wins_ci95": list(wilson_interval(wins, n)),
        "losses_ci95": list(wilson_interval(losses, n)),
        "draws_ci95": list(wilson_interval(draws, n)),
    }
