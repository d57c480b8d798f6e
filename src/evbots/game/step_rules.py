"""The rules of one game step, compiled once (dissertation 5.1, 5.2, 5.6; docs/architecture.md).

:func:`advance_game` plays one step of one running game, given its raw wheel commands
(one pair per robot in the move order red0, green0, red1, green1, ...: four robots in
Capture the Flag, two teams of ``Task.robots_per_team`` in general; every loop takes the
count from the arrays), in this order:

1. **bookkeeping of the commands** (5.2): per robot, a command beyond [-1, 1] counts as
   out of range (``oor``), its graded share ``1 - 1 / max(|c|, 1)`` per wheel is summed
   (``oor_graded``), the largest magnitude kept (``max_command``) and the step counted
   (``robot_steps``); a NaN command (an evolved network's linear units can overflow to
   ``inf - inf``) counts as the worst, an infinite magnitude;
2. **motor noise** (5.7): the commands the motors get are ``c * (1 + sigma z)``, 8
   normals from the game's own generator (:func:`~evbots.game.noise.motor_noise_game`);
   the raw commands are what step 1 counted;
3. **move and capture** (4.3, 5.1): the robots move one at a time in the move order, with
   collisions and the immobilised rule; a robot reaching the opponent goal ends the game
   with its team the winner (:func:`~evbots.simulation.collisions.move_game`; in the
   flocking task the same place ends it when the robot's team has gathered,
   :mod:`evbots.simulation.gathering`); in the
   foraging task (7.3.3, docs/tasks.md) the robots then eat the food they touch, in the
   move order, and a team that has eaten half the food wins
   (:func:`~evbots.simulation.eating.eat_game`);
4. **time limit** (5.1): the step is counted, and a game that has played ``max_steps``
   steps without a capture ends as a draw (the check comes after rule 5's counters,
   which do not read it);
5. **displacement and ground bookkeeping** (5.2, 5.6): blocked steps, each robot's
   largest distance from its start (``reach``, the d of eq 5.3), its smallest distance to
   the goal it must capture (``closest``,
   :func:`~evbots.game.types.robot_goal_distance`; the d of ``fitness.displacement =
   "approach"``) and the 6-inch cells each team's robot centres have occupied
   (:func:`mark_game_cells`);
6. **sense** (4.2-4.4): every robot's 150 team-view inputs of the new state
   (:func:`sense_game`: :func:`~evbots.simulation.sensors.video_compiled.sense_robot_inputs`
   for each robot; for a game that just ended, its final state), then the task's sound
   inputs after them, where the task has sound (7.3.3,
   :func:`~evbots.simulation.sensors.sound.sense_robot_sound`; docs/tasks.md); in the
   foraging task the same kernel sees the uneaten food too, a block of its own after the
   150 (:mod:`evbots.simulation.sensors.food`);
7. **sensor noise** (4.4): ``4 x n_inputs`` normals from the game's own generator
   (:func:`~evbots.game.noise.sensor_noise_game`);
8. **stall** (the task ``ctf-stall``, docs/tasks.md): the last input of every robot is
   1.0 when its move of this step was blocked (``blocked``, rule 3), else 0.0; written
   after the noise, which it does not get (a motor's stall is no camera reading: the
   noise's normals for that input are drawn and then overwritten).
9. **trail** (the task ``ctf-trail``, docs/tasks.md): the three inputs before the stall
   input read the robot's team's map of the cells it has occupied (rule 5's ``visited``,
   this step's marks included) at probes ahead-left, ahead and ahead-right
   (:func:`~evbots.game.trail.sense_robot_trail`); after the noise, which
   they do not get (memory, not a camera reading).

Thinking (the controllers' commands) is the caller's. Two callers: the fused tournament
kernel (:mod:`evbots.game.fused`, every step of a work item in one call) and
:meth:`Stepper.step <evbots.game.stepper.Stepper.step>` through :func:`advance_games`
(one step of every running game, ``prange`` over games: games are independent and each
draws its noise from its own generator, so the order of games does not matter). The
plain NumPy twin of these rules, which defines them, is ``Stepper._advance_reference``
(the ``backend="reference"`` path, and the fallback for generators the compiled noise
cannot draw from or that several games share); tests/game/test_stepper.py and
tests/game/test_fused.py check that they agree bit for bit: every IEEE operation is done
in the same order.
"""

