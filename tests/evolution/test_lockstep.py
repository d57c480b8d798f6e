"""Several runs in one engine call (evbots.evolution.lockstep, run.advance_runs): each run's
records, checkpoint and files are the bytes it gets alone, with worlds that differ between
the runs, a hall of fame, activity records, runs of other lengths and resumed runs."""

from __future__ import annotations

import dataclasses
import sqlite3

import numpy as np

from engine_calls import count_engine_calls
from evbots.evolution.checkpoint import encode_checkpoint
from evbots.evolution.config import preset
from evbots.evolution.lockstep import merged_networks, shifted, spans, step_together
from evbots.evolution.run import Evolution, RunTarget, advance_runs, evolve, genome_ops_for
from evbots.evolution.rundb import DB_NAME, TIMING_COLUMNS
from evbots.game.engine import play_games


def _base(**more):
    return preset("population4-sees").model_copy(update={
        "population_size": 4, "max_steps": 20, "network": preset("population4-sees").network
        .model_copy(update={"n_internal": 3}), **more})


def _configs():
    """Two seeds in the same world sequence moving at different paces (threshold 0: a
    move after every ``min_stay`` generations), one with three tournaments, one with a
    hall of fame, and one with activity records (another engine call)."""
    hof = _base().hall_of_fame.model_copy(update={"size": 2, "interval": 1})
    protect = _base().mutation.model_copy(update={"protect_inactive": True})
    return [_base(seed=5, threshold=0.0, min_stay=1),
            _base(seed=6, threshold=0.0, min_stay=2, tournaments_per_generation=3),
            _base(seed=7, hall_of_fame=hof),
            _base(seed=8, mutation=protect)]


def _evolution(config):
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


def test_merged_networks_and_spans_number_each_run_after_the_ones_before():
    nets, offsets = merged_networks([("a", "b"), ("c",), ("d", "e", "f")])
    assert nets == ("a", "b", "c", "d", "e", "f") and offsets == [0, 2, 3]
    assert spans([1, 3, 0, 2]) == [(0, 1), (1, 4), (4, 4), (4, 6)]
    batch = _evolution(_base(seed=5)).ask()[0]
    assert shifted(batch, 0) is batch
    moved = shifted(batch, 10)
    assert np.array_equal(moved.red_net, batch.red_net + 10)
    assert np.array_equal(moved.green_net, batch.green_net + 10)
    assert np.array_equal(moved.seeds, batch.seeds) and moved.placement is batch.placement


def test_runs_stepped_together_equal_runs_stepped_alone(monkeypatch):
    """Also in the generations where the first two runs are in different worlds (then
    their games are played in calls of their own) and once the hall of fame plays."""
    calls = count_engine_calls(monkeypatch)
    alone = [_evolution(c) for c in _configs()]
    together = [_evolution(c) for c in _configs()]
    worlds = []
    for _ in range(4):
        solo = [evo.step(play_games) for evo in alone]
        worlds.append((solo[0].world, solo[1].world))
        calls.clear()
        joint = step_together(together, play_games)
        for a, b in zip(solo, joint, strict=True):
            _same_record(a, b)
        # runs 0-2 in one world share a call; run 3 records activity: a call of its own
        hall = 8 if together[2].state.generation > 1 else 0
        if solo[0].world == solo[1].world:
            assert sorted(calls) == [8, 8 + 24 + 8 + hall]
        else:
            assert sorted(calls) == sorted([8, 8, 24 + 8 + hall] if solo[1].world ==
                                           solo[2].world else [8, 8, 8 + hall, 24])
    assert worlds[0] == ("train1", "train1") and worlds[1] == ("train2", "train1")
    assert worlds[3] == ("train4", "train2")
    for a, b in zip(alone, together, strict=True):
        assert encode_checkpoint(a.state, a.ops) == encode_checkpoint(b.state, b.ops)
    assert len(together[2].state.hall) == 2
    assert solo[0].fitness.max() > solo[0].fitness.min()


def _tables(run_dir) -> dict[str, list]:
    con = sqlite3.connect(run_dir / DB_NAME)
    out = {}
    for (table,) in con.execute("SELECT name FROM sqlite_master WHERE type = 'table'"):
        cols = [r[1] for r in con.execute(f"PRAGMA table_info({table})")
                if r[1] not in TIMING_COLUMNS]
        out[table] = con.execute(f"SELECT {', '.join(cols)} FROM {table} "
                                 "ORDER BY 1, 2").fetchall()
    con.close()
    return out


def _files(run_dir) -> dict[str, bytes]:
    return {str(p.relative_to(run_dir)): p.read_bytes() for p in sorted(run_dir.rglob("*"))
            if p.is_file() and not p.name.startswith((DB_NAME, "."))}


def _same_run(a, b) -> None:
    ta, tb = _tables(a), _tables(b)
    assert ta == tb and len(ta["generations"]) > 0
    fa, fb = _files(a), _files(b)
    assert fa == fb and "checkpoint.bin" in fa and "config.json" in fa


def test_runs_advanced_together_write_the_files_of_each_run_alone(tmp_path, monkeypatch):
    """Runs of other lengths too: a run at its target drops out, the others go on."""
    configs = _configs()
    lengths = [4, 3, 4, 2]
    for k, (c, n) in enumerate(zip(configs, lengths, strict=True)):
        evolve(c, tmp_path / f"alone{k}", play_games, generations=n, quiet=True)
    calls = count_engine_calls(monkeypatch)
    states = advance_runs([RunTarget(tmp_path / f"together{k}", n, c) for k, (c, n) in
                           enumerate(zip(configs, lengths, strict=True))], play_games)
    assert [s.generation for s in states] == lengths
    assert len(calls) < sum(lengths)  # fewer engine calls than runs stepped alone
    for k in range(len(configs)):
        _same_run(tmp_path / f"alone{k}", tmp_path / f"together{k}")


def test_runs_resumed_together_equal_runs_played_uninterrupted(tmp_path):
    """Half the runs advanced together to generation 2 and then to 4 (resumed from their
    checkpoints, with one new run joining them) equal each run played to 4 alone."""
    configs = _configs()[:3]
    for k, c in enumerate(configs):
        evolve(c, tmp_path / f"alone{k}", play_games, generations=4, quiet=True)
    parts = [tmp_path / f"parts{k}" for k in range(3)]
    advance_runs([RunTarget(parts[0], 2, configs[0]), RunTarget(parts[1], 2, configs[1])],
                 play_games)
    advance_runs([RunTarget(parts[0], 4), RunTarget(parts[1], 4),
                  RunTarget(parts[2], 4, configs[2])], play_games)
    for k in range(3):
        _same_run(tmp_path / f"alone{k}", parts[k])
