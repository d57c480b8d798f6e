"""The named controllers inside the game engine: the compiled and the reference backends
play the same games, and the same seed replays a game exactly (docs/limits.md)."""

from __future__ import annotations

import numpy as np

from evbots.controllers import CONTROLLERS
from evbots.game.engine import play_matches
from evbots.worlds import load_world, random_placement


def _args(seeds: list[int]) -> tuple:
    w = load_world("test2")
    p = random_placement(w, np.random.default_rng(3))
    g = len(seeds)
    ctrls = [CONTROLLERS["kb"], CONTROLLERS["random"], CONTROLLERS["wanderer"],
             CONTROLLERS["idle"]]
    red = np.array([0, 2, 0, 3][:g])
    green = np.array([1, 0, 0, 0][:g])
    return (w, np.repeat(p.robots[None], g, 0), np.repeat(p.goals[None], g, 0), ctrls,
            red, green, 40, np.array(seeds, dtype=np.uint64))


def test_fast_and_reference_backends_agree_exactly() -> None:
    args = _args([5, 6, 7, 8])
    fast = play_matches(*args, record=True)
    ref = play_matches(*args, record=True, backend="reference")
    np.testing.assert_array_equal(fast.record.commands, ref.record.commands)
    np.testing.assert_array_equal(fast.record.poses, ref.record.poses)
    np.testing.assert_array_equal(fast.results.winner, ref.results.winner)


def test_a_game_replays_exactly_and_does_not_depend_on_its_batch() -> None:
    batch = play_matches(*_args([5, 6, 7]), record=True)
    alone = play_matches(*_args([5]), record=True)
    np.testing.assert_array_equal(batch.record.commands[0], alone.record.commands[0])
    again = play_matches(*_args([5]), record=True)
    np.testing.assert_array_equal(alone.record.commands, again.record.commands)
    other_seed = play_matches(*_args([9]), record=True)
    assert not np.array_equal(alone.record.commands, other_seed.record.commands)
