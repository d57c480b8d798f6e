"""Compiled video range-finder emulation for batches of games (4.2-4.4).

See docs/sensors.md and docs/speed.md.

Batch layout (shared by the engine): ``poses`` float64 ``(G, R, 3)`` = x, y, heading with
robots in move order ``[red0, green0, red1, green1]`` (team of robot ``r`` is ``r % 2``);
``goals`` float64 ``(G, n_goals, 2)`` (goal ``q`` belongs to team ``q % 2``; a game has
2); ``active`` bool ``(G,)``: inactive games are skipped and their output rows are left
untouched.

Every robot sees the walls, the other ``R − 1`` robots of its game (radius
``robot_radius``, kind ``1 + team``) and the goals (radius ``goal_radius``, kind
``3 + team``), never its own body.

Kernels (all arguments plain arrays and scalars, so they compose inside other compiled
code; ``W`` stands for the seven leading :meth:`WallIndex.kernel_args` arguments
``rects, tile_start, n_tiles_x, n_tiles_y, tile_size, width, height``):

* :func:`make_scratch` ``(n_rays, n_obj) -> (scratch (5, n_rays) f8, kind (n_rays,) i1,
  obj (3, n_obj) f8, obj_kind (n_obj,) i8)``: per-thread work space.
* :func:`sense_robot_rays` ``(W, poses_g, goals_g, r, robot_radius, goal_radius, cos_off,
  sin_off, max_range, scratch, kind, obj, obj_kind)``: serial, one robot of one game;
  leaves ``dist`` in ``scratch[4]`` and the kinds in ``kind``.
* :func:`sense_robot_inputs` ``(W, poses_g, goals_g, food_g, eaten_g, food_radius, r,
  robot_radius, goal_radius, cos_off, sin_off, phi0, step, bounds, max_range, out,
  scratch, kind, obj, obj_kind)``: serial, the one video sensing kernel of every task:
  the ``5·n_groups`` team-view inputs of one robot into ``out`` (and a sixth block, the
  food, where ``food_g`` has items: the foraging task, :mod:`.food`; a game without
  food passes :func:`no_food_discs`), the fan cast with angular culling
  (:mod:`.fan_cast`; ``phi0, step`` from :func:`~.fan_cast.fan_culling`, ``step = 0``
  for none). :func:`video_consts` gives the
  arguments from ``robot_radius`` to ``max_range`` for a :class:`SimParams`.
* :func:`sense_inputs_batch` / :func:`sense_rays_batch`: parallel (``prange`` over games;
  :func:`sense_inputs_batch` over contiguous chunks of games, one scratch per chunk);
  :func:`sense_inputs_batch_serial`: the same single-threaded.

Python wrappers validate once: :func:`sense_inputs`, :func:`sense_rays`, :func:`observe`.
"""

from __future__ import annotations

import math

import numpy as np

from evbots._numba import inline_kernel, kernel, parallel_kernel, prange
from evbots.simulation.params import SimParams
from evbots.simulation.sensors.fan import check_state, fan_offsets
from evbots.simulation.sensors.fan_cast import cast_fan, fan_culling
from evbots.simulation.sensors.raycast import KIND_FOOD, cast_rays
from evbots.simulation.sensors.reduction import group_bounds, reduce_fan
from evbots.simulation.sensors.wall_index import WallIndex, build_wall_index
from evbots.worlds.world import World

__all__ = [
    "cast_directions", "make_scratch", "no_food_discs", "observe", "observe_rays", "sense_inputs",
    "sense_inputs_batch", "sense_inputs_batch_serial", "sense_rays",
    "observe_fan", "sense_rays_batch", "sense_robot_inputs", "sense_robot_rays",
    "video_consts",
]

_DEFAULT = SimParams()
#: Chunks of games of :func:`sense_inputs_batch` (each makes its scratch once).
_CHUNKS = 32


