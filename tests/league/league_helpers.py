"""Shared helpers of the league tests: small leagues with fast games (fixtures in conftest)."""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np
import pytest

from evbots.league import add_entrant
from evbots.networks.files import save_networks
from evbots.networks.initial import initial_network

PLUGIN = '''
import numpy as np
from evbots.controllers.user import Controller


class Forward(Controller):
    def act(self, inputs):
        return (1.0, 0.9)
'''

#: Short games in the small empty test world keep every league test fast.
FAST = {"worlds": ["test1"], "max_steps": 40}


def digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


@pytest.fixture
def nets_file(tmp_path: Path) -> Path:
    path = tmp_path / "nets.evb"
    save_networks(path, [initial_network(np.random.default_rng(k)) for k in range(2)])
    return path


@pytest.fixture
def plugin_file(tmp_path: Path) -> Path:
    path = tmp_path / "forward.py"
    path.write_text(PLUGIN)
    return path


def make_league(directory: Path, nets_file: Path, extra: tuple[tuple[str, str], ...] = ()
                ) -> Path:
    """A league of kb, random, idle and two unevolved networks (and ``extra``)."""
    for name, spec in (("kb", "kb"), ("random", "random"), ("idle", "idle"),
                       ("net0", f"{nets_file}#0"), ("net1", f"{nets_file}#1"), *extra):
        add_entrant(directory, name, spec)
    return directory
