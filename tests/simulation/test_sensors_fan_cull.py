"""Angular culling of the video fan (evbots.simulation.sensors.fan_cast): the rays it skips
cannot meet the thing, and the fast caster equals the plain reference bit for bit in the
configurations where culling is delicate (touching, aligned, grazing)."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from evbots.simulation.params import HALF_FOV, N_RAYS, SENSOR_RANGE, SimParams
from evbots.simulation.sensors import observe, observe_reference
from evbots.simulation.sensors.fan import fan_angles, fan_offsets
from evbots.simulation.sensors.fan_cast import fan_culling, fan_run
from evbots.simulation.sensors.raycast import inverse_directions
from evbots.worlds.world import World

PHI0, STEP = fan_culling(N_RAYS, HALF_FOV)


def directions(heading: float) -> tuple[np.ndarray, np.ndarray]:
    """The fan's world directions, computed as the compiled caster computes them."""
    cos_off, sin_off = fan_offsets()
    ch, sh = math.cos(heading), math.sin(heading)
    return ch * cos_off - sh * sin_off, sh * cos_off + ch * sin_off


def slab_hits(ox, oy, dx, dy, x0, y0, x1, y1) -> np.ndarray:
    """The reference slab test of one closed rectangle, every ray, at any distance."""
    ix, iy = inverse_directions(dx), inverse_directions(dy)
    t1, t2 = (x0 - ox) * ix, (x1 - ox) * ix
    t3, t4 = (y0 - oy) * iy, (y1 - oy) * iy
    t_near = np.maximum(np.maximum(np.minimum(t1, t2), np.minimum(t3, t4)), 0.0)
    t_far = np.minimum(np.maximum(t1, t2), np.maximum(t3, t4))
    return t_near <= t_far


def disc_hits(ox, oy, dx, dy, cx, cy, r) -> np.ndarray:
    """The reference disc test, every ray, at any distance."""
    fx, fy = ox - cx, oy - cy
    q = fx * fx + fy * fy - r * r
    b = fx * dx + fy * dy
    disc = b * b - q
    with np.errstate(invalid="ignore"):
        sq = np.sqrt(disc)
    return (disc >= 0.0) & (-b + sq >= 0.0)


def outside(run: tuple[int, int]) -> np.ndarray:
    lo, hi = run
    k = np.arange(N_RAYS)
    return (k < lo) | (k > hi)


def test_the_default_fan_is_culled_with_its_own_spacing():
    assert STEP == 2.0 * HALF_FOV / N_RAYS
    np.testing.assert_allclose(PHI0 - STEP * np.arange(N_RAYS), fan_angles(), rtol=0,
                               atol=1e-15)
    assert fan_culling(N_RAYS, math.radians(40.0)) == (0.0, 0.0)  # wider than the wedge
    assert fan_culling(1, HALF_FOV) == (0.0, 0.0)
    assert fan_culling(20_000, HALF_FOV) == (0.0, 0.0)  # rays finer than the atan bound


@st.composite
def scenes(draw):
    """An observer, a heading and a rectangle, often in the delicate configurations."""
    x0 = draw(st.floats(-30, 30))
    y0 = draw(st.floats(-30, 30))
    x1 = x0 + draw(st.sampled_from([0.0, 1.0, 0.5, 16.0]) | st.floats(0, 20))
    y1 = y0 + draw(st.sampled_from([0.0, 1.0, 0.5, 16.0]) | st.floats(0, 20))
    how = draw(st.sampled_from(["free", "aligned", "near", "corner"]))
    ox = draw(st.floats(-70, 70))
    oy = draw(st.floats(-70, 70))
    if how == "aligned":  # exactly on a side line of the rectangle
        ox = draw(st.sampled_from([x0, x1, ox]))
        oy = draw(st.sampled_from([y0, y1, oy]))
    if how == "near":  # just outside a face or a corner
        gap = draw(st.floats(1e-3, 0.1))
        ox = draw(st.sampled_from([x0 - gap, x1 + gap, (x0 + x1) / 2]))
        oy = draw(st.sampled_from([y0 - gap, y1 + gap]))
    heading = draw(st.floats(-math.pi, math.pi))
    if how == "corner":  # one ray aimed (to rounding) at a corner
        cx, cy = draw(st.sampled_from([(x0, y0), (x0, y1), (x1, y0), (x1, y1)]))
        k = draw(st.integers(0, N_RAYS - 1))
        heading = math.atan2(cy - oy, cx - ox) - fan_angles()[k]
    return ox, oy, heading, x0, y0, x1, y1


@settings(deadline=None, max_examples=3000)
@given(scenes())
def test_rays_outside_a_rectangles_run_miss_it(scene):
    ox, oy, heading, x0, y0, x1, y1 = scene
    dx, dy = directions(heading)
    run = fan_run(ox, oy, math.cos(heading), math.sin(heading), x0, y0, x1, y1, PHI0, STEP,
                  N_RAYS)
    hit = slab_hits(ox, oy, dx, dy, x0, y0, x1, y1)
    assert not hit[outside(run)].any(), (run, np.flatnonzero(hit))


