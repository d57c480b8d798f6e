"""The task registry (evbots.tasks; docs/tasks.md): every task is one definition the
engine plays, with its documented parameters, its input count and a baseline controller
that reads those inputs; `evbots tasks` lists them all."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
from typer.testing import CliRunner

from evbots.cli.main import app
from evbots.controllers import CONTROLLERS
from evbots.game.engine import play_matches
from evbots.game.stepper import Stepper
from evbots.game.types import GameOptions
from evbots.tasks import DEFAULT_TASK, TASKS, TaskError, get_task
from evbots.worlds import load_world, random_placement


@pytest.fixture(params=sorted(TASKS))
def task(request):
    return TASKS[request.param]


def test_the_tasks_that_run_are_ctf_sound_forage_flock_ctf_stall_and_ctf_trail_ctf_the_default():
    assert list(TASKS) == ["ctf", "sound", "forage", "flock", "ctf-stall", "ctf-trail"]
    assert DEFAULT_TASK == "ctf"
    assert get_task("ctf").n_inputs() == 150 and get_task("ctf").sound is None
    assert get_task("sound").n_inputs() == 154 and get_task("sound").food is None
    assert get_task("forage").n_inputs() == 180 and get_task("forage").sound is None
    assert get_task("flock").n_inputs() == 150 and get_task("flock").robots_per_team == 4
    assert get_task("ctf-stall").n_inputs() == 151 and get_task("ctf-stall").stall
    assert not any(get_task(t).stall for t in ("ctf", "sound", "forage", "flock"))
    assert get_task("ctf-trail").n_inputs() == 154 and get_task("ctf-trail").stall
    assert get_task("ctf-trail").trail_index() == 150
    assert not any(get_task(t).trail for t in ("ctf", "sound", "forage", "flock", "ctf-stall"))
    assert all(get_task(t).robots_per_team == 2
               for t in ("ctf", "sound", "forage", "ctf-stall", "ctf-trail"))


def test_every_task_has_an_end_and_names_a_baseline_that_reads_its_inputs(task):
    assert task.end == ("food" if task.food else "gather" if task.gather_radius else "capture")
    assert task.success and task.cites.startswith("dissertation")
    baseline = CONTROLLERS[task.baseline]
    assert baseline.min_inputs <= task.n_inputs()
    params = {p.name: p.value for p in task.parameters()}
    assert params["inputs"] == task.n_inputs() and params["baseline"] == task.baseline


def test_the_sound_task_documents_its_model_parameters():
    params = {p.name: p for p in get_task("sound").parameters()}
    assert params["sound.r0"].value == 24.0 and params["sound.r0"].unit == "in"
    assert params["sound.mic_angle"].value == 45.0 and params["sound.mic_angle"].unit == "deg"
    assert all(p.doc for p in params.values())


def test_the_forage_task_documents_its_food_parameters():
    params = {p.name: p for p in get_task("forage").parameters()}
    assert params["food.n_food"].value == 10 and params["food.radius"].unit == "in"
    assert params["food.win_share"].value == 0.5 and params["end"].value == "food"
    assert params["inputs"].doc == "network inputs: 150 video + 30 food"
    assert all(p.doc for p in params.values())


def test_an_unknown_task_names_the_known_ones():
    with pytest.raises(TaskError,
                       match="unknown task 'flocking'; known: ctf, sound, forage, flock"):
        get_task("flocking")


def test_evbots_tasks_lists_every_task_and_its_parameters():
    r = CliRunner().invoke(app, ["tasks", "--json"])
    assert r.exit_code == 0, r.output
    listed = json.loads(r.output)
    assert list(listed) == list(TASKS)
    assert listed["sound"]["parameters"]["inputs"] == 154
    assert listed["sound"]["parameters"]["sound.mic_side"] == 2.5
    table = CliRunner().invoke(app, ["tasks"])
    assert table.exit_code == 0 and "Homing on sound" in table.output


def test_every_task_is_played_by_the_engine_with_its_inputs_and_its_baseline(task):
    w = load_world("test1")
    p = random_placement(w, np.random.default_rng(4))
    opts = GameOptions(task=task.name)
    obs = Stepper(w, 5, options=opts).reset(p, [1])
    assert obs.shape == (1, task.n_robots, task.n_inputs())
    out = play_matches(w, p.robots[None], p.goals[None], [CONTROLLERS[task.baseline],
                       CONTROLLERS["idle"]], np.array([0]), np.array([1]), 200,
                       np.array([2], dtype=np.uint64), options=opts)
    assert out.results.winner[0] == 0  # the baseline beats a robot that never moves


def test_the_registry_is_read_without_loading_numba():
    code = "import sys, evbots.tasks; print('numba' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "False"


def test_a_task_refuses_a_team_size_out_of_bounds_and_a_radius_without_gathering():
    from evbots.tasks import Task

    with pytest.raises(ValueError, match="robots_per_team must be a whole number 1 to 8, got 9"):
        Task(name="x", title="x", cites="x", success="x", baseline="kb", robots_per_team=9)
    with pytest.raises(ValueError, match="the end 'gather' needs a gather_radius > 0"):
        Task(name="x", title="x", cites="x", success="x", baseline="kb", end="gather")


def test_one_input_check_refuses_a_network_of_another_count_in_one_line():
    from evbots.controllers.errors import ControllerError
    from evbots.tasks import check_inputs

    check_inputs(154, 154, "net.evb")
    check_inputs(154, 150, "kb", named=True)
    with pytest.raises(ControllerError) as exc:
        check_inputs(154, 150, "net.evb")
    msg = str(exc.value)
    assert msg.startswith("net.evb: takes 150 inputs, a robot has 154 (150 in the task ctf, "
                          "154 in sound") and "\n" not in msg
    with pytest.raises(ControllerError, match="sound-homer: takes 154 inputs, a robot has 150"):
        check_inputs(150, 154, "sound-homer", named=True)
    with pytest.raises(ControllerError, match="sound-homer: takes 154 inputs, a robot has 180"):
        check_inputs(180, 154, "sound-homer", named=True)  # its 154 are the sound layout
    check_inputs(180, 150, "kb", named=True)  # the video alone plays every task
