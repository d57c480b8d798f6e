"""The generation breakdown of ``evbots bench`` (tiny runs; speed itself is not tested)."""

from __future__ import annotations

import numba

from evbots.bench import parts as bench_parts
from evbots.bench.parts import PARTS, generation_figures, instrument, load_warning, one_thread
from evbots.evolution.config import preset


def test_load_warning_only_when_the_load_is_above_the_core_count():
    assert load_warning((1.9, 0.0, 0.0), cores=2) is None
    assert load_warning((2.0, 0.0, 0.0), cores=2) is None
    msg = load_warning((5.25, 1.0, 1.0), cores=2)
    assert msg is not None and "5.25" in msg and "2 cores" in msg


def test_instrument_times_the_engine_functions_and_puts_them_back():
    import evbots.game.stepper as engine
    import evbots.game.thinking as thinking
    from evbots.controllers.registry import NamedController

    before = (engine.sense_inputs_batch, engine.move_games_kernel, thinking.step_population,
              NamedController.__dict__["act_batch"])
    acc: dict[str, float] = {}
    with instrument(acc):
        assert engine.sense_inputs_batch is not before[0]
        assert engine.sense_inputs_batch.__wrapped__ is before[0]
        assert NamedController.__dict__["act_batch"] is not before[3]
    after = (engine.sense_inputs_batch, engine.move_games_kernel, thinking.step_population,
             NamedController.__dict__["act_batch"])
    assert after == before
    assert set(acc) == {part for _, _, part in bench_parts.PATCHES}


def test_one_thread_limits_numba_and_restores_the_count():
    before = numba.get_num_threads()
    with one_thread():
        assert numba.get_num_threads() == 1
    assert numba.get_num_threads() == before


def test_generation_figures_report_every_part_of_a_small_generation():
    cfg = preset("population1").model_copy(update={"population_size": 8, "max_steps": 12})
    out = generation_figures(repeats=1, config=cfg)
    assert out["population"] == 8 and out["max_steps"] == 12
    assert set(out["breakdown"]) == {*PARTS, "writes_wall", "writes_all"}
    b = out["breakdown"]
    # every part the engine runs in a network-against-network generation was timed
    for part in ("sense", "network", "motion", "packing", "GA", "mutation", "writes"):
        assert b[part] > 0.0, part
    assert b["controllers"] == 0.0  # no named controller plays in population1
    assert b["mutation"] <= b["GA"]
    assert b["writes_all"] >= b["writes"]  # the background thread's checkpoint added
    assert abs(sum(out["breakdown_share"][p] for p in
                   ("sense", "network", "controllers", "motion", "packing", "glue", "GA"))
               - 1.0) < 1e-9
    # the critical path between two generations' games: GA, packing, the run thread's
    # share of the writes (the background writer's CPU is in writes_all, not here)
    assert out["between_generations"] == b["GA"] + b["packing"] + b["writes"]
    assert out["run_thread_seconds"] == out["breakdown_total"] + b["probe"] + b["writes"]
    assert out["between_generations_share"] == \
        out["between_generations"] / out["run_thread_seconds"]
    assert 0.0 < out["between_generations_share"] < 1.0
    assert out["cpu_seconds_1_thread"] > 0.0 and out["threads"] == numba.get_num_threads()
    assert len(out["load_average"]) == 3


def test_bench_table_shows_the_one_thread_breakdown_and_the_load_warning():
    from rich.console import Console

    from evbots.cli.summary import print_bench

    report = {"threads": 2, "warnings": ["machine loaded: load average 5.00 on 2 cores"],
              "generation": {"seconds": 0.3, "speedup_vs_dissertation": 15000.0,
                             "threads": 2, "cpu_seconds_1_thread": 0.35,
                             "breakdown": {"sense": 0.142, "network": 0.146,
                                           "writes_wall": 0.014},
                             "between_generations": 0.0213,
                             "between_generations_share": 0.0871}}
    console = Console(record=True, width=200)
    print_bench(report, console)
    text = console.export_text()
    assert "0.350" in text and "sense 142" in text and "network 146" in text
    assert "writes_wall" not in text
    assert "8.7 %" in text and "21.3 ms" in text
    assert "warning: machine loaded: load average 5.00 on 2 cores" in text
