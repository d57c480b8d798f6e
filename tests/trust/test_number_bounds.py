"""Absurd numbers are refused where they are read (issue 25): an integer of hundreds or
thousands of digits, or a finite float far outside a field's documented range, anywhere in a
network, scene, config, design, world or demonstration file, is one line of the reader's
error naming the file and the field, never an ``OverflowError`` or a silent acceptance
(docs/limits.md)."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from evbots.evolution.config import ConfigError, load_config
from evbots.experiments.demonstrations import DemoError, read_demo
from evbots.networks.files import NetworkFileError, load_networks, network_to_json
from evbots.networks.initial import initial_network
from evbots.simulation.scene import SceneError, load_scene
from evbots.studies.design import DesignError, load_design
from evbots.worlds.format import WorldError, read_world_file

#: Integer texts of 20 to 5 000 digits, either sign.
LONG_INTEGERS = st.builds(
    lambda sign, digits, n: sign + str(digits) + "0" * n,
    st.sampled_from(["", "-"]),
    st.integers(1, 9),
    st.integers(19, 5000),
)
SETTINGS = settings(
    max_examples=15, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)

SCENE = {
    "world": "train7",
    "robots": [
        {"team": "green", "x": 10, "y": 34, "heading_deg": 20},
        {"team": "red", "x": 38, "y": 46, "heading_deg": 180},
    ],
    "goals": [{"team": "red", "x": 55, "y": 40}, {"team": "green", "x": 18, "y": 56}],
    "observer": 0,
}


def _refused(error, load, path, field: str) -> str:
    with pytest.raises(error) as info:
        load(path)
    line = str(info.value)
    assert "\n" not in line and str(path.name) in line
    assert field in line, line
    return line


def _with_text(obj, marker: str, text: str) -> str:
    """``obj`` as JSON with the number ``marker`` stands for replaced by ``text``."""
    return json.dumps(obj).replace(marker, text, 1)


@SETTINGS
@given(text=LONG_INTEGERS, where=st.sampled_from(["weight", "bias"]))
def test_long_integers_in_a_network_json_are_one_line(tmp_path, text, where):
    obj = network_to_json(initial_network(np.random.default_rng(0), n_internal=1))
    if where == "weight":
        obj["neurons"][0]["inputs"][0][1] = 0.123456789
        field = "neurons[0].inputs[0][1]"
    else:
        obj["neurons"][0]["bias"] = 0.123456789
        field = "neurons[0].bias"
    path = tmp_path / "net.json"
    path.write_text(_with_text(obj, "0.123456789", text))
    line = _refused(NetworkFileError, load_networks, path, field)
    assert re.search(r"\(\d+ digits\) is out of range", line)


@SETTINGS
@given(text=LONG_INTEGERS, key=st.sampled_from(["x", "y", "heading_deg"]))
def test_long_integers_in_a_scene_are_one_line(tmp_path, text, key):
    obj = json.loads(json.dumps(SCENE))
    obj["robots"][1][key] = 0.123456789
    path = tmp_path / "scene.json"
    path.write_text(_with_text(obj, "0.123456789", text))
    _refused(SceneError, load_scene, path, f"robots[1].{key}")


@SETTINGS
@given(
    text=LONG_INTEGERS,
    suffix=st.sampled_from([".json", ".toml"]),
    field=st.sampled_from(["seed", "mutation.weight_range", "simulation.motor_noise"]),
)
def test_long_integers_in_a_config_are_one_line(tmp_path, text, suffix, field):
    path = tmp_path / f"c{suffix}"
    table, _, key = field.rpartition(".")
    if suffix == ".json":
        body = f'"{key}": {text}'
        path.write_text("{" + (f'"{table}": {{{body}}}' if table else body) + "}")
    else:
        path.write_text((f"[{table}]\n" if table else "") + f"{key} = {text}\n")
    _refused(
        ConfigError,
        load_config,
        path,
        field if suffix == ".json" or len(text.lstrip("-")) < 4300 else "c.toml",
    )


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("mutation.weight_range", "1e308"),
        ("network.weight_range", "1e300"),
        ("simulation.motor_noise", "1e300"),
        ("simulation.sensor_noise", "1e300"),
        ("fitness.win_win", "1e300"),
        ("fitness.alpha", "1e300"),
        ("threshold", "1e300"),
        ("mutation.activity_threshold", "1e300"),
    ],
)
def test_finite_floats_far_outside_a_config_fields_range_are_refused(tmp_path, field, value):
    table, _, key = field.rpartition(".")
    path = tmp_path / "c.toml"
    path.write_text(
        'preset = "population4"\n' + (f"[{table}]\n" if table else "") + f"{key} = {value}\n"
    )
    _refused(ConfigError, load_config, path, field)


@SETTINGS
@given(text=LONG_INTEGERS)
def test_long_integers_in_a_design_are_one_line(tmp_path, text):
    path = tmp_path / "d.toml"
    path.write_text(f"generations = {text}\n")
    _refused(DesignError, load_design, path, "d.toml")


@SETTINGS
@given(value=st.one_of(LONG_INTEGERS, st.sampled_from(["1e300", "1e20", "-1e300"])))
def test_absurd_cell_sizes_of_a_world_are_one_line(tmp_path, value):
    path = tmp_path / "w.txt"
    path.write_text(
        f"cell_size: {value}\n---\n"
        + "\n".join(["#" * 12] + ["#" + "." * 10 + "#"] * 10 + ["#" * 12])
        + "\n"
    )
    _refused(WorldError, read_world_file, path, "cell_size")


@SETTINGS
@given(text=LONG_INTEGERS)
def test_long_scales_of_a_world_are_one_short_line(tmp_path, text):
    path = tmp_path / "w.txt"
    path.write_text(
        f"scale: {text}\n---\n"
        + "\n".join(["#" * 12] + ["#" + "." * 10 + "#"] * 10 + ["#" * 12])
        + "\n"
    )
    line = _refused(WorldError, read_world_file, path, "scale")
    assert len(line) < len(str(path)) + 120


@SETTINGS
@given(text=LONG_INTEGERS)
def test_long_integers_in_a_demonstration_are_one_line(tmp_path, text):
    path = tmp_path / "demo.jsonl"
    step = {"type": "step", "inputs": [0.5] * 150, "command": [0.25, 0.125]}
    path.write_text(
        json.dumps({"type": "header", "format": "evbots-demo-1"})
        + "\n"
        + _with_text(step, "0.125", text)
        + "\n"
    )
    _refused(DemoError, read_demo, path, "demo.jsonl:2")


def _evb_with(tmp_path, value: float):
    import dataclasses

    from evbots.networks.files import save_networks

    net = initial_network(np.random.default_rng(0), n_internal=1)
    w = net.weights.copy()
    w[tuple(np.argwhere(net.mask)[0])] = value
    path = tmp_path / "net.evb"
    save_networks(path, [dataclasses.replace(net, weights=w)])
    return path


@SETTINGS
@given(
    value=st.floats(allow_nan=False, allow_infinity=False, min_value=-1.7e308, max_value=1.7e308)
)
def test_any_finite_weight_of_a_evb_file_loads_and_plays_a_bounded_game(tmp_path, value):
    from evbots.controllers.registry import CONTROLLERS
    from evbots.game.single import play_one
    from evbots.worlds import load_world

    (net,) = load_networks(_evb_with(tmp_path, value))
    game = play_one(load_world("test1"), net, CONTROLLERS["idle"], seed=1, max_steps=3)
    assert game.summary()["steps"] <= 3


def test_a_non_finite_weight_in_a_evb_file_is_one_line(tmp_path):
    path = _evb_with(tmp_path, 1.0)
    import io
    import zipfile

    raw = path.read_bytes()
    with zipfile.ZipFile(io.BytesIO(raw)) as zf:
        members = {i.filename: zf.read(i) for i in zf.infolist()}
    name = next(n for n in members if "conn_w" in n)
    arr = np.load(io.BytesIO(members[name]))
    arr.flat[0] = np.inf
    buf = io.BytesIO()
    np.save(buf, arr)
    members[name] = buf.getvalue()
    with zipfile.ZipFile(path, "w") as zf:
        for n, data in members.items():
            zf.writestr(n, data)
    _refused(NetworkFileError, load_networks, path, "net.evb")


@pytest.mark.parametrize(
    ("args", "line"),
    [
        (["--seed", str(2**63)], f"--seed {2**63}: must be from 0 to {2**63 - 1}"),
        (["--max-steps", "99999999999"], "--max-steps 99999999999: must be from 1 to 10000"),
    ],
)
def test_league_play_bounds_its_seed_and_game_length_before_any_game(args, line):
    from evbots.league.db import LeagueError
    from evbots.league.play import check_play_args

    seed = int(args[1]) if args[0] == "--seed" else 1
    max_steps = int(args[1]) if args[0] == "--max-steps" else 400
    with pytest.raises(LeagueError) as info:
        check_play_args(2, ["test1"], seed, max_steps, 1)
    assert str(info.value) == line


@SETTINGS
@given(value=st.floats(allow_nan=False, allow_infinity=False).filter(lambda v: abs(v) > 1e6))
def test_headings_beyond_a_million_degrees_in_a_scene_are_one_line(tmp_path, value):
    obj = json.loads(json.dumps(SCENE))
    obj["robots"][1]["heading_deg"] = value
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(obj))
    line = _refused(SceneError, load_scene, path, "robots[1].heading_deg")
    assert line.endswith(f"robots[1].heading_deg {value:g} is out of range (at most 1e+06 "
                         "degrees either way)")


@SETTINGS
@given(value=st.floats(-1e6, 1e6))
def test_headings_within_a_million_degrees_are_read(tmp_path, value):
    obj = json.loads(json.dumps(SCENE))
    obj["robots"][0]["heading_deg"] = value
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(obj))
    assert load_scene(path).robots[0].heading == pytest.approx(np.radians(value))


def _demo_with(tmp_path, field: str, index: int, value) -> object:
    step = {"type": "step", "inputs": [0.5] * 150, "command": [0.25, -0.25]}
    step[field][index] = value
    path = tmp_path / "demo.jsonl"
    path.write_text(json.dumps({"type": "header", "format": "evbots-demo-1"}) + "\n"
                    + json.dumps(step) + "\n")
    return path


@SETTINGS
@given(
    case=st.one_of(
        st.tuples(st.just("inputs"), st.integers(0, 149),
                  st.floats(allow_nan=False, allow_infinity=False).filter(
                      lambda v: not 0 <= v <= 1)),
        st.tuples(st.just("command"), st.integers(0, 1),
                  st.floats(allow_nan=False, allow_infinity=False).filter(
                      lambda v: not -1 <= v <= 1)),
    )
)
def test_demonstration_values_outside_their_range_are_one_line(tmp_path, case):
    field, index, value = case
    path = _demo_with(tmp_path, field, index, value)
    words = "0 to 1" if field == "inputs" else "-1 to 1"
    line = _refused(DemoError, read_demo, path, f"demo.jsonl:2: {field}[{index}]")
    assert line == f"{path}:2: {field}[{index}] {value:g} is out of range ({words})"


@SETTINGS
@given(value=st.one_of(st.text(max_size=5), st.booleans(), st.none(),
                       st.lists(st.floats(0, 1), max_size=2)),
       field=st.sampled_from(["inputs", "command"]))
def test_demonstration_values_that_are_not_numbers_are_one_line(tmp_path, value, field):
    path = _demo_with(tmp_path, field, 1, value)
    _refused(DemoError, read_demo, path, f"demo.jsonl:2: {field}[1]")


@SETTINGS
@given(inputs=st.lists(st.floats(0, 1), min_size=150, max_size=150),
       command=st.lists(st.floats(-1, 1), min_size=2, max_size=2))
def test_demonstration_values_in_their_range_are_read(tmp_path, inputs, command):
    path = tmp_path / "demo.jsonl"
    path.write_text(json.dumps({"type": "header", "format": "evbots-demo-1"}) + "\n"
                    + json.dumps({"type": "step", "inputs": inputs, "command": command}) + "\n")
    demo = read_demo(path)
    assert demo.inputs.tolist() == [inputs] and demo.commands.tolist() == [command]


DESIGN_NUMBERS = ("generations", "pairs", "evaluation_max_steps", "best_tournaments",
                  "evaluation_seed", "chunk_generations", "initial_seed_offset")
#: A TOML value a hand edit might leave: any integer TOML holds, a float (inf and nan
#: included), a string.
TOML_VALUES = st.one_of(
    st.integers(-(2**63), 2**63 - 1).map(str),
    st.floats().map(lambda v: "nan" if v != v else ("inf" if v == float("inf") else
                                                   "-inf" if v == -float("inf") else repr(v))),
    st.text(alphabet="abc019", max_size=6).map(json.dumps),
)


@SETTINGS
@given(field=st.sampled_from(DESIGN_NUMBERS), value=TOML_VALUES)
def test_any_number_of_a_design_is_read_or_one_line_naming_the_field(tmp_path, field, value):
    path = tmp_path / "d.toml"
    fields = {"generations": "3", "pairs": "1", "evaluation_max_steps": "15",
              "best_tournaments": "1", "evaluation_seed": "1", "chunk_generations": "2",
              "initial_seed_offset": "2002", field: value}
    path.write_text('name = "t"\nseeds = [1, 2]\nevaluate_generations = [2]\n'
                    'opponents = ["idle"]\nworlds = ["test1"]\n'
                    + "".join(f"{k} = {v}\n" for k, v in fields.items())
                    + '[conditions.a]\npreset = "population1"\n')
    try:
        design = load_design(path)
    except DesignError as exc:
        line = str(exc)
        assert "\n" not in line and line.startswith(f"{path}: ") and field in line, line
        return
    assert getattr(design, field) == int(value)  # accepted only as the integer written


@pytest.mark.parametrize("kind, field, value, needle", [
    ("header", "seed", -1, "seed -1 must be an integer from 0"),
    ("header", "seed", 2**64, "seed: integer 184"),  # caught by the digit bound first
    ("header", "max_steps", 0, "max_steps 0 must be an integer from 1 to 10000"),
    ("header", "max_steps", 1.5, "max_steps 1.5 must be an integer"),
    ("header", "robot", 4, "robot 4 must be an integer from 0 to 3"),
    ("header", "robot", True, "robot true must be an integer"),
    ("header", "team", "blue", 'team "blue" must be one of "red", "green"'),
    ("outcome", "steps", 10**6, "steps 1000000 must be an integer from 0 to 10000"),
    ("outcome", "winner", "both", 'winner "both" must be one of "red", "green", null'),
    ("outcome", "result", "won", 'result "won" must be one of "win", "loss", "draw"')])
def test_a_demonstrations_header_and_outcome_numbers_are_bounded(tmp_path, kind, field,
                                                                 value, needle):
    header = {"type": "header", "format": "evbots-demo-1", "seed": 3, "max_steps": 400,
              "robot": 0, "team": "red"}
    outcome = {"type": "outcome", "winner": None, "steps": 400, "result": "draw"}
    (header if kind == "header" else outcome)[field] = value
    path = tmp_path / "demo.jsonl"
    path.write_text("\n".join(json.dumps(o) for o in (header, outcome)) + "\n")
    line = _refused(DemoError, read_demo, path, f"demo.jsonl:{1 if kind == 'header' else 2}")
    assert needle in line
    (header if kind == "header" else outcome)[field] = {"seed": 3, "max_steps": 400,
                                                        "robot": 0, "team": "red",
                                                        "steps": 400, "winner": None,
                                                        "result": "draw"}[field]
    path.write_text("\n".join(json.dumps(o) for o in (header, outcome)) + "\n")
    assert read_demo(path).outcome["result"] == "draw"
