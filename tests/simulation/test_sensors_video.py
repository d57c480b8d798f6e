"""The video range-finder emulation (docs/sensors.md): exact values, edge cases, and the compiled
caster agreeing with the plain reference on random scenes."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from evbots.simulation.params import HALF_FOV, N_RAYS, SENSOR_RANGE, SimParams
from evbots.simulation.sensors import (
    build_wall_index,
    observe,
    observe_rays,
    observe_reference,
    sense_inputs,
    sense_inputs_reference,
    sense_rays,
    sense_rays_reference,
)
from evbots.simulation.sensors.fan import fan_angles
from evbots.simulation.sensors.raycast import (
    cast_rays,
    cast_rays_reference,
    inverse_directions,
)
from evbots.worlds import load_world, random_placement
from evbots.worlds.world import World

TOL = 1e-9
NO_OBJ = (np.zeros(0), np.zeros(0), np.zeros(0), np.zeros(0, dtype=np.int64))


def open_world(n: int = 100, cell: float = 1.0) -> World:
    return World("open", cell, np.zeros((n, n), dtype=bool))


def cast_both(world: World, ox: float, oy: float, dx: list[float], dy: list[float],
              max_range: float = SENSOR_RANGE, objects: tuple = NO_OBJ,
              tile_size: float = 16.0) -> tuple[np.ndarray, ...]:
    """Cast explicit directions with both casters; returns (dist_ref, kind_ref, dist, kind)."""
    dx = np.array(dx, dtype=np.float64)
    dy = np.array(dy, dtype=np.float64)
    ox_, oy_, or_, ok_ = (np.asarray(a) for a in objects)
    d_ref, k_ref = cast_rays_reference(world.walls, world.cell_size, ox, oy, dx, dy,
                                       max_range, ox_, oy_, or_, ok_)
    idx = build_wall_index(world, tile_size)
    n = dx.shape[0]
    m = ox_.shape[0]
    pad = max(m, 1)
    bx = np.zeros(pad)
    by = np.zeros(pad)
    br = np.zeros(pad)
    bk = np.zeros(pad, dtype=np.int64)
    bx[:m], by[:m], br[:m], bk[:m] = ox_, oy_, or_, ok_
    dist = np.empty(n)
    kind = np.empty(n, dtype=np.int8)
    cast_rays(*idx.kernel_args(), ox, oy, dx, dy, max_range, bx, by, br, bk, m,
              np.empty(n), np.empty(n), dist, kind)
    return d_ref, k_ref, dist, kind


def test_fan_angles_are_left_to_right_0_3_degrees_apart():
    a = np.degrees(fan_angles())
    assert a.shape == (N_RAYS,)
    assert a[0] == pytest.approx(24.0 - 0.15)
    assert a[-1] == pytest.approx(-24.0 + 0.15)
    np.testing.assert_allclose(np.diff(a), -0.3, atol=1e-12)


def test_walls_of_the_grid_border_read_exact_distances_in_an_open_world():
    w = open_world(100)
    dist, kind = observe(w, 50.0, 50.0, 0.0, *NO_OBJ)
    d_ref, k_ref = observe_reference(w, 50.0, 50.0, 0.0, *NO_OBJ)
    expected = 50.0 / np.cos(fan_angles())
    np.testing.assert_allclose(dist, expected, rtol=0, atol=1e-12)
    np.testing.assert_allclose(d_ref, expected, rtol=0, atol=1e-12)
    assert (kind == 0).all() and (k_ref == 0).all()


def test_nothing_within_range_reads_max_range_and_kind_none():
    w = open_world(300)
    for f in (observe, observe_reference):
        dist, kind = f(w, 150.0, 150.0, 1.234, *NO_OBJ)
        assert (dist == SENSOR_RANGE).all()
        assert (kind == -1).all()


def test_disc_distance_matches_the_analytic_chord_formula():
    w = open_world(200)
    d0, r = 20.0, 3.0
    obj = (np.array([100.0 + d0]), np.array([100.0]), np.array([r]), np.array([2]))
    phi = fan_angles()
    perp = d0 * np.abs(np.sin(phi))
    hit = perp <= r
    expected = np.where(hit, d0 * np.cos(phi) - np.sqrt(np.maximum(r * r - perp ** 2, 0)),
                        np.nan)
    for f in (observe, observe_reference):
        dist, kind = f(w, 100.0, 100.0, 0.0, *obj)
        np.testing.assert_allclose(dist[hit], expected[hit], atol=1e-9)
        assert (kind[hit] == 2).all()
        assert (kind[~hit] == -1).all() and (dist[~hit] == SENSOR_RANGE).all()


def test_rays_run_left_to_right_across_the_view():
    """A goal off to the left (CCW) of the heading appears in the first rays."""
    w = open_world(200)
    ang = math.radians(15.0)
    obj = (np.array([100 + 30 * math.cos(ang)]), np.array([100 + 30 * math.sin(ang)]),
           np.array([4.0]), np.array([3]))
    dist, kind = observe(w, 100.0, 100.0, 0.0, *obj)
    seen = np.nonzero(kind == 3)[0]
    assert seen.size > 0
    assert seen.max() < N_RAYS // 2
    assert np.degrees(fan_angles()[seen]).mean() == pytest.approx(15.0, abs=0.5)


def test_wall_face_exactly_at_max_range_is_seen_and_one_inch_beyond_is_not():
    walls = np.zeros((100, 100), dtype=bool)
    walls[50, 70] = True  # face at x = 70: 60 in from x = 10
    walls[60, 71] = True  # face at x = 71: 61 in from x = 10
    w = World("t", 1.0, walls)
    d_ref, k_ref, d, k = cast_both(w, 10.0, 50.5, [1.0, 1.0], [0.0, 0.0])
    assert d[0] == d_ref[0] == 60.0 and k[0] == k_ref[0] == 0
    d_ref, k_ref, d, k = cast_both(w, 10.0, 60.5, [1.0], [0.0])
    assert d[0] == d_ref[0] == 60.0 and k[0] == k_ref[0] == -1


def test_disc_exactly_at_max_range_is_seen_and_just_beyond_is_not():
    w = open_world(200)
    near = (np.array([73.0]), np.array([50.0]), np.array([3.0]), np.array([1]))
    far = (np.array([73.0 + 1e-9]), np.array([50.0]), np.array([3.0]), np.array([1]))
    d_ref, k_ref, d, k = cast_both(w, 10.0, 50.0, [1.0], [0.0], objects=near)
    assert d[0] == d_ref[0] == 60.0 and k[0] == k_ref[0] == 1
    d_ref, k_ref, d, k = cast_both(w, 10.0, 50.0, [1.0], [0.0], objects=far)
    assert d[0] == d_ref[0] == 60.0 and k[0] == k_ref[0] == -1


def test_axis_parallel_ray_on_a_cell_face_follows_the_half_open_cell_convention():
    """An axis-parallel ray is inside a cell's slab iff lo <= o < hi (docs/worlds.md)."""
    walls = np.zeros((100, 100), dtype=bool)
    walls[50, 40] = True   # cell (40, 50): x in [40, 41), y in [50, 51)
    w = World("t", 1.0, walls)
    cases = [  # (ox, oy, dx, dy, expected distance, expected kind)
        (10.0, 50.0, 1.0, 0.0, 30.0, 0),   # along the bottom face y = 50: inside
        (10.0, 51.0, 1.0, 0.0, 60.0, -1),  # along the top face y = 51: outside
        (90.0, 50.0, -1.0, 0.0, 49.0, 0),  # same from the other side
        (40.0, 10.0, 0.0, 1.0, 40.0, 0),   # along the left face x = 40: inside
        (41.0, 10.0, 0.0, 1.0, 60.0, -1),  # along the right face x = 41: outside
    ]
    for ox, oy, dx, dy, exp_d, exp_k in cases:
        d_ref, k_ref, d, k = cast_both(w, ox, oy, [dx], [dy])
        assert d[0] == d_ref[0] == exp_d
        assert k[0] == k_ref[0] == exp_k


