"""The training options the fused engine serves (docs/speed.md) give the run of the step
loop: with sensor and motor noise (5.7) and with activity-based protection (7.3.4,
``mutation.protect_inactive``), a few generations played fused (the default) and played
step by step (``play_matches(fused=False)``) leave the same records and
checkpoints; and the fused path is the one the run takes."""

from __future__ import annotations

import numpy as np
import pytest

import evbots.game.engine as engine
import evbots.game.fused as fused
from evbots.evolution.checkpoint import encode_checkpoint
from evbots.evolution.config import config_from_dict
from evbots.evolution.run import Evolution, genome_ops_for

OPTIONS = {
    "noise": {"simulation": {"sensor_noise": 0.15, "motor_noise": 0.15}},
    "protection": {"mutation": {"protect_inactive": True, "activity_threshold": 0.01}},
}


def config(option):
    data = {
        "preset": "population4",
        "population_size": 8,
        "max_steps": 100,
        "seed": 5,
        "network": {"n_internal": 10},
        **OPTIONS[option],
    }
    return config_from_dict(data, "fused options test")


def run(cfg, generations):
    """``generations`` generations of ``cfg``: each one's ``row()`` without its wall-clock
    time, and the checkpoint the run would write after them."""
    ops = genome_ops_for(cfg)
    evo = Evolution(cfg, ops, Evolution.initial_state(cfg, ops))
    rows = []
    for _ in range(generations):
        row = evo.step(engine.play_games).row()
        del row["seconds"]
        rows.append(row)
    return rows, encode_checkpoint(evo.state, ops)


@pytest.fixture
def step_loop(monkeypatch):
    """Every game of the run played by the step loop."""
    inner = engine.play_matches

    def step_by_step(*args, **kw):
        kw["fused"] = False
        return inner(*args, **kw)

    monkeypatch.setattr(engine, "play_matches", step_by_step)


@pytest.fixture
def fused_calls(monkeypatch):
    calls = []
    inner = fused.run_fused

    def counted(*args, **kw):
        calls.append(1)
        return inner(*args, **kw)

    monkeypatch.setattr(fused, "run_fused", counted)
    return calls


@pytest.mark.parametrize("option", sorted(OPTIONS))
def test_a_run_with_the_option_is_fused_and_equals_the_step_loops_run(option, fused_calls, request):
    cfg = config(option)
    rows, checkpoint = run(cfg, 3)
    assert len(fused_calls) == 3  # one tournament a generation, each one compiled call
    request.getfixturevalue("step_loop")
    s_rows, s_checkpoint = run(cfg, 3)
    assert len(fused_calls) == 3  # the step loop's run made none
    assert rows == s_rows
    assert checkpoint == s_checkpoint
    if option == "protection":
        assert sum(r["protected_children"] for r in rows) > 0
        assert np.isfinite([r["inactive_share"] for r in rows if r["protected_children"]]).all()
