"""The pipeline: classification, Σp per column, eq 4.1, occlusion, sense format (4.2)."""

from __future__ import annotations

import json

import numpy as np
import pytest
import typer
from hypothesis import given, settings
from hypothesis import strategies as st
from PIL import Image
from typer.testing import CliRunner

from evbots.simulation.params import OBJECT_TYPES
from evbots.vision.camera import COLOURS, DEFAULT_CAMERA, placement_objects, render
from evbots.vision.decode import (
    BLACK,
    GREEN,
    NOISELESS_RANGE_BOUND,
    OTHER,
    RED,
    VisionError,
    candidate_ranges,
    classify,
    column_sums,
    decode_image,
    load_image,
    rays_from_sums,
)


def test_classify_uses_the_documented_thresholds():
    px = np.array([[[0, 0, 0], [79, 79, 79], [80, 20, 20], [205, 35, 35], [110, 50, 50],
                    [150, 84, 84], [35, 170, 60], [100, 160, 100], [101, 160, 100],
                    [55, 85, 195], [150, 150, 150], [228, 228, 222], [180, 130, 130]]],
                  dtype=np.uint8)
    # (80, 20, 20): not black (max 80) and too dark for red; (150, 84, 84): margin 66 but
    # ratio 1.79 < 1.8; (100, 160, 100) green at exactly 1.6x; (101, 160, 100) not.
    assert classify(px).tolist() == [[BLACK, BLACK, OTHER, RED, RED, OTHER, GREEN, GREEN,
                                      OTHER, OTHER, OTHER, OTHER, OTHER]]


def test_every_rendered_colour_has_its_intended_class():
    want = {"backdrop": OTHER, "floor": OTHER, "wall": BLACK, "red": RED, "green": GREEN,
            "robot_body": OTHER, "goal_post": OTHER}
    px = np.array([[COLOURS[k] for k in want]], dtype=np.uint8)
    assert classify(px).tolist() == [list(want.values())]


def test_sums_split_at_the_horizon_by_type():
    cls = np.zeros((120, 3), dtype=np.int8)
    cls[50:70, 0] = BLACK  # a wall, 20 px
    cls[60:66, 1] = RED  # a red robot skirt, 6 px below
    cls[52:60, 2] = GREEN  # a green goal band, 8 px above
    cls[60:63, 2] = RED  # and a red skirt, 3 px
    sums = column_sums(cls, 60)
    assert sums[:, 0].tolist() == [20, 0, 0, 0, 0]
    assert sums[:, 1].tolist() == [0, 6, 0, 0, 0]
    assert sums[:, 2].tolist() == [0, 3, 0, 0, 8]


def test_distance_is_k_h_over_sum_eq_4_1():
    sums = np.array([[12], [6], [0], [0], [3]])
    d = candidate_ranges(sums)
    k = DEFAULT_CAMERA.k
    assert d[0, 0] == pytest.approx(k * 1.88 / 12)
    assert d[1, 0] == pytest.approx(k * 0.94 / 6)
    assert np.isinf(d[2, 0]) and np.isinf(d[3, 0])
    assert d[4, 0] == pytest.approx(k * 0.94 / 3)


def test_only_the_closest_detection_per_column_is_kept():
    # wall at 29.9 in, red robot at 14.96 in in column 0; green goal alone in column 1
    sums = np.array([[12, 0], [12, 0], [0, 0], [0, 0], [0, 6]])
    rays = rays_from_sums(sums)
    assert rays[:, 0].tolist() == pytest.approx([60, DEFAULT_CAMERA.k * 0.94 / 12, 60, 60, 60])
    assert rays[:, 1].tolist() == pytest.approx([60, 60, 60, 60, DEFAULT_CAMERA.k * 0.94 / 6])


def test_detections_at_or_beyond_max_range_read_max_range():
    # 2 px of robot → 89.8 in; 5 px of wall → 71.8 in: both are "nothing"
    rays = rays_from_sums(np.array([[5], [2], [0], [0], [0]]))
    assert rays[:, 0].tolist() == [60.0] * 5


def test_an_empty_view_reads_max_range_and_inputs_one():
    img = np.zeros((120, 160, 3), dtype=np.uint8)
    img[:60] = COLOURS["backdrop"]
    img[60:] = COLOURS["floor"]
    res = decode_image(img)
    assert (res.rays == 60.0).all()
    assert (res.inputs == 1.0).all() and res.inputs.shape == (150,)


