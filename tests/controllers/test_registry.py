"""Every named controller (docs/controllers.md): compiled batch equals its reference, draws are
per-game-seed and order-independent, and the simple rules do what 3.1.2 / 3.1.4 say."""

from __future__ import annotations

import numpy as np
import pytest

from evbots.controllers import CONTROLLERS, KIND_NEURAL, KIND_PYTHON, get_controller, simple
from evbots.controllers.registry import draw_stream


@pytest.fixture(params=sorted(CONTROLLERS))
def named(request: pytest.FixtureRequest):
    return CONTROLLERS[request.param]


def test_registry_names_kinds_are_unique_and_distinct_from_neural_and_python() -> None:
    kinds = [c.kind for c in CONTROLLERS.values()]
    assert len(set(kinds)) == len(kinds)
    assert KIND_NEURAL not in kinds and KIND_PYTHON not in kinds
    assert set(CONTROLLERS) == {"kb", "kb-table", "kb-table-literal", "random", "wanderer",
                                "idle", "sound-homer", "forager", "flocker"}
    for name, c in CONTROLLERS.items():
        assert c.name == name and c.description


def test_batch_equals_reference_over_a_game(named) -> None:
    rng = np.random.default_rng(3)
    n, steps = 8, 60
    rngs = [np.random.default_rng(s) for s in range(4)]
    draws = named.predraw(rngs, np.arange(n) // 2, np.arange(n) % 4, steps)
    assert draws.shape == (n, steps, *named.draw_shape)
    mem_a = np.zeros((n, named.memory_size))
    mem_b = np.zeros((n, named.memory_size))
    for t in range(steps):
        w = named.min_inputs  # 150, the sound task's 154 (sound-homer), forage's 180
        x = np.where(rng.random((n, w)) < 0.3, rng.uniform(0.01, 1.0, (n, w)), 1.0)
        mask = rng.random(n) < 0.8
        a = named.act_batch(x, mem_a, draws[:, t], mask)
        b = named.act_batch_reference(x, mem_b, draws[:, t], mask)
        np.testing.assert_array_equal(a, b)
        np.testing.assert_array_equal(mem_a, mem_b)
        assert np.all(a[~mask] == 0.0)
        assert np.all(np.abs(a) <= 1.0)


@pytest.mark.parametrize("name", [n for n, c in CONTROLLERS.items() if c.draws != "none"])
def test_predraw_depends_only_on_the_game_seed_slot_and_kind(name: str) -> None:
    named = CONTROLLERS[name]
    a = named.predraw([np.random.default_rng(5)], np.array([0, 0]), np.array([0, 2]), 30)
    used = np.random.default_rng(5)
    used.random(1000)  # whatever else consumed the game's generator first
    b = named.predraw([used], np.array([0]), np.array([2]), 30)
    np.testing.assert_array_equal(a[1], b[0])
    assert not np.array_equal(a[0], a[1])  # robots of a game differ
    c = named.predraw([np.random.default_rng(6)], np.array([0]), np.array([0]), 30)
    assert not np.array_equal(a[0], c[0])  # games differ


def test_predraw_of_drawless_controllers_is_empty() -> None:
    for c in CONTROLLERS.values():
        if c.draws == "none":
            d = c.predraw([np.random.default_rng(0)], np.array([0]), np.array([0]), 5)
            assert d.shape == (1, 5, 0)


def test_draw_streams_of_different_kinds_differ() -> None:
    a = draw_stream(np.random.default_rng(1), 1, 0).random(5)
    b = draw_stream(np.random.default_rng(1), 2, 0).random(5)
    assert not np.array_equal(a, b)


def test_get_controller_names_the_known_ones_when_unknown() -> None:
    assert get_controller("kb") is CONTROLLERS["kb"]
    with pytest.raises(KeyError, match="kb, kb-table, kb-table-literal, random, wanderer, idle"):
        get_controller("nope")


def test_wanderer_rule1_veers_away_from_the_nearer_side() -> None:
    x = np.ones(150)
    x[:15] = 0.5  # walls nearer on the left
    left, right = simple.wanderer_reference(x)
    assert left == 1.0 and right == 0.5  # right wheel slower: veers right, away


def test_wanderer_rule2_drives_the_right_wheel_backwards_in_corners() -> None:
    x = np.ones(150)
    x[:30] = 0.2  # sum 6 < threshold 7.5
    left, right = simple.wanderer_reference(x)
    assert left == pytest.approx(0.2) and right == pytest.approx(-0.2)


def test_wanderer_ignores_everything_but_walls() -> None:
    x = np.ones(150)
    x[30:] = 0.1
    assert simple.wanderer_reference(x) == (1.0, 1.0)


def test_random_controller_is_normal_around_the_wanderer_mean_and_ignores_sensors() -> None:
    c = CONTROLLERS["random"]
    draws = c.predraw([np.random.default_rng(0)], np.zeros(200, dtype=np.int64),
                      np.arange(200) % 4, 50)
    cmds = np.concatenate([c.act_batch(np.ones((200, 150)) * v, np.zeros((200, 0)),
                                       draws[:, t], np.ones(200, bool))
                           for t, v in enumerate(np.linspace(0.1, 1.0, 50))])
    expected = np.clip(simple.RANDOM_MEAN + simple.RANDOM_SD * draws.transpose(1, 0, 2),
                       -1.0, 1.0).reshape(-1, 2)
    np.testing.assert_array_equal(cmds, expected)  # the sensors play no part
    assert abs(cmds.mean() - simple.RANDOM_MEAN) < 0.05  # clipping at 1 lowers it a little


def test_idle_never_moves() -> None:
    c = CONTROLLERS["idle"]
    out = c.act_batch(np.full((3, 150), 0.1), np.zeros((3, 0)), np.zeros((3, 0)),
                      np.ones(3, bool))
    assert not out.any()