def test_diagonal_ray_grazing_a_cell_corner_touches_it():
    walls = np.zeros((60, 60), dtype=bool)
    walls[19, 20] = True   # corner (20, 20) lies on the line y = x
    w = World("t", 1.0, walls)
    c = 1.0 / math.sqrt(2.0)
    d_ref, k_ref, d, k = cast_both(w, 10.0, 10.0, [c], [c])
    assert k[0] == k_ref[0] == 0
    assert d[0] == d_ref[0] == pytest.approx(10.0 * math.sqrt(2.0), abs=1e-12)


def test_zero_direction_components_give_no_nan():
    inv = inverse_directions(np.array([0.0, -0.0, 2.0]))
    assert np.isfinite(inv).all() and inv[2] == 0.5
    w = open_world(50)
    d_ref, k_ref, d, k = cast_both(w, 25.0, 25.0, [0.0, 1.0, 0.0, -1.0], [1.0, 0.0, -1.0, 0.0])
    np.testing.assert_array_equal(d, [25.0] * 4)
    np.testing.assert_array_equal(d_ref, d)
    assert (k == 0).all()


def test_ties_go_to_the_lower_kind_in_both_implementations():
    w = open_world(200)
    # Red (kind 1) and green (kind 2) robots both tangent to the ray at (30, 50).
    for order in ((1, 2), (2, 1)):
        ys = {1: 53.0, 2: 47.0}
        objs = (np.array([30.0, 30.0]), np.array([ys[order[0]], ys[order[1]]]),
                np.array([3.0, 3.0]), np.array(order))
        d_ref, k_ref, d, k = cast_both(w, 10.0, 50.0, [1.0], [0.0], objects=objs)
        assert d[0] == d_ref[0] == 20.0
        assert k[0] == k_ref[0] == 1
    # A goal tangent to the ray at a point of a wall face: the wall wins.
    walls = np.zeros((100, 100), dtype=bool)
    walls[40:60, 30:40] = True
    wt = World("t", 1.0, walls)
    goal = (np.array([30.0]), np.array([54.0]), np.array([4.0]), np.array([4]))
    d_ref, k_ref, d, k = cast_both(wt, 10.0, 50.0, [1.0], [0.0], objects=goal)
    assert d[0] == d_ref[0] == 20.0 and k[0] == k_ref[0] == 0
    # A goal and a green robot tangent to the ray at the same point: the robot wins.
    objs = (np.array([30.0, 30.0]), np.array([54.0, 47.0]), np.array([4.0, 3.0]),
            np.array([3, 2]))
    d_ref, k_ref, d, k = cast_both(w, 10.0, 50.0, [1.0], [0.0], objects=objs)
    assert d[0] == d_ref[0] == 20.0 and k[0] == k_ref[0] == 2


