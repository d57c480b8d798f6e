"""step_together (evbots.evolution.together): several runs advanced in one engine call per
generation give each run the records and checkpoint bytes it gets alone."""

from __future__ import annotations

import dataclasses

import numpy as np

from evbots.evolution.checkpoint import encode_checkpoint
from evbots.evolution.config import preset
from evbots.evolution.run import Evolution, genome_ops_for
from evbots.evolution.together import step_together
from evbots.game import types as game_types
from evbots.game.engine import play_games


def _configs():
    base = preset("population4").model_copy(update={"population_size": 8, "max_steps": 40})
    protect = base.mutation.model_copy(update={"protect_inactive": True})
    return [base.model_copy(update={"seed": 5}),
            base.model_copy(update={"seed": 6, "tournaments_per_generation": 3}),
            base.model_copy(update={"seed": 9, "population_size": 6, "mutation": protect})]


def _run(config):
    ops = genome_ops_for(config)
    return Evolution(config, ops, Evolution.initial_state(config, ops))


def _same_record(a, b) -> None:
    for f in dataclasses.fields(a):
        if f.name in ("seconds", "population"):
            continue
        x, y = getattr(a, f.name), getattr(b, f.name)
        if isinstance(x, np.ndarray):
            assert np.array_equal(x, y), f.name
        else:
            assert x == y, f.name


def test_runs_stepped_together_equal_runs_stepped_alone(monkeypatch):
    calls = []
    real = game_types.play_batch

    def counting(play_fn, networks, batch):
        calls.append(batch.n_games)
        return real(play_fn, networks, batch)

    monkeypatch.setattr(game_types, "play_batch", counting)
    alone = [_run(c) for c in _configs()]
    together = [_run(c) for c in _configs()]
    for _ in range(3):
        solo = [evo.step(play_games) for evo in alone]
        calls.clear()
        joint = step_together(together, play_games)
        # one call for the runs without activity records, one for the one with them
        assert sorted(calls) == [12, 16 + 48]
        for a, b in zip(solo, joint, strict=True):
            _same_record(a, b)
    for a, b in zip(alone, together, strict=True):
        assert encode_checkpoint(a.state, a.ops) == encode_checkpoint(b.state, b.ops)
    assert solo[0].fitness.max() > solo[0].fitness.min()
