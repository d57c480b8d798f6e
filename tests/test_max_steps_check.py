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
