"""The ``options`` section of ``evbots bench``: noise and activity-based protection beside
the default, each case replaying its generation 0 in alternate rounds (tiny runs; speed
itself is not tested)."""

from __future__ import annotations

from evbots.bench import SECTIONS, bench_options
from evbots.bench.options import CASES, _evolution, _generation, option_figures
from evbots.game.engine import play_games

TINY = {"population_size": 4, "max_steps": 15, "network": {"n_internal": 5}}


def test_the_cases_are_the_default_noise_015_and_protect_inactive():
    assert SECTIONS["options"] is bench_options
    assert CASES["default"] == {}
    assert CASES["noise"] == {"simulation": {"sensor_noise": 0.15, "motor_noise": 0.15}}
    assert CASES["protection"] == {"mutation": {"protect_inactive": True}}
    for name, over in CASES.items():
        cfg = _evolution(over, TINY).config
        assert (
            cfg.simulation.sensor_noise
            == cfg.simulation.motor_noise
            == (0.15 if name == "noise" else 0.0)
        )
        assert cfg.mutation.protect_inactive is (name == "protection")


def test_a_timed_generation_leaves_the_run_at_generation_0_to_replay_the_same_games():
    evo = _evolution(CASES["noise"], TINY)
    state = evo.state
    _generation(evo, lambda: 0.0)
    assert evo.state is state and evo.state.generation == 0
    a, b = evo.step(play_games), (setattr(evo, "state", state), evo.step(play_games))[1]
    assert a.row() | {"seconds": 0} == b.row() | {"seconds": 0}


def test_every_case_is_timed_in_every_round_and_compared_with_its_rounds_default():
    out = option_figures(repeats=3, base=TINY)
    assert set(out["cases"]) == set(CASES)
    assert out["population"] == 4 and out["max_steps"] == 15 and out["target_ratio"] == 1.2
    for c in out["cases"].values():
        assert len(c["seconds_each"]) == len(c["cpu_seconds_1_thread_each"]) == 3
        assert c["seconds"] > 0 and c["cpu_seconds_1_thread"] > 0
    assert out["cases"]["default"]["ratio"] == out["cases"]["default"]["ratio_1_thread"] == 1.0


def test_the_table_shows_each_case_beside_the_default_with_the_target():
    from rich.console import Console

    from evbots.cli.summary import print_bench

    out = option_figures(repeats=1, base=TINY)
    console = Console(record=True, width=250)
    print_bench({"options": out}, console=console)
    text = console.export_text()
    for name in CASES:
        assert f"one generation, {name} (s)" in text
    ratio = out["cases"]["noise"]["ratio_1_thread"]
    assert f"{ratio:.2f}x default; target at most 1.2x" in text