@kernel
def make_scratch(n_rays: int, n_obj: int) -> tuple:
    """Work arrays of one thread: ``scratch`` float64 ``(5, n_rays)`` rows
    ``dir_x, dir_y, inv_x, inv_y, dist``; ``kind`` int8 ``(n_rays,)``; ``obj`` float64
    ``(3, n_obj)`` rows ``x, y, r``; ``obj_kind`` int64 ``(n_obj,)``."""
    scratch = np.empty((5, n_rays), dtype=np.float64)
    kind = np.empty(n_rays, dtype=np.int8)
    obj = np.empty((3, max(n_obj, 1)), dtype=np.float64)
    obj_kind = np.empty(max(n_obj, 1), dtype=np.int64)
    return scratch, kind, obj, obj_kind


@inline_kernel
def _objects(poses_g: np.ndarray, goals_g: np.ndarray, r: int, robot_radius: float,
             goal_radius: float, obj: np.ndarray, obj_kind: np.ndarray) -> int:
    """The discs robot ``r`` sees (the other robots, then the goals) into ``obj`` rows
    ``x, y, r`` and ``obj_kind``; returns their number."""
    m = 0
    for j in range(poses_g.shape[0]):
        if j != r:
            obj[0, m] = poses_g[j, 0]
            obj[1, m] = poses_g[j, 1]
            obj[2, m] = robot_radius
            obj_kind[m] = 1 + j % 2
            m += 1
    for q in range(goals_g.shape[0]):
        obj[0, m] = goals_g[q, 0]
        obj[1, m] = goals_g[q, 1]
        obj[2, m] = goal_radius
        obj_kind[m] = 3 + q % 2
        m += 1
    return m


@kernel
def sense_robot_rays(rects: np.ndarray, tile_start: np.ndarray, n_tiles_x: int,
                     n_tiles_y: int, tile_size: float, width: float, height: float,
                     poses_g: np.ndarray, goals_g: np.ndarray, r: int,
                     robot_radius: float, goal_radius: float,
                     cos_off: np.ndarray, sin_off: np.ndarray, max_range: float,
                     scratch: np.ndarray, kind: np.ndarray, obj: np.ndarray,
                     obj_kind: np.ndarray) -> None:
    """Ray readings of robot ``r`` of one game (``poses_g (R, 3)``, ``goals_g (n_goals, 2)``).

    Output: ``scratch[4]`` = distances (float64 ``(n_rays,)``), ``kind`` = kinds (int8).
    """
    n = cos_off.shape[0]
    ox = poses_g[r, 0]
    oy = poses_g[r, 1]
    h = poses_g[r, 2]
    ch = math.cos(h)
    sh = math.sin(h)
    dir_x = scratch[0]
    dir_y = scratch[1]
    for k in range(n):
        dir_x[k] = ch * cos_off[k] - sh * sin_off[k]
        dir_y[k] = sh * cos_off[k] + ch * sin_off[k]
    m = _objects(poses_g, goals_g, r, robot_radius, goal_radius, obj, obj_kind)
    cast_rays(rects, tile_start, n_tiles_x, n_tiles_y, tile_size, width, height,
              ox, oy, dir_x, dir_y, max_range, obj[0], obj[1], obj[2], obj_kind, m,
              scratch[2], scratch[3], scratch[4], kind)


@inline_kernel
def _food_objects(food_g: np.ndarray, eaten_g: np.ndarray, food_radius: float,
                  obj: np.ndarray, obj_kind: np.ndarray, m: int) -> int:
    """The uneaten items of ``food_g (F, 2)`` (``eaten_g (F,)``: 0 uneaten) appended to the
    ``m`` discs in ``obj``/``obj_kind`` (kind :data:`~.raycast.KIND_FOOD`, radius
    ``food_radius``); returns the new number of discs (``m`` when ``F`` is 0)."""
    for i in range(food_g.shape[0]):
        if eaten_g[i] == 0:
            obj[0, m] = food_g[i, 0]
            obj[1, m] = food_g[i, 1]
            obj[2, m] = food_radius
            obj_kind[m] = KIND_FOOD
            m += 1
    return m


