"""Fixtures of the evolution tests: the fake engine and fake genomes (see evo_fakes.py)."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))

from evo_fakes import FakeOps, fake_play  # noqa: E402

from evbots.evolution.config import EvolutionConfig  # noqa: E402


@pytest.fixture
def ops() -> FakeOps:
    return FakeOps()


@pytest.fixture
def play():
    return fake_play


@pytest.fixture
def config() -> EvolutionConfig:
    from evo_fakes import small_config

    return small_config()
