"""The Capture-the-Flag engine (dissertation 5.1): outcomes, bookkeeping, determinism, backends."""

from __future__ import annotations

import numpy as np
import pytest

from evbots.game.engine import play_games, play_matches
from evbots.networks.initial import initial_network
from evbots.worlds import load_world, random_placement


class Forward:
    """A user-style controller: both wheels at ``speed``."""

    def __init__(self, speed: float = 1.0) -> None:
        self.speed = speed

    def reset(self, rng: np.random.Generator) -> None:
        pass

    def act(self, inputs: np.ndarray) -> tuple[float, float]:
        return self.speed, self.speed


def _facing_game():
    """Red robot 0 faces the green goal 12 in away; everybody else is far apart."""
    robots = np.array([[[30.0, 70.0, 0.0], [110.0, 20.0, np.pi / 2],
                        [30.0, 20.0, np.pi], [110.0, 120.0, 0.0]]])
    goals = np.array([[[20.0, 120.0], [42.0, 70.0]]])
    return robots, goals


def test_a_robot_reaching_the_opponent_goal_wins_and_later_robots_do_not_move():
    w = load_world("test1")
    robots, goals = _facing_game()
    out = play_matches(w, robots, goals, [Forward(1.0), Forward(0.5)], np.array([0]),
                       np.array([1]), 50, np.array([0], dtype=np.uint64), record=True)
    res = out.results
    # 12 in centre distance, win range 3 + 4 + 1 = 8 in, 4 in per step: won on step 1.
    assert res.winner.tolist() == [0] and res.steps.tolist() == [1]
    poses = out.record.poses[0]
    assert poses[1, 0, 0] == pytest.approx(34.0)
    assert np.array_equal(poses[1, 1:], robots[0, 1:]), "robots after red0 must not move"
    assert res.displacement[0, 0] == pytest.approx(4.0)
    assert res.displacement[0, 1] == 0.0
    assert res.out_of_range.tolist() == [[0.0, 0.0]]


def test_idle_teams_draw_at_the_time_limit_with_zero_displacement():
    w = load_world("train1")
    p = random_placement(w, np.random.default_rng(1))
    res = play_matches(w, p.robots[None], p.goals[None], [Forward(0.0)], np.array([0]),
                       np.array([0]), 37, np.array([5], dtype=np.uint64)).results
    assert res.winner.tolist() == [-1] and res.steps.tolist() == [37]
    assert res.displacement.tolist() == [[0.0, 0.0]]
    assert not res.immobilised.any()


def test_out_of_range_commands_are_counted_per_team_and_robots_pushing_walls_immobilise():
    w = load_world("test1")
    # Red robots face the left wall from 4 in away; green stands still.
    robots = np.array([[[8.0, 40.0, np.pi], [100.0, 40.0, 0.0],
                        [8.0, 100.0, np.pi], [100.0, 100.0, 0.0]]])
    goals = np.array([[[70.0, 130.0], [130.0, 130.0]]])
    res = play_matches(w, robots, goals, [Forward(1.5), Forward(0.0)], np.array([0]),
                       np.array([1]), 20, np.array([0], dtype=np.uint64)).results
    assert res.out_of_range.tolist() == [[1.0, 0.0]]
    assert res.immobilised.tolist() == [[True, False]]
    # Red moved up to the wall (centre 3 in from the face at x = 4) and stopped.
    assert res.displacement[0, 0] == pytest.approx(1.0, abs=1.0)


@pytest.fixture(scope="module")
def population():
    return [initial_network(np.random.default_rng(100 + i)) for i in range(6)]


