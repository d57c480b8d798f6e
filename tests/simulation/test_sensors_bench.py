"""Smoke test of the sensing benchmark (tiny budget; the numbers are not checked)."""

from __future__ import annotations

import numpy as np

from evbots.simulation.geometry import disc_overlaps_walls
from evbots.simulation.sensors.bench import bench_sensing, random_walk_states
from evbots.worlds import load_world


def test_bench_sensing_reports_both_rates_and_agreement():
    r = bench_sensing("train1", n_games=2, steps=3, seed=1, reference_steps=1)
    assert r["world"] == "train1" and r["robots"] == 4
    assert r["reference"]["robot_steps"] == 8 and r["fast"]["robot_steps"] == 24
    assert r["reference"]["robot_steps_per_s"] > 0 and r["fast"]["robot_steps_per_s"] > 0
    assert r["max_abs_diff"] <= 1e-9
    assert r["speedup"] > 0 and r["compile_s"] >= 0


def test_random_walk_keeps_robots_clear_of_walls_and_is_seeded():
    w = load_world("train2")
    a, ga = random_walk_states(w, 3, 20, np.random.default_rng(4))
    b, gb = random_walk_states(w, 3, 20, np.random.default_rng(4))
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(ga, gb)
    for x, y, _ in a.reshape(-1, 3):
        assert not disc_overlaps_walls(w.walls, w.cell_size, x, y, 3.0)
    assert np.abs(np.diff(a[:, :, :, :2], axis=0)).max() > 0  # robots do move