def test_closer_objects_occlude_farther_ones_and_walls_hide_objects():
    walls = np.zeros((200, 200), dtype=bool)
    walls[90:110, 130:132] = True  # a wall 30 in ahead of the observer
    w = World("t", 1.0, walls)
    behind = (np.array([145.0, 115.0]), np.array([100.0, 100.0]), np.array([4.0, 3.0]),
              np.array([3, 2]))
    for f in (observe, observe_reference):
        dist, kind = f(w, 100.0, 100.0, 0.0, *behind)
        assert 3 not in kind  # the goal is behind the wall
        centre = kind[N_RAYS // 2 - 5:N_RAYS // 2 + 5]
        assert (centre == 2).all()  # the robot in front hides the wall
        assert dist[N_RAYS // 2] == pytest.approx(12.0, abs=0.01)


def test_outside_the_grid_counts_as_wall_even_without_border_cells():
    w = open_world(40)
    dist, kind = observe(w, 20.0, 20.0, math.pi / 2, *NO_OBJ)
    np.testing.assert_allclose(dist, 20.0 / np.cos(fan_angles()), atol=1e-12)
    assert (kind == 0).all()


def test_robot_touching_a_wall_agrees_with_the_reference():
    walls = np.zeros((100, 100), dtype=bool)
    walls[:, 60:] = True
    w = World("t", 1.0, walls)
    objs = (np.array([57.0, 57.0]), np.array([50.0, 56.0]), np.array([3.0, 4.0]),
            np.array([1, 3]))  # robot and goal touching the wall face x = 60
    for heading in np.linspace(-0.6, 0.6, 13):
        d, k = observe(w, 30.0, 51.0, heading, *objs)
        d_ref, k_ref = observe_reference(w, 30.0, 51.0, heading, *objs)
        np.testing.assert_allclose(d, d_ref, rtol=0, atol=TOL)
        np.testing.assert_array_equal(k, k_ref)


def random_world(rng: np.random.Generator, cell: float) -> World:
    h, w = rng.integers(20, 70, size=2)
    walls = rng.random((h, w)) < rng.uniform(0.0, 0.15)
    for _ in range(rng.integers(0, 6)):  # some solid blocks and corridors
        j, i = rng.integers(0, h), rng.integers(0, w)
        walls[j:j + rng.integers(1, 12), i:i + rng.integers(1, 12)] = True
    return World("random", cell, walls)


@settings(deadline=None, max_examples=80)
@given(seed=st.integers(0, 2 ** 31 - 1), cell=st.sampled_from([1.0, 0.5, 2.0, 3.0]),
       tile=st.sampled_from([1.0, 5.0, 16.0, 30.0, 200.0]))
def test_compiled_caster_agrees_with_reference_on_random_scenes(seed, cell, tile):
    rng = np.random.default_rng(seed)
    w = random_world(rng, cell)
    free = np.argwhere(~w.walls)
    if free.size == 0:
        return
    idx = build_wall_index(w, tile)
    m = int(rng.integers(0, 6))
    objs = (rng.uniform(0, w.width, m), rng.uniform(0, w.height, m),
            rng.choice([3.0, 4.0], m), rng.integers(1, 5, m))
    for _ in range(4):
        j, i = free[rng.integers(len(free))]
        ox, oy = (i + rng.random()) * cell, (j + rng.random()) * cell
        heading = rng.uniform(-math.pi, math.pi)
        d, k = observe(idx, ox, oy, heading, *objs)
        d_ref, k_ref = observe_reference(w, ox, oy, heading, *objs)
        np.testing.assert_allclose(d, d_ref, rtol=0, atol=TOL)
        np.testing.assert_array_equal(k, k_ref)


@settings(deadline=None, max_examples=40)
@given(seed=st.integers(0, 2 ** 31 - 1))
def test_rays_aimed_at_wall_corners_agree_with_reference(seed):
    """Headings chosen so that a ray points (to rounding) at a wall-cell corner."""
    rng = np.random.default_rng(seed)
    w = random_world(rng, 1.0)
    free = np.argwhere(~w.walls)
    corners = np.argwhere(w.walls)
    if free.size == 0 or corners.size == 0:
        return
    phi = fan_angles()
    for _ in range(4):
        j, i = free[rng.integers(len(free))]
        ox, oy = i + rng.random(), j + rng.random()
        cj, ci = corners[rng.integers(len(corners))]
        cx, cy = ci + rng.integers(0, 2), cj + rng.integers(0, 2)
        k = int(rng.integers(N_RAYS))
        heading = math.atan2(cy - oy, cx - ox) - phi[k]
        d, kd = observe(w, ox, oy, heading, *NO_OBJ)
        d_ref, k_ref = observe_reference(w, ox, oy, heading, *NO_OBJ)
        np.testing.assert_allclose(d, d_ref, rtol=0, atol=TOL)
        np.testing.assert_array_equal(kd, k_ref)


def placements(world: World, n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    ps = [random_placement(world, rng) for _ in range(n)]
    return np.stack([p.robots for p in ps]), np.stack([p.goals for p in ps])


def test_batched_inputs_and_rays_agree_with_reference_in_train7():
    w = load_world("train7")
    poses, goals = placements(w, 6, seed=3)
    # Crowd one game so robots see each other and the goals.
    poses[0, :, :2] = goals[0, 0] + np.array([[10.0, 0], [18.0, 2], [26.0, -3], [34.0, 4]])
    poses[0, :, 2] = math.pi
    active = np.array([True, True, False, True, True, True])
    d, k = sense_rays(w, poses, goals, active)
    d_ref, k_ref = sense_rays_reference(w, poses, goals, active)
    np.testing.assert_allclose(d, d_ref, rtol=0, atol=TOL)
    np.testing.assert_array_equal(k, k_ref)
    assert {1, 2, 3}.issubset(set(np.unique(k[0]).tolist()))
    x = sense_inputs(w, poses, goals, active)
    x_ref = sense_inputs_reference(w, poses, goals, active)
    np.testing.assert_allclose(x, x_ref, rtol=0, atol=TOL)
    assert x.shape == (6, 4, 150)
    assert (x[2] == 1.0).all()  # inactive game untouched (new array of ones)


def test_inactive_games_are_not_written_into_out():
    w = load_world("train1")
    poses, goals = placements(w, 3, seed=5)
    out = np.full((3, 4, 150), -7.0)
    sense_inputs(w, poses, goals, np.array([True, False, True]), out=out)
    assert (out[1] == -7.0).all()
    assert (out[[0, 2]] > 0).all() and (out[[0, 2]] <= 1).all()


def test_a_robot_does_not_see_its_own_body():
    w = open_world(300)
    poses = np.array([[[150.0, 150.0, 0.0]]])
    dist, kind = sense_rays(w, poses, np.zeros((1, 0, 2)))
    assert (kind == -1).all() and (dist == SENSOR_RANGE).all()


def test_ray_and_group_counts_are_parameters():
    w = load_world("train3")
    poses, goals = placements(w, 2, seed=9)
    p = SimParams(n_rays=250, n_groups=50)
    x = sense_inputs(w, poses, goals, params=p)
    x_ref = sense_inputs_reference(w, poses, goals, params=p)
    assert x.shape == (2, 4, 250)
    np.testing.assert_allclose(x, x_ref, rtol=0, atol=TOL)


def test_huge_world_agrees_with_reference():
    w = load_world("huge")
    poses, goals = placements(w, 3, seed=11)
    d, k = sense_rays(w, poses, goals)
    d_ref, k_ref = sense_rays_reference(w, poses, goals)
    np.testing.assert_allclose(d, d_ref, rtol=0, atol=TOL)
    np.testing.assert_array_equal(k, k_ref)


@settings(deadline=None, max_examples=25)
@given(seed=st.integers(0, 2 ** 31 - 1), name=st.sampled_from(["train1", "train7", "test3"]))
def test_every_input_lies_in_the_unit_interval_for_valid_states(seed, name):
    w = load_world(name)
    poses, goals = placements(w, 4, seed)
    x = sense_inputs(w, poses, goals)
    assert (x > 0).all() and (x <= 1).all()


def test_default_fan_spans_plus_minus_24_degrees():
    assert HALF_FOV == pytest.approx(math.radians(24))


def test_a_games_inputs_do_not_depend_on_the_batch_it_is_in():
    w = load_world("train5")
    poses, goals = placements(w, 9, seed=21)
    whole = sense_inputs(w, poses, goals)
    for g in (0, 4, 8):
        alone = sense_inputs(w, poses[g:g + 1], goals[g:g + 1])
        np.testing.assert_array_equal(alone[0], whole[g])
    again = sense_inputs(w, poses[::-1], goals[::-1])
    np.testing.assert_array_equal(again[::-1], whole)


def test_observe_rays_gives_the_five_range_vectors_by_world_colour():
    w = open_world(200)
    obj = (np.array([120.0, 100.0]), np.array([100.0, 130.0]), np.array([3.0, 4.0]),
           np.array([2, 3]))
    rays = observe_rays(w, 100.0, 100.0, 0.0, *obj)
    assert rays.shape == (5, N_RAYS)
    d, k = observe(w, 100.0, 100.0, 0.0, *obj)
    for t in range(5):
        np.testing.assert_array_equal(rays[t], np.where(k == t, d, SENSOR_RANGE))
    assert rays[2].min() == pytest.approx(17.0, abs=1e-3) and (rays[3] == SENSOR_RANGE).all()


BUILTIN_NAMES = ("train1", "train4", "train7", "test2", "test3", "maze", "aggregate", "huge")


@pytest.mark.parametrize("name", BUILTIN_NAMES)
def test_compiled_caster_agrees_with_reference_in_every_kind_of_builtin_world(name):
    w = load_world(name)
    rng = np.random.default_rng(list(BUILTIN_NAMES).index(name))
    free = np.argwhere(~w.walls)
    idx = build_wall_index(w)
    for _ in range(40):
        j, i = free[rng.integers(len(free))]
        ox, oy = i + rng.random(), j + rng.random()
        m = int(rng.integers(0, 6))
        objs = (ox + rng.uniform(-60, 60, m), oy + rng.uniform(-60, 60, m),
                rng.choice([3.0, 4.0], m), rng.integers(1, 5, m))
        heading = rng.uniform(-math.pi, math.pi)
        d, k = observe(idx, ox, oy, heading, *objs)
        d_ref, k_ref = observe_reference(w, ox, oy, heading, *objs)
        np.testing.assert_allclose(d, d_ref, rtol=0, atol=TOL)
        np.testing.assert_array_equal(k, k_ref)


def test_serial_and_parallel_batch_kernels_give_identical_inputs():
    w = load_world("test3")
    poses, goals = placements(w, 7, seed=13)
    active = np.array([True, False, True, True, True, False, True])
    a = sense_inputs(w, poses, goals, active, parallel=True)
    b = sense_inputs(w, poses, goals, active, parallel=False)
    np.testing.assert_array_equal(a, b)
