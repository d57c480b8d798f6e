"""Evolution driven by the real engine: identical whatever the thread count, and a resumed
run equals an uninterrupted one (docs/limits.md, issue 4)."""

from __future__ import annotations

import sqlite3

import numba
import pytest

from evbots.evolution.config import preset
from evbots.evolution.run import evolve, resume
from evbots.game.engine import play_games


def _small(generations: int):
    return preset("population4").model_copy(update={
        "generations": generations, "population_size": 8, "max_steps": 40, "seed": 5,
        "snapshot_interval": 2})


def _rows(run_dir):
    con = sqlite3.connect(run_dir / "run.sqlite")
    cols = [r[1] for r in con.execute("PRAGMA table_info(generations)") if r[1] != "seconds"]
    gens = con.execute(f"SELECT {', '.join(cols)} FROM generations ORDER BY generation"
                       ).fetchall()
    inds = con.execute("SELECT * FROM individuals ORDER BY generation, idx").fetchall()
    best = con.execute("SELECT * FROM best_genomes ORDER BY generation").fetchall()
    con.close()
    return gens, inds, best


@pytest.mark.slow
def test_same_seed_gives_identical_databases_with_one_or_two_threads(tmp_path):
    before = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        evolve(_small(4), tmp_path / "one", play_games, quiet=True)
        numba.set_num_threads(min(2, numba.config.NUMBA_NUM_THREADS))
        evolve(_small(4), tmp_path / "two", play_games, quiet=True)
    finally:
        numba.set_num_threads(before)
    a, b = _rows(tmp_path / "one"), _rows(tmp_path / "two")
    assert len(a[0]) == 4 and a == b
    assert (tmp_path / "one" / "checkpoint.bin").read_bytes() == \
        (tmp_path / "two" / "checkpoint.bin").read_bytes()


@pytest.mark.slow
def test_evolve_then_resume_equals_an_uninterrupted_run_with_the_real_engine(tmp_path):
    evolve(_small(4), tmp_path / "whole", play_games, quiet=True)
    evolve(_small(4), tmp_path / "split", play_games, generations=2, quiet=True)
    resume(tmp_path / "split", play_games, 4, quiet=True)  # evolve wrote 2 as its length
    assert _rows(tmp_path / "whole") == _rows(tmp_path / "split")
    assert (tmp_path / "whole" / "checkpoint.bin").read_bytes() == \
        (tmp_path / "split" / "checkpoint.bin").read_bytes()


def test_a_different_seed_gives_a_different_history(tmp_path):
    evolve(_small(2), tmp_path / "a", play_games, quiet=True)
    evolve(_small(2).model_copy(update={"seed": 6}), tmp_path / "b", play_games, quiet=True)
    assert _rows(tmp_path / "a")[1] != _rows(tmp_path / "b")[1]
