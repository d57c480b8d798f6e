"""Scene files (issue 2): parsing, refusal of bad scenes with one clear line, sensing."""

from __future__ import annotations

import copy
import json
import math
from pathlib import Path

import numpy as np
import pytest

from evbots.simulation.scene import SceneError, load_scene, observe_scene, parse_scene

GOOD = {
    "world": "train7",
    "robots": [{"team": "green", "x": 10, "y": 34, "heading_deg": 20},
               {"team": "red", "x": 38, "y": 46, "heading_deg": 180},
               {"team": "green", "x": 45, "y": 33, "heading_deg": 0},
               {"team": "red", "x": 52, "y": 50, "heading_deg": 90},
               {"team": "red", "x": 100, "y": 100, "heading_deg": 90}],
    "goals": [{"team": "red", "x": 55, "y": 40}, {"team": "green", "x": 18, "y": 56}],
    "observer": 0,
}


def edited(**changes) -> dict:
    d = copy.deepcopy(GOOD)
    d.update(changes)
    return d


def test_a_good_scene_parses_into_typed_objects():
    sc = parse_scene(GOOD)
    assert sc.world.name == "train7"
    assert len(sc.robots) == 5 and len(sc.goals) == 2 and sc.observer == 0
    assert sc.robots[0].team == 1 and sc.robots[1].team == 0
    assert sc.robots[0].heading == pytest.approx(math.radians(20))
    x, y, r, k = sc.objects()
    assert len(x) == 6  # four other robots and two goals
    np.testing.assert_array_equal(k, [1, 2, 1, 1, 3, 4])
    np.testing.assert_array_equal(r, [3, 3, 3, 3, 4, 4])


def test_scene_observation_is_the_same_compiled_and_reference():
    sc = parse_scene(GOOD)
    fast = observe_scene(sc)
    ref = observe_scene(sc, compiled=False)
    np.testing.assert_allclose(fast.dist, ref.dist, rtol=0, atol=1e-9)
    np.testing.assert_array_equal(fast.kind, ref.kind)
    np.testing.assert_allclose(fast.inputs, ref.inputs, rtol=0, atol=1e-12)
    assert fast.rays.shape == (5, 160) and fast.inputs.shape == (150,)
    # The observer is green: the red robots it sees are opponents (block 2).
    assert fast.rays[1].min() < 60 and fast.inputs[60:90].min() < 1
    assert fast.inputs[60:90].min() == pytest.approx(fast.rays[1].min() / 60)
    j = fast.to_json()
    assert list(j["rays"]) == ["wall", "red_robot", "green_robot", "red_goal", "green_goal"]
    assert all(len(v) == 160 for v in j["rays"].values()) and len(j["inputs"]) == 150


BAD = [
    (edited(robots=[{"team": "blue", "x": 10, "y": 34, "heading_deg": 0}]), "unknown team"),
    (edited(robots=[{"team": "red", "x": 10, "y": 34}]), "missing field 'heading_deg'"),
    (edited(robots=[{"team": "red", "x": 10, "y": 34, "heading_deg": 0, "z": 1}]),
     "unknown field 'z'"),
    (edited(robots=[{"team": "red", "x": "10", "y": 34, "heading_deg": 0}]),
     "robots[0].x must be a finite number"),
    (edited(robots=[{"team": "red", "x": 2, "y": 34, "heading_deg": 0}]), "overlaps a wall"),
    (edited(robots=[{"team": "red", "x": 30, "y": 26, "heading_deg": 0}]), "overlaps a wall"),
    (edited(robots=[{"team": "red", "x": 500, "y": 34, "heading_deg": 0}]),
     "outside the world"),
    (edited(goals=[{"team": "red", "x": 14, "y": 36}]), "robots[0] and goals[0] overlap"),
    (edited(robots=[{"team": "red", "x": 10, "y": 34, "heading_deg": 0},
                    {"team": "green", "x": 15.9, "y": 34, "heading_deg": 0}]),
     "robots[0] and robots[1] overlap"),
    (edited(observer=5), "observer 5 is out of range"),
    (edited(observer=-1), "out of range"),
    (edited(observer=True), "observer must be an integer"),
    (edited(robots=[]), "robots must be a non-empty list"),
    (edited(world="no_such_world"), "world: no_such_world"),
    (edited(world=3), "world must be"),
    ({"world": "train7", "robots": GOOD["robots"], "goals": []}, "missing field 'observer'"),
    ([1, 2], "the scene must be a JSON object"),
]


@pytest.mark.parametrize(("data", "message"), BAD)
def test_bad_scenes_are_refused_with_a_one_line_message(data, message):
    with pytest.raises(SceneError) as err:
        parse_scene(data, source="s.json")
    text = str(err.value)
    assert message in text
    assert text.startswith("s.json: ") and "\n" not in text


def test_touching_objects_are_allowed():
    d = edited(robots=[{"team": "red", "x": 10, "y": 34, "heading_deg": 0},
                       {"team": "green", "x": 16, "y": 34, "heading_deg": 0},
                       {"team": "green", "x": 7, "y": 40, "heading_deg": 0}],
               goals=[], observer=2)  # robots[2] touches the wall face x = 4
    sc = parse_scene(d)
    assert sc.observer == 2


def test_load_scene_reports_bad_json_and_missing_files(tmp_path: Path):
    p = tmp_path / "bad.json"
    p.write_text('{"world": "train7",,}')
    with pytest.raises(SceneError, match=r"bad.json: not valid JSON: .* line 1"):
        load_scene(p)
    with pytest.raises(SceneError, match="no such scene file"):
        load_scene(tmp_path / "missing.json")
    b = tmp_path / "binary.json"
    b.write_bytes(b"\xff\xfe\x00\x81")
    with pytest.raises(SceneError, match="not a text file"):
        load_scene(b)


def test_relative_world_paths_resolve_beside_the_scene(tmp_path: Path):
    from evbots.worlds import format_world, load_world

    (tmp_path / "w.txt").write_text(format_world(load_world("train7")))
    p = tmp_path / "s.json"
    p.write_text(json.dumps(edited(world="w.txt")))
    sc = load_scene(p)
    assert sc.world.walls.shape == (144, 144)
