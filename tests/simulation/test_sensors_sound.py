"""The sound sensor (evbots.simulation.sensors.sound; dissertation 7.3.3, docs/tasks.md):
hand-computed readings on built scenes, and the compiled kernel equal to its plain twin."""

from __future__ import annotations

import math

import numpy as np
import pytest

from evbots.simulation.sensors.sound import (
    SoundModel,
    sense_sound_batch,
    sense_sound_reference,
    sound_consts,
)

#: Microphones at the centre, axes straight to the left and right: readings by hand.
CENTRED = SoundModel(i0=1.0, r0=10.0, mic_forward=0.0, mic_side=0.0, mic_angle=90.0)


def _scene(robot, goals, n_robots=4):
    """One game: robot 0 (red) at ``robot``, the others far away, and the goals."""
    poses = np.array([[robot, [200.0, 200.0, 0.0], [300.0, 300.0, 0.0], [400.0, 0.0, 0.0]]])
    return poses[:, :n_robots].copy(), np.array([goals], dtype=np.float64)


def _compiled(poses, goals, model, width=154):
    out = np.full((poses.shape[0], poses.shape[1], width), 7.0)
    sense_sound_batch(poses, goals, np.ones(poses.shape[0], bool), *sound_consts(model), out)
    return out


def _reference(poses, goals, model, width=154):
    out = np.full((poses.shape[0], poses.shape[1], width), 7.0)
    return sense_sound_reference(poses, goals, np.ones(poses.shape[0], bool), model, out)


@pytest.mark.parametrize("hear", [_compiled, _reference])
def test_a_goal_straight_to_the_left_at_r0_is_half_loud_on_the_left_and_silent_on_the_right(
        hear):
    # opponent (green) goal 10 in to the left of red robot 0 heading +x; own goal far ahead
    poses, goals = _scene([50.0, 50.0, 0.0], [[1050.0, 50.0], [50.0, 60.0]])
    out = hear(poses, goals, CENTRED)[0, 0]
    assert out[152] == pytest.approx(0.5, abs=1e-15)  # gain 1, 1 / (1 + 1)
    assert out[153] == pytest.approx(0.0, abs=1e-15)  # straight behind the right axis
    # own goal 1000 in ahead: both axes at 90 degrees, gain 1/2, 1 / (1 + 100^2)
    assert out[150] == pytest.approx(0.5 / (1 + 100.0 ** 2), rel=1e-12)
    assert out[151] == pytest.approx(0.5 / (1 + 100.0 ** 2), rel=1e-12)
    assert np.all(out[:150] == 7.0)  # the video inputs are not the sound sensor's


@pytest.mark.parametrize("hear", [_compiled, _reference])
def test_readings_follow_the_heading_and_the_team_view(hear):
    # red robot 0 turned to face +y: the goal that was on its left is now ahead
    poses, goals = _scene([50.0, 50.0, math.pi / 2], [[1050.0, 50.0], [50.0, 60.0]])
    out = hear(poses, goals, CENTRED)
    assert out[0, 0, 152] == pytest.approx(0.25, abs=1e-15)  # gain 1/2 each, 1/2
    assert out[0, 0, 153] == pytest.approx(0.25, abs=1e-15)
    # green robot 1 at (200, 200): the green goal is its own (inputs 150, 151)
    d2 = 150.0 ** 2 + 140.0 ** 2
    green = out[0, 1]
    assert green[150] + green[151] == pytest.approx(1.0 / (1 + d2 / 100.0), rel=1e-12)


@pytest.mark.parametrize("hear", [_compiled, _reference])
def test_at_the_source_the_reading_is_i0(hear):
    model = SoundModel(i0=0.8, r0=5.0, mic_forward=0.0, mic_side=0.0, mic_angle=45.0)
    poses, goals = _scene([20.0, 30.0, 1.0], [[500.0, 500.0], [20.0, 30.0]])
    out = hear(poses, goals, model)[0, 0]
    assert out[152] == 0.8 and out[153] == 0.8


def test_the_default_microphones_sit_at_the_front_corners_turned_45_degrees():
    model = SoundModel()  # r0 24, forward 2, side 2.5, angle 45
    # a source on the left microphone's axis, r0 away: (52, 52.5) + 24 (cos 45, sin 45)
    s = 24.0 / math.sqrt(2.0)
    poses, goals = _scene([50.0, 50.0, 0.0], [[-900.0, -900.0], [52.0 + s, 52.5 + s]])
    out = _compiled(poses, goals, model)[0, 0]
    assert out[152] == pytest.approx(0.5, rel=1e-12)
    # the right microphone at (52, 47.5), axis (cos -45, sin -45), by hand
    dx, dy = s, 5.0 + s
    d = math.hypot(dx, dy)
    cos_b = (dx - dy) / math.sqrt(2.0) / d
    assert out[153] == pytest.approx(0.5 * (1 + cos_b) / (1 + (d / 24.0) ** 2), rel=1e-12)
    assert out[153] < out[152]  # the goal is to the left: the left one is louder


def test_compiled_readings_equal_the_reference_bit_for_bit_on_random_scenes():
    rng = np.random.default_rng(7)
    g = 64
    poses = np.concatenate([rng.uniform(0, 140, (g, 4, 2)),
                            rng.uniform(-7, 7, (g, 4, 1))], axis=2)
    goals = rng.uniform(0, 140, (g, 2, 2))
    for model in (SoundModel(), CENTRED, SoundModel(r0=3.0, mic_angle=170.0)):
        a = _compiled(poses, goals, model)
        b = _reference(poses, goals, model)
        np.testing.assert_array_equal(a, b)
        assert np.all((a[..., 150:] >= 0.0) & (a[..., 150:] <= 1.0))


def test_inactive_games_are_left_untouched_and_no_sound_writes_nothing():
    poses, goals = _scene([50.0, 50.0, 0.0], [[10.0, 10.0], [90.0, 90.0]])
    out = np.full((1, 4, 154), 7.0)
    sense_sound_batch(poses, goals, np.zeros(1, bool), *sound_consts(SoundModel()), out)
    assert np.all(out == 7.0)
    sense_sound_batch(poses, goals, np.ones(1, bool), *sound_consts(None), out)
    assert np.all(out == 7.0)


def test_bad_models_are_refused_with_the_field_named():
    with pytest.raises(ValueError, match="r0"):
        SoundModel(r0=0.0)
    with pytest.raises(ValueError, match="mic_angle"):
        SoundModel(mic_angle=200.0)
