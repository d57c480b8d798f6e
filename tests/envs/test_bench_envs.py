"""Smoke test of the ``envs`` benchmark section (tiny budget; speed itself is not tested)."""

from __future__ import annotations

from evbots.bench import SECTIONS, bench_envs


def test_the_envs_section_reports_the_vector_and_the_engine_step():
    r = bench_envs(n_games=4, steps=6)
    assert SECTIONS["envs"] is bench_envs
    assert r["games"] == 4 and r["steps"] == 6
    for key in ("engine_step_ms", "opponent_think_ms", "vector_step_ms"):
        assert r[key] > 0
    assert r["vector_over_engine"] == r["vector_step_ms"] / r["engine_step_ms"]