def test_noiseless_images_decode_within_the_documented_bound(random_scenes, sim_readings):
    worst = 0.0
    for world, robots, goals, obs in random_scenes:
        x, y, h = robots[obs]
        img = render(world, x, y, h, *placement_objects(robots, goals, obs))
        res = decode_image(img, obs % 2)
        rays, inputs = sim_readings(world, robots, goals, obs)
        err = np.abs(res.rays - rays)
        worst = max(worst, float(err.max()))
        assert err.max() <= NOISELESS_RANGE_BOUND
        assert np.abs(res.inputs - inputs).max() <= NOISELESS_RANGE_BOUND / 60.0
        # where both see something, they see the same type
        sim_type = np.where((rays < 60).any(axis=0), rays.argmin(axis=0), -1)
        cam_type = np.where((res.rays < 60).any(axis=0), res.rays.argmin(axis=0), -1)
        seen = (sim_type >= 0) & (cam_type >= 0)
        assert np.array_equal(sim_type[seen], cam_type[seen])
    assert worst > 0.5  # the comparison is not vacuous: rounding does show


def test_team_view_swaps_red_and_green_inputs(random_scenes):
    world, robots, goals, obs = random_scenes[2]
    x, y, h = robots[obs]
    img = render(world, x, y, h, *placement_objects(robots, goals, obs))
    red = decode_image(img, "red").inputs.reshape(5, 30)
    green = decode_image(img, "green").inputs.reshape(5, 30)
    assert np.array_equal(red[[0, 2, 1, 4, 3]], green)


def test_json_has_the_structure_of_evbots_sense(tmp_path):
    from evbots.cli.sense_cmd import sense

    scene = tmp_path / "s.json"
    scene.write_text(json.dumps({
        "world": "test2", "observer": 0,
        "robots": [{"team": "red", "x": 20, "y": 30, "heading_deg": 45},
                   {"team": "green", "x": 40, "y": 52, "heading_deg": 0}],
        "goals": [{"team": "red", "x": 35, "y": 62}, {"team": "green", "x": 60, "y": 70}]}))
    app = typer.Typer()
    app.command()(sense)
    sensed = json.loads(CliRunner().invoke(app, [str(scene), "--json"]).output)
    from evbots.simulation.scene import load_scene
    from evbots.vision.camera import render_scene

    decoded = decode_image(render_scene(load_scene(scene))).to_json()
    assert decoded.keys() == sensed.keys()
    assert list(decoded["rays"]) == list(sensed["rays"]) == list(OBJECT_TYPES)
    assert all(len(decoded["rays"][t]) == len(sensed["rays"][t]) == 160 for t in OBJECT_TYPES)
    assert len(decoded["inputs"]) == len(sensed["inputs"]) == 150
    diff = np.abs(np.array(decoded["inputs"]) - np.array(sensed["inputs"]))
    assert diff.max() <= NOISELESS_RANGE_BOUND / 60


def test_wrong_size_arrays_and_images_are_refused(tmp_path):
    with pytest.raises(VisionError, match="expected 160 x 120 pixels"):
        decode_image(np.zeros((100, 160, 3), dtype=np.uint8))
    with pytest.raises(VisionError, match="RGB"):
        decode_image(np.zeros((120, 160), dtype=np.uint8))
    p = tmp_path / "big.png"
    Image.new("RGB", (320, 240)).save(p)
    with pytest.raises(VisionError, match=r"big.png: expected 160 x 120 pixels .* 320 x 240"):
        load_image(p)


def test_unreadable_files_are_refused(tmp_path):
    text = tmp_path / "notes.png"
    text.write_text("not an image")
    with pytest.raises(VisionError, match="not an image"):
        load_image(text)
    with pytest.raises(VisionError, match="no such image"):
        load_image(tmp_path / "missing.png")
    good = tmp_path / "good.png"
    Image.new("RGB", (160, 120)).save(good)
    cut = tmp_path / "cut.png"
    cut.write_bytes(good.read_bytes()[:60])
    with pytest.raises(VisionError, match="cut.png"):
        load_image(cut)


def test_rgba_and_greyscale_files_are_read_as_rgb(tmp_path):
    p = tmp_path / "rgba.png"
    Image.new("RGBA", (160, 120), (205, 35, 35, 255)).save(p)
    assert load_image(p).shape == (120, 160, 3)
    g = tmp_path / "grey.png"
    Image.new("L", (160, 120), 10).save(g)
    assert (classify(load_image(g)) == BLACK).all()


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), level=st.sampled_from([0, 64, 128, 255]))
def test_any_image_decodes_to_valid_readings(seed, level):
    rng = np.random.default_rng(seed)
    img = rng.integers(0, level + 1, size=(120, 160, 3), dtype=np.uint8)
    res = decode_image(img, int(seed % 2))
    assert ((res.rays > 0) & (res.rays <= 60)).all()
    assert ((res.inputs > 0) & (res.inputs <= 1)).all()
    # at most one type below the range per column (occlusion)
    assert ((res.rays < 60).sum(axis=0) <= 1).all()
