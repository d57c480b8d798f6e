"""Plain NumPy reference of the video range-finder emulation (4.3).

See docs/sensors.md and docs/speed.md.

This module *defines* the behaviour that :mod:`.video_compiled` must reproduce: the same
batch layout and semantics (see that module), computed the obvious way — every robot,
every ray against every wall cell within range (with the outside of the grid as wall
cells) and against every other disc (:func:`~.raycast.cast_rays_reference`), then the
min-reduction over the full ``5 × n_rays`` range vectors (:func:`~.reduction.inputs_from_rays`).
"""

from __future__ import annotations

import numpy as np

from evbots.simulation.params import SimParams
from evbots.simulation.sensors.fan import check_state, fan_offsets
from evbots.simulation.sensors.raycast import body_directions, cast_rays_reference
from evbots.simulation.sensors.reduction import inputs_from_rays, rays_by_type
from evbots.worlds.world import World

__all__ = ["observe_reference", "sense_inputs_reference", "sense_rays_reference"]

_DEFAULT = SimParams()


def observe_reference(world: World, x: float, y: float, heading: float,
                      obj_x: np.ndarray, obj_y: np.ndarray, obj_r: np.ndarray,
                      obj_kind: np.ndarray,
                      params: SimParams = _DEFAULT) -> tuple[np.ndarray, np.ndarray]:
    """Reference twin of :func:`~.video_compiled.observe`."""
    cos_off, sin_off = fan_offsets(params.n_rays, params.half_fov)
    dx, dy = body_directions(heading, cos_off, sin_off)
    return cast_rays_reference(world.walls, world.cell_size, float(x), float(y), dx, dy,
                               params.sensor_range, obj_x, obj_y, obj_r, obj_kind)


def _game_objects(poses_g: np.ndarray, goals_g: np.ndarray, r: int,
                  params: SimParams
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    others = [j for j in range(poses_g.shape[0]) if j != r]
    n_goals = goals_g.shape[0]
    obj_x = np.concatenate([poses_g[others, 0], goals_g[:, 0]])
    obj_y = np.concatenate([poses_g[others, 1], goals_g[:, 1]])
    obj_r = np.concatenate([np.full(len(others), params.robot_radius),
                            np.full(n_goals, params.goal_radius)])
    obj_kind = np.concatenate([1 + np.array(others, dtype=np.int64) % 2,
                               3 + np.arange(n_goals, dtype=np.int64) % 2])
    return obj_x, obj_y, obj_r, obj_kind


def sense_rays_reference(world: World, poses: np.ndarray, goals: np.ndarray,
                         active: np.ndarray | None = None,
                         params: SimParams = _DEFAULT) -> tuple[np.ndarray, np.ndarray]:
    """Reference twin of :func:`~.video_compiled.sense_rays`."""
    poses, goals, active = check_state(poses, goals, active)
    g_n, r_n, _ = poses.shape
    dist = np.full((g_n, r_n, params.n_rays), params.sensor_range)
    kind = np.full((g_n, r_n, params.n_rays), -1, dtype=np.int8)
    for g in range(g_n):
        if not active[g]:
            continue
        for r in range(r_n):
            x, y, h = poses[g, r]
            dist[g, r], kind[g, r] = observe_reference(
                world, x, y, h, *_game_objects(poses[g], goals[g], r, params), params=params)
    return dist, kind


def sense_inputs_reference(world: World, poses: np.ndarray, goals: np.ndarray,
                           active: np.ndarray | None = None, params: SimParams = _DEFAULT,
                           out: np.ndarray | None = None) -> np.ndarray:
    """Reference twin of :func:`~.video_compiled.sense_inputs` (via the 5×n range vectors)."""
    poses, goals, active = check_state(poses, goals, active)
    g_n, r_n, _ = poses.shape
    if out is None:
        out = np.ones((g_n, r_n, 5 * params.n_groups))
    dist, kind = sense_rays_reference(world, poses, goals, active, params)
    for g in range(g_n):
        if not active[g]:
            continue
        for r in range(r_n):
            rays = rays_by_type(dist[g, r], kind[g, r], params.sensor_range)
            out[g, r, :5 * params.n_groups] = inputs_from_rays(rays, r % 2, params.n_groups,
                                                              params.sensor_range)
    return out
