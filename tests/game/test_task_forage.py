"""The foraging task in the one engine (docs/tasks.md; dissertation 7.3.3): food is eaten
on contact, once, by the first robot of the move order; a team that has eaten half the
food wins; the video sees food in a block of its own; the step loop, the fused kernel and
the reference backend play the same games; the start groups each team and places the
food from the game's placement alone."""

from __future__ import annotations

import functools

import numpy as np
import pytest
from scenes import assert_same_games, play, starts

from evbots.controllers import CONTROLLERS
from evbots.game.stepper import Stepper
from evbots.game.types import GameOptions
from evbots.networks.initial import initial_network
from evbots.simulation.geometry import disc_overlaps_walls
from evbots.tasks import get_task
from evbots.worlds import load_world, random_placement
from evbots.worlds.forage import FAR_GOALS, forage_start

FORAGE = GameOptions(task="forage")
TASK = get_task("forage")


def _scene(backend, items):
    """One foraging game in test1 whose only uneaten items lie on the given robots (move
    order indices): the hand-built scenes below."""
    w = load_world("test1")
    s = Stepper(w, 50, options=FORAGE, backend=backend)
    s.reset(random_placement(w, np.random.default_rng(0)), [0])
    s.eaten[0] = True
    for i, k in enumerate(items):
        s.food[0, i] = s.poses[0, k, :2]
        s.eaten[0, i] = False
    return s


STILL = np.zeros((1, 4, 2))


@pytest.mark.parametrize("backend", ["fast", "reference"])
def test_a_robot_on_a_food_item_eats_it_and_its_team_scores(backend):
    s = _scene(backend, [1])
    s.step(STILL)
    assert s.eaten[0, 0] and s.score[0].tolist() == [0, 1]
    assert s.active[0] and s.winner[0] == -1  # one item of ten: not yet half
    assert s.results().food_eaten.tolist() == [[0, 1]]


@pytest.mark.parametrize("backend", ["fast", "reference"])
def test_an_item_two_robots_touch_goes_to_the_first_in_the_move_order_and_only_once(backend):
    s = _scene(backend, [2])
    s.poses[0, 1, :2] = s.poses[0, 2, :2] + [3.5, 0.0]  # green0 touches red1's item too
    s.step(STILL)
    assert s.score[0].tolist() == [0, 1]  # green0 moves before red1
    s.step(STILL)
    s.step(STILL)
    assert s.score[0].tolist() == [0, 1]  # an eaten item is gone


@pytest.mark.parametrize("backend", ["fast", "reference"])
def test_half_the_food_ends_the_game_with_that_team_the_winner(backend):
    assert TASK.food_to_win() == 5 and TASK.food.n_food == 10
    s = _scene(backend, [0, 0, 0, 2])  # four of ten: not yet
    s.step(STILL)
    s.step(STILL)
    assert s.active[0] and s.score[0].tolist() == [4, 0]
    assert s.results().food_eaten_at[0, :4].tolist() == [1, 1, 1, 1]  # eaten at step 1
    s = _scene(backend, [0, 0, 0, 2, 2])  # five: red wins in the first step
    _, out = s.step(STILL)
    assert out.done.tolist() == [True] and out.winner.tolist() == [0]
    assert s.steps[0] == 1 and s.score[0].tolist() == [5, 0]
    res = s.results()
    assert res.food_eaten_at[0, :5].tolist() == [1] * 5  # the step each was eaten at
    np.testing.assert_array_equal(res.food, s.food)


@pytest.mark.parametrize("backend", ["fast", "reference"])
def test_the_first_team_to_half_in_the_move_order_wins_and_later_robots_eat_nothing(backend):
    s = _scene(backend, [1, 1, 1, 1, 1, 2, 2, 2, 2, 2])  # green0 then red1 could reach 5
    _, out = s.step(STILL)
    assert out.winner.tolist() == [1] and s.score[0].tolist() == [0, 5]
    assert s.eaten[0].tolist() == [True] * 5 + [False] * 5


def test_forage_inputs_are_the_video_then_a_food_block_with_no_goal_seen():
    assert TASK.n_inputs() == 180 and TASK.extra_inputs() == 30
    assert get_task("ctf").n_inputs() == 150 and get_task("sound").n_inputs() == 154
    s = _scene("fast", [])
    x, y, h = s.poses[0, 0]
    for deg, group in ((20.0, 2), (5.0, 11), (-5.0, 18), (-20.0, 27)):  # left to right
        s.eaten[0] = True
        s.eaten[0, 0] = False
        a = h + np.radians(deg)
        s.food[0, 0] = x + 10.0 * np.cos(a), y + 10.0 * np.sin(a)
        s._sense_food(np.array([True]))
        food = s.inputs[0, 0, 150:]
        assert int(np.argmin(food)) == group
        assert food.min() == pytest.approx(9.0 / 60.0, abs=1e-5)  # 10 in less the radius
    assert np.all(s.inputs[0, :, 90:150] == 1.0)  # the goal blocks: no goal in a forage game


