"""The trail memory in the one engine (the task ``ctf-trail``, docs/tasks.md): of 154
inputs, 150-152 say whether the robot's team has occupied the 6-inch cell at a probe
ahead-left, ahead and ahead-right of it (the team's own map only), 153 is the stall input;
hand-built scenes give the readings worked out by hand, the readings of played games are
those of the recorded poses, the sensor noise leaves them alone, and the step loop, the
fused kernel and the reference backend play the same games."""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest
from scenes import assert_same_games, open_world, play, starts

from evbots.controllers import CONTROLLERS
from evbots.game.stepper import Stepper
from evbots.game.types import GameOptions, cell_code, cover_grid
from evbots.networks.initial import initial_network
from evbots.tasks import get_task
from evbots.worlds import load_world

TRAIL = GameOptions(task="ctf-trail")


@pytest.fixture(scope="module")
def nets():
    return [initial_network(np.random.default_rng(70 + i), n_inputs=154) for i in range(3)]


def test_ctf_trail_has_154_inputs_three_trail_probes_then_the_stall_input():
    task = get_task("ctf-trail")
    assert task.n_inputs() == 154 and task.extra_inputs() == 4
    assert task.trail_index() == 150 and task.stall_index() == 153
    assert get_task("ctf-stall").trail_index() == -1 and get_task("ctf").trail_index() == -1
    assert task.trail_consts() == (150, 12.0, math.cos(math.pi / 4), math.sin(math.pi / 4))
    row = task.nothing_sensed()
    assert np.all(row[:150] == 1.0) and np.all(row[150:] == 0.0)
    params = {p.name: p.value for p in task.parameters()}
    assert params["inputs"] == 154 and params["trail.reach"] == 12.0
    assert params["trail.angle"] == 45.0
    assert [p.doc for p in task.parameters() if p.name == "inputs"] == [
        "network inputs: 150 video + 3 trail + 1 stall"]


@pytest.mark.parametrize("backend", ["reference", "fast"])
def test_a_probe_reads_its_own_teams_map_only(backend):
    # red0 at (60, 60) facing east: probes at (68.49, 68.49) cell (11, 11), (72, 60) cell
    # (12, 10), (68.49, 51.51) cell (11, 8); red1 stands in (11, 11), green0 in (11, 8)
    robots = np.array([[[60.0, 60.0, 0.0], [69.0, 51.0, math.pi / 2], [69.0, 69.0, 0.0],
                        [30.0, 120.0, 0.0]]])
    goals = np.array([[[20.0, 20.0], [130.0, 130.0]]])
    obs = Stepper(open_world(), 10, options=TRAIL, backend=backend).reset((robots, goals), [0])
    assert obs.shape == (1, 4, 154)
    np.testing.assert_array_equal(obs[0, 0, 150:153], [1.0, 0.0, 0.0])
    # red1's probes (12, 12), (13, 11), (12, 10); green0's (10, 9), (11, 10), (12, 9): new
    np.testing.assert_array_equal(obs[0, 1:, 150:153], np.zeros((3, 3)))
    assert np.all(obs[0, :, 153] == 0.0)


@pytest.mark.parametrize("backend", ["reference", "fast"])
def test_a_robot_backing_along_its_own_trail_finds_it_straight_ahead(backend):
    # red0 from (61, 63) east at 4 in a step: cells 10, 11, 12, 13 of row 10 by x = 81;
    # backing up keeps its heading, so the probe 12 in ahead (at x + 12) comes onto them
    robots = np.array([[[61.0, 63.0, 0.0], [30.0, 120.0, 0.0], [30.0, 30.0, 0.0],
                        [120.0, 20.0, 0.0]]])
    goals = np.array([[[20.0, 100.0], [100.0, 130.0]]])
    stepper = Stepper(open_world(), 50, options=TRAIL, backend=backend)
    obs = stepper.reset((robots, goals), [0])
    ahead, sides, x = [obs[0, 0, 151]], [obs[0, 0, [150, 152]].copy()], []
    for c in [1.0] * 5 + [-1.0] * 4:
        commands = np.zeros((1, 4, 2))
        commands[0, 0] = c
        obs, _ = stepper.step(commands)
        ahead.append(obs[0, 0, 151])
        sides.append(obs[0, 0, [150, 152]].copy())
        x.append(float(stepper.poses[0, 0, 0]))
    assert x == [65.0, 69.0, 73.0, 77.0, 81.0, 77.0, 73.0, 69.0, 65.0]
    # probes ahead at 73 .. 93 (cells 12 .. 15, not yet reached), then 89, 85 (cell 14),
    # 81 (13), 77 (12)
    assert ahead == [0.0] * 6 + [0.0, 0.0, 1.0, 1.0]
    assert np.all(np.array(sides) == 0.0)  # rows 11 and 9, 8.49 in to either side: never