from __future__ import annotations

import numpy as np

from evbots._numba import inline_kernel, kernel, parallel_kernel, prange
from evbots.game.cells import cell_index
from evbots.game.cycles import cycles
from evbots.game.noise import motor_noise_game, sensor_noise_game
from evbots.game.trail import sense_robot_trail
from evbots.simulation.collisions import move_game
from evbots.simulation.eating import eat_game
from evbots.simulation.sensors.sound import sense_robot_sound
from evbots.simulation.sensors.video_compiled import make_scratch, sense_robot_inputs

__all__ = ["NO_FOOD", "advance_game", "advance_games", "food_args", "mark_game_cells", "no_food",
           "sense_game", "step_work"]

#: Chunks of games of :func:`advance_games` (each makes its work arrays once), as
#: :func:`~evbots.simulation.sensors.video_compiled.sense_inputs_batch` cuts them.
_CHUNKS = 32


def food_args(food_radius: float, need: int, food: np.ndarray, eaten: np.ndarray,
              score: np.ndarray) -> tuple:
    """The food argument of the compiled step: ``(food_radius, need, food (G, F, 2),
    eaten (G, F) int32 (the step each item was eaten at, 0 not yet), score (G, 2)
    int64)`` (``F`` 0: a task without food)."""
    return (float(food_radius), int(need), food, eaten, score)


def no_food(n_games: int) -> tuple:
    """:func:`food_args` of a task without food (no items)."""
    return food_args(0.0, 0, np.zeros((n_games, 0, 2)), np.zeros((n_games, 0), np.int32),
                     np.zeros((n_games, 2), np.int64))


#: :func:`no_food` of no games.
NO_FOOD = no_food(0)


@inline_kernel
def step_work(n_rays, n_discs, n_robots):  # pragma: no cover - compiled
    """The work arrays of one thread for :func:`advance_game`: ``(moved (n_robots, 2),
    scratch, kind, obj, obj_kind)`` (the commands with motor noise, then the sensor's
    scratch, :func:`~evbots.simulation.sensors.video_compiled.make_scratch`, room for the
    goals and food items, ``n_discs``, beside the other robots)."""
    scratch, kind, obj, obj_kind = make_scratch(n_rays, n_robots - 1 + n_discs)
    return np.empty((n_robots, 2)), scratch, kind, obj, obj_kind


@inline_kernel
def _count_commands(commands, oor, oor_graded, max_command,
                    robot_steps):  # pragma: no cover - compiled
    """Rule 1 for one game: ``commands (R, 2)``, the per-robot counters ``(R,)``."""
    for k in range(commands.shape[0]):
        m0 = commands[k, 0]
        m1 = commands[k, 1]
        m0 = np.inf if np.isnan(m0) else abs(m0)
        m1 = np.inf if np.isnan(m1) else abs(m1)
        if m0 > 1.0 or m1 > 1.0:
            oor[k] += 1
        oor_graded[k] += (1.0 - 1.0 / max(m0, 1.0)) + (1.0 - 1.0 / max(m1, 1.0))
        max_command[k] = max(max_command[k], max(m0, m1))
        robot_steps[k] += 1


@inline_kernel
def mark_game_cells(pose, visited, cells, ny):  # pragma: no cover - compiled
    """Mark the cells of one game's robot centres ``pose (R, 3)`` as visited by their team
    (``visited (2, nx * ny)``), counting the new ones in ``cells (2,)``: the compiled twin
    of ``Stepper._mark_cells`` (:func:`~evbots.game.types.cell_code`), robot by robot in
    the move order, so two robots of a team in one cell count it once."""
    nx = visited.shape[1] // ny
    for k in range(pose.shape[0]):
        c = cell_index(pose[k, 0], pose[k, 1], nx, ny)
        team = k % 2
        if not visited[team, c]:
            visited[team, c] = True
            cells[team] += 1


