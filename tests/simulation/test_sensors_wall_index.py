"""The per-world wall index: rectangles cover exactly the wall cells, tile by tile."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from evbots.simulation.sensors.wall_index import build_wall_index, merge_rectangles
from evbots.worlds import load_world
from evbots.worlds.world import World


def paint(rects: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    count = np.zeros(shape, dtype=int)
    for i0, j0, i1, j1 in rects:
        count[j0:j1, i0:i1] += 1
    return count


@settings(deadline=None, max_examples=60)
@given(seed=st.integers(0, 2 ** 31 - 1), h=st.integers(1, 30), w=st.integers(1, 30),
       p=st.floats(0.0, 1.0))
def test_merged_rectangles_are_disjoint_and_cover_exactly_the_walls(seed, h, w, p):
    walls = np.random.default_rng(seed).random((h, w)) < p
    count = paint(merge_rectangles(walls), walls.shape)
    np.testing.assert_array_equal(count, walls.astype(int))


def test_a_solid_block_merges_into_one_rectangle():
    walls = np.zeros((10, 10), dtype=bool)
    walls[2:7, 3:9] = True
    np.testing.assert_array_equal(merge_rectangles(walls), [[3, 2, 9, 7]])


@settings(deadline=None, max_examples=30)
@given(seed=st.integers(0, 2 ** 31 - 1), tile=st.sampled_from([1.0, 3.0, 7.0, 16.0, 100.0]),
       cell=st.sampled_from([1.0, 0.5, 2.0]))
def test_index_rectangles_tile_the_walls_and_stay_inside_their_tiles(seed, tile, cell):
    rng = np.random.default_rng(seed)
    walls = rng.random((int(rng.integers(1, 40)), int(rng.integers(1, 40)))) < 0.3
    world = World("t", cell, walls)
    idx = build_wall_index(world, tile)
    assert idx.tile_start[0] == 0 and idx.tile_start[-1] == idx.n_rects
    assert (np.diff(idx.tile_start) >= 0).all()
    cells = np.rint(idx.rects / cell).astype(int)
    np.testing.assert_array_equal(paint(cells, walls.shape), walls.astype(int))
    for b in range(idx.n_tiles_y):
        for a in range(idx.n_tiles_x):
            t = b * idx.n_tiles_x + a
            r = idx.rects[idx.tile_start[t]:idx.tile_start[t + 1]]
            ts = idx.tile_size
            assert (r[:, 0] >= a * ts - 1e-9).all() and (r[:, 2] <= (a + 1) * ts + 1e-9).all()
            assert (r[:, 1] >= b * ts - 1e-9).all() and (r[:, 3] <= (b + 1) * ts + 1e-9).all()
    assert idx.width == walls.shape[1] * cell and idx.height == walls.shape[0] * cell


def test_index_is_built_once_per_world_and_read_only():
    w = load_world("train7")
    a = build_wall_index(w)
    assert build_wall_index(w) is a
    assert not a.rects.flags.writeable and not a.tile_start.flags.writeable
    assert build_wall_index(w, 30.0) is not a
