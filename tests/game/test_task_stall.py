"""The stall input in the one engine (the task ``ctf-stall``, docs/tasks.md): the last of 151
inputs is 1.0 exactly on the steps a robot's move was blocked and 0.0 otherwise (0.0 at the
start), the sensor noise leaves it alone, the step loop, the fused kernel and the reference
backend play the same games, and networks of the wrong input count are refused."""

from __future__ import annotations

import functools

import numpy as np
import pytest
from scenes import assert_same_games, open_world, play, starts

from evbots.controllers import CONTROLLERS
from evbots.game.stepper import Stepper
from evbots.game.types import GameOptions
from evbots.networks.initial import initial_network
from evbots.tasks import get_task
from evbots.worlds import load_world

STALL = GameOptions(task="ctf-stall")


@pytest.fixture(scope="module")
def nets():
    return [initial_network(np.random.default_rng(60 + i), n_inputs=151) for i in range(3)]


def wall_scene():
    """Red 0 at (120, 69) facing the east wall, 4 in a step at full speed (radius 3 in: its
    centre stops at 132, the next move, to 136, would touch the wall at 138); the other
    three idle far from it."""
    robots = np.array([[[120.0, 69.0, 0.0], [30.0, 120.0, 0.0], [30.0, 30.0, 0.0],
                        [70.0, 20.0, 0.0]]])
    goals = np.array([[[20.0, 100.0], [100.0, 120.0]]])
    return robots, goals


def test_ctf_stall_has_151_inputs_the_last_one_the_stall_input():
    task = get_task("ctf-stall")
    assert task.n_inputs() == 151 and task.extra_inputs() == 1 and task.stall_index() == 150
    assert task.end == "capture" and task.robots_per_team == 2 and task.baseline == "kb"
    assert get_task("ctf").stall_index() == -1 and get_task("sound").stall_index() == -1
    row = task.nothing_sensed()
    assert np.all(row[:150] == 1.0) and row[150] == 0.0
    params = {p.name: p.value for p in task.parameters()}
    assert params["inputs"] == 151 and params["stall"] == "last input"
    assert [p.doc for p in task.parameters() if p.name == "inputs"] == [
        "network inputs: 150 video + 1 stall"]


@pytest.mark.parametrize("backend", ["reference", "fast"])
def test_a_robot_driven_into_a_wall_feels_the_stall_exactly_on_its_blocked_steps(backend):
    robots, goals = wall_scene()
    stepper = Stepper(open_world(), 50, options=STALL, backend=backend)
    obs = stepper.reset((robots, goals), [0])
    assert obs.shape == (1, 4, 151) and np.all(obs[0, :, 150] == 0.0)
    # forward 6 (blocked from the 4th), back 2, forward 3 (blocked at the last)
    plan = [1.0] * 6 + [-1.0] * 2 + [1.0] * 3
    felt, x = [], []
    for c in plan:
        commands = np.zeros((1, 4, 2))
        commands[0, 0] = c
        obs, _ = stepper.step(commands)
        felt.append(obs[0, :, 150].copy())
        x.append(float(stepper.poses[0, 0, 0]))
    assert x == [124.0, 128.0, 132.0, 132.0, 132.0, 132.0, 128.0, 124.0, 128.0, 132.0, 132.0]
    stalled = [0, 0, 0, 1, 1, 1, 0, 0, 0, 0, 1]
    np.testing.assert_array_equal(np.array(felt)[:, 0], stalled)
    assert np.all(np.array(felt)[:, 1:] == 0.0)  # the idle robots are never blocked
    assert stepper.results().blocked_share[0, 0] == pytest.approx(4 / (2 * len(plan)))


def test_the_video_inputs_are_ctfs_and_the_sensor_noise_leaves_the_stall_input_alone():
    robots, goals = wall_scene()
    ctf = Stepper(open_world(), 20).reset((robots, goals), [1]).copy()
    noisy = Stepper(open_world(), 20, options=GameOptions(task="ctf-stall", sensor_noise=0.2))
    obs = noisy.reset((robots, goals), [1])
    quiet = Stepper(open_world(), 20, options=STALL).reset((robots, goals), [1])
    np.testing.assert_array_equal(quiet[..., :150], ctf)
    seen = ctf < 1.0
    assert seen.any() and np.all(obs[..., :150][seen] != ctf[seen])  # noise on the video
    # the noise would make a 0.0 reading 1e-6 (game/noise.py): the stall input is exact
    assert np.all(obs[..., 150] == 0.0)
    commands = np.zeros((1, 4, 2))
    commands[0, 0] = 1.0
    for _ in range(5):
        obs, _ = noisy.step(commands)
    np.testing.assert_array_equal(obs[0, :, 150], noisy.blocked[0].astype(float))
    assert obs[0, 0, 150] == 1.0


