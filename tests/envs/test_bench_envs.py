"""Smoke test of the ``envs`` benchmark section (tiny budget; speed itself is not tested)."""

from __future__ import annotations

from evbots.bench import SECTIONS, bench_envs


def test_the_envs_section_reports_the_vector_and_the_engine_step():
    r = bench_envs(n_games=4, steps=6, torch_repeats=0)
    assert SECTIONS["envs"] is bench_envs
    assert r["games"] == 4 and r["steps"] == 6
    for key in ("engine_step_ms", "opponent_think_ms", "vector_step_ms"):
        assert r[key] > 0
    assert r["vector_over_engine"] == r["vector_step_ms"] / r["engine_step_ms"]


def test_the_envs_section_measures_the_step_beside_torch_on_one_and_two_threads():
    import pytest

    pytest.importorskip("torch")
    from evbots.bench import bench_envs_beside_torch

    r = bench_envs_beside_torch(repeats=1, steps=35)
    assert set(r) == {"1_threads", "2_threads"}
    for t in r.values():
        assert t["plain_step_ms"] > 0 and t["torch_first_step_ms"] > 0
        assert t["speed_share"] == t["plain_step_ms"] / t["torch_first_step_ms"]
