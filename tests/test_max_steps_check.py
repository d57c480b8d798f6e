"""``max_steps`` is checked by one function (evbots.limits.check_max_steps, issue 28) at
the public functions that take it, with one message, before any game is played."""

from __future__ import annotations

import math

import numpy as np
import pytest

from evbots.limits import MAX_STEPS, check_max_steps


@pytest.mark.parametrize("value", [1, 400, MAX_STEPS, 400.0, np.int64(220), True])
def test_whole_numbers_from_one_to_the_limit_pass_as_ints(value):
    out = check_max_steps(value)
    assert out == value and type(out) is int


@pytest.mark.parametrize("value", [0, -3, MAX_STEPS + 1, 1.5, "400", None, math.nan,
                                   math.inf, 10**30])
def test_anything_else_is_one_line_naming_the_value(value):
    with pytest.raises(ValueError) as err:
        check_max_steps(value)
    assert str(err.value) == (f"max_steps must be a whole number from 1 to {MAX_STEPS}, "
                              f"got {value!r}")


def _public_calls():
    from evbots.evaluation.diagnose import diagnose
    from evbots.evaluation.search import search_diagnostics
    from evbots.evaluation.tournament import evaluate, evaluation_placements
    from evbots.game.engine import play_matches
    from evbots.worlds import load_world

    world = load_world("test1")
    robots, goals = evaluation_placements(world, 1, 1)

    def play(max_steps):
        return play_matches(world, robots, goals, ["kb", "random"], np.array([0]),
                            np.array([1]), max_steps, np.array([1], dtype=np.uint64))

    return {"evaluate": lambda m: evaluate("kb", "random", ("test1",), pairs=1, max_steps=m),
            "diagnose": lambda m: diagnose("kb", "random", "test1", games=2, max_steps=m),
            "search_diagnostics": lambda m: search_diagnostics("kb", "random", "test1",
                                                               pairs=1, max_steps=m),
            "play_matches": play}


@pytest.mark.parametrize("name", ["evaluate", "diagnose", "search_diagnostics",
                                  "play_matches"])
@pytest.mark.parametrize("value", [0, MAX_STEPS + 1])
def test_each_public_function_refuses_a_bad_limit_with_the_same_message(name, value):
    with pytest.raises(ValueError, match=f"^max_steps must be a whole number from 1 to "
                                         f"{MAX_STEPS}, got {value}$"):
        _public_calls()[name](value)


def _batch(max_steps):
    from evbots.game.types import GameBatch
    from evbots.worlds import load_world

    world = load_world("test1")
    return GameBatch(world=world, placement=None, red_net=np.array([0]),
                     green_net=np.array([1]), seeds=np.array([1], dtype=np.uint64),
                     max_steps=max_steps)


@pytest.mark.parametrize("value", [0, MAX_STEPS + 1, 2.5])
def test_a_game_batch_refuses_a_bad_limit_with_the_same_message(value):
    with pytest.raises(ValueError, match=f"^max_steps must be a whole number from 1 to "
                                         f"{MAX_STEPS}, got {value}$"):
        _batch(value)


def test_a_game_batch_keeps_its_limit_as_an_int():
    batch = _batch(np.int64(220))
    assert batch.max_steps == 220 and type(batch.max_steps) is int


@pytest.mark.parametrize("value", [0, MAX_STEPS + 1, 2.5])
def test_the_run_configuration_refuses_a_bad_limit_with_the_same_message(value):
    from evbots.evolution.config import ConfigError, config_from_dict

    with pytest.raises(ConfigError, match=f"^cfg: max_steps: .*max_steps must be a whole "
                                          f"number from 1 to {MAX_STEPS}, got {value}$"):
        config_from_dict({"max_steps": value}, source="cfg", base="population4")


@pytest.mark.parametrize("value", ["220", True])
def test_the_run_configuration_still_refuses_a_limit_of_another_type(value):
    from evbots.evolution.config import ConfigError, config_from_dict

    with pytest.raises(ConfigError, match="^cfg: max_steps: Input should be a valid integer"):
        config_from_dict({"max_steps": value}, source="cfg", base="population4")


def test_the_run_configuration_takes_the_limit_at_its_bounds():
    from evbots.evolution.config import config_from_dict

    assert [config_from_dict({"max_steps": m}, base="population4").max_steps
            for m in (1, MAX_STEPS)] == [1, MAX_STEPS]
