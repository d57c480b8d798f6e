"""Worlds: the text format, the built-in registry, placement (docs/worlds.md)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy import ndimage
from typer.testing import CliRunner

from evbots.cli.main import app
from evbots.simulation.geometry import disc_overlaps_walls, disc_overlaps_walls_reference
from evbots.worlds import (
    BUILTIN_WORLDS,
    World,
    WorldError,
    format_world,
    load_world,
    parse_world,
    random_placement,
)

SUGGESTED = {"train1": 72, "train7": 144, "test3": 144}


@pytest.mark.parametrize("name", BUILTIN_WORLDS)
def test_every_builtin_world_is_enclosed_connected_and_has_16_inch_corridors(name):
    w = load_world(name)
    assert w.walls[0].all() and w.walls[-1].all() and w.walls[:, 0].all() and w.walls[:, -1].all()
    free = ~w.walls
    _, components = ndimage.label(free)
    assert components == 1
    opened = ndimage.binary_opening(free, structure=np.ones((16, 16), bool))
    assert not (free & ~opened).any(), "a passage narrower than 16 in"


def test_builtin_sizes_follow_the_spec():
    for name, size in SUGGESTED.items():
        w = load_world(name)
        assert (w.width, w.height) == (size, size)
    sizes = [load_world(f"train{k}").width for k in range(1, 8)]
    assert sizes == sorted(sizes) and sizes[0] == 72 and sizes[-1] == 144
    assert load_world("huge").width >= 400
    assert not load_world("test1").walls[1:-1, 1:-1][4:-4, 4:-4].any()


def test_cell_indexing_counts_rows_from_the_bottom():
    text = "name: t\ncell_size: 2\n---\n#####\n#..##\n#...#\n#####\n"
    w = parse_world(text)
    assert w.cell_size == 2.0 and (w.width_cells, w.height_cells) == (5, 4)
    # rows()[0] is the top row; walls[j, i] with j from the bottom
    assert w.rows() == ["#####", "#..##", "#...#", "#####"]
    assert w.walls[2, 3] and not w.walls[1, 3]
    assert w.cell_of(7.9, 4.1) == (3, 2)


def test_scale_expands_each_character_into_a_block():
    w = parse_world("scale: 3\n---\n###\n#.#\n###\n")
    assert w.walls.shape == (9, 9)
    assert not w.walls[3:6, 3:6].any() and w.walls.sum() == 81 - 9


def test_format_then_parse_round_trips():
    w = load_world("train3")
    again = parse_world(format_world(w, scale=4))
    assert np.array_equal(again.walls, w.walls) and again.name == "train3"


@pytest.mark.parametrize(
    ("text", "fault"),
    [
        ("", "empty world file"),
        ("name: x\n###\n#.#\n###\n", "no '---' line"),
        ("---\n###\n#.#\n##\n", ":4: ragged row"),
        ("---\n###\n#x#\n###\n", ":3: unknown character 'x'"),
        ("---\n###\n#..\n###\n", ":3: no enclosing border"),
        ("---\n#.#\n#.#\n###\n", ":2: no enclosing border"),
        ("colour: red\n---\n###\n#.#\n###\n", ":1: unknown header field 'colour'"),
        ("scale: two\n---\n###\n#.#\n###\n", ":1: scale must be an integer"),
        ("---\n#####\n#...#\n\n#...#\n#####\n", ":4: blank line inside the map"),
    ],
)
def test_malformed_world_text_names_the_line_and_fault(text, fault, tmp_path):
    p = tmp_path / "bad.txt"
    p.write_text(text)
    with pytest.raises(WorldError, match=rf"bad\.txt{fault}" if fault.startswith(":")
                       else fault):
        load_world(str(p))


def test_world_without_room_for_the_objects_is_refused(tmp_path):
    p = tmp_path / "tiny.txt"
    p.write_text("---\n" + "#" * 12 + "\n" + ("#" + "." * 10 + "#\n") * 10 + "#" * 12 + "\n")
    with pytest.raises(WorldError, match="tiny.txt: no room for 4 robots and 2 goals"):
        load_world(str(p))


def test_binary_and_missing_world_files_are_refused(tmp_path):
    p = tmp_path / "b.txt"
    p.write_bytes(b"\x00\x01\x02---")
    with pytest.raises(WorldError, match="binary file"):
        load_world(str(p))
    with pytest.raises(WorldError, match="no such world file"):
        load_world(str(tmp_path / "missing.txt"))
    with pytest.raises(WorldError, match="no built-in world of that name"):
        load_world("train8")


@pytest.mark.parametrize("name", ["train1", "train7", "test3", "huge"])
def test_random_placement_respects_every_clearance(name):
    w = load_world(name)
    rng = np.random.default_rng(7)
    for _ in range(20):
        p = random_placement(w, rng)
        objs = [(*p.goals[t], 4.0) for t in range(2)] + [(x, y, 3.0) for x, y, _ in p.robots]
        for x, y, r in objs:
            assert not disc_overlaps_walls(w.walls, w.cell_size, x, y, r + 1.0)
        for a in range(len(objs)):
            for b in range(a + 1, len(objs)):
                d = np.hypot(objs[a][0] - objs[b][0], objs[a][1] - objs[b][1])
                assert d >= objs[a][2] + objs[b][2] + 2.0
        for k, (x, y, h) in enumerate(p.robots):
            opp = p.goals[1 - k % 2]
            assert np.hypot(x - opp[0], y - opp[1]) >= 24.0
            assert -np.pi <= h <= np.pi


def test_placement_depends_only_on_the_generator_state():
    w = load_world("train7")
    a = random_placement(w, np.random.default_rng(123))
    b = random_placement(w, np.random.default_rng(123))
    c = random_placement(w, np.random.default_rng(124))
    assert a == b and a != c


def test_disc_wall_overlap_kernel_matches_reference():
    w = load_world("test3")
    rng = np.random.default_rng(0)
    for _ in range(300):
        x, y = rng.uniform(-2, w.width + 2, 2)
        r = rng.uniform(0.5, 6)
        assert disc_overlaps_walls(w.walls, 1.0, x, y, r) == \
            disc_overlaps_walls_reference(w.walls, 1.0, x, y, r)
    # touching a wall face exactly is not an overlap
    walls = np.zeros((10, 10), bool)
    walls[:, 0] = True
    assert not disc_overlaps_walls(walls, 1.0, 4.0, 5.0, 3.0)
    assert disc_overlaps_walls(walls, 1.0, 3.999, 5.0, 3.0)


runner = CliRunner()


def test_cli_world_show_json_prints_rows_top_first():
    res = runner.invoke(app, ["world", "show", "train2", "--json"])
    assert res.exit_code == 0
    data = json.loads(res.stdout)
    assert set(data) == {"name", "cell_size", "width_cells", "height_cells", "rows"}
    assert data["width_cells"] == 84 and len(data["rows"]) == 84
    w = World("t", 1.0, np.array([[c == "#" for c in r] for r in data["rows"][::-1]]))
    assert np.array_equal(w.walls, load_world("train2").walls)


def test_cli_world_show_png_and_list(tmp_path):
    res = runner.invoke(app, ["world", "show", "maze", "--png", str(tmp_path / "m.png")])
    assert res.exit_code == 0 and (tmp_path / "m.png").stat().st_size > 1000
    res = runner.invoke(app, ["worlds"])
    assert res.exit_code == 0
    for name in BUILTIN_WORLDS:
        assert name in res.stdout


def test_cli_malformed_world_exits_2_with_one_line(tmp_path):
    p = tmp_path / "bad.txt"
    p.write_text("---\n###\n#?#\n###\n")
    res = runner.invoke(app, ["world", "show", str(p), "--json"])
    assert res.exit_code == 2
    assert res.stderr.strip().count("\n") == 0 and "bad.txt:3: unknown character" in res.stderr


def test_builtin_folder_matches_the_registry():
    from importlib import resources

    files = {p.name[:-4] for p in resources.files("evbots.worlds").joinpath("builtin").iterdir()
             if p.name.endswith(".txt")}
    assert files == set(BUILTIN_WORLDS)
