"""Game drawings of every task (docs/tasks.md): a sound game's goals carry rings where
their sound has fallen to 80, 50 and 20 % and its title names the task; a foraging game
draws its food (uneaten filled, eaten hollow) at the recorded places, its scores in the
title, no goals, and fans that see the food; a flocking game draws a dashed circle of the
gathering radius round each team's centroid at the end; a Capture the Flag drawing has none
of it."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.patches import Circle

from evbots.controllers.registry import CONTROLLERS
from evbots.figures.game import (
    FOOD_COLOUR,
    GATHER_LABEL,
    SOUND_LABEL,
    Team,
    draw_fans,
    make_game_figure,
    make_strip_figure,
)
from evbots.game.engine import GameRecord, play_matches
from evbots.game.single import PlayedGame, play_one
from evbots.game.types import GameOptions
from evbots.simulation.params import GOAL_RADIUS
from evbots.simulation.sensors.sound import sense_sound_reference
from evbots.tasks.sound_model import SoundModel, ring_radii
from evbots.worlds import load_world, random_placement


@pytest.fixture(scope="module")
def forage_game():
    """kb (red) against forager in test1's foraging task: 400 steps, a draw, items eaten."""
    return play_one(load_world("test1"), CONTROLLERS["kb"], CONTROLLERS["forager"], seed=3,
                    options=GameOptions(task="forage"))


@pytest.fixture(scope="module")
def sound_game():
    return play_one(load_world("test1"), CONTROLLERS["sound-homer"], CONTROLLERS["idle"],
                    seed=3, options=GameOptions(task="sound"))


def _patches(ax, label):
    return [p for p in ax.patches if p.get_label() == label]


def _legend(fig):
    return [t.get_text() for t in fig.legends[0].get_texts()]


def test_a_played_forage_game_carries_the_engines_food_and_scores(forage_game):
    w = load_world("test1")
    p = random_placement(w, np.random.default_rng(3))
    res = play_matches(w, p.robots[None], p.goals[None],
                       [CONTROLLERS["kb"], CONTROLLERS["forager"]], np.array([0]),
                       np.array([1]), 400, np.array([3], dtype=np.uint64),
                       GameOptions(task="forage")).results
    assert forage_game.task == "forage"
    np.testing.assert_array_equal(forage_game.food, res.food[0])
    np.testing.assert_array_equal(forage_game.food_eaten_at, res.food_eaten_at[0])
    np.testing.assert_array_equal(forage_game.food_eaten, res.food_eaten[0])
    assert forage_game.food_eaten.sum() == np.count_nonzero(forage_game.food_eaten_at) > 0
    assert np.count_nonzero(forage_game.food_eaten_at == 0) > 0  # both kinds get drawn


def test_a_forage_figure_draws_every_item_where_it_lay_filled_until_eaten(forage_game):
    fig = make_game_figure(forage_game, teams=(Team("kb"), Team("forager")))
    ax = fig.axes[0]
    eaten_at = forage_game.food_eaten_at
    uneaten, eaten = _patches(ax, "food uneaten"), _patches(ax, "food eaten")
    assert len(uneaten) == np.count_nonzero(eaten_at == 0)
    assert len(eaten) == np.count_nonzero(eaten_at > 0)
    np.testing.assert_allclose(sorted(tuple(p.center) for p in uneaten),
                               sorted(map(tuple, forage_game.food[eaten_at == 0])))
    np.testing.assert_allclose(sorted(tuple(p.center) for p in eaten),
                               sorted(map(tuple, forage_game.food[eaten_at > 0])))
    assert {p.get_radius() for p in uneaten + eaten} == {1.0}  # food.radius
    assert all(p.get_facecolor()[3] == 1.0 for p in uneaten)  # filled
    assert all(p.get_facecolor()[3] == 0.0 for p in eaten)  # hollow
    red, green = (int(n) for n in forage_game.food_eaten)
    lines = ax.get_title().split("\n")
    assert lines[0] == "test1, seed 3: group foraging, draw after 400 steps"
    assert lines[1] == f"food eaten: red {red}, green {green} of 10"
    legend = _legend(fig)
    assert "food item, uneaten at the end" in legend and "food item, eaten (hollow)" in legend
    assert not any(s.startswith("G:") for s in legend) and not ax.texts  # no goals
    assert SOUND_LABEL not in legend and not _patches(ax, "sound ring")


def test_a_sound_figure_rings_each_goal_where_its_sound_falls_and_names_the_task(sound_game):
    fig = make_game_figure(sound_game, teams=(Team("sound-homer"), Team("idle")))
    ax = fig.axes[0]
    rings = _patches(ax, "sound ring")
    assert len(rings) == 6
    goals = sound_game.record.goals[0]
    for t in range(2):
        mine = [p for p in rings if np.allclose(p.center, goals[t])]
        np.testing.assert_allclose(sorted(p.get_radius() for p in mine), [12.0, 24.0, 48.0])
        assert all(p.get_facecolor()[3] == 0.0 for p in mine)
    assert ax.get_title().startswith(f"test1, seed 3: homing on sound, red won in "
                                     f"{sound_game.steps} steps")
    legend = _legend(fig)
    assert SOUND_LABEL in legend and legend.index(SOUND_LABEL) == legend.index(
        "G: green goal (red wins by reaching it)") + 1
    assert [t.get_text() for t in ax.texts] == ["G", "G"]
    assert not _patches(ax, "food uneaten") and not _patches(ax, "food eaten")


