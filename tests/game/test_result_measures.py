"""The per-team measures the engine adds for fitness readings and diagnostics:
``blocked_share``, ``max_abs_command`` and ``out_of_range_graded`` equal what the game's own
record says, on both backends."""

from __future__ import annotations

import numpy as np
import pytest

from evbots.controllers.registry import get_controller
from evbots.game.engine import play_matches
from evbots.game.types import GameResults, GameResultsError
from evbots.networks.initial import initial_network
from evbots.worlds import load_world, random_placement
from nan_network import nan_network


@pytest.mark.parametrize("backend,steps", [("fast", 220), ("reference", 25)])
def test_measures_equal_the_recorded_game(backend, steps):
    world = load_world("train7")
    p = random_placement(world, np.random.default_rng(3))
    nets = [initial_network(np.random.default_rng(i)) for i in range(2)]
    g = 2
    out = play_matches(world, np.broadcast_to(p.robots, (g, 4, 3)),
                       np.broadcast_to(p.goals, (g, 2, 2)), nets, np.array([0, 1]),
                       np.array([1, 0]), steps, np.arange(g, dtype=np.uint64),
                       record=True, backend=backend)
    r, rec = out.results, out.record
    for game in range(g):
        n = int(r.steps[game])
        for team, robots in ((0, [0, 2]), (1, [1, 3])):
            cmd = rec.commands[game, :n][:, robots]
            assert r.max_abs_command[game, team] == np.abs(cmd).max()
            assert r.blocked_share[game, team] == pytest.approx(
                rec.blocked[game, :n][:, robots].mean(), abs=1e-12)
            graded = (1.0 - 1.0 / np.maximum(np.abs(cmd), 1.0)).mean()
            assert r.out_of_range_graded[game, team] == pytest.approx(graded, rel=1e-12)
            assert r.out_of_range[game, team] == pytest.approx(
                (np.abs(cmd) > 1.0).any(axis=-1).mean(), abs=1e-12)
    # unevolved networks: far out of range, and a robot of some team gets blocked
    assert r.max_abs_command.max() > 1.0 and r.blocked_share.max() > 0.0


def test_an_engine_may_leave_the_new_measures_out_and_bad_values_are_refused():
    base = dict(winner=np.array([-1]), steps=np.array([5]), displacement=np.zeros((1, 2)),
                immobilised=np.zeros((1, 2), bool), out_of_range=np.zeros((1, 2)))
    r = GameResults(**base)
    assert np.array_equal(r.blocked_share, np.zeros((1, 2)))
    with pytest.raises(GameResultsError, match="blocked_share"):
        GameResults(**base, blocked_share=np.full((1, 2), 1.5))
    with pytest.raises(GameResultsError, match="max_abs_command"):
        GameResults(**base, max_abs_command=np.full((1, 2), np.nan))


@pytest.mark.parametrize("backend", ["fast", "reference"])
def test_a_nan_command_counts_as_the_worst_out_of_range_command(backend):
    world = load_world("train7")
    p = random_placement(world, np.random.default_rng(3))
    ctrls = [nan_network(), get_controller("idle")]
    out = play_matches(world, p.robots[None], p.goals[None], ctrls,
                       np.array([0]), np.array([1]), 6, np.zeros(1, np.uint64),
                       record=True, backend=backend)
    r = out.results
    assert np.isnan(out.record.commands[0, 2:, 0, 0]).all()  # the overflow happened
    assert r.max_abs_command[0, 0] == np.inf
    assert r.out_of_range[0, 0] == 1.0  # every step had a wheel out (inf or NaN)
    assert 0.5 < r.out_of_range_graded[0, 0] <= 1.0
    assert r.out_of_range[0, 1] == 0.0 and r.max_abs_command[0, 1] == 0.0
