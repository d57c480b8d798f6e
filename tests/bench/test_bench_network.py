"""Smoke test of the network benchmark (tiny budget; speed itself is not tested)."""

from __future__ import annotations

from evbots.bench.network import bench_network


def test_bench_network_reports_both_engines_and_their_agreement():
    r = bench_network(seconds_budget=0.05, n_networks=2, robots_per_network=3)
    assert r["robots"] == 6 and r["networks"] == 2 and r["agree"] is True
    for key in ("reference", "fast", "fast_serial"):
        assert r[key]["robot_steps_per_s"] > 0
    assert r["speedup"] == r["fast"]["robot_steps_per_s"] / r["reference"]["robot_steps_per_s"]
    assert 6800 < r["mean_weights"] < 7500
