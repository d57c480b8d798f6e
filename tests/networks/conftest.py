"""Fixtures of the network tests."""

from __future__ import annotations

import pytest
from network_cases import mixed_population

from evbots.networks import Network


@pytest.fixture
def population() -> list[Network]:
    """Seven networks: every unit type, delays, feedback, sizes 9 to 23 neurons."""
    return mixed_population(11)
