"""Tactile whiskers (dissertation 3.2).

Five binary whiskers at −60°, −30°, 0°, 30°, 60° from the heading. A whisker reads 1 when
any solid object — a wall cell (cells outside the grid included), another robot or a
goal — lies within ``reach`` (2 in) of the robot's body edge along its direction, i.e.
when the ray from the robot's centre in that direction meets something at a distance
``≤ robot_radius + reach`` (5 in by default); else 0. The ray geometry, the closed-shape
convention (touching counts) and the object set are those of
:mod:`evbots.simulation.sensors.raycast` and of the video sensor (the robot's own body is
ignored).

Output layout: int8 ``(G, R, n_whiskers)`` in the order of ``angles``
(default :data:`~.fan.WHISKER_ANGLES`), for the batch layout of :mod:`.video_compiled`.
Robots of chapter-3 experiments, which do not interact, are games with ``R = 1`` and
goals of shape ``(G, 0, 2)``.
"""

from __future__ import annotations

import numpy as np

from evbots._numba import kernel, parallel_kernel, prange
from evbots.simulation.params import SimParams
from evbots.simulation.sensors.fan import WHISKER_ANGLES, check_state, offsets_of
from evbots.simulation.sensors.raycast import body_directions, cast_rays_reference
from evbots.simulation.sensors.video_compiled import _index, make_scratch, sense_robot_rays
from evbots.simulation.sensors.video_reference import _game_objects
from evbots.simulation.sensors.wall_index import WallIndex
from evbots.worlds.world import World

__all__ = ["WHISKER_REACH", "whiskers", "whiskers_batch", "whiskers_reference",
           "whiskers_robot"]

#: Distance beyond the body edge within which a whisker fires (dissertation 3.2), inches.
WHISKER_REACH = 2.0
_DEFAULT = SimParams()


@kernel
def whiskers_robot(rects: np.ndarray, tile_start: np.ndarray, n_tiles_x: int,
                   n_tiles_y: int, tile_size: float, width: float, height: float,
                   poses_g: np.ndarray, goals_g: np.ndarray, r: int, robot_radius: float,
                   goal_radius: float, cos_off: np.ndarray, sin_off: np.ndarray,
                   reach: float, out: np.ndarray, scratch: np.ndarray, kind: np.ndarray,
                   obj: np.ndarray, obj_kind: np.ndarray) -> None:
    """Whiskers of robot ``r`` of one game into ``out`` (int8 ``(n_whiskers,)``), serial.

    ``scratch``/``kind``/``obj``/``obj_kind`` from ``make_scratch(n_whiskers, n_obj)``.
    """
    sense_robot_rays(rects, tile_start, n_tiles_x, n_tiles_y, tile_size, width, height,
                     poses_g, goals_g, r, robot_radius, goal_radius, cos_off, sin_off,
                     robot_radius + reach, scratch, kind, obj, obj_kind)
    for k in range(cos_off.shape[0]):
        out[k] = 1 if kind[k] >= 0 else 0


@parallel_kernel
def whiskers_batch(rects: np.ndarray, tile_start: np.ndarray, n_tiles_x: int,
                   n_tiles_y: int, tile_size: float, width: float, height: float,
                   poses: np.ndarray, goals: np.ndarray, active: np.ndarray,
                   robot_radius: float, goal_radius: float, cos_off: np.ndarray,
                   sin_off: np.ndarray, reach: float, out: np.ndarray) -> None:
    """Whiskers int8 ``(G, R, n_whiskers)`` of all robots of all active games (prange)."""
    n_games = poses.shape[0]
    n_robots = poses.shape[1]
    n_obj = n_robots - 1 + goals.shape[1]
    for g in prange(n_games):
        if not active[g]:
            continue
        scratch, kind, obj, obj_kind = make_scratch(cos_off.shape[0], n_obj)
        for r in range(n_robots):
            whiskers_robot(rects, tile_start, n_tiles_x, n_tiles_y, tile_size, width,
                           height, poses[g], goals[g], r, robot_radius, goal_radius,
                           cos_off, sin_off, reach, out[g, r], scratch, kind, obj,
                           obj_kind)


def whiskers(world: World | WallIndex, poses: np.ndarray, goals: np.ndarray,
             active: np.ndarray | None = None, params: SimParams = _DEFAULT,
             angles: tuple[float, ...] = WHISKER_ANGLES,
             reach: float = WHISKER_REACH) -> np.ndarray:
    """Compiled whiskers int8 ``(G, R, len(angles))``; inactive games read 0."""
    poses, goals, active = check_state(poses, goals, active)
    idx = _index(world)
    cos_off, sin_off = offsets_of(np.asarray(angles))
    out = np.zeros(poses.shape[:2] + (len(angles),), dtype=np.int8)
    whiskers_batch(*idx.kernel_args(), poses, goals, active, params.robot_radius,
                   params.goal_radius, cos_off, sin_off, float(reach), out)
    return out


def whiskers_reference(world: World, poses: np.ndarray, goals: np.ndarray,
                       active: np.ndarray | None = None, params: SimParams = _DEFAULT,
                       angles: tuple[float, ...] = WHISKER_ANGLES,
                       reach: float = WHISKER_REACH) -> np.ndarray:
    """Plain twin of :func:`whiskers`."""
    poses, goals, active = check_state(poses, goals, active)
    cos_off, sin_off = offsets_of(np.asarray(angles))
    out = np.zeros(poses.shape[:2] + (len(angles),), dtype=np.int8)
    for g in range(poses.shape[0]):
        if not active[g]:
            continue
        for r in range(poses.shape[1]):
            x, y, h = poses[g, r]
            dx, dy = body_directions(h, cos_off, sin_off)
            _, kind = cast_rays_reference(world.walls, world.cell_size, x, y, dx, dy,
                                          params.robot_radius + reach,
                                          *_game_objects(poses[g], goals[g], r, params))
            out[g, r] = kind >= 0
    return out
