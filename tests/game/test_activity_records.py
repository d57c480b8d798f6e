"""Neuron activity records of the engine (7.3.4, :mod:`evbots.networks.activity`): the
compiled and reference backends agree exactly, the records are the range of the outputs the
networks really produced, and they do not depend on which games share a batch."""

from __future__ import annotations

import numpy as np
import pytest

from evbots.controllers import get_controller
from evbots.game.engine import play_games, play_matches
from evbots.networks import reference as ref
from evbots.networks.initial import initial_network
from evbots.worlds import load_world, random_placement

STEPS = 25


@pytest.fixture(scope="module")
def setup():
    w = load_world("train2")
    rng = np.random.default_rng(4)
    nets = [initial_network(np.random.default_rng(i), n_internal=8 + 4 * i) for i in range(4)]
    pls = [random_placement(w, rng) for _ in range(4)]
    robots = np.stack([q.robots for q in pls])
    goals = np.stack([q.goals for q in pls])
    red, green = np.array([0, 2, 1, 3]), np.array([1, 3, 1, 0])
    seeds = np.array([7, 8, 9, 10], dtype=np.uint64)
    return w, nets, robots, goals, red, green, seeds


def play(setup, backend, **kw):
    w, nets, robots, goals, red, green, seeds = setup
    return play_matches(w, robots, goals, nets, red, green, STEPS, seeds, backend=backend,
                        **kw)


def test_compiled_and_reference_activity_records_agree_exactly(setup):
    w, nets, robots, goals, red, green, seeds = setup
    # the first two games hold all four networks (the reference backend is slow)
    fast, slow = (play_matches(w, robots[:2], goals[:2], nets, red[:2], green[:2], 12,
                               seeds[:2], backend=b, activity=True).results
                  for b in ("fast", "reference"))
    assert fast.activity_min.shape == (2, 2, max(n.n_neurons for n in nets))
    assert np.array_equal(fast.activity_min, slow.activity_min)
    assert np.array_equal(fast.activity_max, slow.activity_max)
    spread = fast.activity_max - fast.activity_min
    assert (spread > 0.01).any() and (spread[:, :, :150] <= 0.01).any()


def test_a_record_is_the_range_of_what_the_teams_network_output_on_its_robot_steps(setup):
    out = play(setup, "fast", activity=True, record=True, record_inputs=True)
    res, rec = out.results, out.record
    _, nets, _, _, red, green, _ = setup
    for g in range(4):
        for team, net_id in ((0, red[g]), (1, green[g])):
            net = nets[net_id]
            seen = []
            for robot in (team, team + 2):  # move order: red0, green0, red1, green1
                h = ref.new_history(net)
                for t in range(int(res.steps[g])):
                    ref.step(net, rec.inputs[g, t, robot], h)
                    seen.append(h[0].copy())
            seen = np.array(seen)
            n = net.n_neurons
            assert np.array_equal(res.activity_min[g, team, :n], seen.min(axis=0))
            assert np.array_equal(res.activity_max[g, team, :n], seen.max(axis=0))
            assert np.all(res.activity_min[g, team, n:] == np.inf)


def test_records_do_not_depend_on_the_batch_and_are_absent_unless_asked_for(setup):
    w, nets, robots, goals, red, green, seeds = setup
    whole = play(setup, "fast", activity=True).results
    for g in range(4):
        one = play_matches(w, robots[g:g + 1], goals[g:g + 1], nets, red[g:g + 1],
                           green[g:g + 1], STEPS, seeds[g:g + 1], activity=True).results
        k = one.activity_min.shape[2]
        assert np.array_equal(one.activity_min[0], whole.activity_min[g, :, :k])
        assert np.array_equal(one.activity_max[0], whole.activity_max[g, :, :k])
    plain = play(setup, "fast").results
    assert plain.activity_min is None and plain.activity_max is None
    assert np.array_equal(plain.winner, whole.winner)
    assert np.array_equal(plain.displacement, whole.displacement)


def test_a_team_without_a_network_has_an_empty_record_beside_a_networks(setup):
    w, nets, robots, goals, _, _, seeds = setup
    ctrls = [nets[0], get_controller("kb")]
    for backend in ("fast", "reference"):
        res = play_matches(w, robots[:2], goals[:2], ctrls, np.array([0, 1]),
                           np.array([1, 0]), 10, seeds[:2], activity=True,
                           backend=backend).results
        assert np.all(res.activity_min[0, 1] == np.inf) and np.all(res.activity_min[1, 0]
                                                                  == np.inf)
        assert np.all(np.isfinite(res.activity_min[0, 0, :nets[0].n_neurons]))
        if backend == "fast":
            fast = res
    assert np.array_equal(fast.activity_min, res.activity_min)


def test_play_games_passes_the_request_on(setup):
    w, nets, *_ = setup
    p = random_placement(w, np.random.default_rng(0))
    res = play_games(nets, w, p, np.array([0, 1]), np.array([1, 0]), 5,
                     np.array([1, 2], dtype=np.uint64), activity=True)
    assert res.activity_min.shape == (2, 2, max(n.n_neurons for n in nets[:2]))
