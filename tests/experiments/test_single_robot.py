"""Non-interacting robots, the chapter-3 sensors and controllers (3.1, 3.2; docs/chapter3.md)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from evbots.experiments.single_robot import move_robots, random_starts, run_robots
from evbots.experiments.wanderers import (
    NeuralController,
    RandomController,
    RuleBasedWanderer,
    laser_sensor,
    whisker_sensor,
)
from evbots.networks import reference
from evbots.networks.initial import time_delay_network
from evbots.simulation.geometry import disc_overlaps_walls
from evbots.simulation.move_reference import move_games_reference
from evbots.simulation.params import SimParams
from evbots.worlds import load_world


@pytest.fixture(scope="module")
def maze():
    return load_world("maze")


def test_random_starts_are_clear_of_walls_and_deterministic(maze):
    a = random_starts(maze, np.random.default_rng(3), 50)
    b = random_starts(maze, np.random.default_rng(3), 50)
    assert np.array_equal(a, b)
    assert a.shape == (50, 3)
    assert not any(disc_overlaps_walls(maze.walls, 1.0, x, y, 3.0 + 1.0) for x, y, _ in a)
    assert np.all((a[:, 2] >= -math.pi) & (a[:, 2] < math.pi))


def test_single_robot_move_equals_the_engine_reference_with_no_other_objects(maze):
    """Our walls-only mover is the engine's halving rule: compare with a 4-robot game
    whose other robots and goals are far outside the world (so they never interact)."""
    rng = np.random.default_rng(0)
    poses = random_starts(maze, rng, 4)
    far_goals = np.array([[[1e6, 1e6], [-1e6, -1e6]]])
    for _ in range(60):
        cmds = rng.uniform(-1.2, 1.2, size=(4, 2))
        ours = poses.copy()
        move_robots(maze, ours, cmds.copy(), np.zeros(4, bool), np.zeros(4, np.int32))
        for k in range(4):  # each robot alone in its own game, others far away
            game = np.full((1, 4, 3), 1e6)
            game[0, 0] = poses[k]
            c = np.zeros((1, 4, 2))
            c[0, 0] = cmds[k]
            move_games_reference(maze.walls, 1.0, game, far_goals, c, np.ones(1, bool),
                                 np.zeros((1, 4), bool), np.zeros((1, 4), np.int32),
                                 np.zeros((1, 4), bool), np.full(1, -1, np.int32),
                                 params=SimParams())
            np.testing.assert_allclose(ours[k], game[0, 0], rtol=0, atol=1e-12)
        poses = ours


def test_blocked_robot_neither_moves_nor_turns_and_counts_its_run(maze):
    # facing the left border wall (x < 4 is wall) at 0.5 in from touching it
    poses = np.array([[7.5, 60.0, math.pi]])
    blocked = np.zeros(1, bool)
    run = np.zeros(1, np.int32)
    for step in range(3):
        before = poses.copy()
        move_robots(maze, poses, np.array([[1.0, 0.8]]), blocked, run)
        if step:
            assert blocked[0]
            assert np.array_equal(poses, before)
    assert run[0] >= 2
    move_robots(maze, poses, np.array([[-1.0, -1.0]]), blocked, run)  # backing up escapes
    assert not blocked[0] and run[0] == 0


def test_trajectory_metrics_on_a_straight_run():
    world = load_world("empty")
    starts = np.array([[20.0, 60.0, 0.0]])

    class Forward:
        def reset(self, n: int) -> None: ...

        def __call__(self, r: np.ndarray) -> np.ndarray:
            return np.ones((r.shape[0], 2))

    tr = run_robots(world, starts, whisker_sensor, Forward(), 10)
    assert tr.distance()[0] == pytest.approx(40.0)
    assert tr.net_offset()[0] == pytest.approx(40.0)
    assert tr.max_offset()[0] == pytest.approx(40.0)
    assert tr.longest_blocked_run()[0] == 0


def test_laser_readings_are_scaled_and_ordered_right_to_left():
    world = load_world("empty")
    sensor = laser_sensor()
    # facing +x near the bottom wall (y < 4 is wall): the right side (−90°) is close
    r = sensor(world, np.array([[60.0, 10.0, 0.0]]))
    assert r.shape == (1, 7)
    assert np.all((r > 0) & (r <= 1))
    assert r[0, 0] == pytest.approx(6.0 / 60.0)
    assert r[0, 6] == pytest.approx(1.0)
    assert sensor.angles[0] < 0 < sensor.angles[-1]


def test_whiskers_fire_only_within_reach_of_the_body_edge():
    world = load_world("empty")
    near = whisker_sensor(world, np.array([[8.5, 60.0, math.pi]]))  # wall 4.5 in ahead
    far = whisker_sensor(world, np.array([[9.5, 60.0, math.pi]]))  # 5.5 in: beyond 3 + 2
    assert near[0].tolist() == [0.0, 0.0, 1.0, 0.0, 0.0]
    assert far[0].tolist() == [0.0] * 5


def test_rule_based_wanderer_rules():
    angles = laser_sensor().angles
    w = RuleBasedWanderer(angles)
    open_space = np.ones((1, 7))
    assert w(open_space).tolist() == [[1.0, 1.0]]  # rule 1: full speed when all is far
    left_wall = np.array([[1.0, 1.0, 1.0, 1.0, 0.4, 0.4, 0.4]])
    left, right = w(left_wall)[0]
    assert left == pytest.approx(1.0) and right == pytest.approx(0.4)  # veer right
    corner = np.full((1, 7), 0.2)  # sum 1.4 < threshold: rule 2
    assert w(corner)[0].tolist() == [pytest.approx(0.2), -1.0]


def test_random_controller_keeps_its_rates_for_a_run_and_ignores_readings():
    c = RandomController(0.3, 0.2, np.random.default_rng(1))
    c.reset(5)
    a = c(np.zeros((5, 7)))
    b = c(np.ones((5, 7)))
    assert np.array_equal(a, b)
    c2 = RandomController(0.3, 0.2, np.random.default_rng(1))
    c2.reset(5)
    assert np.array_equal(a, c2(np.zeros((5, 7))))


def test_neural_controller_matches_the_reference_update():
    rng = np.random.default_rng(4)
    nets = [time_delay_network(rng, 5, [4], n_delays=2).network for _ in range(2)]
    ctrl = NeuralController(nets, robot_net=np.array([0, 1, 1]))
    ctrl.reset(3)
    hist = [reference.new_history(nets[i]) for i in (0, 1, 1)]
    for _ in range(6):
        x = rng.integers(0, 2, size=(3, 5)).astype(float)
        out = ctrl(x)
        for r, i in enumerate((0, 1, 1)):
            np.testing.assert_array_equal(out[r], reference.step(nets[i], x[r], hist[r]))


@pytest.mark.parametrize("world_name", ["maze", "aggregate"])
def test_no_robot_ever_overlaps_a_wall(world_name):
    world = load_world(world_name)
    starts = random_starts(world, np.random.default_rng(8), 20)
    ctrl = RandomController(0.2, 0.8, np.random.default_rng(9))
    tr = run_robots(world, starts, laser_sensor(), ctrl, 150)
    for x, y, _ in tr.poses.reshape(-1, 3):
        assert not disc_overlaps_walls(world.walls, 1.0, x, y, 3.0)
    assert np.all(tr.step_lengths() <= 4.0 + 1e-12)  # v_max · Δt
    assert tr.blocked.any()  # fixed random arcs do run into walls
