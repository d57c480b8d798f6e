"""Non-interacting single robots in a world: the simulation of the chapter-3 experiments.

Chapter 3 puts several robots in one world that neither see nor hit one another ("the
robot agents do not interact; thus, this is equivalent to ten repetitions of a simulation
with a single agent", 3.1.4). Each robot here is a disc of radius 3 in that collides with
walls only.

Motion is the engine's: every robot moves by
:func:`evbots.simulation.collisions.move_robot` (eq 4.2 and the step-halving rule of
docs/motion.md) with a one-robot pose array and no goals, so there is exactly one implementation
of the collision rule. A blocked robot neither moves nor turns.

Batched state of ``n`` robots
=============================

==============  ================  =======================================================
array           dtype, shape      meaning
==============  ================  =======================================================
``poses``       float64 (n, 3)    x, y (in), heading (rad, CCW, 0 = +x); updated in place
``commands``    float64 (n, 2)    (left, right) wheel commands, clipped to [-1, 1]
``blocked``     bool (n,)         robot blocked this step (output)
``blocked_run`` int32 (n,)        consecutive blocked steps so far (updated in place)
==============  ================  =======================================================

One run (:func:`run_robots`) is, per step: every robot senses (one batched sensor call),
the controller maps the readings to commands (:class:`Controller`), every robot moves.
The :class:`Trajectory` records poses, commands, blocked flags and (optionally) readings.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from evbots._numba import kernel
from evbots.simulation.collisions import move_robot
from evbots.simulation.geometry import disc_overlaps_walls
from evbots.simulation.motion import model_code
from evbots.simulation.params import DT, ROBOT_RADIUS, V_MAX, WHEEL_BASE
from evbots.worlds.placement import MAX_TRIES_PER_OBJECT, WALL_CLEARANCE, PlacementError
from evbots.worlds.world import World

__all__ = [
    "Controller",
    "Sensor",
    "Trajectory",
    "move_robots",
    "move_robots_kernel",
    "random_starts",
    "run_robots",
]

#: A sensor: ``(world, poses (n, 3)) -> readings (n, k)`` float64.
Sensor = Callable[[World, np.ndarray], np.ndarray]


class Controller(Protocol):
    """Maps the sensor readings of ``n`` robots to their wheel commands (eq 3.1).

    ``reset(n)`` starts a run of ``n`` robots (clears any memory); ``__call__`` takes the
    readings ``(n, k)`` of one step and returns the commands ``(n, 2)`` (left, right).
    """

    def reset(self, n: int) -> None: ...

    def __call__(self, readings: np.ndarray) -> np.ndarray: ...


def random_starts(world: World, rng: np.random.Generator, n: int,
                  radius: float = ROBOT_RADIUS,
                  clearance: float = WALL_CLEARANCE) -> np.ndarray:
    """``n`` random start poses (n, 3) in free space, headings uniform in [-π, π).

    Each robot is placed uniformly at random where its disc is clear of walls by
    ``clearance`` (the 1 in of docs/worlds.md); robots do not interact, so they may overlap
    each other.
    Draws, per robot: x, y (repeated until clear), then the heading.

    Raises:
        PlacementError: no free spot found for a robot.
    """
    out = np.empty((n, 3), dtype=np.float64)
    for k in range(n):
        for _ in range(MAX_TRIES_PER_OBJECT):
            x = rng.uniform(0.0, world.width)
            y = rng.uniform(0.0, world.height)
            if not disc_overlaps_walls(world.walls, world.cell_size, x, y, radius + clearance):
                break
        else:
            raise PlacementError(f"world {world.name!r}: no room for a robot of radius "
                                 f"{radius:g} in")
        out[k] = x, y, rng.uniform(-math.pi, math.pi)
    return out


@kernel
def move_robots_kernel(walls: np.ndarray, cell: float, poses: np.ndarray,
                       commands: np.ndarray, blocked: np.ndarray, blocked_run: np.ndarray,
                       model: int, radius: float, wheel_base: float, v_max: float,
                       dt: float) -> None:
    """Move every robot once, walls only (trusts its inputs; layouts in the module doc)."""
    no_goals = np.zeros((0, 2), dtype=np.float64)
    for k in range(poses.shape[0]):
        b = move_robot(walls, cell, poses[k:k + 1], no_goals, 0, commands[k, 0],
                       commands[k, 1], model, radius, 0.0, wheel_base, v_max, dt)
        blocked[k] = b
        if b:
            blocked_run[k] += 1
        else:
            blocked_run[k] = 0


def move_robots(world: World, poses: np.ndarray, commands: np.ndarray,
                blocked: np.ndarray, blocked_run: np.ndarray, model: str | int = "nelson2003",
                radius: float = ROBOT_RADIUS) -> None:
    """Move ``n`` non-interacting robots by one step (eq 4.2, halving rule of docs/motion.md).

    Raises:
        ValueError: arrays of the wrong dtype, shape or layout, or non-finite poses.
    """
    n = poses.shape[0] if poses.ndim == 2 else -1
    for name, arr, dtype, shape in (("poses", poses, np.float64, (n, 3)),
                                    ("commands", commands, np.float64, (n, 2)),
                                    ("blocked", blocked, np.bool_, (n,)),
                                    ("blocked_run", blocked_run, np.int32, (n,))):
        if arr.dtype != dtype or arr.shape != shape or not arr.flags.c_contiguous:
            raise ValueError(f"{name} must be C-contiguous {np.dtype(dtype)} of shape {shape}, "
                             f"got {arr.dtype} {arr.shape}")
    if not np.all(np.isfinite(poses)):
        raise ValueError("poses must be finite")
    move_robots_kernel(world.walls, float(world.cell_size), poses, commands, blocked,
                       blocked_run, model_code(model), float(radius), WHEEL_BASE, V_MAX, DT)


@dataclass(frozen=True, eq=False)
class Trajectory:
    """What one run of ``n`` robots over ``T`` steps recorded.

    Attributes:
        poses: float64 (T + 1, n, 3), ``poses[0]`` the starts.
        commands: float64 (T, n, 2), the commands given at each step (before clipping).
        blocked: bool (T, n), robot blocked at that step.
        readings: float64 (T, n, k) sensor readings at each step, or None if not kept.
    """

    poses: np.ndarray
    commands: np.ndarray
    blocked: np.ndarray
    readings: np.ndarray | None = None

    @property
    def steps(self) -> int:
        return int(self.commands.shape[0])

    def step_lengths(self) -> np.ndarray:
        """(T, n) distance moved at each step (in)."""
        d = np.diff(self.poses[:, :, :2], axis=0)
        return np.hypot(d[..., 0], d[..., 1])

    def distance(self) -> np.ndarray:
        """(n,) total distance travelled, the path length (3.1.4's metric), in inches."""
        return self.step_lengths().sum(axis=0)

    def net_offset(self) -> np.ndarray:
        """(n,) straight-line distance from start to final position (eq 3.16), in."""
        d = self.poses[-1, :, :2] - self.poses[0, :, :2]
        return np.hypot(d[:, 0], d[:, 1])

    def max_offset(self) -> np.ndarray:
        """(n,) greatest distance from the start reached at any time (eq 3.16), in."""
        d = self.poses[:, :, :2] - self.poses[0, None, :, :2]
        return np.hypot(d[..., 0], d[..., 1]).max(axis=0)

    def longest_blocked_run(self) -> np.ndarray:
        """(n,) the longest run of consecutive blocked steps of each robot."""
        best = np.zeros(self.blocked.shape[1], dtype=np.int64)
        run = np.zeros_like(best)
        for row in self.blocked:
            run = np.where(row, run + 1, 0)
            best = np.maximum(best, run)
        return best


def run_robots(world: World, starts: np.ndarray, sensor: Sensor, controller: Controller,
               steps: int, keep_readings: bool = False,
               model: str | int = "nelson2003") -> Trajectory:
    """Run ``n`` non-interacting robots from ``starts`` (n, 3) for ``steps`` steps.

    Per step: ``readings = sensor(world, poses)``; ``commands = controller(readings)``;
    every robot moves (:func:`move_robots`). The controller is ``reset(n)`` first.
    """
    poses = np.ascontiguousarray(starts, dtype=np.float64).copy()
    n = poses.shape[0]
    controller.reset(n)
    path = np.empty((steps + 1, n, 3))
    path[0] = poses
    cmds = np.empty((steps, n, 2))
    blocked_hist = np.empty((steps, n), dtype=np.bool_)
    blocked = np.zeros(n, dtype=np.bool_)
    blocked_run = np.zeros(n, dtype=np.int32)
    kept: list[np.ndarray] = []
    for t in range(steps):
        readings = sensor(world, poses)
        if keep_readings:
            kept.append(np.array(readings, dtype=np.float64))
        c = np.ascontiguousarray(controller(readings), dtype=np.float64)
        cmds[t] = c
        move_robots(world, poses, c, blocked, blocked_run, model=model)
        path[t + 1] = poses
        blocked_hist[t] = blocked
    return Trajectory(poses=path, commands=cmds, blocked=blocked_hist,
                      readings=np.stack(kept) if keep_readings and kept else None)
