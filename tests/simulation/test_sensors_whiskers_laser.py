"""Tactile whiskers (dissertation 3.2) and the laser range fan (dissertation 3.1.1)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from evbots.simulation.sensors import laser, laser_reference, whiskers, whiskers_reference
from evbots.simulation.sensors.fan import laser_angles
from evbots.worlds import load_world, random_placement
from evbots.worlds.world import World

NO_GOALS = np.zeros((1, 0, 2))


def wall_at_x(face: float, n: int = 100) -> World:
    walls = np.zeros((n, n), dtype=bool)
    walls[:, int(face):] = True
    return World("t", 1.0, walls)


@pytest.mark.parametrize(("gap", "front"), [(1.9, 1), (2.0, 1), (2.1, 0)])
def test_front_whisker_fires_within_two_inches_of_the_body_edge(gap, front):
    w = wall_at_x(60)
    poses = np.array([[[60.0 - 3.0 - gap, 50.0, 0.0]]])
    for f in (whiskers, whiskers_reference):
        out = f(w, poses, NO_GOALS)
        assert out.shape == (1, 1, 5) and out.dtype == np.int8
        assert out[0, 0, 2] == front
        # ±30° whiskers reach 5·cos 30° = 4.33 in along x: they fire iff 3 + gap <= 4.33
        assert out[0, 0, 1] == out[0, 0, 3] == int(3 + gap <= 5 * math.cos(math.pi / 6))
        assert out[0, 0, 0] == out[0, 0, 4] == int(3 + gap <= 5 * math.cos(math.pi / 3))


def test_whiskers_feel_other_robots_and_goals_but_not_the_robot_itself():
    w = World("open", 1.0, np.zeros((100, 100), dtype=bool))
    a = math.radians(60)
    poses = np.array([[[50.0, 50.0, 0.0], [50 + 7.5 * math.cos(a), 50 + 7.5 * math.sin(a), 0.0]]])
    goals = np.array([[[50.0 + 4.5 * math.cos(-a) + 4.0 * math.cos(-a),
                        50.0 + 8.5 * math.sin(-a)]]])
    for f in (whiskers, whiskers_reference):
        out = f(w, poses, goals)
        np.testing.assert_array_equal(out[0, 0], [1, 0, 0, 0, 1])


@settings(deadline=None, max_examples=20)
@given(seed=st.integers(0, 2 ** 31 - 1), name=st.sampled_from(["maze", "aggregate", "train7"]))
def test_compiled_whiskers_equal_reference(seed, name):
    w = load_world(name)
    rng = np.random.default_rng(seed)
    ps = [random_placement(w, rng) for _ in range(3)]
    poses = np.stack([p.robots for p in ps])
    goals = np.stack([p.goals for p in ps])
    # Push robots against things so some whiskers fire.
    poses[:, :, :2] += rng.normal(0, 1.0, poses[:, :, :2].shape)
    np.testing.assert_array_equal(whiskers(w, poses, goals), whiskers_reference(w, poses, goals))


def test_laser_fan_spans_minus_to_plus_90_degrees():
    np.testing.assert_allclose(np.degrees(laser_angles(7)), [-90, -60, -30, 0, 30, 60, 90])
    np.testing.assert_array_equal(laser_angles(1), [0.0])


def test_laser_reads_distances_to_the_walls_of_an_open_world():
    w = World("open", 1.0, np.zeros((100, 100), dtype=bool))
    poses = np.array([[30.0, 40.0, 0.0]])
    expected = [40.0, 40 / math.cos(math.radians(30)), 60.0, 60.0, 60.0,
                60 / math.cos(math.radians(30)), 60.0]
    expected = np.minimum(expected, [60.0] * 7)
    for f in (laser, laser_reference):
        out = f(w, poses)
        assert out.shape == (1, 1, 7)
        np.testing.assert_allclose(out[0, 0], expected, atol=1e-12)


def test_laser_ignores_robots_and_goals():
    w = World("open", 1.0, np.zeros((100, 100), dtype=bool))
    poses = np.array([[[50.0, 50.0, 0.0], [60.0, 50.0, 0.0]]])
    out = laser(w, poses)
    assert out[0, 0, 3] == 50.0


@settings(deadline=None, max_examples=20)
@given(seed=st.integers(0, 2 ** 31 - 1), n=st.sampled_from([1, 5, 7, 16]),
       name=st.sampled_from(["maze", "aggregate", "huge"]))
def test_compiled_laser_equals_reference(seed, n, name):
    w = load_world(name)
    rng = np.random.default_rng(seed)
    poses = np.stack([random_placement(w, rng).robots for _ in range(3)])
    a = laser(w, poses, n=n)
    b = laser_reference(w, poses, n=n)
    np.testing.assert_allclose(a, b, rtol=0, atol=1e-9)
    assert (a > 0).all() and (a <= 60).all()
