"""User controllers from Python files and controller specs (docs/controllers.md)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from evbots.controllers import (
    CONTROLLERS,
    Controller,
    ControllerError,
    load_user_controller,
)
from evbots.evaluation.controller_spec import parse_controller

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "controllers" / "spinner.py"


def write(tmp_path: Path, text: str, name: str = "ctrl.py") -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


def test_example_spinner_loads_resets_and_acts() -> None:
    inst = load_user_controller(f"python:{EXAMPLE}:Spinner")
    assert isinstance(inst, Controller) and inst.name == "Spinner"
    inst.reset(np.random.default_rng(0))
    x = np.ones(150)
    x[120 + 2:120 + 5] = 0.5  # opponent goal on the left
    left, right = inst.act(x)
    assert right > left
    x = np.ones(150)
    x[:30] = 0.1  # wall close: spins
    left, right = inst.act(x)
    assert left == -right


def test_example_spinner_plays_a_game_in_the_engine() -> None:
    from evbots.game.engine import play_matches
    from evbots.worlds import load_world, random_placement

    w = load_world("test1")
    p = random_placement(w, np.random.default_rng(0))
    spinner = load_user_controller(f"python:{EXAMPLE}:Spinner")
    out = play_matches(w, p.robots[None], p.goals[None], [spinner, CONTROLLERS["idle"]],
                       np.array([0]), np.array([1]), 30, np.array([1], dtype=np.uint64))
    assert out.results.displacement[0, 0] > 10.0  # the spinner's team moved
    assert out.results.displacement[0, 1] == 0.0  # idle did not


@pytest.mark.parametrize("text, spec_tail, message", [
    (None, "Missing", "no such file"),
    ("class A:\n    pass\n", "Nope", "no class 'Nope'"),
    ("X = 3\n", "X", "'X' is not a class"),
    ("class A:\n    def reset(self, rng): ...\n", "A",
     "does not derive from evbots.controllers.user.Controller (missing act)"),
    ("from evbots.controllers.user import Controller\nclass A(Controller):\n    pass\n", "A",
     "does not define act"),
    ("def broken(:\n", "A", "syntax error"),
    ("raise RuntimeError('boom')\n", "A", "import failed: RuntimeError: boom"),
])
def test_user_controller_errors_are_one_line_naming_the_file(
        tmp_path: Path, text: str | None, spec_tail: str, message: str) -> None:
    path = tmp_path / "ctrl.py" if text is None else write(tmp_path, text)
    with pytest.raises(ControllerError) as info:
        load_user_controller(f"python:{path}:{spec_tail}")
    msg = str(info.value)
    assert message in msg and str(path) in msg and "\n" not in msg


def test_syntax_error_message_names_the_line(tmp_path: Path) -> None:
    path = write(tmp_path, "x = 1\n\ndef broken(:\n")
    with pytest.raises(ControllerError, match=rf"{path}:3: syntax error"):
        load_user_controller(f"python:{path}:A")


@pytest.mark.parametrize("spec", ["python:nocolon", "python:file.txt:A", "python:f.py:1x"])
def test_malformed_python_specs_are_rejected(spec: str) -> None:
    with pytest.raises(ControllerError, match="controller"):
        load_user_controller(spec)


@pytest.mark.parametrize("name", sorted(CONTROLLERS))
def test_named_specs_resolve_to_the_registry(name: str) -> None:
    spec = parse_controller(name)
    assert spec.kind == "named" and spec.label == name
    # in a task whose robots have the inputs it reads (150; sound-homer: the sound task's)
    assert spec.resolve(n_inputs=CONTROLLERS[name].min_inputs) is CONTROLLERS[name]


def test_a_named_controller_reading_more_inputs_than_the_task_gives_is_one_line() -> None:
    with pytest.raises(ControllerError,
                       match="takes 154 inputs, a robot has 150 \\(150 in the task ctf"):
        parse_controller("sound-homer").resolve()


def test_python_spec_parses_and_resolves() -> None:
    spec = parse_controller(f"python:{EXAMPLE}:Spinner")
    assert spec.kind == "python" and spec.name == "Spinner" and spec.path == EXAMPLE
    assert isinstance(spec.resolve(), Controller)


def _networks(n: int):
    from evbots.networks import initial_network

    return [initial_network(np.random.default_rng(i)) for i in range(n)]


def test_genome_specs_json_population_and_index(tmp_path: Path) -> None:
    from evbots.networks.files import save_networks

    nets = _networks(3)
    pop = tmp_path / "pop.evnet"
    js = tmp_path / "one.json"
    save_networks(pop, nets)
    save_networks(js, nets[:1])
    assert parse_controller(str(js)).resolve().equals(nets[0])
    first = parse_controller(str(pop))
    assert first.kind == "genome" and first.index == 0 and first.resolve().equals(nets[0])
    third = parse_controller(f"{pop}#2")
    assert third.index == 2 and third.resolve().equals(nets[2])
    with pytest.raises(ControllerError, match="has 3 network"):
        parse_controller(f"{pop}#5").resolve()


def test_corrupt_genome_file_is_a_controller_error(tmp_path: Path) -> None:
    bad = write(tmp_path, "not a network", "bad.evnet")
    with pytest.raises(ControllerError, match="bad.evnet"):
        parse_controller(str(bad)).resolve()


def test_run_directory_specs(tmp_path: Path) -> None:
    run = tmp_path / "run"
    run.mkdir()
    assert parse_controller(str(run)).kind == "run"
    spec = parse_controller(f"{run}@150")
    assert spec.kind == "run" and spec.generation == 150 and spec.path == run
    with pytest.raises(ControllerError):
        spec.resolve()  # not a run: a clear error, not a traceback


@pytest.mark.parametrize("spec, message", [
    ("", "empty"),
    ("kbb", "unknown controller 'kbb'"),
    ("missing/file.json", "no such file"),
    ("missing.evnet#2", "no such network file"),
    ("missing_dir@3", "no such run directory"),
])
def test_bad_specs_are_rejected_with_clear_messages(spec: str, message: str) -> None:
    with pytest.raises(ControllerError, match=message):
        parse_controller(spec)


def test_non_integer_suffix_is_rejected(tmp_path: Path) -> None:
    with pytest.raises(ControllerError, match="not an integer"):
        parse_controller(f"{tmp_path}/x.evnet#two")
