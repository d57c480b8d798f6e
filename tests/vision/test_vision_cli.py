"""Smoke tests of `evbots vision render|decode|calibrate|fidelity` (tiny budgets)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from PIL import Image
from typer.testing import CliRunner

from evbots.cli.vision_cmd import app
from evbots.simulation.params import OBJECT_TYPES
from evbots.simulation.scene import load_scene, observe_scene
from evbots.vision.decode import NOISELESS_RANGE_BOUND

SCENE = {"world": "test2", "observer": 0,
         "robots": [{"team": "red", "x": 20, "y": 30, "heading_deg": 45},
                    {"team": "green", "x": 40, "y": 52, "heading_deg": 0},
                    {"team": "red", "x": 52, "y": 40, "heading_deg": 90}],
         "goals": [{"team": "green", "x": 60, "y": 70}, {"team": "red", "x": 35, "y": 62}]}


def _run(*args: str):
    return CliRunner().invoke(app, list(args))


@pytest.fixture()
def scene(tmp_path):
    p = tmp_path / "scene.json"
    p.write_text(json.dumps(SCENE))
    return p


def test_render_then_decode_gives_the_sense_readings_within_the_bound(scene, tmp_path):
    png = tmp_path / "eye.png"
    res = _run("render", str(scene), "--png", str(png))
    assert res.exit_code == 0 and f"wrote {png}" in res.output
    with Image.open(png) as im:
        assert im.size == (160, 120) and im.mode == "RGB"
    res = _run("decode", str(png), "--json")
    assert res.exit_code == 0
    out = json.loads(res.output)
    obs = observe_scene(load_scene(scene))
    rays = np.array([out["rays"][t] for t in OBJECT_TYPES])
    assert np.abs(rays - obs.rays).max() <= NOISELESS_RANGE_BOUND
    assert np.abs(np.array(out["inputs"]) - obs.inputs).max() <= NOISELESS_RANGE_BOUND / 60
    assert (rays < 60).sum() > 100  # the scene shows robots, goals and walls


def test_render_noise_is_seeded(scene, tmp_path):
    a, b, c = tmp_path / "a.png", tmp_path / "b.png", tmp_path / "c.png"
    for p, seed in ((a, "1"), (b, "1"), (c, "2")):
        assert _run("render", str(scene), "--png", str(p), "--noise", "1",
                    "--seed", seed).exit_code == 0
    assert a.read_bytes() == b.read_bytes() != c.read_bytes()


def test_decode_team_option_swaps_the_inputs(scene, tmp_path):
    png = tmp_path / "eye.png"
    _run("render", str(scene), "--png", str(png))
    red = np.array(json.loads(_run("decode", str(png), "--json").output)["inputs"])
    green = np.array(json.loads(_run("decode", str(png), "--json", "--team",
                                     "green").output)["inputs"])
    assert np.array_equal(red.reshape(5, 30)[[0, 2, 1, 4, 3]], green.reshape(5, 30))


def test_decode_png_draws_the_decomposition_and_text_summary(scene, tmp_path):
    png, fig = tmp_path / "eye.png", tmp_path / "fig43.png"
    _run("render", str(scene), "--png", str(png))
    res = _run("decode", str(png), "--png", str(fig))
    assert res.exit_code == 0 and fig.stat().st_size > 10_000
    res = _run("decode", str(png))
    assert res.exit_code == 0 and "green_robot" in res.output and "inputs: 150" in res.output


@pytest.mark.parametrize("make,message", [
    (lambda p: Image.new("RGB", (320, 240)).save(p), "expected 160 x 120 pixels"),
    (lambda p: p.write_text("hello"), "not an image"),
    (lambda p: None, "no such image file"),
])
def test_bad_images_fail_with_one_line_and_exit_2(make, message, tmp_path):
    p = tmp_path / "bad.png"
    make(p)
    res = _run("decode", str(p), "--json")
    assert res.exit_code == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0] and "bad.png" in lines[0]
    assert res.stdout == ""


def test_bad_scene_and_values_fail_with_one_line(scene, tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{")
    for args in (("render", str(bad), "--png", str(tmp_path / "x.png")),
                 ("render", str(scene), "--png", str(tmp_path / "x.png"), "--noise", "-1"),
                 ("calibrate", "--scenes", "0"), ("fidelity", "--scenes", "0"),
                 ("decode", str(scene), "--team", "blue")):
        res = _run(*args)
        assert res.exit_code == 2, args
        assert len(res.stderr.strip().splitlines()) == 1, args
    assert not (tmp_path / "x.png").exists()


def test_calibrate_json_reports_k_per_type_and_the_residual():
    res = _run("calibrate", "--scenes", "3", "--json")
    assert res.exit_code == 0
    r = json.loads(res.output)
    assert set(r["per_type"]) == set(OBJECT_TYPES)
    assert {"k", "H", "columns", "rms_residual_in"} <= set(r["per_type"]["wall"])
    assert 150 < r["k"] < 220 and r["rms_residual_in"] > 0
    assert "K (pooled)" in _run("calibrate", "--scenes", "2").output


def test_fidelity_json_and_figure(tmp_path):
    fig = tmp_path / "fig46.png"
    res = _run("fidelity", "--scenes", "4", "--noise", "1", "--seed", "2", "--json",
               "--png", str(fig))
    assert res.exit_code == 0
    r = json.loads(res.output)
    assert r["scenes"] == 4 and r["noise"] == 1.0
    assert 0 < r["relative_error"] < 1 and 0 < r["max_range_error"] < 1
    assert set(r["per_type"]) == set(OBJECT_TYPES)
    assert r["without_noise"]["relative_error"] < r["relative_error"]
    assert fig.stat().st_size > 20_000
    text = _run("fidelity", "--scenes", "2")
    assert text.exit_code == 0 and "dissertation 21.0 %" in text.output