@settings(deadline=None, max_examples=2000)
@given(ox=st.floats(-20, 20), oy=st.floats(-20, 20), heading=st.floats(-math.pi, math.pi),
       cx=st.floats(-20, 20), cy=st.floats(-20, 20), r=st.sampled_from([3.0, 4.0, 0.5]),
       tangent=st.booleans(), k=st.integers(0, N_RAYS - 1))
def test_rays_outside_a_discs_run_miss_it(ox, oy, heading, cx, cy, r, tangent, k):
    if tangent:  # ray k (to rounding) tangent to the disc
        d = math.hypot(cx - ox, cy - oy)
        if d > r:
            heading = math.atan2(cy - oy, cx - ox) + math.asin(r / d) - fan_angles()[k]
    dx, dy = directions(heading)
    run = fan_run(ox, oy, math.cos(heading), math.sin(heading), cx - r, cy - r, cx + r,
                  cy + r, PHI0, STEP, N_RAYS)
    hit = disc_hits(ox, oy, dx, dy, cx, cy, r)
    assert not hit[outside(run)].any(), (run, np.flatnonzero(hit))


def test_culling_skips_most_rays_of_a_small_far_thing():
    lo, hi = fan_run(0.0, 0.0, 1.0, 0.0, 30.0, -1.0, 31.0, 1.0, PHI0, STEP, N_RAYS)
    assert 0 < hi - lo + 1 < 20  # about 2 * atan(1/30) / 0.3 degrees = 13 rays, and margins
    assert fan_run(0.0, 0.0, 1.0, 0.0, -31.0, -1.0, -30.0, 1.0, PHI0, STEP, N_RAYS)[0] > \
        fan_run(0.0, 0.0, 1.0, 0.0, -31.0, -1.0, -30.0, 1.0, PHI0, STEP, N_RAYS)[1]  # behind


def room(walls_at: list[tuple[int, int, int, int]], n: int = 80) -> World:
    walls = np.zeros((n, n), dtype=bool)
    walls[0, :] = walls[-1, :] = walls[:, 0] = walls[:, -1] = True
    for i0, j0, i1, j1 in walls_at:
        walls[j0:j1, i0:i1] = True
    return World("room", 1.0, walls)


@settings(deadline=None, max_examples=150)
@given(seed=st.integers(0, 2**31 - 1))
def test_fast_caster_equals_the_reference_exactly_touching_and_grazing(seed):
    rng = np.random.default_rng(seed)
    blocks = [tuple(int(v) for v in (i, j, i + rng.integers(1, 10), j + rng.integers(1, 10)))
              for i, j in rng.integers(5, 70, size=(6, 2))]
    w = room(blocks)
    walls = np.argwhere(w.walls)
    for _ in range(6):
        j, i = walls[rng.integers(len(walls))]
        # an observer touching (radius 3) or nearly touching a wall face, or on a cell line
        ox = float(rng.choice([i - 3.0, i + 4.0, i + 0.5, i - 3.0 - 1e-9]))
        oy = float(rng.choice([j + 0.5, j - 3.0, j + 4.0, float(j)]))
        if not (1.0 < ox < w.width - 1.0 and 1.0 < oy < w.height - 1.0):
            continue
        heading = float(rng.uniform(-math.pi, math.pi))
        if rng.random() < 0.5:  # aim a ray at a wall corner
            cj, ci = walls[rng.integers(len(walls))] + rng.integers(0, 2, size=2)
            heading = math.atan2(cj - oy, ci - ox) - fan_angles()[rng.integers(N_RAYS)]
        m = int(rng.integers(0, 5))
        ang = rng.uniform(-math.pi, math.pi, m)
        rad = rng.choice([3.0, 4.0], m)
        gap = rng.choice([3.0, 0.0, 1e-9, 10.0], m)  # discs touching the observer's body
        cx = ox + (3.0 + rad + gap) * np.cos(ang)
        cy = oy + (3.0 + rad + gap) * np.sin(ang)
        objs = (cx, cy, rad, rng.integers(1, 5, m))
        d, k = observe(w, ox, oy, heading, *objs)
        d_ref, k_ref = observe_reference(w, ox, oy, heading, *objs)
        np.testing.assert_array_equal(d, d_ref)
        np.testing.assert_array_equal(k, k_ref)


def test_a_fan_too_wide_to_cull_still_equals_the_reference():
    params = SimParams(half_fov=math.radians(50.0))
    assert fan_culling(params.n_rays, params.half_fov) == (0.0, 0.0)
    w = room([(30, 30, 40, 45), (50, 10, 52, 70)])
    objs = (np.array([20.0, 45.0]), np.array([20.0, 60.0]), np.array([3.0, 4.0]),
            np.array([2, 3]))
    for heading in np.linspace(-math.pi, math.pi, 9):
        d, k = observe(w, 25.0, 40.0, heading, *objs, params=params)
        d_ref, k_ref = observe_reference(w, 25.0, 40.0, heading, *objs, params=params)
        np.testing.assert_array_equal(d, d_ref)
        np.testing.assert_array_equal(k, k_ref)
    assert (d < SENSOR_RANGE).any()
