"""Scenes the engine tests share: an open world and random starts."""

from __future__ import annotations

import numpy as np

from evbots.game.engine import play_matches
from evbots.worlds import random_placement
from evbots.worlds.world import World


def open_world() -> World:
    """144 x 144 in of free cells inside the enclosing walls (the east wall from x = 138)."""
    walls = np.zeros((24, 24), dtype=bool)
    walls[[0, -1], :] = True
    walls[:, [0, -1]] = True
    return World(name="open", cell_size=6.0, walls=walls)


def starts(world: World, n: int, seed: int, robots_per_team: int = 2):
    """``(robots (n, 2 r, 3), goals (n, 2, 2))`` of ``n`` random placements in ``world``."""
    rng = np.random.default_rng(seed)
    pls = [random_placement(world, rng, robots_per_team=robots_per_team) for _ in range(n)]
    return np.stack([p.robots for p in pls]), np.stack([p.goals for p in pls])


def play(world: World, ctrls, red, green, robots, goals, steps: int, seed0: int = 9, **kw):
    """``play_matches`` of these games, recorded, with seeds ``seed0, seed0 + 1, ...``."""
    seeds = np.arange(len(red), dtype=np.uint64) + seed0
    return play_matches(world, robots, goals, ctrls, np.array(red), np.array(green), steps,
                        seeds, record=True, **kw)


def assert_same_games(a, b, fields: tuple[str, ...], inputs: bool = False) -> None:
    """Two recorded plays of the same games agree: the named result fields, the poses and
    the commands (and the recorded inputs if ``inputs``), bit for bit."""
    for field in fields:
        np.testing.assert_array_equal(getattr(a.results, field), getattr(b.results, field),
                                      err_msg=field)
    np.testing.assert_array_equal(a.record.poses, b.record.poses)
    np.testing.assert_array_equal(a.record.commands, b.record.commands)
    if inputs:
        np.testing.assert_array_equal(a.record.inputs, b.record.inputs)
