"""Games of other team sizes (docs/tasks.md, ``Task.robots_per_team``): the engine takes
the robot count from the arrays, so a Capture-the-Flag game of R robots a team plays the
same in the reference backend, the step loop and the fused kernel; the placement puts 2R
robots without overlap; results fold every team's robots."""

from __future__ import annotations

import numpy as np
import pytest
from scenes import starts

from evbots.controllers import CONTROLLERS
from evbots.game.engine import play_matches
from evbots.game.stepper import Stepper
from evbots.game.types import GameOptions
from evbots.networks.initial import perceptron
from evbots.tasks import TASKS, Task
from evbots.worlds import load_world, random_placement


@pytest.fixture(params=[1, 3, 4])
def team_size(request, monkeypatch):
    """A Capture the Flag task of ``request.param`` robots a team, registered for the test."""
    r = request.param
    monkeypatch.setitem(TASKS, f"ctf{r}", Task(
        name=f"ctf{r}", title="Capture the Flag", cites="dissertation 5.1",
        success="capture", baseline="kb", robots_per_team=r))
    return r


def test_the_placement_puts_2r_robots_without_overlap(team_size):
    w = load_world("test2")
    robots, goals = starts(w, 10, 3, robots_per_team=team_size)
    assert robots.shape == (10, 2 * team_size, 3)
    d = np.hypot(robots[:, :, None, 0] - robots[:, None, :, 0],
                 robots[:, :, None, 1] - robots[:, None, :, 1])
    off = ~np.eye(2 * team_size, dtype=bool)
    assert d[:, off].min() >= 2 * 3.0 + 2.0  # robot radius 3 in, clearance 2 in


def test_a_stepper_of_r_robots_a_team_holds_2r_robots(team_size):
    w = load_world("test1")
    s = Stepper(w, 10, options=GameOptions(task=f"ctf{team_size}"))
    robots, goals = starts(w, 2, 1, robots_per_team=team_size)
    obs = s.reset((robots, goals), [0, 1])
    assert obs.shape == (2, 2 * team_size, 150) and s.poses.shape == (2, 2 * team_size, 3)
    # an ordinary 4-robot placement does not fit: no start of this task makes the robots
    with pytest.raises(ValueError, match=f"has {2 * team_size} robots, got 4"):
        Stepper(w, 10, options=GameOptions(task=f"ctf{team_size}")).reset(
            random_placement(w, np.random.default_rng(0)), [0])
    with pytest.raises(ValueError, match=f"commands must have shape \\(2, {2 * team_size}, 2\\)"):
        s.step(np.zeros((2, 2 * team_size + 1, 2)))


def test_reference_step_loop_and_fused_play_the_same_games_of_r_robots_a_team(team_size):
    w = load_world("test1")
    robots, goals = starts(w, 4, 7, robots_per_team=team_size)
    ctrls = [CONTROLLERS["kb"], CONTROLLERS["wanderer"], CONTROLLERS["random"],
             perceptron(np.random.default_rng(2), 150, 1)]
    red, green = np.array([0, 3, 2, 1]), np.array([1, 0, 3, 3])
    opts = GameOptions(task=f"ctf{team_size}")
    args = (w, robots, goals, ctrls, red, green, 80, np.arange(4))
    ref = play_matches(*args, options=opts, backend="reference", record=True)
    loop = play_matches(*args, options=opts, fused=False, record=True)
    fused = play_matches(*args, options=opts, fused=True, record=True)
    assert ref.record.poses.shape == (4, 81, 2 * team_size, 3)
    for out in (loop, fused):
        assert np.array_equal(out.record.poses, ref.record.poses)
        assert np.array_equal(out.results.winner, ref.results.winner)
        assert np.array_equal(out.results.steps, ref.results.steps)
        assert np.array_equal(out.results.displacement, ref.results.displacement)
        assert np.array_equal(out.results.cells, ref.results.cells)
    # the per-team results fold every robot of the team
    reach = np.hypot(*(ref.record.poses[:, :, :, :2] - ref.record.poses[:, :1, :, :2])
                     .transpose(3, 0, 1, 2)).max(axis=1)  # (G, 2R)
    assert np.allclose(ref.results.displacement[:, 0], reach[:, 0::2].max(axis=1))
    assert np.allclose(ref.results.displacement[:, 1], reach[:, 1::2].max(axis=1))


@pytest.mark.parametrize("robots", [2, 4, 8, 16])
def test_team_of_robot_alternates_red_and_green_in_move_order_as_robot_names_say(robots):
    from evbots.game.stepper import robot_name
    from evbots.game.types import team_of_robot
    teams = team_of_robot(robots)
    assert teams.tolist() == [0, 1] * (robots // 2)
    assert [("red", "green")[t] for t in teams] == [robot_name(k).split("_")[0]
                                                   for k in range(robots)]
