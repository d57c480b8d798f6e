"""Moving the robots of many games: collisions, blocking, the move order, the win check.

docs/motion.md (collisions, move order, immobilised), dissertation 5.1 (win inside the move order),
dissertation 4.3 ("the time step is successively reduced ... to the point that calculated
next position is within one world-cell size or less. If this still produces an overlap,
the object (robot) is considered stuck").

Batched state (one world per batch, ``G`` games, ``R`` robots per game: 4 in Capture the
Flag, ``2 * Task.robots_per_team`` in general, at most :data:`MAX_ROBOTS`)
=========================================================================================

============== ================ ==========================================================
array          dtype, shape     meaning
============== ================ ==========================================================
``walls``      bool (H, W)      ``walls[j, i]``: cell (i, j), row j from the bottom
``poses``      float64 (G,R,3)  x, y, heading (rad, CCW, 0 = +x); robots in MOVE ORDER
                                [red0, green0, red1, green1], team of robot k is k % 2
``goals``      float64 (G,2,2)  (x, y) of goal 0 (red) and goal 1 (green)
``commands``   float64 (G,R,2)  (left, right) wheel commands; clipped to [−1, 1] here
``active``     bool (G,)        games still running; inactive games are not touched
``blocked``    bool (G,R)       robot was blocked this step (output)
``blocked_run`` int32 (G,R)     consecutive blocked steps so far
``immobilised`` bool (G,R)      sticky: set once ``blocked_run ≥ immobilised_steps``
``winner``     int32 (G,)       −1 none yet, 0 red, 1 green
============== ================ ==========================================================

All arrays are C-contiguous and updated **in place**.

One step of one game (:func:`move_game`)
=======================================

1. ``blocked[g, :]`` is cleared.
2. Robots move one at a time in index order k = 0, 1, 2, 3, ... (red0, green0, red1, green1, ...),
   each seeing the already-updated poses of the robots before it (docs/motion.md).
3. A robot's move (:func:`move_robot`), with commands clipped to [−1, 1]:
   try step lengths Δt, Δt/2, Δt/4, … in turn. For each, compute the free-space move
   of the motion model (translation AND turn with that step length,
   :func:`~evbots.simulation.motion.pose_delta`) and accept the first whose new disc
   overlaps nothing: no wall cell (:func:`~evbots.simulation.geometry.disc_overlaps_walls`,
   cells outside the grid are walls), no other robot of the game (centre distance
   < 2·robot_radius) and neither goal (centre distance < robot_radius + goal_radius;
   a robot touching its own goal just collides). Touching is never an overlap. If a
   tried move overlaps and its displacement length |Δposition| (``distance`` of
   ``pose_delta``) is already ≤ one cell (``cell``), halving stops: the robot neither
   moves nor turns and is **blocked**. (A safety cap of :data:`MAX_HALVINGS` halvings
   also ends in "blocked"; with |Δposition| ≤ 4 in it is never reached for cells above
   1e-17 in.)
   A move of zero length (R = −L: a spin in place, or both wheels stopped) is accepted
   without a test: a disc's footprint does not depend on its heading, so a spin in place
   always succeeds and a zero-length move is never blocked. The state is assumed valid
   (nothing overlaps at the start of the step); a robot that overlaps something at the
   start can only spin.
4. Bookkeeping for the robot that moved: ``blocked_run += 1`` if blocked else 0;
   ``immobilised |= blocked_run ≥ immobilised_steps``. A blocked robot escapes by
   backing up or spinning in place (docs/motion.md).
5. Win check (dissertation 5.1), after each robot's turn: if its centre is within
   robot_radius + goal_radius + cell (≤, inclusive) of the OPPONENT goal (goal
   ``1 − k % 2``), its team wins, robots later in the order do not move (their
   ``blocked`` stays False and their ``blocked_run`` unchanged), and :func:`move_games`
   records ``winner[g]`` and clears ``active[g]``. In the flocking task (``gather_radius``
   > 0, docs/tasks.md) the same place checks whether the robot's team is now gathered
   (:func:`~evbots.simulation.gathering.team_gathered`): if so its team wins, as above.

Wheel noise (docs/motion.md, sim-to-real, default 0) is the caller's: multiply the commands by
factors drawn outside the kernels, e.g. :func:`wheel_noise_factors`, before calling
(noise first, then the clip here), so results never depend on threads.

:mod:`evbots.simulation.move_reference` is the plain-Python twin that defines this
behaviour; the tests check that both agree on poses, flags and winners.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from evbots._numba import kernel, parallel_kernel, prange
from evbots.simulation.gathering import team_gathered
from evbots.simulation.geometry import disc_overlaps_walls
from evbots.simulation.motion import clip_command, model_code, pose_delta, wrap_angle
from evbots.simulation.params import ROBOTS_PER_TEAM, SimParams

__all__ = [
    "MAX_HALVINGS",
    "MAX_ROBOTS",
    "MoveState",
    "move_game",
    "move_games",
    "move_games_kernel",
    "move_games_serial_kernel",
    "move_robot",
    "robot_overlaps",
    "validate_move_arrays",
    "wheel_noise_factors",
]

#: Safety cap on the number of step halvings of one move (ends in "blocked").
MAX_HALVINGS = 60
#: Robots per game of Capture the Flag (2 teams × 2).
N_ROBOTS = 2 * ROBOTS_PER_TEAM
#: The most robots a game may have (2 teams × 8): bounds the sensors' object lists.
MAX_ROBOTS = 16


@kernel
def robot_overlaps(walls: np.ndarray, cell: float, poses: np.ndarray, goals: np.ndarray,
                   k: int, x: float, y: float, robot_radius: float,
                   goal_radius: float) -> bool:
    """True if robot ``k`` of one game placed at ``(x, y)`` would overlap anything.

    ``poses`` (R, 3) and ``goals`` (2, 2) are one game's arrays; robot ``k`` itself is
    skipped. Strict overlaps only: touching is allowed.
    """
    rr = 2.0 * robot_radius
    rr2 = rr * rr
    for j in range(poses.shape[0]):
        if j == k:
            continue
        dx = x - poses[j, 0]
        dy = y - poses[j, 1]
        if dx * dx + dy * dy < rr2:
            return True
    rg = robot_radius + goal_radius
    rg2 = rg * rg
    for q in range(goals.shape[0]):
        dx = x - goals[q, 0]
        dy = y - goals[q, 1]
        if dx * dx + dy * dy < rg2:
            return True
    return disc_overlaps_walls(walls, cell, x, y, robot_radius)


@kernel
def move_robot(walls: np.ndarray, cell: float, poses: np.ndarray, goals: np.ndarray,
               k: int, left: float, right: float, model: int, robot_radius: float,
               goal_radius: float, wheel_base: float, v_max: float, dt: float) -> bool:
    """Move robot ``k`` of one game by the halving rule; update ``poses[k]`` in place.

    Returns True if the robot is blocked (pose unchanged). See the module docstring,
    step 3, for the exact rule.
    """
    left = clip_command(left)
    right = clip_command(right)
    x = poses[k, 0]
    y = poses[k, 1]
    heading = poses[k, 2]
    step = dt
    for _ in range(MAX_HALVINGS + 1):
        dx, dy, d_theta, distance = pose_delta(left, right, heading, model, v_max, step,
                                               wheel_base)
        if distance == 0.0:
            poses[k, 2] = wrap_angle(heading + d_theta)
            return False
        nx = x + dx
        ny = y + dy
        if not robot_overlaps(walls, cell, poses, goals, k, nx, ny, robot_radius,
                              goal_radius):
            poses[k, 0] = nx
            poses[k, 1] = ny
            poses[k, 2] = wrap_angle(heading + d_theta)
            return False
        if distance <= cell:
            return True
        step = step * 0.5
    return True


@kernel
def move_game(walls: np.ndarray, cell: float, poses: np.ndarray, goals: np.ndarray,
              commands: np.ndarray, blocked: np.ndarray, blocked_run: np.ndarray,
              immobilised: np.ndarray, model: int, robot_radius: float, goal_radius: float,
              wheel_base: float, v_max: float, dt: float, immobilised_steps: int,
              gather_radius: float = 0.0) -> int:
    """One step of motion of ONE game (serial; callable from other compiled code).

    Args are one game's slices: ``poses`` (R, 3), ``goals`` (2, 2), ``commands`` (R, 2),
    ``blocked`` (R,) bool, ``blocked_run`` (R,) int32, ``immobilised`` (R,) bool, all
    updated in place; the rest are scalars (``model`` an integer code).

    ``gather_radius`` > 0: the flocking task's end (module docstring, rule 5); 0: none.

    Returns:
        The winning team (0 red, 1 green) if a robot reached the opponent goal (or, with
        ``gather_radius``, its team gathered) during this step, else −1. The caller
        records it (``winner``, ``active``).
    """
    n = poses.shape[0]
    for k in range(n):
        blocked[k] = False
    win_r = robot_radius + goal_radius + cell
    win_r2 = win_r * win_r
    for k in range(n):
        b = move_robot(walls, cell, poses, goals, k, commands[k, 0], commands[k, 1], model,
                       robot_radius, goal_radius, wheel_base, v_max, dt)
        blocked[k] = b
        if b:
            blocked_run[k] += 1
        else:
            blocked_run[k] = 0
        if blocked_run[k] >= immobilised_steps:
            immobilised[k] = True
        opponent = 1 - k % 2
        dx = poses[k, 0] - goals[opponent, 0]
        dy = poses[k, 1] - goals[opponent, 1]
        if dx * dx + dy * dy <= win_r2:
            return k % 2
        if gather_radius > 0.0 and team_gathered(poses, k % 2, gather_radius):
            return k % 2
    return -1


@parallel_kernel
def move_games_kernel(walls: np.ndarray, cell: float, poses: np.ndarray, goals: np.ndarray,
                      commands: np.ndarray, active: np.ndarray, blocked: np.ndarray,
                      blocked_run: np.ndarray, immobilised: np.ndarray, winner: np.ndarray,
                      model: int, robot_radius: float, goal_radius: float, wheel_base: float,
                      v_max: float, dt: float, immobilised_steps: int,
                      gather_radius: float = 0.0) -> None:
    """One step of motion of every active game, ``prange`` over games (trusts inputs).

    Layouts as in the module docstring. A game won this step gets ``winner[g]`` set and
    ``active[g]`` cleared.
    """
    for g in prange(poses.shape[0]):
        if not active[g]:
            continue
        w = move_game(walls, cell, poses[g], goals[g], commands[g], blocked[g],
                      blocked_run[g], immobilised[g], model, robot_radius, goal_radius,
                      wheel_base, v_max, dt, immobilised_steps, gather_radius)
        if w >= 0:
            winner[g] = w
            active[g] = False


@kernel
def move_games_serial_kernel(walls: np.ndarray, cell: float, poses: np.ndarray,
                             goals: np.ndarray, commands: np.ndarray, active: np.ndarray,
                             blocked: np.ndarray, blocked_run: np.ndarray,
                             immobilised: np.ndarray, winner: np.ndarray, model: int,
                             robot_radius: float, goal_radius: float, wheel_base: float,
                             v_max: float, dt: float, immobilised_steps: int,
                             gather_radius: float = 0.0) -> None:
    """:func:`move_games_kernel` on one thread (for callers that parallelise above it)."""
    for g in range(poses.shape[0]):
        if not active[g]:
            continue
        w = move_game(walls, cell, poses[g], goals[g], commands[g], blocked[g],
                      blocked_run[g], immobilised[g], model, robot_radius, goal_radius,
                      wheel_base, v_max, dt, immobilised_steps, gather_radius)
        if w >= 0:
            winner[g] = w
            active[g] = False


def _require(arr: object, name: str, dtype: type, shape: tuple[int | None, ...]) -> None:
    if not isinstance(arr, np.ndarray):
        raise TypeError(f"{name} must be a numpy array, got {type(arr).__name__}")
    if arr.dtype != np.dtype(dtype):
        raise TypeError(f"{name} must have dtype {np.dtype(dtype)}, got {arr.dtype}")
    if arr.ndim != len(shape) or any(s is not None and s != a
                                     for s, a in zip(shape, arr.shape, strict=True)):
        want = "(" + ", ".join("?" if s is None else str(s) for s in shape) + ")"
        raise ValueError(f"{name} must have shape {want}, got {arr.shape}")
    if not arr.flags.c_contiguous:
        raise ValueError(f"{name} must be C-contiguous")
    if not arr.flags.writeable and name not in ("walls", "goals"):
        raise ValueError(f"{name} must be writeable (it is updated in place)")


def validate_move_arrays(walls: np.ndarray, cell: float, poses: np.ndarray,
                         goals: np.ndarray, commands: np.ndarray, active: np.ndarray,
                         blocked: np.ndarray, blocked_run: np.ndarray,
                         immobilised: np.ndarray, winner: np.ndarray,
                         params: SimParams) -> None:
    """Check the dtypes, shapes and values of a batched move once (STUMPY style).

    Raises:
        TypeError: a wrong type or dtype. ValueError: a wrong shape or value.
    """
    _require(walls, "walls", np.bool_, (None, None))
    if not (isinstance(cell, int | float | np.floating | np.integer)
            and math.isfinite(cell) and cell > 0):
        raise ValueError(f"cell must be a positive finite number, got {cell!r}")
    _require(poses, "poses", np.float64, (None, None, 3))
    g, n = poses.shape[:2]
    if not (2 <= n <= MAX_ROBOTS and n % 2 == 0):
        raise ValueError(f"poses must hold an even number of robots, 2 to {MAX_ROBOTS} "
                         f"(two teams), got {n}")
    _require(goals, "goals", np.float64, (g, 2, 2))
    _require(commands, "commands", np.float64, (g, n, 2))
    _require(active, "active", np.bool_, (g,))
    _require(blocked, "blocked", np.bool_, (g, n))
    _require(blocked_run, "blocked_run", np.int32, (g, n))
    _require(immobilised, "immobilised", np.bool_, (g, n))
    _require(winner, "winner", np.int32, (g,))
    if not (np.isfinite(poses).all() and np.isfinite(goals).all()):
        raise ValueError("poses and goals must be finite")
    for name in ("robot_radius", "goal_radius", "wheel_base", "v_max", "dt"):
        value = getattr(params, name)
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"params.{name} must be a positive finite number, got {value!r}")
    if params.immobilised_steps < 1:
        raise ValueError(f"params.immobilised_steps must be ≥ 1, got {params.immobilised_steps}")


def move_games(walls: np.ndarray, cell: float, poses: np.ndarray, goals: np.ndarray,
               commands: np.ndarray, active: np.ndarray, blocked: np.ndarray,
               blocked_run: np.ndarray, immobilised: np.ndarray, winner: np.ndarray,
               model: str | int = "nelson2003", params: SimParams | None = None,
               parallel: bool = True) -> None:
    """Move the robots of every active game by one control step (eq 4.2, 5.1; docs/motion.md).

    The compiled engine path: validates the arrays once, then runs
    :func:`move_games_kernel` (``prange`` over games) or, with ``parallel=False``,
    :func:`move_games_serial_kernel`; both give identical results. Everything is updated
    in place; layouts and the exact rule are in the module docstring. Its plain twin is
    :func:`evbots.simulation.move_reference.move_games_reference` (same signature but
    ``parallel``).
    """
    params = SimParams() if params is None else params
    code = model_code(model)
    validate_move_arrays(walls, cell, poses, goals, commands, active, blocked, blocked_run,
                         immobilised, winner, params)
    run = move_games_kernel if parallel else move_games_serial_kernel
    run(walls, float(cell), poses, goals, commands, active, blocked, blocked_run, immobilised,
        winner, code, float(params.robot_radius), float(params.goal_radius),
        float(params.wheel_base), float(params.v_max), float(params.dt),
        int(params.immobilised_steps))


@dataclass
class MoveState:
    """The per-robot collision bookkeeping of a batch of games (mutable, updated in place).

    Attributes:
        blocked: bool (G, R), robot blocked this step.
        blocked_run: int32 (G, R), consecutive blocked steps.
        immobilised: bool (G, R), blocked ≥ ``immobilised_steps`` steps in a row at some
            point (docs/motion.md, dissertation 5.1).
        winner: int32 (G,), −1 none, 0 red, 1 green.
    """

    blocked: np.ndarray
    blocked_run: np.ndarray
    immobilised: np.ndarray
    winner: np.ndarray

    @classmethod
    def new(cls, n_games: int, n_robots: int = N_ROBOTS) -> MoveState:
        """Fresh state: nothing blocked, no winner."""
        return cls(
            blocked=np.zeros((n_games, n_robots), dtype=np.bool_),
            blocked_run=np.zeros((n_games, n_robots), dtype=np.int32),
            immobilised=np.zeros((n_games, n_robots), dtype=np.bool_),
            winner=np.full(n_games, -1, dtype=np.int32),
        )

    def arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(blocked, blocked_run, immobilised, winner)`` in the order the movers take."""
        return self.blocked, self.blocked_run, self.immobilised, self.winner

    def copy(self) -> MoveState:
        return MoveState(*(a.copy() for a in self.arrays()))


def wheel_noise_factors(rng: np.random.Generator, shape: tuple[int, ...],
                        sigma: float) -> np.ndarray:
    """Multiplicative Gaussian wheel-command noise factors ``1 + sigma·N(0, 1)`` (docs/motion.md).

    Multiply the commands by these before moving (the movers clip afterwards). With
    ``sigma == 0`` the factors are exactly 1 and ``rng`` is not advanced. Draw one
    generator per game (docs/limits.md) to keep a game's randomness independent of the batch.
    """
    if not (np.isfinite(sigma) and sigma >= 0):
        raise ValueError(f"sigma must be a non-negative finite number, got {sigma!r}")
    if sigma == 0:
        return np.ones(shape, dtype=np.float64)
    return 1.0 + sigma * rng.standard_normal(shape)