def test_a_ctf_figure_has_no_rings_no_food_no_gathering_and_no_task_in_its_title():
    game = play_one(load_world("test1"), CONTROLLERS["kb"], CONTROLLERS["idle"], seed=2,
                    max_steps=300)
    fig = make_game_figure(game)
    ax = fig.axes[0]
    labels = {p.get_label() for p in ax.patches}
    assert not labels & {"sound ring", "food uneaten", "food eaten", "gathering circle"}
    assert not [p for p in ax.patches if isinstance(p, Circle) and p.get_linestyle() == "--"]
    assert ax.get_title() == f"test1, seed 2: red won in {game.steps} steps"
    assert not any("food" in s or "sound" in s or "gather" in s for s in _legend(fig))


def test_ring_radii_are_where_a_microphone_facing_the_goal_hears_that_share():
    model = SoundModel(mic_forward=0.0, mic_side=0.0, mic_angle=0.0)  # a mic at the centre
    goals = np.array([[[60.0, 60.0], [500.0, 500.0]]])
    for share, r in zip((0.8, 0.5, 0.2), ring_radii(model), strict=True):
        poses = np.array([[[60.0 + r, 60.0, np.pi], [0, 0, 0], [0, 0, 0], [0, 0, 0]]])
        out = sense_sound_reference(poses, goals, np.array([True]), model, np.zeros((1, 4, 4)))
        assert out[0, 0, 0] == pytest.approx(share)  # own goal, left microphone
    assert ring_radii(SoundModel()) == pytest.approx([12.0, 24.0, 48.0])


def _scene(eaten_at):
    """Red0 at (30, 30) facing +x, one item 20 in ahead, the others far off."""
    poses = np.array([[30.0, 30.0, 0.0], [120.0, 120.0, 0.0], [30.0, 120.0, 0.0],
                      [120.0, 30.0, np.pi]])
    rec = GameRecord(poses=np.stack([poses, poses])[None], goals=np.array(
        [[[-1e5, -1e5], [-1e5, -2e5]]]), inputs=None, commands=np.zeros((1, 1, 4, 2)),
        blocked=np.zeros((1, 1, 4), bool))
    return PlayedGame(world=load_world("test1"), seed=0, max_steps=1, winner=-1, steps=1,
                      displacement=np.zeros(2), immobilised=np.zeros(2, bool),
                      out_of_range=np.zeros(2), record=rec, task="forage",
                      food=np.array([[50.0, 30.0]]), food_eaten_at=np.array([eaten_at]),
                      food_eaten=np.array([int(eaten_at > 0), 0]))


def _food_rays(game):
    from matplotlib.figure import Figure

    ax = Figure().add_subplot()
    draw_fans(ax, game, 1)
    return [ln for ln in ax.lines if ln.get_color() == FOOD_COLOUR]


def test_a_forage_fan_sees_the_food_left_and_not_the_food_eaten():
    seen = _food_rays(_scene(0))
    assert seen and all(ln.get_xdata()[0] == 30.0 for ln in seen)  # red0's rays only
    ends = [np.hypot(ln.get_xdata()[1] - 50.0, ln.get_ydata()[1] - 30.0) for ln in seen]
    assert ends == pytest.approx([1.0] * len(ends))  # they stop on the item's edge
    assert not _food_rays(_scene(1))  # eaten at step 1: gone from the fans at step 1


def test_a_forage_strip_names_the_task_and_each_panels_scores(forage_game):
    fig = make_strip_figure([forage_game], ["generation 50"], title="run: strip")
    red, green = (int(n) for n in forage_game.food_eaten)
    assert fig.axes[0].get_title().split("\n") == [
        "(a) generation 50", "draw after 400 steps", f"food eaten: red {red}, green {green} "
                                                     "of 10"]
    assert fig._suptitle.get_text() == "run: strip (group foraging)"
    assert GOAL_RADIUS not in {p.get_radius() for p in fig.axes[0].patches
                               if isinstance(p, Circle)}  # no goal discs


@pytest.fixture(scope="module")
def flock_game():
    return play_one(load_world("test1"), CONTROLLERS["flocker"], CONTROLLERS["idle"], seed=3,
                    options=GameOptions(task="flock"), max_steps=60)


def test_a_flocking_figure_circles_each_teams_centroid_at_the_end_with_the_radius(flock_game):
    fig = make_game_figure(flock_game, teams=(Team("flocker"), Team("idle")))
    ax = fig.axes[0]
    circles = _patches(ax, "gathering circle")
    assert len(circles) == 2
    end = flock_game.record.poses[0, -1]
    for t, circle in enumerate(circles):
        np.testing.assert_allclose(circle.center, end[t::2, :2].mean(axis=0))
        assert circle.get_radius() == 12.0  # the flock task's gather_radius
        assert circle.get_linestyle() == "--" and circle.get_facecolor()[3] == 0.0
    assert not np.allclose(circles[0].center, circles[1].center)
    legend = _legend(fig)
    assert GATHER_LABEL in legend and SOUND_LABEL not in legend


def test_a_flocking_figure_draws_all_eight_trails_no_goals_and_names_the_task(flock_game):
    game = flock_game
    assert game.record.poses.shape[1:] == (61, 8, 3)
    fig = make_game_figure(game, teams=(Team("flocker"), Team("idle")))
    ax = fig.axes[0]
    trails = {ln.get_label() for ln in ax.lines}
    assert {f"{t}{k}" for t in ("red", "green") for k in range(4)} <= trails
    assert ax.get_title().split("\n")[0].startswith("test1, seed 3: flocking")
    legend = _legend(fig)
    assert not any(s.startswith("G:") for s in legend) and not ax.texts  # no goals