def _trail_from_record(out, task, world):
    """The trail inputs that the recorded poses give: at row t, each probe of each robot
    reads whether the team's robots stood in its cell at any of rows 0 .. t."""
    rec = out.record
    index, reach, ca, sa = task.trail_consts()
    nx, ny = cover_grid(world.width, world.height)
    want = np.zeros(rec.inputs.shape[:3] + (3,))
    for g in range(rec.inputs.shape[0]):
        seen: list[set] = [set(), set()]
        for t in range(rec.inputs.shape[1]):
            codes = cell_code(rec.poses[g, t, :, 0], rec.poses[g, t, :, 1], nx, ny)
            for k in range(4):
                seen[k % 2].add(int(codes[k]))
            for k in range(4):
                x, y, h = rec.poses[g, t, k]
                for m, (cm, sm) in enumerate(((ca, sa), (1.0, 0.0), (ca, -sa))):
                    px = x + reach * (math.cos(h) * cm - math.sin(h) * sm)
                    py = y + reach * (math.sin(h) * cm + math.cos(h) * sm)
                    c = int(cell_code(np.array([px]), np.array([py]), nx, ny)[0])
                    want[g, t, k, m] = float(c in seen[k % 2])
    return want


_play = functools.partial(play, seed0=3, record_inputs=True)


@pytest.mark.parametrize("noise", [0.0, 0.1])
def test_fused_and_step_loop_play_the_same_trail_games_and_read_the_recorded_ground(nets,
                                                                                      noise):
    w = load_world("train3")
    ctrls = [*nets, CONTROLLERS["kb"], CONTROLLERS["wanderer"]]
    red, green = [0, 1, 3, 3, 4, 2, 0, 1], [1, 0, 4, 0, 3, 3, 2, 2]
    robots, goals = starts(w, len(red), 8)
    opts = GameOptions(task="ctf-trail", sensor_noise=noise, motor_noise=noise)
    a = _play(w, ctrls, red, green, robots, goals, 100, options=opts)
    b = _play(w, ctrls, red, green, robots, goals, 100, options=opts, fused=False)
    assert_same_games(a, b, ("winner", "steps", "displacement", "cells", "blocked_share"),
                      inputs=True)
    trail = a.record.inputs[..., 150:153]
    assert set(np.unique(trail)) == {0.0, 1.0}  # exact: no noise on the memory
    steps = a.results.steps
    want = _trail_from_record(a, get_task("ctf-trail"), w)
    for g in range(len(red)):
        np.testing.assert_array_equal(trail[g, :steps[g]], want[g, :steps[g]])


def test_the_reference_backend_plays_the_same_trail_games(nets):
    w = load_world("train3")
    ctrls = [*nets, CONTROLLERS["kb"]]
    red, green = [0, 3, 1], [3, 2, 3]
    robots, goals = starts(w, 3, 6)
    a = _play(w, ctrls, red, green, robots, goals, 30, options=TRAIL)
    b = _play(w, ctrls, red, green, robots, goals, 30, options=TRAIL, backend="reference")
    np.testing.assert_array_equal(a.record.poses, b.record.poses)
    np.testing.assert_array_equal(a.record.inputs, b.record.inputs)
    assert a.record.inputs[..., 150:153].max() == 1.0


def test_controllers_that_read_only_the_video_play_the_same_games_as_in_ctf():
    w = load_world("train5")
    ctrls = [CONTROLLERS["kb"], CONTROLLERS["wanderer"]]
    red, green = [0, 1, 0], [1, 0, 0]
    robots, goals = starts(w, 3, 12)
    a = _play(w, ctrls, red, green, robots, goals, 120)
    b = _play(w, ctrls, red, green, robots, goals, 120, options=TRAIL)
    np.testing.assert_array_equal(a.record.poses, b.record.poses)
    np.testing.assert_array_equal(a.record.inputs, b.record.inputs[..., :150])
