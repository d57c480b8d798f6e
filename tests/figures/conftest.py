"""Fixtures of the figure tests: tiny real runs (real engine, 10 individuals, a few
generations) and tournament records with scipy's Wilson intervals."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))

from fig_data import GENERATIONS, record  # noqa: E402


def _run(path: Path, **over) -> Path:
    import numba

    from evbots.evolution.config import config_from_dict
    from evbots.evolution.run import evolve
    from evbots.game.engine import play_games

    base = {"population_size": 10, "max_steps": 120, "snapshot_interval": 4,
            "network": {"n_internal": 6}}
    # one thread: ten games a call are too few for threads to pay, and the parallel
    # kernels' barriers crawl on a loaded machine (results do not depend on it)
    threads = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        evolve(config_from_dict({**base, **over}), path, play_games, quiet=True)
    finally:
        numba.set_num_threads(threads)
    return path


@pytest.fixture(scope="session")
def tiny_run(tmp_path_factory) -> Path:
    """An incremental population-4 run of 8 generations whose threshold (1 win, after one
    generation) makes it climb the training worlds, so the world panel has steps."""
    return _run(tmp_path_factory.mktemp("fig") / "run", preset="population4-sees", generations=8,
                threshold=1.0, min_stay=1, rolling_window=1)


@pytest.fixture(scope="session")
def single_world_run(tmp_path_factory) -> Path:
    """An all-in-one population-1 run (train7 only) of 3 generations."""
    return _run(tmp_path_factory.mktemp("fig") / "run1", preset="population1-sees", generations=3)


@pytest.fixture
def sweep_data() -> dict:
    """A Fig 6.3 file's object: 4 generations in the three test worlds."""
    return {"against": "kb", "generations": list(GENERATIONS),
            "worlds": {w: [record(10 + 20 * i + 5 * k, 130 - 15 * i) for i in range(4)]
                       for k, w in enumerate(("test1", "test2", "test3"))}}


@pytest.fixture
def final_data() -> dict:
    """A Fig 6.4 file's object: final generation 450 against 4 earlier ones in test3."""
    return {"world": "test3", "final_generation": 450, "generations": list(GENERATIONS),
            "records": [record(150 - 20 * i, 30 + 15 * i) for i in range(4)]}


@pytest.fixture
def populations_data() -> dict:
    """A Fig 6.2 comparison: two populations, three worlds each."""
    return {"populations": {p: {w: record(40 + 10 * j + 30 * i, 100 - 10 * j)
                                for j, w in enumerate(("test1", "test2", "test3"))}
                            for i, p in enumerate(("population1", "population4"))}}
