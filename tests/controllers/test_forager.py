"""forager, the foraging task's baseline (evbots.controllers.forager; docs/tasks.md): each
rule does what docs/controllers.md says, the kernel equals its reference, the engine's
batch gives the same, and it refuses to play on fewer inputs than the foraging task's."""

from __future__ import annotations

import numpy as np
import pytest

from evbots.controllers import CONTROLLERS
from evbots.controllers import forager as fg
from evbots.controllers import wall_rules as wr
from evbots.controllers.errors import ControllerError
from evbots.evaluation.controller_spec import parse_controller


def _inputs(walls=1.0, food=None):
    x = np.ones(180)
    x[:30] = walls
    for group, reading in (food or {}).items():
        x[150 + group] = reading
    return x


def _both(x):
    out = np.zeros(2)
    fg.forager_act(x, out)
    ref = fg.forager_reference(x)
    assert tuple(out) == ref
    return ref


def test_rule2_steers_towards_the_nearest_food_seen():
    left, right = _both(_inputs(food={3: 0.4, 17: 0.2}))  # group 17 is nearer: right
    b = (14.5 - 17) / 14.5
    assert (left, right) == (pytest.approx(wr.SPEED - wr.GAIN * b),
                             pytest.approx(wr.SPEED + wr.GAIN * b))
    assert left > right
    left, right = _both(_inputs(food={0: 0.3}))  # far left: the right wheel at its limit
    assert right == 1.0 and left == pytest.approx(wr.SPEED - wr.GAIN)


def test_rule2_comes_before_the_wall_ahead():
    x = _inputs(food={14: 0.1})
    x[12:18] = 0.15  # a wall 9 in ahead, the item nearer in front of it
    assert _both(x)[0] == pytest.approx(wr.SPEED - wr.GAIN * (0.5 / 14.5))


def test_rule1_spins_when_cornered_whatever_it_sees():
    assert _both(_inputs(walls=0.2, food={10: 0.1})) == (-wr.SPIN, wr.SPIN)


def test_rule3_turns_off_a_wall_ahead_towards_the_roomier_side():
    x = _inputs()
    x[12:18] = 0.1
    x[20:30] = 0.3  # less room on the right
    assert _both(x) == (wr.CREEP, wr.TURN)
    x = _inputs()
    x[12:18] = 0.1
    x[0:10] = 0.3
    assert _both(x) == (wr.TURN, wr.CREEP)


def test_rule4_sweeps_in_a_left_arc_when_nothing_is_seen():
    assert _both(_inputs()) == (fg.ARC_OUT, fg.ARC_IN) == (0.5, 0.8)


def test_the_kernel_equals_the_reference_on_random_inputs_and_in_the_engine_batch():
    rng = np.random.default_rng(3)
    x = rng.uniform(0.01, 1.0, (400, 180))
    x[:, 150:] = np.where(rng.uniform(size=(400, 30)) < 0.85, 1.0, x[:, 150:])
    c = CONTROLLERS["forager"]
    mask = np.ones(400, dtype=bool)
    fast = c.act_batch(x, np.zeros((400, 0)), np.zeros((400, 0)), mask)
    ref = c.act_batch_reference(x, np.zeros((400, 0)), np.zeros((400, 0)), mask)
    np.testing.assert_array_equal(fast, ref)
    assert len({tuple(r) for r in ref.tolist()}) > 20  # rules 2-4 all in play


def test_it_plays_only_the_foraging_task():
    assert CONTROLLERS["forager"].min_inputs == 180
    with pytest.raises(ControllerError, match="forager: takes 180 inputs, a robot has 150"):
        parse_controller("forager").resolve()
    with pytest.raises(ControllerError, match="takes 180 inputs, a robot has 154"):
        parse_controller("forager").resolve(n_inputs=154)
    assert parse_controller("forager").resolve(n_inputs=180) is CONTROLLERS["forager"]
