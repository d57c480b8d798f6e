"""Replaying controllers on an input stream, and sensor dependence (docs/diagnostics.md;
dissertation 7.3.1).

**Sensor dependence** of a controller in a set of games: the share of its robot-steps
whose *clipped* wheel commands (either wheel, clipped to [-1, 1] as the motors apply them)
differ between

* the game as played, seeing normally (the recorded commands), and
* the same controllers fed the **blind stream** from step 0: every input 1.0 ("nothing
  seen") at every step (in the sound task every sound input 0.0, silence: docs/tasks.md),
  with the same memories, histories and pre-drawn random numbers (the same game seeds).

The blind stream is open-loop: the blind robot is not moved by its blind commands; the
question is only "would its commands have been different had it seen nothing?". A
controller that ignores its sensors (``random``, ``idle``, an evolved network whose
outputs never depend on its inputs) scores exactly 0; a robot-step counts only while its
game runs (``t < steps[g]``).

The replay drives the engine's own think phase (:class:`evbots.game.thinking.Thinkers`),
so every controller kind (networks, named, user Python) is replayed exactly as the engine
runs it, on either backend.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from evbots.game.matches import play_matches
from evbots.game.types import GameBatch, GameOptions, GameResults, team_of_robot
from evbots.simulation.params import SimParams
from evbots.tasks import DEFAULT_TASK, get_task

__all__ = ["replay_commands", "changed_robot_steps", "sensor_dependence_counts", "blind_changes",
           "probe_batch"]


def replay_commands(controllers: Sequence[Any], red: np.ndarray, green: np.ndarray,
                    seeds: np.ndarray, steps: np.ndarray, max_steps: int,
                    inputs: np.ndarray | None = None, params: SimParams | None = None,
                    backend: str = "fast", fused: bool = True,
                    precision: str = "exact", task: str = DEFAULT_TASK) -> np.ndarray:
    """Raw commands ``(G, max_steps, 4, 2)`` of the controllers fed an input stream.

    Args:
        controllers, red, green, seeds, max_steps: as for
            :func:`evbots.game.engine.play_matches` (the same seeds give the same draws).
        steps: ``(G,)`` steps each game runs; rows from ``steps[g]`` on are zeros.
        inputs: ``(G, max_steps, 4, n)`` the stream (e.g. a record's inputs; n = 150, or
            the task's inputs), or None for the blind stream: every video input 1.0
            ("nothing seen"), every sound input 0.0 (silence; ``Task.nothing_sensed``).
        fused: all steps in one compiled call (:func:`evbots.game.fused.replay_fused`)
            when the controllers allow it (the compiled backend, no user Python
            controllers); False: step by step. The commands are the same.
        precision: the networks' arithmetic (``GameOptions.precision``); ``fast`` needs the
            fused replay (docs/speed.md, "Fast precision").
        task: the task played (docs/tasks.md): its robots' inputs
            (:meth:`evbots.tasks.Task.n_inputs`) and blind stream.
    """
    # local: it loads the compiled network (0.06 s), needed only here
    from evbots.game.thinking import Thinkers

    params = params or SimParams()
    red = np.asarray(red, dtype=np.int64)
    green = np.asarray(green, dtype=np.int64)
    steps = np.asarray(steps, dtype=np.int64)
    g = red.shape[0]
    the_task = get_task(task)
    n_rob = the_task.n_robots  # 4, or two teams of the task's size (docs/tasks.md)
    team = team_of_robot(n_rob)
    robot_ctrl = np.where(team[None, :] == 0, red[:, None], green[:, None])
    rngs = [np.random.default_rng(int(s)) for s in np.asarray(seeds, dtype=np.uint64)]
    n_in = the_task.n_inputs(params)
    nothing = the_task.nothing_sensed(params)
    thinkers = Thinkers(controllers, robot_ctrl, rngs, max_steps, params,
                        reference=backend == "reference", n_inputs=n_in)
    # local: it loads the fused engine (0.2 s), needed only here
    from evbots.game.fused import replay_fused, replay_supported

    if fused and replay_supported(thinkers):  # the same think phase, one compiled call
        return replay_fused(thinkers, steps, max_steps, n_in, inputs, precision=precision,
                            blind_row=nothing)
    if precision != "exact":
        raise ValueError("precision 'fast' replays only on the fused engine (compiled "
                         "controllers, no activity records)")
    out = np.zeros((g, max_steps, n_rob, 2))
    blind = np.ascontiguousarray(np.broadcast_to(nothing, (g, n_rob, n_in)))
    for t in range(max_steps):
        running = steps > t
        if not running.any():
            break
        x = blind if inputs is None else np.ascontiguousarray(inputs[:, t])
        out[running, t] = thinkers.act(x, running, t)[running]
    return out


def changed_robot_steps(sighted: np.ndarray, blind: np.ndarray, steps: np.ndarray,
                        robots: np.ndarray) -> tuple[int, int]:
    """(robot-steps whose clipped commands differ, robot-steps) of the chosen robots.

    Args:
        sighted, blind: ``(G, T, 4, 2)`` raw commands.
        steps: ``(G,)`` steps each game ran.
        robots: bool ``(G, 4)``, which robots count.
    """
    t = sighted.shape[1]
    alive = np.arange(t)[None, :] < np.asarray(steps)[:, None]  # (G, T)
    mask = alive[:, :, None] & np.asarray(robots, dtype=bool)[:, None, :]  # (G, T, 4)
    differ = (np.clip(sighted, -1.0, 1.0) != np.clip(blind, -1.0, 1.0)).any(axis=3)
    return int((differ & mask).sum()), int(mask.sum())


def sensor_dependence_counts(world: Any, robots: np.ndarray, goals: np.ndarray,
                             controllers: Sequence[Any], red: np.ndarray, green: np.ndarray,
                             max_steps: int, seeds: np.ndarray, focal_team: np.ndarray,
                             options: GameOptions | None = None,
                             params: SimParams | None = None,
                             backend: str = "fast") -> tuple[int, int]:
    """Play the games seeing normally (recorded), replay them blind, and count the focal
    team's robot-steps whose clipped commands change (module docstring).

    Args:
        world ... seeds: as for :func:`evbots.game.engine.play_matches`.
        focal_team: ``(G,)`` 0 or 1, the team whose dependence is measured in game g.

    Returns:
        ``(changed, robot_steps)``; the sensor dependence is their ratio.
    """
    out = play_matches(world, robots, goals, controllers, red, green, max_steps, seeds,
                       options=options, record=True, params=params, backend=backend)
    assert out.record is not None
    opts = options or GameOptions()
    return blind_changes(out.record.commands, out.results.steps, controllers, red, green,
                         seeds, max_steps, focal_team, params, backend,
                         precision=opts.precision, task=opts.task)


def blind_changes(sighted: np.ndarray, steps: np.ndarray, controllers: Sequence[Any],
                  red: np.ndarray, green: np.ndarray, seeds: np.ndarray, max_steps: int,
                  focal_team: np.ndarray, params: SimParams | None = None,
                  backend: str = "fast", precision: str = "exact",
                  task: str = DEFAULT_TASK) -> tuple[int, int]:
    """:func:`sensor_dependence_counts` of games already played: ``sighted`` ``(G, T, 4,
    2)`` their raw commands as played, ``steps`` their lengths; the blind replay and the
    count (``task``: the task played, docs/tasks.md)."""
    blind = replay_commands(controllers, red, green, seeds, steps, max_steps, None, params,
                            backend, precision=precision, task=task)
    focal = team_of_robot(sighted.shape[2])[None, :] == np.asarray(focal_team)[:, None]
    return changed_robot_steps(sighted, blind, steps, focal)


def probe_batch(networks: Sequence[Any], batch: GameBatch, games: np.ndarray,
                focal_team: np.ndarray, results: GameResults | None = None
                ) -> tuple[int, int]:
    """The engine's sensor probe for evolution (:class:`evbots.evolution.diagnostics.
    SensorProbe`): :func:`sensor_dependence_counts` of games ``games`` of a tournament
    batch (one shared placement), the focal team of each given by ``focal_team``. With the
    batch's ``results`` carrying the commands (``GameBatch.record_commands``), the games
    are not played again: their commands as played are the same numbers (the games are
    pure functions of their inputs), and only the blind stream is replayed."""
    games = np.asarray(games, dtype=np.int64)
    if results is not None and results.commands is not None:
        return blind_changes(results.commands[games], results.steps[games], networks,
                             batch.red_net[games], batch.green_net[games], batch.seeds[games],
                             batch.max_steps, focal_team,
                             precision=batch.options.precision, task=batch.options.task)
    n = games.size
    robots = np.broadcast_to(batch.placement.robots, (n, *batch.placement.robots.shape))
    goals = np.broadcast_to(batch.placement.goals, (n, 2, 2))
    return sensor_dependence_counts(batch.world, robots, goals, networks,
                                    batch.red_net[games], batch.green_net[games],
                                    batch.max_steps, batch.seeds[games], focal_team,
                                    options=batch.options)
