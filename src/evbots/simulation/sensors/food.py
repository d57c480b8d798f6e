"""The video sensor seeing food (dissertation 7.3.3, group foraging; docs/tasks.md).

In the foraging task the food items are discs of their own kind (:data:`~.raycast.
KIND_FOOD`, 5) that the video sensor sees like every other object (4.2-4.3): they are
cast in the same fan as the walls, the robots and the goals, so an item hides what lies
behind it and is hidden by what lies before it (walls, robots). An eaten item is gone.
The readings are reduced as every other kind (4.4, :mod:`.reduction`): one more block of
``n_groups`` inputs, the nearest food per group / range (1.0 none seen), after the 150
video inputs. Food has no team, so both teams' robots read it in the same block.

====== ===================================================
inputs block (defaults: 160 rays, 30 groups)
====== ===================================================
0-149  the 150 video inputs, as in Capture the Flag (docs/sensors.md); the goal blocks
       90-149 read 1.0 (a foraging game has no goals in reach)
150-179 food, nearest per group, left to right across the view
====== ===================================================

Kernels: one robot of one game is the video's own kernel,
:func:`~.video_compiled.sense_robot_inputs`, given the game's food (the compiled step's,
:mod:`evbots.game.step_rules`); :func:`sense_food_batch` runs it for every robot of every
active game (``prange``); :func:`sense_food_reference` is the plain twin that defines
them, over :func:`~.raycast.cast_rays_reference` and the 6-type range vectors.
"""

from __future__ import annotations

import numpy as np

from evbots._numba import parallel_kernel, prange
from evbots.simulation.params import SimParams
from evbots.simulation.sensors.fan import fan_offsets
from evbots.simulation.sensors.raycast import (
    KIND_FOOD,
    body_directions,
    cast_rays_reference,
)
from evbots.simulation.sensors.reduction import (
    MIN_INPUT,
    group_bounds,
    inputs_from_rays,
)
from evbots.simulation.sensors.video_compiled import make_scratch, sense_robot_inputs
from evbots.simulation.sensors.video_reference import _game_objects
from evbots.worlds.world import World

__all__ = ["KIND_FOOD", "sense_food_batch", "sense_food_reference"]

_DEFAULT = SimParams()


@parallel_kernel
def sense_food_batch(rects, tile_start, n_tiles_x, n_tiles_y, tile_size, width, height,
                     poses, goals, food, eaten, food_radius, active, robot_radius,
                     goal_radius, cos_off, sin_off, phi0, step, bounds, max_range,
                     out):  # pragma: no cover - compiled
    """The video inputs with the food block
    (:func:`~.video_compiled.sense_robot_inputs`, the one sensing kernel) of every robot
    of every active game (``food (G, F, 2)``, ``eaten (G, F)``; ``out (G, R, n >=
    6·n_groups)``), ``prange`` over games."""
    n_robots = poses.shape[1]
    n_obj = n_robots - 1 + goals.shape[1] + food.shape[1]
    for g in prange(poses.shape[0]):
        if not active[g]:
            continue
        scratch, kind, obj, obj_kind = make_scratch(cos_off.shape[0], n_obj)
        for r in range(n_robots):
            sense_robot_inputs(rects, tile_start, n_tiles_x, n_tiles_y, tile_size, width,
                               height, poses[g], goals[g], food[g], eaten[g], food_radius,
                               r, robot_radius, goal_radius, cos_off, sin_off, phi0, step,
                               bounds, max_range, out[g, r], scratch, kind, obj, obj_kind)


def sense_food_reference(world: World, poses: np.ndarray, goals: np.ndarray,
                         food: np.ndarray, eaten: np.ndarray, food_radius: float,
                         active: np.ndarray, params: SimParams = _DEFAULT,
                         out: np.ndarray | None = None) -> np.ndarray:
    """The plain twin of :func:`sense_food_batch`: per robot, every ray against every
    wall cell and disc (food included, :func:`~.raycast.cast_rays_reference`), then the
    video's reduction of the five kinds (:func:`~.reduction.inputs_from_rays`) and the
    food block: per group the nearest food ray / range, clamped below at
    :data:`~.reduction.MIN_INPUT` (1.0 none). Returns ``out`` ``(G, R, n >= 6·n_groups)``."""
    g_n, r_n, _ = poses.shape
    ng, mr = params.n_groups, params.sensor_range
    if out is None:
        out = np.ones((g_n, r_n, 6 * ng))
    cos_off, sin_off = fan_offsets(params.n_rays, params.half_fov)
    bounds = group_bounds(params.n_rays, ng)
    for g in range(g_n):
        if not active[g]:
            continue
        left = np.asarray(eaten[g]) == 0
        for r in range(r_n):
            x, y, h = (float(v) for v in poses[g, r])
            ox, oy, orad, okind = _game_objects(poses[g], goals[g], r, params)
            ox = np.concatenate([ox, food[g, left, 0]])
            oy = np.concatenate([oy, food[g, left, 1]])
            orad = np.concatenate([orad, np.full(int(left.sum()), float(food_radius))])
            okind = np.concatenate([okind, np.full(int(left.sum()), KIND_FOOD)])
            dx, dy = body_directions(h, cos_off, sin_off)
            dist, kind = cast_rays_reference(world.walls, world.cell_size, x, y, dx, dy,
                                             mr, ox, oy, orad, okind)
            rays = np.stack([np.where(kind == t, dist, mr) for t in range(5)])
            out[g, r, :5 * ng] = inputs_from_rays(rays, r % 2, ng, mr)
            seen = np.where(kind == KIND_FOOD, dist, mr)
            block = np.array([seen[bounds[i]:bounds[i + 1]].min() for i in range(ng)])
            out[g, r, 5 * ng:6 * ng] = np.maximum(block / mr, MIN_INPUT)
    return out