@inline_kernel
def sense_robot_inputs(rects: np.ndarray, tile_start: np.ndarray, n_tiles_x: int,
                       n_tiles_y: int, tile_size: float, width: float, height: float,
                       poses_g: np.ndarray, goals_g: np.ndarray, food_g: np.ndarray,
                       eaten_g: np.ndarray, food_radius: float, r: int,
                       robot_radius: float, goal_radius: float,
                       cos_off: np.ndarray, sin_off: np.ndarray, phi0: float, step: float,
                       bounds: np.ndarray, max_range: float, out: np.ndarray,
                       scratch: np.ndarray, kind: np.ndarray, obj: np.ndarray,
                       obj_kind: np.ndarray) -> None:
    """The video inputs of robot ``r`` of one game into the first ``5·n_groups`` entries
    of ``out``, or ``6·n_groups`` where the game has food (a task's other sensors fill
    the rest: :mod:`evbots.tasks`): the video fan cast with angular culling
    (:func:`~.fan_cast.cast_fan`; ``(phi0, step)`` from :func:`~.fan_cast.fan_culling`)
    among the other robots, the goals and the uneaten items of ``food_g (F, 2)``
    (``eaten_g (F,)``: 0 uneaten; the foraging task, :mod:`.food`), then the reduction
    (``bounds`` from :func:`~.reduction.group_bounds`), with the food block last when
    ``F > 0``. The one sensing kernel of every task: with no items (``F`` 0, Capture the
    Flag) the food adds no disc and no block. ``obj``/``obj_kind`` hold ``R - 1 + n_goals
    + F`` discs."""
    m = _objects(poses_g, goals_g, r, robot_radius, goal_radius, obj, obj_kind)
    m = _food_objects(food_g, eaten_g, food_radius, obj, obj_kind, m)
    cast_fan(rects, tile_start, n_tiles_x, n_tiles_y, tile_size, width, height,
             poses_g[r, 0], poses_g[r, 1], poses_g[r, 2], cos_off, sin_off, phi0, step,
             max_range, obj[0], obj[1], obj[2], obj_kind, m, scratch, kind)
    n_blocks = 5 if food_g.shape[0] == 0 else 6
    reduce_fan(scratch[4], kind, r % 2, bounds, max_range,
               out[:n_blocks * (bounds.shape[0] - 1)], scratch[0])


@kernel
def no_food_discs() -> tuple:
    """The food arguments of :func:`sense_robot_inputs` for a game without food: ``(food_g
    (0, 2), eaten_g (0,) int32)``."""
    return np.empty((0, 2), dtype=np.float64), np.empty(0, dtype=np.int32)


