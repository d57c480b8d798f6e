"""The ``precision`` section of ``evbots bench``: the exact and the fast precision's
generation 0 in alternate rounds (tiny runs; speed itself is not tested)."""

from __future__ import annotations

from evbots.bench import SECTIONS, bench_precision
from evbots.bench.options import _evolution
from evbots.bench.precision import CASES, TARGET_SECONDS, TARGET_SPEEDUP, precision_figures

TINY = {"population_size": 4, "max_steps": 15, "network": {"n_internal": 5}}


def test_the_cases_are_the_two_precisions():
    assert SECTIONS["precision"] is bench_precision
    assert set(CASES) == {"exact", "fast"}
    for name, over in CASES.items():
        assert _evolution(over, TINY).config.simulation.precision == name


def test_both_precisions_are_timed_in_every_round_and_shown_with_the_target():
    from rich.console import Console

    from evbots.cli.summary import print_bench

    out = precision_figures(repeats=2, base=TINY)
    assert set(out["cases"]) == set(CASES)
    assert (out["target_seconds"], out["target_speedup"]) == (TARGET_SECONDS, TARGET_SPEEDUP)
    for c in out["cases"].values():
        cpu = c["cpu_seconds_1_thread"]
        assert len(cpu["each"]) == len(c["seconds"]["each"]) == 2
        assert 0 < cpu["min"] <= cpu["median"]
    console = Console(record=True, width=250)
    print_bench({"precision": out}, console=console)
    text = console.export_text()
    assert "one generation, 1 thread, exact / fast (CPU s)" in text
    assert f"{out['speedup_1_thread']:.2f}x" in text
