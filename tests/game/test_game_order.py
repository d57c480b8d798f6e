"""The order the engine plays a batch in (evbots.game.order): fewer history blocks on a
real tournament, and the same results, records and activity as the caller's order."""

from __future__ import annotations

import numpy as np
import pytest

from evbots.controllers.registry import CONTROLLERS
from evbots.evolution.tournament import build_tournament
from evbots.game import matches
from evbots.game.engine import play_matches
from evbots.game.fused import ITEM_GAMES, fused_layout
from evbots.game.order import game_order, layout_blocks
from evbots.game.types import GameOptions
from evbots.networks import mutate
from evbots.networks.initial import initial_network
from evbots.worlds import load_world, random_placement

FIELDS = ("winner", "steps", "displacement", "immobilised", "out_of_range",
          "out_of_range_graded", "blocked_share", "max_abs_command", "cells",
          "activity_min", "activity_max", "commands")


@pytest.fixture(scope="module")
def population():
    rng = np.random.default_rng(7)
    nets = [initial_network(rng) for _ in range(6)]
    nets += [mutate(n, rng) for n in nets[:4]]
    return nets + [mutate(n, rng) for n in nets]  # 20: a tournament of 40 games


def test_the_order_of_a_default_tournament_uses_fewer_blocks():
    t = build_tournament(40, "random", np.random.default_rng(0))
    neural = np.ones(40, dtype=bool)
    order = game_order(t.red_net, t.green_net, neural, ITEM_GAMES)
    assert np.array_equal(np.sort(order), np.arange(80))
    before = layout_blocks(t.red_net, t.green_net, neural, ITEM_GAMES)
    after = layout_blocks(t.red_net[order], t.green_net[order], neural, ITEM_GAMES)
    assert (before, after) == (102, 85)  # 40 blocks would hold every robot (320 / 8)


def test_layout_blocks_counts_the_blocks_of_the_fused_layout():
    t = build_tournament(40, "random", np.random.default_rng(0))
    order = game_order(t.red_net, t.green_net, np.ones(40, dtype=bool), ITEM_GAMES)
    for red, green in ((t.red_net, t.green_net), (t.red_net[order], t.green_net[order])):
        robot_net = np.stack([red, green, red, green], axis=1).reshape(-1)
        layout = fused_layout(80, np.arange(320), robot_net, ITEM_GAMES)
        assert layout[2].size == layout_blocks(red, green, np.ones(40, dtype=bool),
                                               ITEM_GAMES)


def test_named_controllers_take_no_lanes_in_the_order():
    # networks 0, 1 against kb (controller 2): each network's games end up together
    red = np.array([0, 2, 1, 2, 0, 2, 1, 2])
    green = np.array([2, 0, 2, 1, 2, 0, 2, 1])
    order = game_order(red, green, np.array([True, True, False]), 4)
    assert np.array_equal(order, [0, 1, 4, 5, 2, 3, 6, 7])
    assert layout_blocks(red[order], green[order], np.array([True, True, False]), 4) == 2


def play_both(monkeypatch, *args, **kwargs):
    """The batch played in the engine's order and in the caller's."""
    ordered = play_matches(*args, **kwargs)
    with monkeypatch.context() as m:
        m.setattr(matches, "_fill_order", lambda *a: None)
        plain = play_matches(*args, **kwargs)
    return ordered, plain


def same_outcome(a, b) -> None:
    for f in FIELDS:
        x, y = getattr(a.results, f), getattr(b.results, f)
        assert (x is None) == (y is None), f
        if x is not None:
            assert np.array_equal(x, y), f
    if a.record is not None:
        for f in ("poses", "goals", "inputs", "commands", "blocked"):
            assert np.array_equal(getattr(a.record, f), getattr(b.record, f)), f


def tournament(world, n, seed=1):
    rng = np.random.default_rng(seed)
    t = build_tournament(n, "random", rng)
    p = random_placement(world, rng)
    g = t.n_games
    return (np.broadcast_to(p.robots, (g, 4, 3)), np.broadcast_to(p.goals, (g, 2, 2)),
            t.red_net, t.green_net, np.arange(g, dtype=np.uint64) + 11)


def test_a_tournament_in_the_engines_order_gives_the_callers_results(monkeypatch, population):
    w = load_world("train7")
    robots, goals, red, green, seeds = tournament(w, len(population))
    assert matches._fill_order(population, red, green) is not None  # it does reorder
    a, b = play_both(monkeypatch, w, robots, goals, population, red, green, 60, seeds,
                     record=True, activity=True)
    same_outcome(a, b)
    assert a.results.displacement.max() > 0.0


def test_noise_in_the_engines_order_gives_the_callers_results(monkeypatch, population):
    w = load_world("train7")
    robots, goals, red, green, seeds = tournament(w, len(population), seed=2)
    opts = GameOptions(sensor_noise=0.15, motor_noise=0.15)
    a, b = play_both(monkeypatch, w, robots, goals, population, red, green, 60, seeds,
                     options=opts, record_commands=True)
    same_outcome(a, b)
    assert not np.array_equal(a.results.displacement, play_matches(
        w, robots, goals, population, red, green, 60, seeds).results.displacement)


def test_kb_opponents_in_the_engines_order_give_the_callers_results(monkeypatch, population):
    w = load_world("test1")
    rng = np.random.default_rng(3)
    n = 16
    pls = [random_placement(w, rng) for _ in range(n)]
    ctrls = [*population[:4], CONTROLLERS["kb"], CONTROLLERS["random"]]
    red = np.where(np.arange(n) % 2 == 0, np.arange(n) % 4, 4 + np.arange(n) % 3 // 2)
    green = np.where(np.arange(n) % 2 == 0, 4 + np.arange(n) % 3 // 2, np.arange(n) % 4)
    robots = np.stack([p.robots for p in pls])
    goals = np.stack([p.goals for p in pls])
    seeds = np.arange(n, dtype=np.uint64) + 40
    assert matches._fill_order(ctrls, red, green) is not None
    a, b = play_both(monkeypatch, w, robots, goals, ctrls, red, green, 150, seeds,
                     record=True)
    same_outcome(a, b)
    assert (a.results.winner >= 0).any()


def test_a_python_controller_keeps_the_callers_order(population):
    t = build_tournament(20, "random", np.random.default_rng(0))
    assert matches._fill_order(population, t.red_net, t.green_net) is not None
    user = [*population[:19], object()]  # any controller the fused kernel cannot run
    assert matches._fill_order(user, t.red_net, t.green_net) is None


def test_a_constant_opponent_tournament_keeps_the_callers_order():
    # the common opponent already fills its blocks: ordering would save 1 block of 60
    t = build_tournament(40, "constant", np.random.default_rng(0))
    nets = [initial_network(np.random.default_rng(k)) for k in range(40)]
    assert matches._fill_order(nets, t.red_net, t.green_net) is None
