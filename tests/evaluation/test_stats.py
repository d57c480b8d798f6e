"""Wilson intervals and per-world records (docs/evaluation.md)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.stats import binomtest

from evbots.evaluation.stats import DRAW, LOSS, WIN, outcome_record, wilson_interval

CASES = [(k, n) for n in (1, 2, 3, 5, 10, 17, 40, 100, 240, 1000)
         for k in sorted({0, 1, n // 3, n // 2, n - 1, n})]


@pytest.mark.parametrize("k, n", CASES)
def test_wilson_matches_scipy_including_0_and_n(k: int, n: int) -> None:
    ci = binomtest(k, n).proportion_ci(method="wilson")
    lo, hi = wilson_interval(k, n)
    assert lo == pytest.approx(ci.low, abs=1e-12)
    assert hi == pytest.approx(ci.high, abs=1e-12)


def test_wilson_matches_scipy_on_every_k_of_240() -> None:
    for k in range(241):
        ci = binomtest(k, 240).proportion_ci(method="wilson")
        assert wilson_interval(k, 240) == pytest.approx((ci.low, ci.high), abs=1e-12)


def test_wilson_ends_are_exact_at_0_and_n() -> None:
    assert wilson_interval(0, 240)[0] == 0.0
    assert wilson_interval(240, 240)[1] == 1.0
    assert wilson_interval(0, 0) == (0.0, 1.0)


@pytest.mark.parametrize("k, n", [(-1, 5), (6, 5), (0, -1)])
def test_wilson_rejects_impossible_counts(k: int, n: int) -> None:
    with pytest.raises(ValueError):
        wilson_interval(k, n)


def test_outcome_record_counts_and_intervals() -> None:
    outcomes = [WIN] * 103 + [LOSS] * 89 + [DRAW] * 48  # the dissertation's gen-450 result
    r = outcome_record(np.array(outcomes))
    assert (r["games"], r["wins"], r["losses"], r["draws"]) == (240, 103, 89, 48)
    assert r["wins_ci95"] == list(wilson_interval(103, 240))
    assert r["losses_ci95"] == list(wilson_interval(89, 240))
    assert r["draws_ci95"] == list(wilson_interval(48, 240))
    assert set(r) == {"games", "wins", "losses", "draws", "wins_ci95", "losses_ci95",
                      "draws_ci95"}


def test_outcome_record_rejects_unknown_codes() -> None:
    with pytest.raises(ValueError):
        outcome_record([1, 2])