_play = functools.partial(play, record_inputs=True)


def _stall_follows_blocked(out):
    """The recorded stall input of step t is the blocked flag of the move of step t - 1
    (0.0 at the start), for every robot of every game while it runs."""
    felt = out.record.inputs[..., 150]
    blocked = out.record.blocked.astype(float)
    steps = out.results.steps
    for g in range(felt.shape[0]):
        t = int(steps[g])
        assert np.all(felt[g, 0] == 0.0)
        np.testing.assert_array_equal(felt[g, 1:t], blocked[g, :t - 1])


@pytest.mark.parametrize("noise", [0.0, 0.1])
def test_fused_and_step_loop_play_the_same_stall_games(nets, noise):
    w = load_world("train3")
    ctrls = [*nets, CONTROLLERS["kb"], CONTROLLERS["wanderer"]]
    red, green = [0, 1, 3, 3, 4, 2, 0, 1, 2, 3], [1, 0, 4, 0, 3, 3, 2, 2, 0, 1]
    robots, goals = starts(w, len(red), 5)
    opts = GameOptions(task="ctf-stall", sensor_noise=noise, motor_noise=noise)
    a = _play(w, ctrls, red, green, robots, goals, 120, options=opts)
    b = _play(w, ctrls, red, green, robots, goals, 120, options=opts, fused=False)
    assert_same_games(a, b, ("winner", "steps", "displacement", "out_of_range", "cells",
                             "blocked_share"), inputs=True)
    assert a.record.inputs.shape[-1] == 151
    _stall_follows_blocked(a)
    assert a.record.inputs[..., 150].max() == 1.0  # some robots stall: the input is in play


def test_the_reference_backend_plays_the_same_stall_games(nets):
    w = load_world("train3")
    ctrls = [*nets, CONTROLLERS["kb"]]
    red, green = [0, 3, 1], [3, 2, 3]
    robots, goals = starts(w, 3, 6)
    a = _play(w, ctrls, red, green, robots, goals, 12, options=STALL)
    b = _play(w, ctrls, red, green, robots, goals, 12, options=STALL, backend="reference")
    np.testing.assert_array_equal(a.record.poses, b.record.poses)
    np.testing.assert_array_equal(a.record.inputs, b.record.inputs)
    _stall_follows_blocked(b)


def test_networks_of_another_input_count_are_refused_in_one_line(nets):
    w = load_world("train3")
    robots, goals = starts(w, 1, 1)
    ctf_net = initial_network(np.random.default_rng(1))
    with pytest.raises(ValueError, match="controller 0: takes 150 inputs, a robot has 151") as e:
        _play(w, [ctf_net], [0], [0], robots, goals, 3, options=STALL)
    assert "\n" not in str(e.value)
    with pytest.raises(ValueError, match="controller 0: takes 151 inputs, a robot has 150"):
        _play(w, nets, [0], [1], robots, goals, 3)


def test_controllers_that_read_only_the_video_play_the_same_games_as_in_ctf():
    w = load_world("train5")
    ctrls = [CONTROLLERS["kb"], CONTROLLERS["wanderer"], CONTROLLERS["random"]]
    red, green = [0, 1, 2, 0], [1, 0, 0, 2]
    robots, goals = starts(w, 4, 12)
    a = _play(w, ctrls, red, green, robots, goals, 150)
    b = _play(w, ctrls, red, green, robots, goals, 150, options=STALL)
    np.testing.assert_array_equal(a.record.poses, b.record.poses)
    np.testing.assert_array_equal(a.results.winner, b.results.winner)
    np.testing.assert_array_equal(a.record.inputs, b.record.inputs[..., :150])
    assert (a.results.winner >= 0).any()
