"""The ``evbots sense`` command, run through a tiny typer app (CliRunner)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import typer
from typer.testing import CliRunner

from evbots.cli.sense_cmd import sense
from evbots.simulation.scene import load_scene, observe_scene

app = typer.Typer(pretty_exceptions_enable=False, add_completion=False)
app.command("sense")(sense)


@app.command("other")
def _other() -> None:  # a second command keeps "sense" a sub-command, as in evbots
    pass


SCENE = {
    "world": "train7",
    "robots": [{"team": "green", "x": 10, "y": 34, "heading_deg": 20},
               {"team": "red", "x": 38, "y": 46, "heading_deg": 180},
               {"team": "green", "x": 45, "y": 33, "heading_deg": 0},
               {"team": "red", "x": 52, "y": 50, "heading_deg": 90}],
    "goals": [{"team": "red", "x": 55, "y": 40}, {"team": "green", "x": 18, "y": 56}],
    "observer": 0,
}


@pytest.fixture
def scene_file(tmp_path: Path) -> Path:
    p = tmp_path / "scene.json"
    p.write_text(json.dumps(SCENE))
    return p


def test_sense_json_prints_rays_by_world_colour_and_team_view_inputs(scene_file: Path):
    res = CliRunner().invoke(app, ["sense", str(scene_file), "--json"])
    assert res.exit_code == 0, res.output
    out = json.loads(res.stdout)
    assert list(out["rays"]) == ["wall", "red_robot", "green_robot", "red_goal", "green_goal"]
    assert all(len(v) == 160 for v in out["rays"].values())
    assert len(out["inputs"]) == 150
    obs = observe_scene(load_scene(scene_file))
    np.testing.assert_array_equal(np.array(list(out["rays"].values())), obs.rays)
    np.testing.assert_array_equal(out["inputs"], obs.inputs)
    assert min(out["rays"]["red_robot"]) < 60  # the green observer sees red robots ...
    assert min(out["inputs"][60:90]) < 1       # ... as opponents


def test_sense_png_writes_an_image(scene_file: Path, tmp_path: Path):
    png = tmp_path / "fan.png"
    res = CliRunner().invoke(app, ["sense", str(scene_file), "--png", str(png)])
    assert res.exit_code == 0, res.output
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000


def test_sense_without_options_prints_a_summary(scene_file: Path):
    res = CliRunner().invoke(app, ["sense", str(scene_file)])
    assert res.exit_code == 0
    assert "red_robot" in res.stdout and "inputs: 150 values" in res.stdout


@pytest.mark.parametrize(("scene", "message"), [
    ({**SCENE, "observer": 9}, "observer 9 is out of range"),
    ({**SCENE, "goals": [{"team": "purple", "x": 55, "y": 40}]}, "unknown team"),
    ({**SCENE, "goals": [{"team": "red", "x": 30, "y": 26}]}, "overlaps a wall"),
    ({**SCENE, "world": "nowhere"}, "world: nowhere"),
])
def test_bad_scenes_exit_2_with_one_line_and_no_traceback(tmp_path: Path, scene, message):
    p = tmp_path / "bad.json"
    p.write_text(json.dumps(scene))
    res = CliRunner().invoke(app, ["sense", str(p), "--json"])
    assert res.exit_code == 2
    assert res.stdout == ""
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0] and lines[0].startswith("error: ")
    assert "Traceback" not in res.output


def test_bad_json_and_missing_file_exit_2(tmp_path: Path):
    p = tmp_path / "broken.json"
    p.write_text("{not json")
    for path in (p, tmp_path / "absent.json"):
        res = CliRunner().invoke(app, ["sense", str(path)])
        assert res.exit_code == 2
        assert len(res.stderr.strip().splitlines()) == 1
