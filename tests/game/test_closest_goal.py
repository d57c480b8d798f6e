"""The closest approach to the goal to capture (GameResults.closest_goal): each team's
smallest distance from a robot centre to the opponent goal's centre over the game, start
included; kept alike by the compiled step loop, its NumPy reference and the fused kernel,
equal to the minimum over the recorded poses, and carried through play_batches' merged
calls and the game orders of play_matches."""

from __future__ import annotations

import numpy as np
import pytest
from scenes import open_world

from evbots.evolution.tournament import build_tournament
from evbots.game.engine import play_games, play_matches
from evbots.game.stepper import Stepper
from evbots.game.types import (
    GameBatch,
    GameResults,
    goal_distance,
    play_batch,
    play_batches,
    robot_goal_distance,
)
from evbots.networks.initial import initial_network
from evbots.worlds import load_world, random_placement


def straight_scene():
    """Red 0 at (20, 70) heading +x at the green goal (120, 70), 100 in away; red 1 at
    (20, 20) is 111.8 in from it (red's start distance is red 0's, 100); green's robots
    stand 50 and 60 in from the red goal (20, 120)."""
    robots = np.array([[[20.0, 70.0, 0.0], [70.0, 120.0, np.pi], [20.0, 20.0, 0.0],
                        [80.0, 120.0, np.pi]]])
    goals = np.array([[[20.0, 120.0], [120.0, 70.0]]])
    return robots, goals


def test_goal_distance_reads_each_robots_opponent_goal_and_the_nearer_robot_of_a_team():
    robots, goals = straight_scene()
    assert robot_goal_distance(robots, goals)[0].tolist() == pytest.approx(
        [100.0, 50.0, np.hypot(100.0, 50.0), 60.0])
    assert goal_distance(robots, goals).tolist() == [[100.0, 50.0]]
    assert goal_distance(robots[0], goals[0]).tolist() == [100.0, 50.0]  # one placement


@pytest.mark.parametrize("backend", ["fast", "reference"])
def test_a_robot_driven_straight_at_the_goal_closes_4_in_a_step_and_idle_teams_keep_the_start(
        backend):
    robots, goals = straight_scene()
    commands = np.zeros((1, 4, 2))
    commands[0, 0] = 1.0  # red 0 at full speed, 4 in a step, straight at the green goal
    stepper = Stepper(open_world(), 50, backend=backend)
    stepper.reset((robots, goals), [0])
    assert stepper.results().closest_goal.tolist() == [[100.0, 50.0]]  # the start
    for _ in range(10):
        stepper.step(commands)
    assert stepper.poses[0, 0, 0] == pytest.approx(60.0)
    res = stepper.results()
    assert res.closest_goal[0, 0] == pytest.approx(60.0)  # 100 - 10 x 4
    assert res.closest_goal[0, 1] == 50.0  # green never moved: r_min = r_start exactly
    back = commands.copy()
    back[0, 0] = -1.0  # red 0 backs away: the closest approach stays
    for _ in range(5):
        stepper.step(back)
    assert stepper.results().closest_goal[0, 0] == pytest.approx(60.0)


@pytest.mark.parametrize("backend", ["fast", "reference"])
def test_a_capture_ends_within_the_capture_distance(backend):
    robots, goals = straight_scene()
    commands = np.zeros((1, 4, 2))
    commands[0, 0] = 1.0
    stepper = Stepper(open_world(), 100, backend=backend)
    stepper.reset((robots, goals), [0])
    while not stepper.done.all():
        stepper.step(commands)
    res = stepper.results()
    assert res.winner.tolist() == [0]
    p = stepper.params
    assert res.closest_goal[0, 0] <= p.robot_radius + p.goal_radius + 6.0
    assert res.closest_goal[0, 1] == 50.0


def test_results_without_the_closest_approach_hold_none_and_bad_values_are_refused():
    base = dict(winner=np.zeros(1), steps=np.ones(1), displacement=np.zeros((1, 2)),
                immobilised=np.zeros((1, 2)), out_of_range=np.zeros((1, 2)))
    assert GameResults(**base).closest_goal is None  # not zeros: 0 would be a capture
    assert GameResults(**base, closest_goal=[[3, 4]]).closest_goal.dtype == np.float64
    for bad in ([[-1.0, 0.0]], [[np.nan, 0.0]], [[1.0, 2.0, 3.0]]):
        with pytest.raises(ValueError, match="closest_goal"):
            GameResults(**base, closest_goal=np.array(bad))


@pytest.fixture(scope="module")
def tournament_games():
    rng = np.random.default_rng(23)
    nets = [initial_network(rng) for _ in range(4)]
    w = load_world("train7")
    t = build_tournament(len(nets), "random", rng)
    p = random_placement(w, rng)
    g = t.n_games
    return (w, np.broadcast_to(p.robots, (g, 4, 3)), np.broadcast_to(p.goals, (g, 2, 2)),
            nets, t.red_net, t.green_net, np.arange(g, dtype=np.uint64) + 11)


def recorded_closest(poses: np.ndarray, goals: np.ndarray) -> np.ndarray:
    """The smallest goal_distance over every recorded pose ``(G, T + 1, 4, 3)``."""
    return goal_distance(poses, goals[:, None]).min(axis=1)


def test_fused_step_loop_and_record_agree_on_the_closest_approach_in_real_games(
        tournament_games):
    w, robots, goals, nets, red, green, seeds = tournament_games
    fused = play_matches(w, robots, goals, nets, red, green, 120, seeds, fused=True,
                         record=True)
    loop = play_matches(w, robots, goals, nets, red, green, 120, seeds, fused=False)
    assert np.array_equal(fused.results.closest_goal, loop.results.closest_goal)
    assert np.array_equal(fused.results.closest_goal,
                          recorded_closest(fused.record.poses, goals))
    start = goal_distance(robots, goals)
    assert np.all(fused.results.closest_goal <= start)
    assert np.any(fused.results.closest_goal < start)  # the networks moved


def test_the_reference_backend_keeps_the_closest_approach_of_the_fused_kernel(
        tournament_games):
    w, robots, goals, nets, red, green, seeds = tournament_games
    fused = play_matches(w, robots[:2], goals[:2], nets, red[:2], green[:2], 12, seeds[:2],
                         fused=True)
    ref = play_matches(w, robots[:2], goals[:2], nets, red[:2], green[:2], 12, seeds[:2],
                       backend="reference")
    assert np.array_equal(fused.results.closest_goal, ref.results.closest_goal)


def test_merged_batches_cut_back_each_batchs_closest_approach(tournament_games):
    w, _, _, nets, red, green, seeds = tournament_games
    batches = [GameBatch(world=w, placement=random_placement(w, np.random.default_rng(k)),
                         red_net=red, green_net=green, seeds=seeds + k, max_steps=60)
               for k in range(2)]
    merged = play_batches(play_games, nets, batches)
    for b, res in zip(batches, merged, strict=True):
        alone = play_batch(play_games, nets, b)
        assert np.array_equal(res.closest_goal, alone.closest_goal)
        assert np.all(res.closest_goal <= goal_distance(b.placement.robots,
                                                        b.placement.goals))
    assert not np.array_equal(merged[0].closest_goal, merged[1].closest_goal)

