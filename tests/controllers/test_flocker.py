"""flocker, the flocking task's baseline (evbots.controllers.flocker; docs/tasks.md): each
rule does what docs/controllers.md says, the kernel equals its reference, and the
engine's batch gives the same."""

from __future__ import annotations

import numpy as np
import pytest

from evbots.controllers import CONTROLLERS
from evbots.controllers import flocker as fl
from evbots.controllers import wall_rules as wr


def _inputs(walls=1.0, own=None):
    x = np.ones(150)
    x[:30] = walls
    for group, reading in (own or {}).items():
        x[30 + group] = reading
    return x


def _both(x):
    out = np.zeros(2)
    fl.flocker_act(x, out)
    ref = fl.flocker_reference(x)
    assert tuple(out) == ref
    return ref


def test_rule1_spins_when_cornered_whatever_it_sees():
    assert _both(_inputs(walls=0.2, own={10: 0.5})) == (-wr.SPIN, wr.SPIN)


def test_rule2_steers_towards_the_nearest_teammate_beyond_the_near_range():
    # group 17 is the nearer of the two beyond 12 in (0.2); group 5's, closer, is passed
    left, right = _both(_inputs(own={3: 0.4, 17: 0.25, 5: 0.1}))
    b = (14.5 - 17) / 14.5
    assert (left, right) == (pytest.approx(wr.SPEED - wr.GAIN * b),
                             pytest.approx(wr.SPEED + wr.GAIN * b))
    assert left > right
    assert _both(_inputs(own={17: 0.2}))[0] > _both(_inputs(own={17: 0.2}))[1]  # 0.2: beyond


def test_rule3_looks_round_on_the_spot_when_only_close_teammates_are_seen():
    assert _both(_inputs(own={20: 0.15, 5: 0.08})) == (-fl.LOOK, fl.LOOK)


def test_rule2_comes_before_the_wall_ahead_and_opponents_are_ignored():
    x = _inputs(own={14: 0.5})
    x[12:18] = 0.15
    x[60:90] = 0.05  # opponents everywhere, close: ignored
    assert _both(x)[0] == pytest.approx(wr.SPEED - wr.GAIN * (0.5 / 14.5))


def test_rule4_turns_off_a_wall_ahead_towards_the_roomier_side():
    x = _inputs()
    x[12:18] = 0.1
    x[20:30] = 0.3
    assert _both(x) == (wr.CREEP, wr.TURN)


def test_rule5_searches_in_a_tight_arc_when_no_teammate_is_seen():
    assert _both(_inputs()) == (fl.ARC_OUT, fl.ARC_IN)


def test_the_engine_batch_equals_the_reference_on_random_inputs():
    rng = np.random.default_rng(3)
    x = np.where(rng.random((400, 150)) < 0.2, rng.random((400, 150)), 1.0)
    ctrl = CONTROLLERS["flocker"]
    mask = np.ones(400, dtype=bool)
    got = ctrl.act_batch(x, np.zeros((400, 0)), np.zeros(400), mask)
    ref = ctrl.act_batch_reference(x, np.zeros((400, 0)), np.zeros(400), mask)
    assert np.array_equal(got, ref)
    assert len({tuple(r) for r in ref}) > 5  # the rules all fire somewhere
