"""The one video sensing kernel with and without food (docs/tasks.md, docs/sensors.md;
dissertation 4.2-4.4, 7.3.3): given food it gives the plain reference's food readings;
with every item eaten, or no items, it gives the Capture the Flag inputs bit for bit, and
without items it writes no food block at all."""

from __future__ import annotations

import numpy as np
import pytest

from evbots.simulation.params import SimParams
from evbots.simulation.sensors import build_wall_index, sense_inputs
from evbots.simulation.sensors.food import sense_food_batch, sense_food_reference
from evbots.simulation.sensors.video_compiled import video_consts
from evbots.worlds import load_world, random_placement
from evbots.worlds.forage import forage_start

PARAMS = SimParams()
N_FOOD, FOOD_RADIUS = 10, 1.0


def _forage_games(world, n_games, seed):
    """Foraging starts (teams grouped, no goals in reach, food placed) of ``n_games``."""
    rng = np.random.default_rng(seed)
    poses, goals, food = [], [], []
    for _ in range(n_games):
        p = random_placement(world, rng)
        r, g, f = forage_start(world, p.robots, p.goals, N_FOOD, FOOD_RADIUS, 12.0,
                               PARAMS.robot_radius)
        poses.append(r)
        goals.append(g)
        food.append(f)
    return np.stack(poses), np.stack(goals), np.stack(food)


def _batch(world, poses, goals, food, eaten, width):
    out = np.full((poses.shape[0], 4, width), 7.0)  # 7.0: not written
    sense_food_batch(*build_wall_index(world).kernel_args(), poses, goals, food, eaten,
                     FOOD_RADIUS, np.ones(poses.shape[0], dtype=np.bool_),
                     *video_consts(PARAMS), out)
    return out


@pytest.mark.parametrize("world_name", ["test1", "train7"])
def test_with_food_the_kernel_gives_the_references_readings_food_block_included(world_name):
    world = load_world(world_name)
    poses, goals, food = _forage_games(world, 6, 3)
    eaten = (np.random.default_rng(4).random((6, N_FOOD)) < 0.3).astype(np.int32) * 17
    got = _batch(world, poses, goals, food, eaten, 180)
    want = sense_food_reference(world, poses, goals, food, eaten, FOOD_RADIUS,
                                np.ones(6, dtype=np.bool_), PARAMS)
    np.testing.assert_array_equal(got, want)
    assert (got[..., 150:] < 1.0).any()  # some food is seen: the block is in play


def test_with_every_item_eaten_the_inputs_are_capture_the_flags_and_a_blank_food_block():
    world = load_world("train7")
    poses, goals, food = _forage_games(world, 5, 8)
    got = _batch(world, poses, goals, food, np.ones((5, N_FOOD), dtype=np.int32), 180)
    ctf = sense_inputs(world, poses, goals, params=PARAMS)
    np.testing.assert_array_equal(got[..., :150], ctf)
    assert np.all(got[..., 150:] == 1.0)


def test_without_items_the_kernel_writes_the_150_capture_the_flag_inputs_and_no_more():
    world = load_world("train7")
    poses, goals, _ = _forage_games(world, 5, 9)
    got = _batch(world, poses, goals, np.zeros((5, 0, 2)), np.zeros((5, 0), np.int32), 180)
    np.testing.assert_array_equal(got[..., :150], sense_inputs(world, poses, goals,
                                                               params=PARAMS))
    assert np.all(got[..., 150:] == 7.0)  # no food block: the row's rest is untouched
