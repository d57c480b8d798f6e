"""Fixtures of the studies tests."""

from __future__ import annotations

import pytest
from study_data import tiny_design_dict

from evbots.studies.design import design_from_dict


@pytest.fixture
def tiny():
    return design_from_dict(tiny_design_dict())