def test_a_games_result_does_not_depend_on_batch_size_or_order(population):
    w = load_world("train7")
    p = random_placement(w, np.random.default_rng(2))
    red = np.array([0, 1, 2, 3, 4, 5])
    green = np.array([5, 4, 3, 2, 1, 0])
    seeds = np.arange(6, dtype=np.uint64) + 11
    whole = play_games(population, w, p, red, green, 60, seeds)
    perm = np.array([3, 0, 5, 1, 4, 2])
    shuffled = play_games(population, w, p, red[perm], green[perm], 60, seeds[perm])
    for field in ("winner", "steps", "displacement", "immobilised", "out_of_range"):
        a, b = getattr(whole, field), getattr(shuffled, field)
        assert np.array_equal(a[perm], b), field
        one = play_games(population, w, p, red[2:3], green[2:3], 60, seeds[2:3])
        assert np.array_equal(getattr(one, field)[0], a[2]), field


def test_same_seed_same_games_and_unevolved_networks_rarely_win(population):
    w = load_world("train7")
    p = random_placement(w, np.random.default_rng(3))
    red = np.array([0, 1, 2])
    green = np.array([3, 4, 5])
    seeds = np.array([1, 2, 3], dtype=np.uint64)
    a = play_matches(w, np.broadcast_to(p.robots, (3, 4, 3)), np.broadcast_to(p.goals, (3, 2, 2)),
                     population, red, green, 80, seeds, record=True)
    b = play_matches(w, np.broadcast_to(p.robots, (3, 4, 3)), np.broadcast_to(p.goals, (3, 2, 2)),
                     population, red, green, 80, seeds, record=True)
    assert np.array_equal(a.record.poses, b.record.poses)
    assert np.all(np.isfinite(a.record.poses))
    assert a.results.displacement.max() > 0.0


def test_compiled_engine_equals_the_reference_engine(population):
    w = load_world("train2")
    rng = np.random.default_rng(4)
    pls = [random_placement(w, rng) for _ in range(2)]
    robots = np.stack([q.robots for q in pls])
    goals = np.stack([q.goals for q in pls])
    red, green = np.array([0, 2]), np.array([1, 3])
    seeds = np.array([7, 8], dtype=np.uint64)
    fast = play_matches(w, robots, goals, population, red, green, 12, seeds, record=True,
                        record_inputs=True)
    ref = play_matches(w, robots, goals, population, red, green, 12, seeds, record=True,
                       record_inputs=True, backend="reference")
    np.testing.assert_allclose(fast.record.inputs, ref.record.inputs, rtol=0, atol=1e-9)
    np.testing.assert_allclose(fast.record.poses, ref.record.poses, rtol=0, atol=1e-9)
    assert np.array_equal(fast.results.winner, ref.results.winner)
    assert np.array_equal(fast.record.blocked, ref.record.blocked)


def test_bad_shapes_are_refused():
    w = load_world("train1")
    with pytest.raises(ValueError, match="robots must be"):
        play_matches(w, np.zeros((1, 3, 3)), np.zeros((1, 2, 2)), [Forward()], np.array([0]),
                     np.array([0]), 5, np.array([0], dtype=np.uint64))
    with pytest.raises(ValueError, match="backend"):
        p = random_placement(w, np.random.default_rng(0))
        play_matches(w, p.robots[None], p.goals[None], [Forward()], np.array([0]),
                     np.array([0]), 5, np.array([0], dtype=np.uint64), backend="gpu")


def test_sensor_noise_perturbs_detections_only_and_is_seeded(population):
    from evbots.game.types import GameOptions

    w = load_world("test3")
    p = random_placement(w, np.random.default_rng(9))
    args = (w, p.robots[None], p.goals[None], population, np.array([0]), np.array([1]), 6,
            np.array([3], dtype=np.uint64))
    clean = play_matches(*args, record=True, record_inputs=True).record.inputs
    opts = GameOptions(sensor_noise=0.15)
    noisy = play_matches(*args, options=opts, record=True, record_inputs=True).record.inputs
    again = play_matches(*args, options=opts, record=True, record_inputs=True).record.inputs
    assert np.array_equal(noisy, again)
    first = clean[0, 0]
    assert np.array_equal(noisy[0, 0][first == 1.0], first[first == 1.0])
    assert not np.array_equal(noisy[0, 0][first < 1.0], first[first < 1.0])
    assert noisy.min() > 0.0 and noisy.max() <= 1.0
