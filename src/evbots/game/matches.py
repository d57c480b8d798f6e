"""Capture the Flag: many games at once (dissertation 5.1), with controllers of any kind.

:mod:`evbots.game.engine` re-exports everything here and adds the evolution engine
(:data:`~evbots.game.engine.play_games`); this module is apart from it so that the
engine's sensor probe (:mod:`evbots.game.replay`, which plays through
:func:`play_matches`) can be named by the engine without an import circle.

Two teams of two robots (red, green) and one goal per team. A team wins the moment one of
its robots comes within ``robot_radius + goal_radius + 1 cell`` of the opponent goal; the
game ends there and robots later in that step's order do not move. Otherwise the game is a
draw at the time limit (220 steps in training, 400 in evaluation). There are no other
rules.

The rules live in one place, the step API (:class:`evbots.game.stepper.Stepper`);
:func:`play_matches` is a loop over it with the controllers inside the loop. One step of
every running game:

1. **sense**: every robot senses from the same world state, one compiled call over all
   games (:func:`evbots.simulation.sensors.sense_inputs`), optional multiplicative sensor
   noise (the stepper's observations);
2. **think**: every controller computes its commands: the neural robots of all games in one
   compiled call over the packed population (:mod:`evbots.networks.compiled`), the named
   controllers (``kb``, ``random``, ``wanderer``, ``idle``) each in one compiled call, user
   Python controllers robot by robot (:mod:`evbots.game.thinking`);
3. **move**: the robots move one at a time in the order red0, green0, red1, green1, with
   collisions and the win check, one compiled call over all games
   (:func:`evbots.simulation.collisions.move_games`), then sense again
   (:meth:`Stepper.step <evbots.game.stepper.Stepper.step>`).

Per game and team the engine records the outcome, the steps played, the largest distance
any robot of the team reached from its own start (d of eq 5.3), whether any robot of the
team was immobilised, and the fraction of the team's robot-steps with an out-of-range
wheel command (|command| > 1, 5.2); on request the full trajectories and sensor data.

Randomness: game g draws everything (KB rotations, random controllers, noise) from its own
``numpy.random.Generator`` seeded by ``seeds[g]``, so its outcome never depends on the batch
size, on the order of games or on threads (docs/limits.md).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from evbots.game.order import game_order, layout_blocks
from evbots.game.stepper import BACKENDS, N_ROBOTS, Stepper
from evbots.game.types import GameOptions, GameResults, team_of_robot
from evbots.limits import check_max_steps
from evbots.networks.activity import team_records
from evbots.networks.genome import Network
from evbots.simulation.params import SimParams
from evbots.worlds.world import World

__all__ = ["GameRecord", "Outcome", "play_matches"]


@dataclass
class GameRecord:
    """Full record of a batch of games (for replays, figures and videos).

    Attributes:
        poses: float64 ``(G, T + 1, 4, 3)``: poses before step 1 and after every step;
            rows past a game's end repeat its final poses.
        goals: float64 ``(G, 2, 2)``.
        inputs: float64 ``(G, T, 4, n)`` team-view inputs sensed at each step (n = 150,
            or the task's: docs/tasks.md), or None.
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
    commands: np.ndarray | None = None
    """``(G, T, 4, 2)`` raw commands, with ``record`` or ``record_commands``, else None."""


def play_matches(world: World, robots: np.ndarray, goals: np.ndarray,
                 controllers: Sequence[Any], red: np.ndarray, green: np.ndarray,
                 max_steps: int, seeds: np.ndarray, options: GameOptions | None = None,
                 record: bool = False, record_inputs: bool = False,
                 params: SimParams | None = None, backend: str = "fast",
                 blind: np.ndarray | None = None, blind_from: int = 0,
                 activity: bool = False, fused: bool | None = None,
                 record_commands: bool = False) -> Outcome:
    """Play G games of Capture the Flag at once (dissertation 5.1): a loop over the step API.

    Args:
        world: the world of every game.
        robots: float64 ``(G, 4, 3)`` initial poses in move order [red0, green0, red1,
            green1]; goals: float64 ``(G, 2, 2)`` red goal, green goal.
        controllers: the controllers taking part: :class:`~evbots.networks.genome.Network`
            genomes and controller objects of :mod:`evbots.controllers`.
        red, green: int ``(G,)`` indices into ``controllers`` of each game's two teams (a
            team's controller is copied onto both its robots, 5.3.3).
        max_steps: draw at this many steps (a whole number from 1 to ``limits.MAX_STEPS``,
            checked here: :func:`evbots.limits.check_max_steps`).
        seeds: ``(G,)`` per-game seeds (all of game g's randomness).
        options: motion model and noise (docs/motion.md).
        record: also return the trajectories (and the inputs if ``record_inputs``).
        record_commands: also return every robot-step's raw commands (``Outcome.commands``;
            with ``record`` they are the record's), without the rest of the record.
        backend: ``"fast"`` (compiled, default) or ``"reference"`` (the plain NumPy twins of
            sensing, networks, controllers and motion; slow, defines the behaviour).
        blind: bool ``(G, 2)``, optional: team k of game g sees nothing: from step
            ``blind_from`` (0-based) on, its robots' inputs are set to 1.0 ("nothing seen";
            the sound task's sound inputs to 0.0, silence: ``Task.nothing_sensed``)
            after sensing and sensor noise, before its controller thinks (the sensor
            dependence probes of docs/diagnostics.md). Recorded inputs are what the
            controllers received.
        activity: also record every network's neuron activity (7.3.4): the results'
            ``activity_min`` / ``activity_max`` (:mod:`evbots.networks.activity`); off by
            default, and then no work is done for it.
        fused: play all steps in one compiled call (:mod:`evbots.game.fused`): None
            (default) whenever the batch allows it (the compiled backend, no blinding,
            no user Python controllers, noise only from NumPy's own bit generators, one
            per game; docs/speed.md), False never, True or a ValueError. The results,
            records, activity records and the generators' states are the same either way.
            Unless False (or with blinding or ``record_inputs``), the games are played
            in the order of :func:`evbots.game.order.game_order`, which fills the fused
            kernel's 8-lane blocks, and come back in the caller's order (the same
            numbers: no game depends on the others).

    Returns:
        an :class:`Outcome`; ``results`` from each game's point of view by team.
    """
    robots = np.asarray(robots, dtype=np.float64)
    goals = np.asarray(goals, dtype=np.float64)
    red = np.asarray(red, dtype=np.int64)
    green = np.asarray(green, dtype=np.int64)
    seeds = np.asarray(seeds)
    g = red.shape[:1]
    order = None
    if (fused is not False and backend == "fast" and red.ndim == 1 and green.shape == g
            and seeds.shape == g and robots.shape[:1] == g and goals.shape[:1] == g
            and blind is None and not record_inputs):
        # blinding plays step by step (no items to fill); recorded inputs (G, T, 4, 150)
        # would be copied to be put back in order
        order = _fill_order(controllers, red, green)
    if order is None:
        return _play_in_order(world, robots, goals, controllers, red, green, max_steps, seeds,
                              options, record, record_inputs, params, backend, blind,
                              blind_from, activity, fused, record_commands)
    out = _play_in_order(world, robots[order], goals[order], controllers, red[order],
                         green[order], max_steps, seeds[order], options, record,
                         record_inputs, params, backend, None, blind_from, activity, fused,
                         record_commands)
    return _unpermute(out, np.argsort(order))


#: Why a batch in the fast precision was refused (docs/speed.md, "Fast precision").
FAST_NEEDS_FUSED = ("precision 'fast' runs only on the fused engine (the compiled backend, "
                    "no blinding, no user controllers, noise from each game's own NumPy "
                    "generator); this batch needs the step loop, which is exact only")

#: The share of the history blocks an order must save to be played in.
_MIN_SAVING = 0.05


def _fill_order(controllers: Sequence[Any], red: np.ndarray, green: np.ndarray
                ) -> np.ndarray | None:
    """The order that fills the fused kernel's history blocks (:mod:`evbots.game.order`):
    the results do not depend on the order of games, the kernel's cost does. None where
    it saves less than :data:`_MIN_SAVING` of the caller's order's history blocks (not
    worth putting the results back in order), where no network plays, or where a user's
    Python controller plays (it might keep state across games)."""
    # local: it loads the fused engine (0.2 s), needed only here
    from evbots.game.fused import FUSED_KINDS, ITEM_GAMES

    neural = np.array([isinstance(c, Network) for c in controllers], dtype=bool)
    if not all(n or getattr(c, "kind", None) in FUSED_KINDS
               for n, c in zip(neural, controllers, strict=True)):
        return None
    if red.size <= ITEM_GAMES or not neural.any() or red.min(initial=0) < 0 \
            or max(red.max(initial=0), green.max(initial=0)) >= neural.size \
            or green.min(initial=0) < 0:
        return None
    order = game_order(red, green, neural, ITEM_GAMES)
    if layout_blocks(red[order], green[order], neural, ITEM_GAMES) > \
            (1.0 - _MIN_SAVING) * layout_blocks(red, green, neural, ITEM_GAMES):
        return None  # one opponent for all (constant): already about as full as it gets
    return order


def _unpermute(out: Outcome, back: np.ndarray) -> Outcome:
    """``out`` with every per-game array indexed by ``back`` (the caller's order)."""
    res = out.results
    fields = {f.name: getattr(res, f.name)[back] for f in dataclasses.fields(res)
              if getattr(res, f.name) is not None}
    results = GameResults(**fields)
    commands = None if out.commands is None else out.commands[back]
    rec = out.record
    if rec is not None:
        assert commands is not None  # a record's commands are the outcome's too
        rec = GameRecord(poses=rec.poses[back], goals=rec.goals[back],
                         inputs=None if rec.inputs is None else rec.inputs[back],
                         commands=commands, blocked=rec.blocked[back])
    return Outcome(results=results, record=rec, commands=commands)


def _play_in_order(world: World, robots: np.ndarray, goals: np.ndarray,
                   controllers: Sequence[Any], red: np.ndarray, green: np.ndarray,
                   max_steps: int, seeds: np.ndarray, options: GameOptions | None,
                   record: bool, record_inputs: bool, params: SimParams | None, backend: str,
                   blind: np.ndarray | None, blind_from: int, activity: bool,
                   fused: bool | None, record_commands: bool) -> Outcome:
    """:func:`play_matches` with the games played in the order given."""
    # local: it loads the compiled network (0.06 s), needed only here
    from evbots.game.thinking import Thinkers

    robots = np.asarray(robots, dtype=np.float64)
    goals = np.asarray(goals, dtype=np.float64)
    g = robots.shape[0]
    if robots.ndim != 3 or robots.shape[2] != 3 or goals.shape != (g, 2, 2):
        raise ValueError(f"robots must be (G, 4, 3) and goals (G, 2, 2), got {robots.shape}, "
                         f"{goals.shape}")
    red = np.asarray(red, dtype=np.int64)
    green = np.asarray(green, dtype=np.int64)
    seeds = np.asarray(seeds, dtype=np.uint64)
    if red.shape != (g,) or green.shape != (g,) or seeds.shape != (g,):
        raise ValueError("red, green and seeds must have shape (G,)")
    max_steps = check_max_steps(max_steps)
    if blind_from < 0:
        raise ValueError(f"blind_from must be >= 0, got {blind_from}")
    blind_teams = None
    if blind is not None:
        blind = np.asarray(blind, dtype=np.bool_)
        if blind.shape != (g, 2):
            raise ValueError(f"blind must have shape ({g}, 2), got {blind.shape}")
        if blind.any():
            blind_teams = blind
    if backend not in BACKENDS:
        raise ValueError(f"backend must be one of {BACKENDS}, got {backend!r}")

    stepper = Stepper(world, max_steps, options=options, params=params, backend=backend)
    n_rob = stepper.n_robots  # 4, or two teams of the task's size (docs/tasks.md)
    if robots.shape[1:] not in ((N_ROBOTS, 3), (n_rob, 3)) or goals.shape != (g, 2, 2):
        raise ValueError(f"robots must be (G, 4, 3) and goals (G, 2, 2), got {robots.shape}, "
                         f"{goals.shape}")
    blind_robot = None if blind_teams is None else blind_teams[:, team_of_robot(n_rob)]
    # Controller index of every robot, (G, n_rob): team k % 2.
    team = team_of_robot(n_rob)
    robot_ctrl = np.where(team[None, :] == 0, red[:, None], green[:, None])
    rngs = [np.random.default_rng(int(s)) for s in seeds]
    # The controllers take their generators before the first sensing draws from them.
    thinkers = Thinkers(controllers, robot_ctrl, rngs, max_steps, stepper.params,
                        reference=stepper.reference, activity=activity,
                        n_inputs=stepper.n_inputs)
    inputs = stepper.reset((robots, goals), rngs)
    rec_poses: np.ndarray | None = None  # each made when it is recorded
    rec_cmd: np.ndarray | None = None
    rec_blocked: np.ndarray | None = None
    rec_inputs: np.ndarray | None = None
    if record:
        n_in = stepper.n_inputs
        rec_poses = np.empty((g, max_steps + 1, n_rob, 3))
        rec_poses[:, 0] = stepper.poses
        rec_cmd = np.zeros((g, max_steps, n_rob, 2))
        rec_blocked = np.zeros((g, max_steps, n_rob), dtype=bool)
        if record_inputs:
            rec_inputs = np.ones((g, max_steps, n_rob, n_in))
    elif record_commands:
        rec_cmd = np.zeros((g, max_steps, n_rob, 2))

    steps_left = range(max_steps)
    if fused is False and stepper.options.precision == "fast":
        raise ValueError(FAST_NEEDS_FUSED)
    if fused is not False:
        # local: it loads the fused engine (0.2 s), needed only here
        from evbots.game.fused import fused_supported, run_fused

        can = fused_supported(stepper, thinkers, blinding=blind_robot is not None)
        if fused and not can:
            raise ValueError("fused=True: this batch needs the step-by-step engine (blinding, "
                             "user controllers, noise from a generator the kernel cannot "
                             "draw from or that games share, or the reference backend)")
        if not can and stepper.options.precision == "fast":
            raise ValueError(FAST_NEEDS_FUSED)
        if can:
            fused_rec: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray | None] | None
            if rec_poses is not None and rec_cmd is not None and rec_blocked is not None:
                fused_rec = (rec_poses, rec_cmd, rec_blocked, rec_inputs)  # record
            elif rec_cmd is not None:  # commands alone: no rows of poses and blocked
                fused_rec = (np.zeros((0, 1, n_rob, 3)), rec_cmd,
                             np.zeros((0, 1, n_rob), dtype=bool), None)
            else:
                fused_rec = None
            run_fused(stepper, thinkers, record=fused_rec)
            steps_left = range(0)
    for t in steps_left:
        running = stepper.active.copy()
        if not running.any():
            if rec_poses is not None:  # record
                rec_poses[:, t + 1:] = stepper.poses[:, None]
            break
        if blind_robot is not None and t >= blind_from:
            # The stepper's observation buffer: it senses afresh at the next step.
            inputs[blind_robot] = stepper.task.nothing_sensed(stepper.params)
        if rec_inputs is not None:  # record_inputs (with record)
            rec_inputs[running, t] = inputs[running]
        commands = thinkers.act(inputs, running, t)
        inputs, _ = stepper.step(commands, outcome=False, allow_nonfinite=True)
        if rec_cmd is not None:
            rec_cmd[running, t] = commands[running]
        if rec_poses is not None and rec_blocked is not None:  # record
            rec_poses[:, t + 1] = stepper.poses
            rec_blocked[running, t] = stepper.blocked[running]

    results = stepper.results()
    if thinkers.activity is not None:
        lo, hi = team_records(*thinkers.activity, g, n_rob)
        results = dataclasses.replace(results, activity_min=lo, activity_max=hi)
    rec = None
    if rec_poses is not None and rec_cmd is not None and rec_blocked is not None:  # record
        rec = GameRecord(poses=rec_poses, goals=stepper.goals.copy(), inputs=rec_inputs,
                         commands=rec_cmd, blocked=rec_blocked)
    return Outcome(results=results, record=rec, commands=rec_cmd)