@kernel
def sense_game(index, video, poses_g, goals_g, food_g, eaten_g, food_radius, inputs_g,
               scratch, kind, obj, obj_kind):  # pragma: no cover - compiled
    """Rule 6's video inputs of the robots of one game into ``inputs_g (R, n)``
    (:func:`~evbots.simulation.sensors.video_compiled.sense_robot_inputs`, with the
    game's food: none in Capture the Flag). A call, not inlined into
    :func:`advance_game`: the robots' sensing is compiled on its own, as in the
    batch sensing kernels; a Capture the Flag generation measured about 3 % over the
    step before foraging this way, 7-10 % with the loop inlined (docs/speed.md, "A
    regression left open")."""
    rects, tile_start, n_tiles_x, n_tiles_y, tile_size, width, height = index
    robot_radius, goal_radius, cos_off, sin_off, phi0, step, bounds, max_range = video
    for k in range(poses_g.shape[0]):
        sense_robot_inputs(rects, tile_start, n_tiles_x, n_tiles_y, tile_size, width,
                           height, poses_g, goals_g, food_g, eaten_g, food_radius, k,
                           robot_radius, goal_radius, cos_off, sin_off, phi0, step, bounds,
                           max_range, inputs_g[k], scratch, kind, obj, obj_kind)


