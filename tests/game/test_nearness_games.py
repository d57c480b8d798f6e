"""Games of networks with nearness inputs (docs/networks.md, "Nearness inputs"): the
fused kernel, the step loop and the reference backend play the same games, and a
nearness network plays as the distance network it is equivalent to on its inputs."""

from __future__ import annotations

import numpy as np
from scenes import assert_same_games, play, starts

from evbots.controllers import CONTROLLERS
from evbots.evolution.config import EvolutionConfig, NetworkConfig
from evbots.evolution.generation import genome_ops_for
from evbots.game.types import GameOptions
from evbots.networks.genome import NEARNESS
from evbots.worlds import load_world

STALL = GameOptions(task="ctf-stall")


def nearness_nets(k: int):
    ops = genome_ops_for(EvolutionConfig(task="ctf-stall",
                                         network=NetworkConfig(inputs="nearness")))
    return [ops.initial(np.random.default_rng(70 + i)) for i in range(k)]


def test_fused_step_loop_and_reference_play_the_same_nearness_games():
    w = load_world("train3")
    nets = nearness_nets(2)
    assert (nets[0].types[:150] == NEARNESS).all()
    ctrls = [*nets, CONTROLLERS["kb"]]
    red, green = [0, 1, 2, 0, 2], [1, 2, 0, 0, 1]
    robots, goals = starts(w, len(red), 4)
    a = play(w, ctrls, red, green, robots, goals, 80, options=STALL, record_inputs=True)
    b = play(w, ctrls, red, green, robots, goals, 80, options=STALL, record_inputs=True,
             fused=False)
    assert_same_games(a, b, ("winner", "steps", "displacement", "cells", "blocked_share"),
                      inputs=True)
    c = play(w, ctrls, red[:2], green[:2], robots[:2], goals[:2], 10, options=STALL,
             backend="reference")
    np.testing.assert_array_equal(c.record.poses, a.record.poses[:2, :11])
    assert np.ptp(a.record.commands) > 0  # the networks drive


def test_a_nearness_network_plays_as_the_distance_network_that_reads_the_same():
    """Weights w on nearness inputs are weights -w on the readings with the bias raised by
    the sum of w (w (1 - x) = w - w x): the games match to rounding (the sums run in
    another order), the same winners and lengths over 60 steps."""
    w = load_world("train5")
    (near,) = nearness_nets(1)
    weights = near.weights.copy()
    L = 150
    rows = np.arange(near.n_inputs, near.n_neurons)
    weights[rows, near.n_neurons] += weights[rows, :L].sum(axis=1)
    weights[rows, :L] *= -1.0
    mask = near.mask.copy()
    mask[rows, near.n_neurons] = True  # every non-input neuron keeps (or gets) its bias
    types = near.types.copy()
    types[:L] = 0
    dist = near.replace(types=types, weights=np.where(mask, weights, 0.0), mask=mask)
    ctrls = [near, dist, CONTROLLERS["kb"]]
    robots, goals = starts(w, 3, 9)
    a = play(w, ctrls, [0, 0, 0], [2, 2, 2], robots, goals, 60, options=STALL)
    b = play(w, ctrls, [1, 1, 1], [2, 2, 2], robots, goals, 60, options=STALL)
    np.testing.assert_allclose(a.record.poses, b.record.poses, atol=1e-3)
    assert np.abs(a.record.poses - b.record.poses).max() > 0  # not the same network
    np.testing.assert_array_equal(a.results.winner, b.results.winner)
    np.testing.assert_array_equal(a.results.steps, b.results.steps)
