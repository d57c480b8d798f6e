"""Smoke test of the motion benchmark with a tiny budget (docs/speed.md): shape and agreement."""

from __future__ import annotations

import importlib.util
from pathlib import Path

_spec = importlib.util.spec_from_file_location(
    "speed_motion", Path(__file__).resolve().parents[2] / "tools" / "speed_motion.py")
_tool = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_tool)
bench_motion = _tool.bench_motion


def test_bench_motion_reports_rates_and_twins_agree_on_the_same_work() -> None:
    r = bench_motion("train1", n_games=4, steps=3, seed=1, fast_repeats=1, min_fast_s=0.0)
    assert r["world"] == "train1" and r["n_games"] == 4 and r["steps"] == 3
    assert r["agree"] is True
    for key in ("reference", "fast", "fast_serial"):
        assert r[key]["robot_steps"] == 4 * 4 * 3
        assert r[key]["robot_steps_per_s"] > 0
    assert r["speedup"] == r["fast"]["robot_steps_per_s"] / r["reference"]["robot_steps_per_s"]
    assert r["compile_s"] >= 0
