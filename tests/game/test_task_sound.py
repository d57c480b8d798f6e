"""The sound task in the one engine (docs/tasks.md; dissertation 7.3.3): the step loop,
the fused kernel and the reference backend play the same games, the robots' rows end in
the sound readings of their poses, the sensor noise reaches them, and networks of the
wrong input count are refused."""

from __future__ import annotations

import numpy as np
import pytest
from scenes import assert_same_games, play, starts

from evbots.controllers import CONTROLLERS
from evbots.game.replay import replay_commands
from evbots.game.stepper import Stepper
from evbots.game.types import GameOptions
from evbots.networks.initial import initial_network
from evbots.simulation.sensors.sound import sense_sound_reference
from evbots.tasks import TaskError, get_task
from evbots.worlds import load_world

SOUND = GameOptions(task="sound")


@pytest.fixture(scope="module")
def nets():
    return [initial_network(np.random.default_rng(40 + i), n_inputs=154) for i in range(3)]


def _sound_of(poses, goals):
    out = np.zeros((*poses.shape[:2], 154))
    sense_sound_reference(poses, goals, np.ones(poses.shape[0], bool), get_task("sound").sound,
                          out)
    return out[..., 150:]


def test_the_sound_task_gives_154_inputs_the_last_four_heard_from_the_poses():
    w = load_world("train3")
    robots, goals = starts(w, 3, 2)
    stepper = Stepper(w, 20, options=SOUND)
    obs = stepper.reset((robots, goals), [1, 2, 3])
    assert obs.shape == (3, 4, 154) and stepper.n_inputs == 154
    np.testing.assert_array_equal(obs[..., 150:], _sound_of(stepper.poses, stepper.goals))
    ctf = Stepper(w, 20).reset((robots, goals), [1, 2, 3])
    np.testing.assert_array_equal(obs[..., :150], ctf)  # the video is ctf's
    obs, _ = stepper.step(np.full((3, 4, 2), 0.7))
    np.testing.assert_array_equal(obs[..., 150:], _sound_of(stepper.poses, stepper.goals))


_play = play


@pytest.mark.parametrize("noise", [0.0, 0.1])
def test_fused_and_step_loop_play_the_same_sound_games(nets, noise):
    w = load_world("train3")
    ctrls = [*nets, CONTROLLERS["sound-homer"], CONTROLLERS["kb"]]
    red, green = [0, 1, 3, 3, 4, 2, 0, 1, 2, 3], [1, 0, 4, 0, 3, 3, 2, 2, 0, 1]
    robots, goals = starts(w, len(red), 5)
    opts = GameOptions(task="sound", sensor_noise=noise, motor_noise=noise)
    a = _play(w, ctrls, red, green, robots, goals, 120, options=opts)
    b = _play(w, ctrls, red, green, robots, goals, 120, options=opts, fused=False)
    assert_same_games(a, b, ("winner", "steps", "displacement", "out_of_range", "cells"))
    assert (a.results.winner >= 0).any()  # some games are decided: the rules are in play


def test_the_reference_backend_plays_the_same_sound_games(nets):
    w = load_world("train3")
    ctrls = [*nets, CONTROLLERS["sound-homer"]]
    red, green = [0, 3, 1], [3, 2, 3]
    robots, goals = starts(w, 3, 6)
    a = _play(w, ctrls, red, green, robots, goals, 5, options=SOUND, record_inputs=True)
    b = _play(w, ctrls, red, green, robots, goals, 5, options=SOUND, record_inputs=True,
              backend="reference")
    np.testing.assert_array_equal(a.record.poses, b.record.poses)
    np.testing.assert_array_equal(a.record.inputs, b.record.inputs)
    assert a.record.inputs.shape[-1] == 154


def test_the_sensor_noise_multiplies_the_sound_inputs_too():
    w = load_world("train3")
    robots, goals = starts(w, 2, 3)
    quiet = Stepper(w, 5, options=SOUND).reset((robots, goals), [4, 5]).copy()
    noisy = Stepper(w, 5, options=GameOptions(task="sound", sensor_noise=0.2)).reset(
        (robots, goals), [4, 5])
    ratio = noisy[..., 150:] / quiet[..., 150:]
    assert np.all(ratio != 1.0) and 0.05 < np.std(ratio - 1.0) < 0.5


def test_networks_of_the_other_task_are_refused(nets):
    w = load_world("train3")
    robots, goals = starts(w, 1, 1)
    ctf_net = initial_network(np.random.default_rng(1))
    with pytest.raises(ValueError, match="controller 0: takes 150 inputs, a robot has 154"):
        _play(w, [ctf_net], [0], [0], robots, goals, 3, options=SOUND)
    with pytest.raises(ValueError, match="controller 0: takes 154 inputs, a robot has 150"):
        _play(w, nets, [0], [1], robots, goals, 3)
    with pytest.raises(ValueError, match="sound-homer: takes 154 inputs, a robot has 150"):
        _play(w, [CONTROLLERS["sound-homer"]], [0], [0], robots, goals, 3)


def test_an_unknown_task_is_refused_naming_the_known_ones():
    with pytest.raises(TaskError, match="unknown task 'flocking'; known: ctf, sound, forage"):
        Stepper(load_world("train3"), 5, options=GameOptions(task="flocking"))


@pytest.mark.parametrize("fused", [True, False])
def test_the_blind_stream_of_the_sound_task_sees_nothing_and_hears_silence(fused):
    row = get_task("sound").nothing_sensed()
    assert row.shape == (154,) and np.all(row[:150] == 1.0) and np.all(row[150:] == 0.0)
    # sound-homer fed it: no walls, both microphones silent: rule 3 with b = 0
    out = replay_commands([CONTROLLERS["sound-homer"]], [0], [0], [3], [4], 4, fused=fused,
                          task="sound")
    np.testing.assert_array_equal(out, np.full((1, 4, 4, 2), 0.8))
    assert np.all(get_task("ctf").nothing_sensed() == 1.0)


def test_blinding_in_the_sound_task_silences_the_sound_inputs(nets):
    w = load_world("train3")
    robots, goals = starts(w, 2, 8)
    ctrls = [CONTROLLERS["sound-homer"], CONTROLLERS["idle"]]
    out = _play(w, ctrls, [0, 1], [1, 0], robots, goals, 6, options=SOUND,
                record_inputs=True, blind=np.array([[True, False], [False, True]]))
    heard = out.record.inputs[:, :, :, 150:]
    homer = np.array([[True, False, True, False], [False, True, False, True]])
    assert np.all(heard[homer[:, None, :].repeat(6, 1)] == 0.0)  # the blinded team
    assert np.all(heard[~homer[:, None, :].repeat(6, 1)] > 0.0)  # the other hears


def test_controllers_that_ignore_the_sound_play_the_same_games_in_both_tasks():
    w = load_world("train5")
    ctrls = [CONTROLLERS["kb"], CONTROLLERS["wanderer"], CONTROLLERS["random"]]
    red, green = [0, 1, 2, 0], [1, 0, 0, 2]
    robots, goals = starts(w, 4, 12)
    a = _play(w, ctrls, red, green, robots, goals, 150)
    b = _play(w, ctrls, red, green, robots, goals, 150, options=SOUND)
    np.testing.assert_array_equal(a.record.poses, b.record.poses)
    np.testing.assert_array_equal(a.results.winner, b.results.winner)
    assert (a.results.winner >= 0).any()
