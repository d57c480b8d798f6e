"""Capture the Flag: many games at once (SPEC 8; dissertation 5.1).

Two teams of two robots (red, green) and one goal per team. A team wins the moment one of
its robots comes within ``robot_radius + goal_radius + 1 cell`` of the opponent goal; the
game ends there and robots later in that step's order do not move. Otherwise the game is a
draw at the time limit (220 steps in training, 400 in evaluation). There are no other
rules.

One step (SPEC 8) of every running game of a batch:

1. **sense**: every robot senses from the same world state, one compiled call over all
   games (:func:`evbots.simulation.sensors.sense_inputs`), optional multiplicative sensor
   noise;
2. **think**: every controller computes its commands: the neural robots of all games in one
   compiled call over the packed population (:mod:`evbots.networks.compiled`), the named
   controllers (``kb``, ``random``, ``wanderer``, ``idle``) each in one compiled call, user
   Python controllers robot by robot;
3. **move**: the robots move one at a time in the order red0, green0, red1, green1, with
   collisions and the win check, one compiled call over all games
   (:func:`evbots.simulation.collisions.move_games`).

Per game and team the engine records the outcome, the steps played, the largest distance
any robot of the team reached from its own start (d of eq 5.3), whether any robot of the
team was immobilised, and the fraction of the team's robot-steps with an out-of-range
wheel command (|command| > 1, 5.2); on request the full trajectories and sensor data.

Randomness: game g draws everything (KB rotations, random controllers, noise) from its own
``numpy.random.Generator`` seeded by ``seeds[g]``, so its outcome never depends on the batch
size, on the order of games or on threads (SPEC 2, 15).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from evbots.game.types import GameOptions, GameResults
from evbots.simulation.collisions import model_code, move_games_kernel
from evbots.simulation.move_reference import move_games_reference
from evbots.simulation.params import SimParams
from evbots.simulation.sensors.fan import fan_offsets
from evbots.simulation.sensors.reduction import group_bounds
from evbots.simulation.sensors.video_compiled import sense_inputs, sense_inputs_batch
from evbots.simulation.sensors.video_reference import sense_inputs_reference
from evbots.simulation.sensors.wall_index import build_wall_index
from evbots.worlds.placement import Placement
from evbots.worlds.world import World

N_ROBOTS = 4
BACKENDS = ("fast", "reference")
TEAM_OF_ROBOT = np.arange(N_ROBOTS) % 2


@dataclass
class GameRecord:
    """Full record of a batch of games (for replays, figures and videos).

    Attributes:
        poses: float64 ``(G, T + 1, 4, 3)``: poses before step 1 and after every step;
            rows past a game's end repeat its final poses.
        goals: float64 ``(G, 2, 2)``.
        inputs: float64 ``(G, T, 4, 150)`` team-view inputs sensed at each step, or None.
        commands: float64 ``(G, T, 4, 2)`` raw (unclipped) wheel commands.
        blocked: bool ``(G, T, 4)``.
    """

    poses: np.ndarray
    goals: np.ndarray
    inputs: np.ndarray | None
    commands: np.ndarray
    blocked: np.ndarray


@dataclass
class Outcome:
    """What :func:`play_matches` returns: results, and a record when asked for."""

    results: GameResults
    record: GameRecord | None = None


@dataclass
class _Batch:
    """Mutable state of a batch of games during play."""

    poses: np.ndarray
    goals: np.ndarray
    start: np.ndarray
    active: np.ndarray
    blocked: np.ndarray
    blocked_run: np.ndarray
    immobilised: np.ndarray
    winner: np.ndarray
    steps: np.ndarray
    reach: np.ndarray
    oor: np.ndarray
    oor_graded: np.ndarray
    blocked_steps: np.ndarray
    max_command: np.ndarray
    robot_steps: np.ndarray


def _new_batch(robots: np.ndarray, goals: np.ndarray) -> _Batch:
    g = robots.shape[0]
    poses = np.ascontiguousarray(robots, dtype=np.float64).copy()
    return _Batch(
        poses=poses,
        goals=np.ascontiguousarray(goals, dtype=np.float64).copy(),
        start=poses[:, :, :2].copy(),
        active=np.ones(g, dtype=np.bool_),
        blocked=np.zeros((g, N_ROBOTS), dtype=np.bool_),
        blocked_run=np.zeros((g, N_ROBOTS), dtype=np.int32),
        immobilised=np.zeros((g, N_ROBOTS), dtype=np.bool_),
        winner=np.full(g, -1, dtype=np.int32),
        steps=np.zeros(g, dtype=np.int32),
        reach=np.zeros((g, N_ROBOTS)),
        oor=np.zeros((g, N_ROBOTS), dtype=np.int64),
        oor_graded=np.zeros((g, N_ROBOTS)),
        blocked_steps=np.zeros((g, N_ROBOTS), dtype=np.int64),
        max_command=np.zeros((g, N_ROBOTS)),
        robot_steps=np.zeros((g, N_ROBOTS), dtype=np.int64),
    )


def play_matches(world: World, robots: np.ndarray, goals: np.ndarray,
                 controllers: Sequence[Any], red: np.ndarray, green: np.ndarray,
                 max_steps: int, seeds: np.ndarray, options: GameOptions | None = None,
                 record: bool = False, record_inputs: bool = False,
                 params: SimParams | None = None, backend: str = "fast") -> Outcome:
    """Play G games of Capture the Flag at once (SPEC 8).

    Args:
        world: the world of every game.
        robots: float64 ``(G, 4, 3)`` initial poses in move order [red0, green0, red1,
            green1]; goals: float64 ``(G, 2, 2)`` red goal, green goal.
        controllers: the controllers taking part: :class:`~evbots.networks.genome.Network`
            genomes and controller objects of :mod:`evbots.controllers`.
        red, green: int ``(G,)`` indices into ``controllers`` of each game's two teams (a
            team's controller is copied onto both its robots, 5.3.3).
        max_steps: draw at this many steps.
        seeds: ``(G,)`` per-game seeds (all of game g's randomness).
        options: motion model and noise (SPEC 4).
        record: also return the trajectories (and the inputs if ``record_inputs``).
        backend: ``"fast"`` (compiled, default) or ``"reference"`` (the plain NumPy twins of
            sensing, networks, controllers and motion; slow, defines the behaviour).

    Returns:
        an :class:`Outcome`; ``results`` from each game's point of view by team.
    """
    from evbots.game.thinking import Thinkers

    options = options or GameOptions()
    params = params or SimParams()
    robots = np.asarray(robots, dtype=np.float64)
    goals = np.asarray(goals, dtype=np.float64)
    g = robots.shape[0]
    if robots.shape != (g, N_ROBOTS, 3) or goals.shape != (g, 2, 2):
        raise ValueError(f"robots must be (G, 4, 3) and goals (G, 2, 2), got {robots.shape}, "
                         f"{goals.shape}")
    red = np.asarray(red, dtype=np.int64)
    green = np.asarray(green, dtype=np.int64)
    seeds = np.asarray(seeds, dtype=np.uint64)
    if red.shape != (g,) or green.shape != (g,) or seeds.shape != (g,):
        raise ValueError("red, green and seeds must have shape (G,)")
    if max_steps < 1:
        raise ValueError(f"max_steps must be >= 1, got {max_steps}")

    if backend not in BACKENDS:
        raise ValueError(f"backend must be one of {BACKENDS}, got {backend!r}")
    reference = backend == "reference"
    index = build_wall_index(world)
    state = _new_batch(robots, goals)
    # Controller index of every robot, (G, 4): team k % 2.
    robot_ctrl = np.where(TEAM_OF_ROBOT[None, :] == 0, red[:, None], green[:, None])
    rngs = [np.random.default_rng(int(s)) for s in seeds]
    thinkers = Thinkers(controllers, robot_ctrl, rngs, max_steps, params, reference=reference)
    sensor_noise = float(options.sensor_noise)
    motor_noise = float(options.motor_noise)
    model = model_code(options.motion_model)
    inputs = np.ones((g, N_ROBOTS, 5 * params.n_groups))

    rec_poses = rec_cmd = rec_blocked = rec_inputs = None
    if record:
        rec_poses = np.empty((g, max_steps + 1, N_ROBOTS, 3))
        rec_poses[:, 0] = state.poses
        rec_cmd = np.zeros((g, max_steps, N_ROBOTS, 2))
        rec_blocked = np.zeros((g, max_steps, N_ROBOTS), dtype=bool)
        if record_inputs:
            rec_inputs = np.ones((g, max_steps, N_ROBOTS, 5 * params.n_groups))

    cell = float(world.cell_size)
    # The public sensing wrapper validates; per step the engine calls the kernel directly
    # on arrays it owns (validated once here).
    sense_inputs(index, state.poses, state.goals, state.active, params, out=inputs)
    sense_args = (*index.kernel_args(),)
    sense_consts = (params.robot_radius, params.goal_radius,
                    *fan_offsets(params.n_rays, params.half_fov),
                    group_bounds(params.n_rays, params.n_groups), params.sensor_range)
    for t in range(max_steps):
        running = state.active.copy()
        if not running.any():
            if record:
                rec_poses[:, t + 1:] = state.poses[:, None]
            break
        if reference:
            sense_inputs_reference(world, state.poses, state.goals, running, params, out=inputs)
        else:
            sense_inputs_batch(*sense_args, state.poses, state.goals, running, *sense_consts,
                               inputs)
        if sensor_noise > 0.0:
            _apply_sensor_noise(inputs, running, rngs, sensor_noise)
        commands = thinkers.act(inputs, running, t)
        # Robots of finished games have zero commands, so only running ones count.
        # a NaN command (linear units can overflow to inf - inf) moves nothing (the motors
        # read it as 0) but counts as the worst out-of-range command
        magnitude = np.where(np.isnan(commands), np.inf, np.abs(commands))
        state.oor += (magnitude > 1.0).any(axis=2)
        state.oor_graded += (1.0 - 1.0 / np.maximum(magnitude, 1.0)).sum(axis=2)
        np.maximum(state.max_command, magnitude.max(axis=2), out=state.max_command)
        state.robot_steps += running[:, None]
        if motor_noise > 0.0:
            moved = _apply_motor_noise(commands, running, rngs, motor_noise)
        else:
            moved = commands
        if reference:
            move_games_reference(world.walls, cell, state.poses, state.goals,
                                 np.ascontiguousarray(moved), state.active, state.blocked,
                                 state.blocked_run, state.immobilised, state.winner, model,
                                 params)
        else:
            move_games_kernel(world.walls, cell, state.poses, state.goals,
                              np.ascontiguousarray(moved), state.active, state.blocked,
                              state.blocked_run, state.immobilised, state.winner, model,
                              params.robot_radius, params.goal_radius, params.wheel_base,
                              params.v_max, params.dt, params.immobilised_steps)
        state.steps[running] += 1
        state.blocked_steps += state.blocked & running[:, None]
        dist = np.hypot(state.poses[:, :, 0] - state.start[:, :, 0],
                        state.poses[:, :, 1] - state.start[:, :, 1])
        np.maximum(state.reach, dist, out=state.reach)
        if record:
            rec_poses[:, t + 1] = state.poses
            rec_cmd[running, t] = commands[running]
            rec_blocked[running, t] = state.blocked[running]
            if record_inputs:
                rec_inputs[running, t] = inputs[running]

    results = _results(state)
    rec = None
    if record:
        rec = GameRecord(poses=rec_poses, goals=state.goals.copy(), inputs=rec_inputs,
                         commands=rec_cmd, blocked=rec_blocked)
    return Outcome(results=results, record=rec)


def _results(state: _Batch) -> GameResults:
    team = TEAM_OF_ROBOT
    disp = np.stack([state.reach[:, team == k].max(axis=1) for k in (0, 1)], axis=1)
    immob = np.stack([state.immobilised[:, team == k].any(axis=1) for k in (0, 1)], axis=1)
    rs = np.stack([state.robot_steps[:, team == k].sum(axis=1) for k in (0, 1)], axis=1)

    def share(per_robot: np.ndarray, per_step: int = 1) -> np.ndarray:
        total = np.stack([per_robot[:, team == k].sum(axis=1) for k in (0, 1)], axis=1)
        return np.where(rs > 0, total / np.maximum(per_step * rs, 1), 0.0)

    max_cmd = np.stack([state.max_command[:, team == k].max(axis=1) for k in (0, 1)], axis=1)
    return GameResults(winner=state.winner.astype(np.int8), steps=state.steps,
                       displacement=disp, immobilised=immob, out_of_range=share(state.oor),
                       out_of_range_graded=np.minimum(share(state.oor_graded, 2), 1.0),
                       blocked_share=share(state.blocked_steps), max_abs_command=max_cmd)


def _apply_sensor_noise(inputs: np.ndarray, running: np.ndarray,
                        rngs: list[np.random.Generator], sigma: float) -> None:
    """Multiplicative Gaussian noise on every detection (SPEC 4), kept in (0, 1].

    **Decision**: readings of "nothing seen" (1.0, the maximum range) stay exact. Noise on
    them would turn half the empty directions into phantom objects just inside the range,
    which no camera produces (4.4: the error is on the ranges of detected objects).
    """
    for g in np.flatnonzero(running):
        noise = rngs[g].standard_normal(inputs[g].shape)
        seen = inputs[g] < 1.0
        noisy = np.clip(inputs[g] * (1.0 + sigma * noise), 1e-6, 1.0)
        inputs[g] = np.where(seen, noisy, inputs[g])


def _apply_motor_noise(commands: np.ndarray, running: np.ndarray,
                       rngs: list[np.random.Generator], sigma: float) -> np.ndarray:
    """Multiplicative Gaussian noise on every wheel command (SPEC 4)."""
    out = commands.copy()
    for g in np.flatnonzero(running):
        out[g] *= 1.0 + sigma * rngs[g].standard_normal(out[g].shape)
    return out


def play_games(networks: Sequence[Any], world: World, placement: Placement,
               red_net: np.ndarray, green_net: np.ndarray, max_steps: int,
               seeds: np.ndarray, *, options: GameOptions | None = None) -> GameResults:
    """The evolution engine's :class:`~evbots.game.types.PlayFn`: G games from one shared
    placement (one tournament, SPEC 9.1), each team a network of the population."""
    g = len(red_net)
    robots = np.broadcast_to(placement.robots, (g, N_ROBOTS, 3))
    goals = np.broadcast_to(placement.goals, (g, 2, 2))
    return play_matches(world, robots, goals, networks, red_net, green_net, max_steps,
                        seeds, options=options).results