@inline_kernel
def advance_game(g, commands, index, video, task, motion, noise, work, poses, goals,
                 start,
                 active, blocked, blocked_run, immobilised, winner, steps, reach, closest,
                 visited, cells, cover_ny, oor, oor_graded, blocked_steps, max_command,
                 robot_steps, inputs, max_steps, prof):  # pragma: no cover - compiled
    """One step of running game ``g`` (module docstring, rules 1-9), on the
    :class:`~evbots.game.stepper.Stepper` state arrays (all games), updated in place.

    ``commands (G, R, 2)``: the raw wheel commands (``R = poses.shape[1]`` robots a game,
    2 a team in Capture the Flag: every loop over robots takes its count from the arrays);
    ``index``, ``video``, ``task``, ``motion``: the argument tuples of the wall index
    (:meth:`WallIndex.kernel_args`), the video sensor
    (:func:`~evbots.simulation.sensors.video_compiled.video_consts`), the task's
    ``(sound, food)`` (one tuple: an inlined call takes at most 30 arguments, beyond which
    Python passes them as ``*args``): its sound sensor
    (:func:`~evbots.simulation.sensors.sound.sound_consts`; ``n`` 0: none), its food
    (:func:`food_args`; no items: none); and the motion (``walls, cell, model,
    wheel_base, v_max, dt, immobilised_steps, gather_radius, stall, trail_i, trail_reach,
    trail_cos, trail_sin``: ``gather_radius`` the flocking task's end, 0 none; ``stall``
    the index of the stall input, rule 8, -1 none; the last four the trail memory's
    constants, rule 9, :func:`~evbots.tasks.trail_model.trail_consts`, index -1 none; one
    flat tuple: a parallel kernel takes no tuple inside a tuple); ``noise``: ``(sensor sigma,
    motor sigma, handles)`` (:func:`~evbots.game.noise.noise_handles`; a sigma of 0:
    none); ``work``: :func:`step_work`'s arrays (one set per thread).
    Returns the processor's cycles spent sensing (rules 6-8) when ``prof``, else 0.
    """
    robot_radius = video[0]
    goal_radius = video[1]
    (walls, cell, model, wheel_base, v_max, dt, immobilised_steps, gather_radius, stall,
     trail_i, trail_reach, trail_cos, trail_sin) = motion
    sensor_noise, motor_noise, handles = noise
    sound, food = task
    n_sound, i0, r0, mic_forward, mic_side, mic_cos, mic_sin = sound
    food_radius, need, food_xy, eaten, score = food
    n_food = food_xy.shape[1]
    moved, scratch, kind, obj, obj_kind = work
    # 1. bookkeeping of the raw commands
    _count_commands(commands[g], oor[g], oor_graded[g], max_command[g], robot_steps[g])
    # 2. motor noise: game g's first normals of the step
    cmd = commands[g]
    if motor_noise > 0.0:
        motor_noise_game(commands[g], moved, handles, g, motor_noise)
        cmd = moved
    # 3. move and capture
    w = move_game(walls, cell, poses[g], goals[g], cmd, blocked[g], blocked_run[g],
                  immobilised[g], model, robot_radius, goal_radius, wheel_base, v_max, dt,
                  immobilised_steps, gather_radius)
    if w < 0 and n_food > 0:  # 3b. eating (foraging)
        w = eat_game(poses[g], food_xy[g], eaten[g], score[g], robot_radius + food_radius,
                     need, steps[g] + 1)
    if w >= 0:
        winner[g] = w
        active[g] = False
    # 4. the step counted; 5. blocked steps, reach, the closest approach to the goal to
    # capture (the opponent's) and the ground covered
    steps[g] += 1
    n_robots = poses.shape[1]
    for k in range(n_robots):
        blocked_steps[g, k] += blocked[g, k]
        d = np.hypot(poses[g, k, 0] - start[g, k, 0], poses[g, k, 1] - start[g, k, 1])
        reach[g, k] = max(reach[g, k], d)
        q = 1 - k % 2
        r = np.hypot(poses[g, k, 0] - goals[g, q, 0], poses[g, k, 1] - goals[g, q, 1])
        closest[g, k] = min(closest[g, k], r)
    mark_game_cells(poses[g], visited[g], cells[g], cover_ny)
    # 4. the time limit
    active[g] = active[g] and steps[g] < max_steps
    # 6. sense the new state; 7. sensor noise, game g's next normals
    c0 = cycles() if prof else 0
    sense_game(index, video, poses[g], goals[g], food_xy[g], eaten[g], food_radius,
               inputs[g], scratch, kind, obj, obj_kind)
    if n_sound > 0:
        for k in range(n_robots):
            sense_robot_sound(poses[g], goals[g], k, i0, r0, mic_forward, mic_side, mic_cos,
                              mic_sin, inputs[g, k])
    if sensor_noise > 0.0:
        sensor_noise_game(inputs[g], handles, g, sensor_noise)
    if stall >= 0:  # 8. the stall input, after the noise
        for k in range(n_robots):
            inputs[g, k, stall] = 1.0 if blocked[g, k] else 0.0
    if trail_i >= 0:  # 9. the trail memory, after the noise
        for k in range(n_robots):
            sense_robot_trail(poses[g, k], k, visited[g], cover_ny, trail_i, trail_reach,
                              trail_cos, trail_sin, inputs[g, k])
    return cycles() - c0 if prof else 0


@parallel_kernel
def advance_games(running, commands, index, video, sound, food, motion, noise, poses, goals,
                  start,
                  active, blocked, blocked_run, immobilised, winner, steps, reach, closest,
                  visited, cells, cover_ny, oor, oor_graded, blocked_steps, max_command,
                  robot_steps, inputs, max_steps):  # pragma: no cover - compiled
    """One step (:func:`advance_game`) of every game with ``running[g]``, ``prange`` over
    chunks of consecutive games (games are independent; each game's noise comes from its
    own generator, so no two threads draw from one generator)."""
    n_games = poses.shape[0]
    n_chunks = min(n_games, _CHUNKS)
    cos_off = video[2]
    for c in prange(n_chunks):
        work = step_work(cos_off.shape[0], goals.shape[1] + food[2].shape[1], poses.shape[1])
        for g in range(c * n_games // n_chunks, (c + 1) * n_games // n_chunks):
            if running[g]:
                advance_game(g, commands, index, video, (sound, food), motion, noise, work,
                             poses,
                             goals, start, active, blocked, blocked_run, immobilised, winner, steps,
                             reach, closest, visited, cells, cover_ny, oor, oor_graded,
                             blocked_steps, max_command, robot_steps, inputs, max_steps, False)
