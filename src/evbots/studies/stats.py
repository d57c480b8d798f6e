"""Statistics across seeds, all from SciPy (no statistic is written by hand here).

* :func:`mean_ci`: the across-seed mean with a 95 % bootstrap confidence interval
  (:func:`scipy.stats.bootstrap`, BCa, 9,999 resamples, a fixed seed so a report is
  reproducible; the percentile method where BCa is undefined; no interval for one seed,
  and the single value as the interval when every seed gives the same value).
* :func:`paired_test`: a paired sign-flip permutation test of mean differences
  (:func:`scipy.stats.permutation_test`, ``permutation_type="samples"``; exact for up to
  2^13 sign patterns). Runs of one seed of every condition share their initial
  population (5.3.3), so conditions are compared seed by seed.
* :func:`adjust`: Benjamini-Hochberg false discovery rate control over a report's tests
  (:func:`scipy.stats.false_discovery_control`).
* :func:`trend`: Spearman's rank correlation (:func:`scipy.stats.spearmanr`).
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from typing import Any

import numpy as np
from scipy import stats

__all__ = ["mean_ci", "paired_test", "rise_test", "adjust", "trend", "quartiles",
           "BOOTSTRAP_SEED"]

BOOTSTRAP_SEED = 20030
RESAMPLES = 9999


def mean_ci(values: Sequence[float]) -> tuple[float | None, list[float] | None]:
    """(mean, [low, high]) of ``values`` with a 95 % bootstrap interval."""
    x = np.asarray(values, dtype=float)
    if x.size == 0:
        return None, None
    mean = float(np.mean(x))
    if x.size < 2:
        return mean, None
    if np.all(x == x[0]):
        return mean, [mean, mean]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for method in ("BCa", "percentile"):
            res = stats.bootstrap((x,), np.mean, confidence_level=0.95,
                                  n_resamples=RESAMPLES, method=method,
                                  rng=np.random.default_rng(BOOTSTRAP_SEED))
            lo, hi = res.confidence_interval
            if np.isfinite(lo) and np.isfinite(hi):
                return mean, [float(lo), float(hi)]
    return mean, None  # pragma: no cover - percentile intervals are always finite


def _mean_stat(d: np.ndarray, axis: int = -1) -> np.ndarray:
    return np.mean(d, axis=axis)


def paired_test(differences: Sequence[float]) -> dict[str, Any]:
    """Two-sided sign-flip permutation test that the mean paired difference is 0.

    Returns ``{"n", "difference"`` (mean), ``"p"``, ``"effect_size"`` (Cohen's d_z: the
    mean difference over its standard deviation, None where that is 0)``}``.
    """
    d = np.asarray(differences, dtype=float)
    out: dict[str, Any] = {"n": int(d.size), "difference": float(np.mean(d)) if d.size else None,
                           "p": None, "effect_size": None}
    if d.size < 2:
        return out
    sd = float(np.std(d, ddof=1))
    out["effect_size"] = float(np.mean(d)) / sd if sd > 0 else None
    if np.all(d == 0):
        out["p"] = 1.0
        return out
    res = stats.permutation_test((d,), _mean_stat, permutation_type="samples",
                                 alternative="two-sided", n_resamples=RESAMPLES,
                                 vectorized=True, rng=np.random.default_rng(BOOTSTRAP_SEED))
    out["p"] = float(res.pvalue)
    return out


def adjust(pvalues: Sequence[float | None]) -> list[float | None]:
    """Benjamini-Hochberg adjusted p-values (None stays None)."""
    idx = [i for i, p in enumerate(pvalues) if p is not None]
    out: list[float | None] = [None] * len(pvalues)
    if idx:
        adj = stats.false_discovery_control([pvalues[i] for i in idx], method="bh")
        for i, a in zip(idx, adj, strict=True):
            out[i] = float(a)
    return out


def rise_test(differences: Sequence[float]) -> dict[str, Any]:
    """One-sided Wilcoxon signed-rank test that paired differences (later minus earlier)
    are above 0 (scipy.stats.wilcoxon, alternative="greater"; exact for small samples).

    Returns ``{"n", "rising"`` (how many differences are above 0), ``"p"`` (None for fewer
    than two differences; 1.0 when all are 0)``}``.
    """
    d = np.asarray(differences, dtype=float)
    out: dict[str, Any] = {"n": int(d.size), "rising": int(np.sum(d > 0)), "p": None}
    if d.size >= 2:
        out["p"] = (float(stats.wilcoxon(d, alternative="greater").pvalue)
                    if np.any(d != 0) else 1.0)
    return out


def trend(x: Sequence[float], y: Sequence[float]) -> dict[str, Any]:
    """Spearman's rho and its p-value, floats (both None when either side is constant)."""
    if len(x) < 3 or len(set(x)) < 2 or len(set(y)) < 2:
        return {"rho": None, "p": None}
    res = stats.spearmanr(x, y)
    return {"rho": float(res.statistic), "p": float(res.pvalue)}


def quartiles(values: np.ndarray, axis: int = 0) -> np.ndarray:
    """The 25th, 50th and 75th percentiles along ``axis`` (rows: q25, median, q75)."""
    return np.percentile(values, [25, 50, 75], axis=axis)
