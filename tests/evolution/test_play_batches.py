"""play_batches (evbots.game.types): a generation's tournaments in one engine call, each
tournament's results the same as playing it alone, and a run the same as before."""

from __future__ import annotations

import sqlite3

import numpy as np
import pytest

from evbots.evolution import lockstep
from evbots.evolution.config import preset
from evbots.evolution.diagnostics import sensor_probe_for, with_commands
from evbots.evolution.run import Evolution, evolve, genome_ops_for
from evbots.game.engine import play_games
from evbots.game.types import (
    NO_CAPABILITIES,
    Engine,
    EngineCapabilities,
    capabilities_of,
    play_batch,
    play_batches,
)

FIELDS = ("winner", "steps", "displacement", "immobilised", "out_of_range",
          "out_of_range_graded", "blocked_share", "max_abs_command", "cells",
          "activity_min", "activity_max", "commands")


def _config(generations: int = 3, **more):
    return preset("population4").model_copy(update={
        "generations": generations, "population_size": 8, "max_steps": 40, "seed": 5,
        "tournaments_per_generation": 3, **more})


def _generation_batches(config):
    ops = genome_ops_for(config)
    evo = Evolution(config, ops, Evolution.initial_state(config, ops))
    batches = with_commands(play_games, sensor_probe_for(play_games), evo.ask())
    return evo.networks(), batches


def _same(a, b) -> None:
    for f in FIELDS:
        x, y = getattr(a, f), getattr(b, f)
        assert (x is None) == (y is None), f
        if x is not None:
            assert x.shape == y.shape and np.array_equal(x, y), f


def test_three_tournaments_in_one_call_equal_three_calls():
    config = _config()
    config = config.model_copy(update={"mutation": config.mutation.model_copy(
        update={"protect_inactive": True})})  # activity records too
    nets, batches = _generation_batches(config)
    assert len(batches) == 3 and all(b.record_commands and b.record_activity
                                     for b in batches)
    together = play_batches(play_games, nets, batches)
    alone = [play_batch(play_games, nets, b) for b in batches]
    for a, b in zip(together, alone, strict=True):
        _same(a, b)
    assert together[0].displacement.max() > 0.0


def _counting(per_game: bool):
    calls = []

    def engine(networks, world, placement, red_net, green_net, max_steps, seeds, *,
               options=None, commands=False):
        calls.append(np.shape(placement.robots))
        return play_games(networks, world, placement, red_net, green_net, max_steps, seeds,
                          options=options, commands=commands)

    if per_game:
        engine.capabilities = EngineCapabilities(per_game_placements=True)
    return engine, calls


@pytest.mark.parametrize("per_game, shapes", [(True, [(48, 4, 3)]),
                                              (False, [(4, 3)] * 3)])
def test_an_engine_takes_the_batches_together_only_when_marked(per_game, shapes):
    nets, batches = _generation_batches(_config())
    engine, calls = _counting(per_game)
    got = play_batches(engine, nets, batches)
    assert calls == shapes
    for a, b in zip(got, [play_batch(play_games, nets, b) for b in batches], strict=True):
        _same(a, b)


def _rows(run_dir):
    con = sqlite3.connect(run_dir / "run.sqlite")
    out = {}
    for (table,) in con.execute("SELECT name FROM sqlite_master WHERE type = 'table'"):
        cols = [r[1] for r in con.execute(f"PRAGMA table_info({table})")
                if not (table == "generations" and r[1] == "seconds")]
        out[table] = con.execute(f"SELECT {', '.join(cols)} FROM {table}").fetchall()
    con.close()
    return out


def test_a_three_tournament_run_equals_one_played_tournament_by_tournament(tmp_path,
                                                                          monkeypatch):
    evolve(_config(), tmp_path / "together", play_games, quiet=True)
    monkeypatch.setattr(lockstep, "play_batches", lambda fn, nets, batches: [
        play_batch(fn, nets, b) for b in batches])
    evolve(_config(), tmp_path / "alone", play_games, quiet=True)
    a, b = _rows(tmp_path / "together"), _rows(tmp_path / "alone")
    assert len(a["generations"]) == 3 and a == b
    assert (tmp_path / "together" / "checkpoint.bin").read_bytes() == \
        (tmp_path / "alone" / "checkpoint.bin").read_bytes()


def test_the_compiled_engine_declares_what_it_can_do_and_a_plain_function_nothing():
    from evbots.game.replay import probe_batch

    def plain(*args, **kwargs):
        return play_games(*args, **kwargs)

    assert isinstance(play_games, Engine) and not isinstance(plain, Engine)
    assert capabilities_of(play_games) == EngineCapabilities(
        records_commands=True, per_game_placements=True, sensor_probe=probe_batch)
    assert capabilities_of(plain) is NO_CAPABILITIES
    assert NO_CAPABILITIES == EngineCapabilities(False, False, None)


def test_capabilities_that_are_not_engine_capabilities_are_refused():
    def engine(*args, **kwargs):
        return play_games(*args, **kwargs)

    engine.capabilities = {"per_game_placements": True}
    with pytest.raises(TypeError, match="must be EngineCapabilities, got dict"):
        capabilities_of(engine)
