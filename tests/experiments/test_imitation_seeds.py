"""The Fig 3.4 seed study's statistics (examples/imitation_seeds.py; docs/chapter3.md)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "imitation_seeds.py"


@pytest.fixture(scope="module")
def study():
    spec = importlib.util.spec_from_file_location("imitation_seeds", EXAMPLE)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _summary(rule, rnd, trained):
    worlds = ("empty", "maze")
    return {
        "distance": {
            c: {w: {"mean": v + 10 * i, "std": 0.0} for i, w in enumerate(worlds)}
            for c, v in (("rule_based", rule), ("random", rnd), ("trained", trained))
        },
        "immobilised_fraction": {
            c: {w: 0.5 for w in worlds} for c in ("rule_based", "random", "trained")
        },
        "training_error": [1.0, 0.1],
    }


def test_t_interval_is_the_student_t_half_width(study):
    mean, half = study.t_interval(np.array([1.0, 2.0, 3.0]))
    assert mean == 2.0 and half == pytest.approx(4.302653 * 1.0 / np.sqrt(3), rel=1e-6)


def test_report_gives_ratio_margin_and_order_over_seeds(study):
    rep = study.report([_summary(100, 50, 95), _summary(110, 60, 100), _summary(90, 40, 92)])
    maze = rep["worlds"]["maze"]
    assert rep["seeds"] == 3
    assert maze["distance"]["trained"][0] == pytest.approx(105.666666, rel=1e-6)
    assert maze["trained_over_rule"] == pytest.approx(317 / 330)
    assert maze["trained_minus_0.9_rule"][0] == pytest.approx(317 / 3 - 0.9 * 110)
    assert maze["order"] == ["rule_based", "trained", "random"]
    lo, hi = maze["trained_over_rule_bootstrap_95"]
    assert 92 / 90 >= hi >= lo >= 100 / 110
    assert maze["immobilised"]["random"] == 0.5
