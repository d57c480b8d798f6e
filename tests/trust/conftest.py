"""Fixtures of the trust tests: the fake engine of the evolution tests (tiny, fast)."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parents[1] / "evolution"))


@pytest.fixture
def fake_engine(monkeypatch):
    """The real command line with the fake game engine of tests/evolution/evo_fakes.py."""
    from evo_fakes import fake_play

    import evbots.game.engine

    monkeypatch.setattr(evbots.game.engine, "play_games", fake_play)
    return fake_play


@pytest.fixture
def tiny(tmp_path):
    """A tiny population-3 config file (6 individuals, 4 generations, small networks)."""
    path = tmp_path / "tiny.toml"
    path.write_text('preset = "population3-sees"\npopulation_size = 6\ngenerations = 4\n'
                    "[network]\nn_internal = 4\n")
    return path