@parallel_kernel
def sense_inputs_batch(rects: np.ndarray, tile_start: np.ndarray, n_tiles_x: int,
                       n_tiles_y: int, tile_size: float, width: float, height: float,
                       poses: np.ndarray, goals: np.ndarray, active: np.ndarray,
                       robot_radius: float, goal_radius: float,
                       cos_off: np.ndarray, sin_off: np.ndarray, phi0: float, step: float,
                       bounds: np.ndarray, max_range: float, out: np.ndarray) -> None:
    """Inputs float64 ``(G, R, 5·n_groups)`` of every robot of every active game."""
    n_games = poses.shape[0]
    n_robots = poses.shape[1]
    n_obj = n_robots - 1 + goals.shape[1]
    # games in contiguous chunks, scratch made once per chunk (not per game); a fixed
    # chunk count (get_num_threads here would stop the disk cache) enough for 8 threads
    n_chunks = min(n_games, _CHUNKS)
    for c in prange(n_chunks):
        scratch, kind, obj, obj_kind = make_scratch(cos_off.shape[0], n_obj)
        food_g, eaten_g = no_food_discs()
        for g in range(c * n_games // n_chunks, (c + 1) * n_games // n_chunks):
            if not active[g]:
                continue
            for r in range(n_robots):
                sense_robot_inputs(rects, tile_start, n_tiles_x, n_tiles_y, tile_size,
                                   width, height, poses[g], goals[g], food_g, eaten_g, 0.0,
                                   r, robot_radius, goal_radius, cos_off, sin_off, phi0,
                                   step, bounds, max_range, out[g, r], scratch, kind, obj,
                                   obj_kind)


@parallel_kernel
def sense_rays_batch(rects: np.ndarray, tile_start: np.ndarray, n_tiles_x: int,
                     n_tiles_y: int, tile_size: float, width: float, height: float,
                     poses: np.ndarray, goals: np.ndarray, active: np.ndarray,
                     robot_radius: float, goal_radius: float,
                     cos_off: np.ndarray, sin_off: np.ndarray, phi0: float, step: float,
                     max_range: float, dist_out: np.ndarray, kind_out: np.ndarray) -> None:
    """Ray readings ``dist (G, R, n_rays)`` float64, ``kind (G, R, n_rays)`` int8 (the fan
    cast as in :func:`sense_robot_inputs`)."""
    n_games = poses.shape[0]
    n_robots = poses.shape[1]
    n_obj = n_robots - 1 + goals.shape[1]
    n = cos_off.shape[0]
    for g in prange(n_games):
        if not active[g]:
            continue
        scratch, kind, obj, obj_kind = make_scratch(n, n_obj)
        for r in range(n_robots):
            m = _objects(poses[g], goals[g], r, robot_radius, goal_radius, obj, obj_kind)
            cast_fan(rects, tile_start, n_tiles_x, n_tiles_y, tile_size, width, height,
                     poses[g, r, 0], poses[g, r, 1], poses[g, r, 2], cos_off, sin_off, phi0,
                     step, max_range, obj[0], obj[1], obj[2], obj_kind, m, scratch, kind)
            for k in range(n):
                dist_out[g, r, k] = scratch[4, k]
                kind_out[g, r, k] = kind[k]


@kernel
def observe_fan(rects: np.ndarray, tile_start: np.ndarray, n_tiles_x: int, n_tiles_y: int,
                tile_size: float, width: float, height: float, x: float, y: float,
                heading: float, cos_off: np.ndarray, sin_off: np.ndarray, phi0: float,
                step: float, max_range: float, obj_x: np.ndarray, obj_y: np.ndarray,
                obj_r: np.ndarray, obj_kind: np.ndarray, n_obj: int, scratch: np.ndarray,
                kind: np.ndarray) -> None:
    """The fan's readings of one observer among ``n_obj`` discs (:func:`~.fan_cast.cast_fan`;
    distances into ``scratch[4]``)."""
    cast_fan(rects, tile_start, n_tiles_x, n_tiles_y, tile_size, width, height, x, y,
             heading, cos_off, sin_off, phi0, step, max_range, obj_x, obj_y, obj_r, obj_kind,
             n_obj, scratch, kind)


@kernel
def sense_inputs_batch_serial(rects: np.ndarray, tile_start: np.ndarray, n_tiles_x: int,
                              n_tiles_y: int, tile_size: float, width: float, height: float,
                              poses: np.ndarray, goals: np.ndarray, active: np.ndarray,
                              robot_radius: float, goal_radius: float,
                              cos_off: np.ndarray, sin_off: np.ndarray, phi0: float,
                              step: float, bounds: np.ndarray, max_range: float,
                              out: np.ndarray) -> None:
    """Single-threaded twin of :func:`sense_inputs_batch` (same arguments, same results;
    for one-process-per-core runs and for calling from other serial kernels)."""
    n_robots = poses.shape[1]
    scratch, kind, obj, obj_kind = make_scratch(cos_off.shape[0],
                                                n_robots - 1 + goals.shape[1])
    food_g, eaten_g = no_food_discs()
    for g in range(poses.shape[0]):
        if not active[g]:
            continue
        for r in range(n_robots):
            sense_robot_inputs(rects, tile_start, n_tiles_x, n_tiles_y, tile_size, width,
                               height, poses[g], goals[g], food_g, eaten_g, 0.0, r,
                               robot_radius, goal_radius, cos_off, sin_off, phi0, step,
                               bounds, max_range, out[g, r], scratch, kind, obj, obj_kind)


def video_consts(params: SimParams) -> tuple:
    """The arguments of :func:`sense_inputs_batch` after ``active`` and before ``out``:
    ``(robot_radius, goal_radius, cos_off, sin_off, phi0, step, bounds, max_range)``."""
    phi0, step = fan_culling(params.n_rays, params.half_fov)
    return (params.robot_radius, params.goal_radius,
            *fan_offsets(params.n_rays, params.half_fov), phi0, step,
            group_bounds(params.n_rays, params.n_groups), params.sensor_range)


def _index(world_or_index: World | WallIndex) -> WallIndex:
    if isinstance(world_or_index, WallIndex):
        return world_or_index
    return build_wall_index(world_or_index)


def sense_inputs(world: World | WallIndex, poses: np.ndarray, goals: np.ndarray,
                 active: np.ndarray | None = None, params: SimParams = _DEFAULT,
                 out: np.ndarray | None = None, parallel: bool = True) -> np.ndarray:
    """Team-view inputs float64 ``(G, R, 5·n_groups)`` of all robots (docs/sensors.md).

    Args:
        world: the world or its cached :class:`WallIndex`.
        poses: float64 ``(G, R, 3)``; goals: float64 ``(G, n_goals, 2)``.
        active: bool ``(G,)``, default all; rows of inactive games are not written.
        params: ray count, group count, field of view, range and radii.
        out: optional output array (C-contiguous float64 ``(G, R, n)``, ``n >=
            5·n_groups``: the video inputs fill the first ``5·n_groups`` of each row, a
            task's other sensors the rest, :mod:`evbots.tasks`); a new array of ones of
            ``n = 5·n_groups`` is made if omitted.
        parallel: ``prange`` over games (default) or the single-threaded kernel; the
            results are identical.
    """
    poses, goals, active = check_state(poses, goals, active)
    idx = _index(world)
    g, r, _ = poses.shape
    n_in = 5 * params.n_groups
    if out is None:
        out = np.ones((g, r, n_in), dtype=np.float64)
    elif (out.ndim != 3 or out.shape[:2] != (g, r) or out.shape[2] < n_in
          or out.dtype != np.float64 or not out.flags.c_contiguous
          or not out.flags.writeable):
        raise ValueError(f"out must be a writeable C-contiguous float64 {(g, r, n_in)} array "
                         "(or wider: a task's other inputs after the video's)")
    run = sense_inputs_batch if parallel else sense_inputs_batch_serial
    run(*idx.kernel_args(), poses, goals, active, *video_consts(params), out)
    return out


def sense_rays(world: World | WallIndex, poses: np.ndarray, goals: np.ndarray,
               active: np.ndarray | None = None,
               params: SimParams = _DEFAULT) -> tuple[np.ndarray, np.ndarray]:
    """Per-ray readings of all robots: ``dist`` float64 ``(G, R, n_rays)`` (inches, at most
    the range) and ``kind`` int8 ``(G, R, n_rays)`` (-1 none, 0 wall, 1/2 red/green robot,
    3/4 red/green goal). Inactive games read ``(range, -1)``."""
    poses, goals, active = check_state(poses, goals, active)
    idx = _index(world)
    g, r, _ = poses.shape
    dist = np.full((g, r, params.n_rays), params.sensor_range)
    kind = np.full((g, r, params.n_rays), -1, dtype=np.int8)
    cos_off, sin_off = fan_offsets(params.n_rays, params.half_fov)
    phi0, step = fan_culling(params.n_rays, params.half_fov)
    sense_rays_batch(*idx.kernel_args(), poses, goals, active, params.robot_radius,
                     params.goal_radius, cos_off, sin_off, phi0, step, params.sensor_range,
                     dist, kind)
    return dist, kind


def observe(world: World | WallIndex, x: float, y: float, heading: float,
            obj_x: np.ndarray, obj_y: np.ndarray, obj_r: np.ndarray, obj_kind: np.ndarray,
            params: SimParams = _DEFAULT) -> tuple[np.ndarray, np.ndarray]:
    """Video readings ``(dist, kind)`` of one observer among arbitrary discs (any number of
    robots per team, as in scene files): ``obj_*`` ``(m,)`` exclude the observer. The
    fan cast of the batch kernels (:func:`~.fan_cast.cast_fan`)."""
    idx = _index(world)
    cos_off, sin_off = fan_offsets(params.n_rays, params.half_fov)
    phi0, step = fan_culling(params.n_rays, params.half_fov)
    ox, oy, orr, ok, m = _disc_arrays(obj_x, obj_y, obj_r, obj_kind)
    scratch, kind, _, _ = make_scratch(params.n_rays, 0)
    observe_fan(*idx.kernel_args(), float(x), float(y), float(heading), cos_off, sin_off,
                phi0, step, float(params.sensor_range), ox, oy, orr, ok, m, scratch, kind)
    return scratch[4].copy(), kind


def _disc_arrays(obj_x: np.ndarray, obj_y: np.ndarray, obj_r: np.ndarray,
                 obj_kind: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray,
                                                np.ndarray, int]:
    """Discs as contiguous kernel arrays (at least one element) and their number."""
    ox = np.ascontiguousarray(obj_x, dtype=np.float64).reshape(-1)
    oy = np.ascontiguousarray(obj_y, dtype=np.float64).reshape(-1)
    orr = np.ascontiguousarray(obj_r, dtype=np.float64).reshape(-1)
    ok = np.ascontiguousarray(obj_kind, dtype=np.int64).reshape(-1)
    m = ox.shape[0]
    if not (oy.shape[0] == orr.shape[0] == ok.shape[0] == m):
        raise ValueError("obj_x, obj_y, obj_r and obj_kind must have the same length")
    if m == 0:
        ox = oy = orr = np.zeros(1)
        ok = np.zeros(1, dtype=np.int64)
    return ox, oy, orr, ok, m


def observe_rays(world: World | WallIndex, x: float, y: float, heading: float,
                 obj_x: np.ndarray, obj_y: np.ndarray, obj_r: np.ndarray,
                 obj_kind: np.ndarray, params: SimParams = _DEFAULT) -> np.ndarray:
    """The full range vectors float64 ``(5, n_rays)`` of one observer, world colours
    ``[wall, red_robot, green_robot, red_goal, green_goal]``, left to right (for the CLI,
    figures and the vision pipeline)."""
    from evbots.simulation.sensors.reduction import rays_by_type

    dist, kind = observe(world, x, y, heading, obj_x, obj_y, obj_r, obj_kind, params)
    return rays_by_type(dist, kind, params.sensor_range)


def cast_directions(idx: WallIndex, x: float, y: float, heading: float,
                    cos_off: np.ndarray, sin_off: np.ndarray, max_range: float,
                    obj_x: np.ndarray, obj_y: np.ndarray, obj_r: np.ndarray,
                    obj_kind: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Compiled cast of arbitrary body-frame rays ``(cos_off, sin_off)`` from one pose
    (:func:`~.raycast.cast_rays`, no angular culling)."""
    n = cos_off.shape[0]
    ch, sh = math.cos(heading), math.sin(heading)
    dir_x = ch * cos_off - sh * sin_off
    dir_y = sh * cos_off + ch * sin_off
    ox, oy, orr, ok, m = _disc_arrays(obj_x, obj_y, obj_r, obj_kind)
    dist = np.empty(n)
    kind = np.empty(n, dtype=np.int8)
    cast_rays(*idx.kernel_args(), float(x), float(y), dir_x, dir_y, float(max_range),
              ox, oy, orr, ok, m, np.empty(n), np.empty(n), dist, kind)
    return dist, kind
