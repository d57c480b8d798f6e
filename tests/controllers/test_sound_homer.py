"""sound-homer, the sound task's baseline (evbots.controllers.sound_homer; docs/tasks.md):
each rule does what docs/controllers.md says, the kernel equals its reference, and it
refuses to play on the 150 inputs of Capture the Flag."""

from __future__ import annotations

import numpy as np
import pytest

from evbots.controllers import CONTROLLERS
from evbots.controllers import sound_homer as sh
from evbots.controllers import wall_rules as wr


def _inputs(walls=1.0, left=0.0, right=0.0):
    x = np.ones(154)
    x[:30] = walls
    x[150:152] = 0.3  # the own goal's sound: ignored
    x[152], x[153] = left, right
    return x


def _both(x):
    out = np.zeros(2)
    sh.sound_homer_act(x, out)
    ref = sh.sound_homer_reference(x)
    assert tuple(out) == ref
    return ref


def test_rule3_turns_towards_the_louder_microphone():
    left, right = _both(_inputs(left=0.25, right=0.15))  # b = 0.25
    assert left == pytest.approx(wr.SPEED - wr.GAIN * 0.25)
    assert right == pytest.approx(wr.SPEED + wr.GAIN * 0.25)
    assert _both(_inputs(left=0.3, right=0.0))[1] == 1.0  # b = 1: clipped to the range
    left, right = _both(_inputs(left=0.1, right=0.3))
    assert left > right  # louder on the right: turns right


def test_rule3_drives_straight_when_both_are_equal_or_silent():
    assert _both(_inputs(left=0.2, right=0.2)) == (wr.SPEED, wr.SPEED)
    assert _both(_inputs(left=0.0, right=0.0)) == (wr.SPEED, wr.SPEED)


def test_rule2_a_wall_ahead_turns_towards_the_roomier_half():
    x = _inputs(left=0.0, right=0.5)  # the sound says right ...
    x[12:18] = 0.1  # ... but a wall is 6 in ahead
    x[20:30] = 0.5  # and the right half is more cluttered
    assert _both(x) == (wr.CREEP, wr.TURN)  # turns left
    x[20:30] = 1.0
    x[0:10] = 0.5
    assert _both(x) == (wr.TURN, wr.CREEP)


def test_rule1_cornered_spins_towards_the_louder_microphone():
    assert _both(_inputs(walls=0.2, left=0.4, right=0.1)) == (-wr.SPIN, wr.SPIN)
    assert _both(_inputs(walls=0.2, left=0.1, right=0.4)) == (wr.SPIN, -wr.SPIN)


def test_batch_equals_reference_on_random_inputs():
    rng = np.random.default_rng(11)
    x = rng.uniform(0.0, 1.0, (500, 154))
    x[:, :30] = np.where(rng.random((500, 30)) < 0.5, rng.uniform(0.02, 1, (500, 30)), 1.0)
    mask = rng.random(500) < 0.9
    named = CONTROLLERS["sound-homer"]
    a = named.act_batch(x, np.zeros((500, 0)), np.zeros((500, 0)), mask)
    b = named.act_batch_reference(x, np.zeros((500, 0)), np.zeros((500, 0)), mask)
    np.testing.assert_array_equal(a, b)
    assert np.all(a[~mask] == 0.0) and np.all(np.abs(a) <= 1.0)


def test_it_refuses_the_150_inputs_of_capture_the_flag():
    named = CONTROLLERS["sound-homer"]
    assert named.min_inputs == 154
    with pytest.raises(ValueError, match="needs 154 inputs"):
        named.act_batch(np.ones((2, 150)), np.zeros((2, 0)), np.zeros((2, 0)),
                        np.ones(2, bool))