def test_the_start_groups_each_team_removes_the_goals_and_places_food_from_the_placement():
    w = load_world("test2")
    p = random_placement(w, np.random.default_rng(3))
    f = TASK.food
    robots, goals, food = forage_start(w, p.robots, p.goals, f.n_food, f.radius,
                                       f.group_radius)
    again = forage_start(w, p.robots, p.goals, f.n_food, f.radius, f.group_radius)
    assert np.array_equal(food, again[2]) and np.array_equal(robots, again[0])
    np.testing.assert_array_equal(goals, FAR_GOALS)
    np.testing.assert_array_equal(robots[:2], p.robots[:2])  # the leaders keep their place
    np.testing.assert_array_equal(robots[:, 2], p.robots[:, 2])  # and every heading
    for k in (2, 3):
        assert np.hypot(*(robots[k, :2] - robots[k - 2, :2])) <= f.group_radius
    assert food.shape == (10, 2)
    assert not any(disc_overlaps_walls(w.walls, w.cell_size, fx, fy, f.radius + 1.0)
                   for fx, fy in food)
    q = random_placement(w, np.random.default_rng(4))
    other = forage_start(w, q.robots, q.goals, f.n_food, f.radius, f.group_radius)[2]
    assert not np.array_equal(food, other)  # another placement, other food


_play = functools.partial(play, options=FORAGE)


@pytest.fixture(scope="module")
def nets():
    return [initial_network(np.random.default_rng(50 + i), n_inputs=180) for i in range(2)]


@pytest.mark.parametrize("noise", [0.0, 0.1])
def test_fused_and_step_loop_play_the_same_forage_games(nets, noise):
    w = load_world("train3")
    ctrls = [*nets, CONTROLLERS["forager"], CONTROLLERS["kb"], CONTROLLERS["random"]]
    red, green = [0, 2, 2, 3, 4, 2, 1, 3], [1, 3, 4, 2, 2, 0, 2, 4]
    robots, goals = starts(w, len(red), 5)
    opts = GameOptions(task="forage", sensor_noise=noise, motor_noise=noise)
    a = _play(w, ctrls, red, green, robots, goals, 300, options=opts)
    b = _play(w, ctrls, red, green, robots, goals, 300, options=opts, fused=False)
    assert_same_games(a, b, ("winner", "steps", "displacement", "out_of_range", "cells",
                             "food_eaten"))
    assert a.results.food_eaten.sum() > 0  # food is eaten: the rule is in play


def test_the_reference_backend_plays_the_same_forage_games(nets):
    w = load_world("train3")
    ctrls = [*nets, CONTROLLERS["forager"], CONTROLLERS["random"]]
    red, green = [0, 2, 3], [2, 3, 1]
    robots, goals = starts(w, 3, 6)
    a = _play(w, ctrls, red, green, robots, goals, 40, record_inputs=True)
    b = _play(w, ctrls, red, green, robots, goals, 40, record_inputs=True,
              backend="reference")
    np.testing.assert_array_equal(a.record.poses, b.record.poses)
    np.testing.assert_array_equal(a.record.inputs, b.record.inputs)
    np.testing.assert_array_equal(a.results.food_eaten, b.results.food_eaten)
    assert a.record.inputs.shape[-1] == 180 and (a.record.inputs[..., 150:] < 1.0).any()


def test_random_forage_games_end_the_same_in_the_compiled_and_the_reference_step():
    w = load_world("test1")
    robots, goals = starts(w, 6, 8)
    ends = []
    for backend in ("fast", "reference"):
        s = Stepper(w, 400, options=FORAGE, backend=backend)
        s.reset((robots, goals), list(range(6)))
        rng = np.random.default_rng(1)
        while not s.done.all():
            s.step(rng.uniform(-1.0, 1.0, (6, 4, 2)))
        ends.append((s.winner.copy(), s.steps.copy(), s.score.copy(), s.eaten.copy(),
                     s.poses.copy()))
    for x, y in zip(*ends, strict=True):
        np.testing.assert_array_equal(x, y)


def test_capture_the_flag_has_no_food_and_its_150_inputs():
    w = load_world("train3")
    robots, goals = starts(w, 4, 2)
    ctrls = [CONTROLLERS["kb"], CONTROLLERS["random"]]
    a = _play(w, ctrls, [0, 1, 0, 1], [1, 0, 0, 1], robots, goals, 60,
              options=GameOptions())
    s = Stepper(w, 5)
    assert s.reset((robots, goals), [1, 2, 3, 4]).shape == (4, 4, 150)
    assert a.results.food_eaten is None and s.food.shape == (4, 0, 2)


@pytest.mark.parametrize("bad, msg", [
    ({"n_food": 0}, "food: n_food must be a whole number in 1 .. 1000, got 0"),
    ({"radius": -1.0}, "food: radius must be finite and > 0, got -1.0"),
    ({"win_share": 1.5}, "food: win_share must lie in (0, 1], got 1.5"),
])
def test_bad_food_parameters_are_refused_in_one_line(bad, msg):
    from evbots.tasks.food_model import FoodModel

    with pytest.raises(ValueError) as exc:
        FoodModel(**bad)
    assert str(exc.value) == msg
