"""User code is contained (issue 25): a ``python:FILE.py:Class`` controller that raises,
or calls ``sys.exit``, at import, in ``__init__``, ``reset`` or ``act`` stops the command
with one line naming the file, the class and the step, and exit 2 (docs/controllers.md)."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from evbots.cli.main import app
from evbots.controllers.errors import ControllerError
from evbots.controllers.user import load_user_controller

runner = CliRunner()

HEAD = "import sys\nfrom evbots.controllers.user import Controller\n"


def _controller(tmp_path, body: str, top: str = ""):
    path = tmp_path / "mine.py"
    path.write_text(HEAD + top + "class Mine(Controller):\n" + body)
    return path


def _one_line(*args) -> str:
    res = runner.invoke(app, [str(a) for a in args])
    assert res.exit_code == 2, res.output
    assert isinstance(res.exception, SystemExit), res.exception
    lines = res.output.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in res.output, res.output
    return lines[0]


def _play(path) -> str:
    return _one_line(
        "play", "--red", f"python:{path}:Mine", "--green", "idle", "--max-steps", "5", "--seed", "1"
    )


ACT = "    def act(self, inputs):\n        return 0.5, 0.5\n"


@pytest.mark.parametrize(
    ("top", "expected"),
    [
        ("sys.exit(0)\n", "import failed: called sys.exit(0)"),
        ("sys.exit('bye')\n", "import failed: called sys.exit('bye')"),
        ("raise KeyError('k')\n", "import failed: KeyError: 'k'"),
    ],
)
def test_a_module_that_exits_or_raises_at_import_is_one_line_naming_the_file(
    tmp_path, top, expected
):
    path = _controller(tmp_path, ACT, top)
    with pytest.raises(ControllerError) as info:
        load_user_controller(f"python:{path}:Mine")
    assert str(info.value) == f"{path}: {expected}"
    assert _play(path) == f"error: {path}: {expected}"


def test_sys_exit_in_init_is_one_line(tmp_path):
    path = _controller(tmp_path, "    def __init__(self):\n        sys.exit(3)\n" + ACT)
    assert _play(path) == f"error: {path}: Mine() failed: called sys.exit(3)"


def test_act_raising_names_the_file_class_and_step(tmp_path):
    path = _controller(
        tmp_path,
        "    def reset(self, rng):\n        self.t = 0\n"
        "    def act(self, inputs):\n        self.t += 1\n"
        "        if self.t == 3:\n"
        "            raise ZeroDivisionError('oops')\n"
        "        return 0.5, 0.5\n",
    )
    assert _play(path) == (
        f"error: {path}: user controller Mine: act at step 2 of game 0 "
        "raised ZeroDivisionError: oops"
    )


def test_sys_exit_in_act_is_one_line_and_exit_2_not_0(tmp_path):
    path = _controller(tmp_path, "    def act(self, inputs):\n        sys.exit(0)\n")
    assert _play(path) == (
        f"error: {path}: user controller Mine: act at step 0 of game 0 called sys.exit(0)"
    )


def test_act_returning_no_pair_is_one_line(tmp_path):
    path = _controller(tmp_path, "    def act(self, inputs):\n        return None\n")
    line = _play(path)
    assert line.startswith(
        f"error: {path}: user controller Mine: act at step 0 of game 0 raised TypeError: "
    )


def test_reset_raising_is_one_line(tmp_path):
    path = _controller(
        tmp_path, "    def reset(self, rng):\n        raise ValueError('no')\n" + ACT
    )
    assert _play(path) == (
        f"error: {path}: user controller Mine: reset at the start of game 0 raised ValueError: no"
    )
