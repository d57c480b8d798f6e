"""Plain-Python reference of moving the robots of many games (4.3, 5.1; docs/motion.md).

This is the definition the compiled mover (:mod:`evbots.simulation.collisions`) must
reproduce; it is written to be read, not to be fast. The rule, the array layouts and
the choices (zero-length moves, touching, win range) are documented in
:mod:`evbots.simulation.collisions`.

Wall overlaps use the NumPy twin
:func:`~evbots.simulation.geometry.disc_overlaps_walls_reference` (which looks at every
wall cell) and the kinematics the plain twins of :mod:`evbots.simulation.motion`.
"""

from __future__ import annotations

import numpy as np

from evbots.simulation.collisions import MAX_HALVINGS, validate_move_arrays
from evbots.simulation.gathering import team_gathered_reference
from evbots.simulation.geometry import disc_overlaps_walls_reference
from evbots.simulation.motion import (
    clip_command_reference,
    model_code,
    pose_delta_reference,
    wrap_angle_reference,
)
from evbots.simulation.params import SimParams

__all__ = ["move_games_reference", "overlaps_anything_reference"]


def _closer_than(ax: float, ay: float, bx: float, by: float, limit: float) -> bool:
    """True if the centres are strictly closer than ``limit`` (a strict overlap)."""
    dx = ax - bx
    dy = ay - by
    return dx * dx + dy * dy < limit * limit


def overlaps_anything_reference(walls: np.ndarray, cell: float, poses: np.ndarray,
                                goals: np.ndarray, k: int, x: float, y: float,
                                params: SimParams) -> bool:
    """Would robot ``k`` of one game (``poses`` (R, 3), ``goals`` (2, 2)) overlap at (x, y)?"""
    r = params.robot_radius
    if disc_overlaps_walls_reference(walls, cell, x, y, r):
        return True
    for j in range(poses.shape[0]):
        if j != k and _closer_than(x, y, poses[j, 0], poses[j, 1], 2.0 * r):
            return True
    return any(_closer_than(x, y, goals[q, 0], goals[q, 1], r + params.goal_radius)
               for q in range(goals.shape[0]))


def _move_one_robot(walls: np.ndarray, cell: float, poses: np.ndarray, goals: np.ndarray,
                    k: int, command: np.ndarray, code: int, params: SimParams) -> bool:
    """Robot ``k``'s move by step halving (dissertation 4.3). Returns True if blocked."""
    left = clip_command_reference(float(command[0]))
    right = clip_command_reference(float(command[1]))
    x, y, heading = (float(v) for v in poses[k])
    step = params.dt
    for _attempt in range(MAX_HALVINGS + 1):
        dx, dy, d_theta, distance = pose_delta_reference(
            left, right, heading, code, params.v_max, step, params.wheel_base)
        if distance == 0.0:
            # A spin in place (or a stop) leaves the disc where it is: always allowed.
            poses[k, 2] = wrap_angle_reference(heading + d_theta)
            return False
        if not overlaps_anything_reference(walls, cell, poses, goals, k, x + dx, y + dy,
                                           params):
            poses[k] = (x + dx, y + dy, wrap_angle_reference(heading + d_theta))
            return False
        if distance <= cell:
            return True  # the shortest allowed attempt still overlaps: blocked
        step = step * 0.5
    return True


def move_games_reference(walls: np.ndarray, cell: float, poses: np.ndarray,
                         goals: np.ndarray, commands: np.ndarray, active: np.ndarray,
                         blocked: np.ndarray, blocked_run: np.ndarray,
                         immobilised: np.ndarray, winner: np.ndarray,
                         model: str | int = "nelson2003",
                         params: SimParams | None = None,
                         gather_radius: float = 0.0) -> None:
    """Reference twin of :func:`evbots.simulation.collisions.move_games` (same signature;
    ``gather_radius`` > 0: the flocking task's end, as the compiled ``move_game``'s).

    Updates ``poses``, ``blocked``, ``blocked_run``, ``immobilised``, ``winner`` and
    ``active`` in place.
    """
    params = SimParams() if params is None else params
    code = model_code(model)
    validate_move_arrays(walls, cell, poses, goals, commands, active, blocked, blocked_run,
                         immobilised, winner, params)
    cell = float(cell)
    win_range = params.robot_radius + params.goal_radius + cell
    for g in range(poses.shape[0]):
        if not active[g]:
            continue
        blocked[g, :] = False
        for k in range(poses.shape[1]):  # the fixed move order red0, green0, red1, ...
            is_blocked = _move_one_robot(walls, cell, poses[g], goals[g], k, commands[g, k],
                                         code, params)
            blocked[g, k] = is_blocked
            blocked_run[g, k] = blocked_run[g, k] + 1 if is_blocked else 0
            if blocked_run[g, k] >= params.immobilised_steps:
                immobilised[g, k] = True
            team = k % 2
            opponent_goal = goals[g, 1 - team]
            if _within(poses[g, k], opponent_goal, win_range):
                winner[g] = team  # the game ends: later robots in the order do not move
                active[g] = False
                break
            if gather_radius > 0.0 and team_gathered_reference(poses[g], team, gather_radius):
                winner[g] = team  # gathered (flocking): ends the game as a capture does
                active[g] = False
                break


def _within(pose: np.ndarray, goal: np.ndarray, limit: float) -> bool:
    """Centre distance ≤ ``limit`` (the inclusive win range of dissertation 5.1)."""
    dx = float(pose[0]) - float(goal[0])
    dy = float(pose[1]) - float(goal[1])
    return dx * dx + dy * dy <= limit * limit
