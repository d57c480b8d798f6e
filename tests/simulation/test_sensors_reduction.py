"""Reduction of the 5×160 range vectors to the 150 controller inputs (docs/sensors.md)."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from evbots.simulation.sensors.reduction import (
    MIN_INPUT,
    group_bounds,
    inputs_from_rays,
    rays_by_type,
    reduce_fan,
    reduce_inputs,
    reduce_inputs_reference,
    team_view,
)


def test_groups_of_160_rays_into_30_follow_the_floor_formula():
    b = group_bounds(160, 30)
    assert b[0] == 0 and b[-1] == 160 and len(b) == 31
    sizes = np.diff(b)
    assert set(sizes.tolist()) == {5, 6} and sizes.sum() == 160
    for g in range(30):
        assert b[g] == (160 * g) // 30


def test_rays_by_type_puts_each_reading_in_its_own_vector_only():
    dist = np.array([10.0, 20.0, 30.0, 40.0, 50.0, 60.0])
    kind = np.array([0, 1, 2, 3, 4, -1], dtype=np.int8)
    rays = rays_by_type(dist, kind, 60.0)
    expected = np.full((5, 6), 60.0)
    for t in range(5):
        expected[t, t] = dist[t]
    np.testing.assert_array_equal(rays, expected)


def test_green_observers_see_red_and_green_swapped():
    rays = np.arange(5)[:, None] * np.ones((5, 4))
    np.testing.assert_array_equal(team_view(rays, 0)[:, 0], [0, 1, 2, 3, 4])
    np.testing.assert_array_equal(team_view(rays, 1)[:, 0], [0, 2, 1, 4, 3])


def test_inputs_are_group_minima_divided_by_range_in_team_view():
    n, groups = 12, 3  # groups of 4 rays
    dist = np.full(n, 60.0)
    kind = np.full(n, -1, dtype=np.int8)
    dist[1], kind[1] = 30.0, 1     # red robot, group 0
    dist[2], kind[2] = 15.0, 1     # nearer red robot, group 0
    dist[9], kind[9] = 6.0, 4      # green goal, group 2
    dist[5], kind[5] = 12.0, 0     # wall, group 1
    red = reduce_inputs_reference(dist, kind, 0, groups, 60.0)
    exp = np.ones(15)
    exp[0 * 3 + 1] = 0.2          # wall block, group 1
    exp[1 * 3 + 0] = 0.25         # own robots (red) block, group 0
    exp[4 * 3 + 2] = 0.1          # opponent goal (green) block, group 2
    np.testing.assert_allclose(red, exp)
    green = reduce_inputs_reference(dist, kind, 1, groups, 60.0)
    exp_g = np.ones(15)
    exp_g[0 * 3 + 1] = 0.2
    exp_g[2 * 3 + 0] = 0.25       # red robots are the opponents of green
    exp_g[3 * 3 + 2] = 0.1        # the green goal is green's own
    np.testing.assert_allclose(green, exp_g)


def test_a_zero_reading_is_clamped_to_a_positive_input():
    dist = np.zeros(160)
    kind = np.zeros(160, dtype=np.int8)
    out = np.empty(150)
    reduce_inputs(dist, kind, 0, group_bounds(160, 30), 60.0, out)
    assert (out[:30] == MIN_INPUT).all() and (out[30:] == 1.0).all()
    np.testing.assert_array_equal(out, reduce_inputs_reference(dist, kind, 0, 30, 60.0))


@settings(deadline=None, max_examples=80)
@given(seed=st.integers(0, 2 ** 31 - 1), team=st.integers(0, 1),
       shape=st.sampled_from([(160, 30), (250, 50), (30, 30), (7, 2)]))
def test_compiled_reduction_equals_reference(seed, team, shape):
    n, groups = shape
    rng = np.random.default_rng(seed)
    kind = rng.integers(-1, 5, n).astype(np.int8)
    dist = np.where(kind >= 0, rng.uniform(0.5, 60.0, n), 60.0)
    out = np.empty(5 * groups)
    reduce_inputs(dist, kind, team, group_bounds(n, groups), 60.0, out)
    ref = reduce_inputs_reference(dist, kind, team, groups, 60.0)
    np.testing.assert_array_equal(out, ref)
    assert (out > 0).all() and (out <= 1).all()
    np.testing.assert_array_equal(
        ref, inputs_from_rays(rays_by_type(dist, kind, 60.0), team, groups, 60.0))


@settings(deadline=None, max_examples=80)
@given(seed=st.integers(0, 2 ** 31 - 1), team=st.integers(0, 1),
       shape=st.sampled_from([(160, 30), (250, 50), (30, 30), (7, 2)]),
       walls=st.sampled_from([0.2, 0.9]))
def test_the_engines_reduction_equals_reference(seed, team, shape, walls):
    """reduce_fan (walls by group minima, robots and goals ray by ray, each reading
    divided before its minimum) gives the reference's numbers, bit for bit: ties, readings
    of exactly max_range, readings clamped to MIN_INPUT, every kind in runs of rays."""
    n, groups = shape
    rng = np.random.default_rng(seed)
    other = rng.integers(1, 5, n)
    kind = np.where(rng.random(n) < walls, 0, np.where(rng.random(n) < 0.3, -1, other))
    kind = np.repeat(kind[: -(-n // 3)], 3)[:n].astype(np.int8)  # runs of three rays
    dist = rng.choice([rng.uniform(0.5, 60.0), 60.0, 1e-6, 0.0], n, p=[0.1, 0.1, 0.1, 0.7])
    dist = np.where(rng.random(n) < 0.7, rng.uniform(0.0, 60.0, n), dist)
    dist = np.where(kind >= 0, dist, 60.0)
    out = np.full(5 * groups, np.nan)
    reduce_fan(dist, kind, team, group_bounds(n, groups), 60.0, out, np.empty(n))
    ref = reduce_inputs_reference(dist, kind, team, groups, 60.0)
    assert np.array_equal(out.view(np.uint64), ref.view(np.uint64))
