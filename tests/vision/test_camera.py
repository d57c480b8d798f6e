"""The synthetic camera: eq 4.1 geometry, columns matching rays, layout, noise (4.2)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from evbots.simulation.params import SENSOR_RANGE
from evbots.simulation.sensors.video_compiled import observe
from evbots.vision.camera import (
    COLOURS,
    DEFAULT_CAMERA,
    HORIZON,
    K_DESIGN,
    CameraModel,
    CameraNoise,
    placement_objects,
    render,
)
from evbots.vision.decode import BLACK, GREEN, RED, classify
from evbots.worlds.world import World


def _room(size: int = 160) -> World:
    walls = np.zeros((size, size), dtype=bool)
    walls[0, :] = walls[-1, :] = walls[:, 0] = walls[:, -1] = True
    return World("room", 1.0, walls)


NONE = (np.zeros(0), np.zeros(0), np.zeros(0), np.zeros(0, np.int64))


def test_design_k_gives_square_pixels_at_the_horizon():
    assert K_DESIGN == pytest.approx(1.0 / math.radians(0.3))
    assert DEFAULT_CAMERA.rows == 120 and DEFAULT_CAMERA.cols == 160 and HORIZON == 60


def test_no_object_saturates_before_the_closest_valid_approach():
    cam = DEFAULT_CAMERA
    for name, h in cam.heights().items():
        half_rows = cam.k * h / 3.0 / (2 if name == "wall" else 1)
        assert half_rows < cam.rows / 2, name


@pytest.mark.parametrize("d", [3.5, 7.0, 15.0, 30.0, 45.0, 59.0])
def test_wall_spans_k_h_over_d_pixels_eq_4_1(d):
    world = _room()
    x = 159.0 - d  # facing the face of the east border wall at x = 159
    img = render(world, x, 80.0, 0.0, *NONE)
    n = (classify(img) == BLACK).sum(axis=0)
    expect = DEFAULT_CAMERA.apparent_height("wall", d)
    # the two central columns look 0.15° off the normal: distance d / cos(0.15°)
    assert abs(int(n[79]) - expect) <= 1.0
    assert abs(int(n[80]) - expect) <= 1.0


@pytest.mark.parametrize("kind,below", [(1, True), (2, True), (3, False), (4, False)])
def test_robot_skirts_below_and_goal_bands_above_the_horizon(kind, below):
    world = _room()
    r = 3.0 if kind <= 2 else 4.0
    img = render(world, 80.0, 80.0, 0.0, np.array([100.0]), np.array([80.0]), np.array([r]),
                 np.array([kind]))
    cls = classify(img)
    colour = RED if kind in (1, 3) else GREEN
    mask = cls == colour
    assert mask.any()
    rows = np.nonzero(mask.any(axis=1))[0]
    if below:
        assert rows.min() >= HORIZON
    else:
        assert rows.max() < HORIZON
    # K·H/d pixels in the central column, d = centre distance - radius
    d = 20.0 - r
    assert abs(int(mask[:, 80].sum()) - DEFAULT_CAMERA.k * 0.94 / d) <= 1.0


def test_column_k_shows_first_what_ray_k_meets(random_scenes):
    for world, robots, goals, obs in random_scenes:
        x, y, h = robots[obs]
        objs = placement_objects(robots, goals, obs)
        img = render(world, x, y, h, *objs)
        cls = classify(img)
        _, kind = observe(world, x, y, h, *objs)
        # The pixel just below the horizon shows the first thing on the ray (wall black,
        # robot skirt in its colour); just above it, a goal's band.
        below = cls[HORIZON]
        above = cls[HORIZON - 1]
        for k in range(160):
            if kind[k] == 0:
                assert below[k] == BLACK
            elif kind[k] in (1, 2):
                assert below[k] == (RED if kind[k] == 1 else GREEN)
            elif kind[k] in (3, 4):
                assert above[k] == (RED if kind[k] == 3 else GREEN)


def test_blue_backdrop_above_and_floor_below_when_nothing_is_near():
    world = _room(2000)  # walls 1000 in away: thinner than a pixel
    img = render(world, 1000.0, 1000.0, 0.3, *NONE)
    assert (img[:HORIZON] == COLOURS["backdrop"]).all()
    assert (img[HORIZON + 1:] == COLOURS["floor"]).all()


def test_objects_beyond_the_sensor_range_are_drawn_but_small():
    world = _room(300)
    d = SENSOR_RANGE + 20.0
    img = render(world, 100.0, 150.0, 0.0, np.array([100.0 + d + 3.0]), np.array([150.0]),
                 np.array([3.0]), np.array([1]))
    n = (classify(img)[:, 80] == RED).sum()
    assert 1 <= n <= 3


def test_same_noise_seed_gives_the_same_image_and_another_seed_another(random_scenes):
    world, robots, goals, obs = random_scenes[0]
    x, y, h = robots[obs]
    objs = placement_objects(robots, goals, obs)
    noise = CameraNoise.from_level(1.0)
    a = render(world, x, y, h, *objs, noise=noise, rng=np.random.default_rng(5))
    b = render(world, x, y, h, *objs, noise=noise, rng=np.random.default_rng(5))
    c = render(world, x, y, h, *objs, noise=noise, rng=np.random.default_rng(6))
    clean = render(world, x, y, h, *objs)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)
    assert not np.array_equal(a, clean)
    assert a.dtype == np.uint8 and a.shape == (120, 160, 3)


def test_zero_noise_level_is_the_noiseless_image(random_scenes):
    world, robots, goals, obs = random_scenes[1]
    x, y, h = robots[obs]
    objs = placement_objects(robots, goals, obs)
    assert np.array_equal(render(world, x, y, h, *objs, noise=CameraNoise.from_level(0.0),
                                 rng=np.random.default_rng(1)),
                          render(world, x, y, h, *objs))


def test_noise_levels_scale_linearly_and_need_a_generator():
    n = CameraNoise.from_level(2.0)
    assert (n.pixel, n.blur, n.jitter) == (40.0, 2.0, 0.16)
    with pytest.raises(ValueError, match="Generator"):
        render(_room(), 80.0, 80.0, 0.0, *NONE, noise=n)
    with pytest.raises(ValueError, match="noise level"):
        CameraNoise.from_level(-1.0)
    with pytest.raises(ValueError, match="noise pixel"):
        CameraNoise(pixel=float("nan"))


def test_camera_model_refuses_walls_lower_than_goal_bands():
    with pytest.raises(ValueError, match="walls"):
        CameraModel(wall_height=1.0)
    with pytest.raises(ValueError, match="kinds"):
        render(_room(), 80.0, 80.0, 0.0, np.array([90.0]), np.array([80.0]), np.array([3.0]),
               np.array([7]))


def test_compiled_and_reference_casters_render_the_same_image():
    walls = _room(40).walls.copy()
    walls[24:30, 8:14] = True  # a block in the room
    world = World("small", 1.0, walls)
    objs = (np.array([30.0, 12.0, 30.0]), np.array([12.0, 34.0, 30.0]),
            np.array([3.0, 4.0, 3.0]), np.array([2, 3, 1]))
    coloured = 0
    for x, y, h in ((6.0, 6.0, 0.9), (20.0, 20.0, 2.5), (34.0, 20.0, -2.0)):
        img = render(world, x, y, h, *objs)
        assert np.array_equal(img, render(world, x, y, h, *objs, compiled=False))
        coloured += int(np.isin(classify(img), (RED, GREEN)).sum())
    assert coloured > 100
