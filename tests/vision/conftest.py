"""Shared helpers of the vision tests: random scenes and simulator readings."""

from __future__ import annotations

import numpy as np
import pytest

from evbots.simulation.sensors.reduction import inputs_from_rays, rays_by_type
from evbots.simulation.sensors.video_compiled import observe
from evbots.vision.camera import placement_objects
from evbots.worlds import load_world, random_placement


def _sim_readings(world, robots, goals, observer):
    """The simulator's world-colour rays (5, 160) and team-view inputs (150,)."""
    x, y, h = robots[observer]
    d, k = observe(world, x, y, h, *placement_objects(robots, goals, observer))
    rays = rays_by_type(d, k, 60.0)
    return rays, inputs_from_rays(rays, observer % 2, 30, 60.0)


@pytest.fixture(scope="session")
def random_scenes():
    """24 random (world, robots, goals, observer) scenes in four built-in worlds."""
    rng = np.random.default_rng(20260)
    out = []
    for i in range(24):
        world = load_world(("test2", "test3", "train2", "train7")[i % 4])
        p = random_placement(world, rng)
        out.append((world, p.robots, p.goals, i % 4))
    return out


@pytest.fixture(scope="session")
def sim_readings():
    """``f(world, robots, goals, observer) -> (rays (5, 160), inputs (150,))`` of the
    simulator."""
    return _sim_readings
