"""The step API: a batch of Capture-the-Flag games advanced one step at a time by commands
given from outside (dissertation 5.1; the one set of rules of the game).

:class:`Stepper` owns the state of G games in one world (poses, goals, who is still
playing, the per-team bookkeeping) and nothing about controllers. A caller, be it
:func:`evbots.game.engine.play_matches` (whose controllers run inside its loop), a
reinforcement-learning environment (:mod:`evbots.envs`) or a person in a browser, does::

    stepper = Stepper(world, max_steps=400)
    obs = stepper.reset(placements, seeds)        # (G, 4, 150) team-view inputs
    while not stepper.done.all():
        commands = ...                            # (G, 4, 2) from obs, move order
        obs, out = stepper.step(commands)         # out.winner, out.steps, out.done, ...
    results = stepper.results()                   # GameResults (as play_matches returns)

One step of every running game (5.1), in the order :mod:`evbots.game.step_rules` names
(one compiled call over all games, :func:`~evbots.game.step_rules.advance_games`; the
fused tournament kernel calls the same per-game step):

1. the commands (raw wheel commands, one pair per robot in the move order red0, green0,
   red1, green1) are counted (out of range, the largest) and get the optional
   multiplicative motor noise;
2. the robots move one at a time in that order, with collisions and the win check; a game
   ends the moment a robot reaches the opponent goal, or at ``max_steps`` (a draw); the
   steps, blocked steps, reach, the closest approach to the goal to capture and cells
   are counted;
3. every robot of every game that was running senses the new state, with the optional
   sensor noise: these are the next observations (for a game that just ended, its final
   state).

The reference backend, and noise the compiled step cannot draw game by game
(:meth:`Stepper.compiled_step`), play the same rules in NumPy over all games
(``Stepper._advance_reference``, which defines them).

The observations are team views (4.4): inputs ``[wall, own robots, opponent robots, own
goal, opponent goal]`` x 30, each in (0, 1] (1 = nothing seen), so a green robot sees red
and green swapped and one controller can play either colour. A task with more sensing
(``GameOptions.task``, :mod:`evbots.tasks`) appends its inputs after these 150: the
sound task's four microphone readings (own goal left, right, opponent goal left, right;
:mod:`evbots.simulation.sensors.sound`), sensed after the video in every path; the task
``ctf-stall``'s stall input, last (1.0 when the robot's move of the step just played was
blocked, else 0.0; 0.0 at the start; no sensor noise: :meth:`Stepper._sense_stall`); the
task ``ctf-trail``'s three trail inputs before it (whether the team has occupied the cell
at a probe ahead-left, ahead, ahead-right: :mod:`evbots.game.trail`; no noise).

**Team sizes.** A task of another team size (``Task.robots_per_team``: the flocking task's
4, docs/tasks.md) plays ``Stepper.n_robots = 2 R`` robots a game in the move order red0,
green0, red1, green1, ...: every ``4`` of the shapes here is then ``n_robots``. ``reset``
takes the ordinary 4-robot placements (the task's start makes its robots from them, as
:mod:`evbots.worlds.flock` does) or placements of ``n_robots`` robots.

**Buffers.** ``reset`` and ``step`` return the stepper's own observation array: it is
overwritten by the next call (copy it to keep it); writing into it changes nothing in the
game. Rows of games that are over keep their final observation.

**Randomness.** Game g's noise is drawn from its own ``numpy.random.Generator`` seeded by
``seeds[g]`` (``stepper.rngs[g]``, shared with the controllers ``play_matches`` runs), so a
game never depends on the batch size, the order of games, threads or the backend.

**Bad commands.** ``step`` refuses commands of the wrong shape and NaN or infinite
commands with a :class:`ValueError` naming the game and robot, before touching the state.
``play_matches`` steps with ``allow_nonfinite=True``: an evolved network's runaway linear
units can output inf or NaN, which the engine's rule treats as the worst out-of-range
command (a NaN moves nothing).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from evbots.game.noise import (
    apply_motor_noise,
    apply_sensor_noise,
    motor_noise_batch,
    noise_handles,
    sensor_noise_batch,
)
from evbots.game.reset_inputs import game_rngs, placement_arrays
from evbots.game.step_rules import advance_games, food_args
from evbots.game.trail import sense_trail_reference
from evbots.game.types import (
    GameOptions,
    GameResults,
    cell_code,
    cover_grid,
    robot_goal_distance,
    team_of_robot,
)
from evbots.simulation.collisions import move_games_kernel
from evbots.simulation.eating import eat_reference
from evbots.simulation.motion import model_code
from evbots.simulation.move_reference import move_games_reference
from evbots.simulation.params import SimParams
from evbots.simulation.sensors.food import sense_food_batch, sense_food_reference
from evbots.simulation.sensors.sound import sense_sound_batch, sense_sound_reference
from evbots.simulation.sensors.video_compiled import (
    sense_inputs,
    sense_inputs_batch,
    video_consts,
)
from evbots.simulation.sensors.video_reference import sense_inputs_reference
from evbots.simulation.sensors.wall_index import build_wall_index
from evbots.tasks import get_task
from evbots.worlds.flock import flock_start
from evbots.worlds.forage import forage_start
from evbots.worlds.placement import Placement
from evbots.worlds.world import World

__all__ = ["BACKENDS", "N_ROBOTS", "ROBOT_NAMES", "TEAM_OF_ROBOT", "StepOutcome", "Stepper",
           "robot_name"]

#: Robots of a Capture the Flag game (a task's own: ``Stepper.n_robots``, docs/tasks.md).
N_ROBOTS = 4
BACKENDS = ("fast", "reference")
#: Team of robot k in the move order: k % 2 (0 red, 1 green).
TEAM_OF_ROBOT = team_of_robot(N_ROBOTS)


def robot_name(k: int) -> str:
    """The name of robot ``k`` in the move order: ``red_0``, ``green_0``, ``red_1``, ..."""
    return f"{('red', 'green')[k % 2]}_{k // 2}"


#: The robots of a Capture the Flag game in the move order.
ROBOT_NAMES = tuple(robot_name(k) for k in range(N_ROBOTS))

#: Upper bound on the games of one batch (bounds memory before allocating).
MAX_GAMES = 1_000_000
#: The compiled step's noise handles where there is no noise.
_NO_HANDLES = np.zeros((0, 4), dtype=np.uintp)


@dataclass(frozen=True, eq=False)
class StepOutcome:
    """Per-game outcome after a step (copies; shapes ``(G,)``).

    Attributes:
        winner: int8, 0 red, 1 green, -1 no winner (yet, or a draw at the time limit).
        steps: int32, steps played so far.
        done: bool, the game is over (captured or at the time limit).
        ended: bool, the game ended in this very step.
    """

    winner: np.ndarray
    steps: np.ndarray
    done: np.ndarray
    ended: np.ndarray


class Stepper:
    """A batch of games advanced one step at a time (module docstring).

    Args:
        world: the world of every game.
        max_steps: a game still running after this many steps is a draw.
        options: motion model and noise levels (:class:`~evbots.game.types.GameOptions`).
        params: the simulator's physical parameters.
        backend: ``"fast"`` (compiled, default) or ``"reference"`` (the plain NumPy twins
            of sensing and motion; slow, defines the behaviour).

    State (read it, never write it): ``poses (G, 4, 3)``, ``goals (G, 2, 2)``,
    ``active (G,)`` (still running), ``winner``, ``steps``, ``blocked (G, 4)`` (last step),
    ``immobilised``, ``reach (G, 4)`` (largest distance from the start), ``closest (G,
    4)`` (smallest distance to the goal the robot must capture, the start included:
    :func:`~evbots.game.types.robot_goal_distance`), ``visited (G, 2, n_cells)`` (the
    6-inch cells each team's robot centres have occupied, cell ``(i, j)`` at ``i *
    cover_ny + j``: :func:`cell_code`), ``cells (G, 2)`` (how many), ``rngs``; in the
    foraging task (docs/tasks.md) ``food (G, F, 2)``, ``eaten (G, F)`` int32 (the step
    each item was eaten at, 0 not yet) and ``score (G, 2)`` (items each team ate).
    """

    def __init__(self, world: World, max_steps: int, *, options: GameOptions | None = None,
                 params: SimParams | None = None, backend: str = "fast") -> None:
        if not isinstance(world, World):
            raise TypeError(f"world must be a World, got {type(world).__name__}")
        if int(max_steps) != max_steps or max_steps < 1:
            raise ValueError(f"max_steps must be a whole number >= 1, got {max_steps}")
        if backend not in BACKENDS:
            raise ValueError(f"backend must be one of {BACKENDS}, got {backend!r}")
        self.world = world
        self.max_steps = int(max_steps)
        self.options = options or GameOptions()
        self.params = params or SimParams()
        self.backend = backend
        self.reference = backend == "reference"
        # the task (GameOptions.task, docs/tasks.md): its inputs after the 150 video ones
        self.task = get_task(self.options.task)
        self.n_inputs = self.task.n_inputs(self.params)
        self._sound = self.task.sound_consts()
        self._stall = self.task.stall_index(self.params)  # the stall input's index, -1 none
        self._trail = self.task.trail_consts(self.params)  # the trail memory's, index -1 none
        self._food = self.task.food  # the foraging task's food (docs/tasks.md), or None
        # robots of a game: 4 in Capture the Flag, two teams of the task's size in general
        self.n_robots = self.task.n_robots
        self._gather = float(self.task.gather_radius)  # flocking's end (0: none)
        self._sensor_noise = float(self.options.sensor_noise)
        self._motor_noise = float(self.options.motor_noise)
        self._model = model_code(self.options.motion_model)
        self._cell = float(world.cell_size)
        # the ground-covered grid: cells (floor(x / 6), floor(y / 6)) of the world's extent
        self.cover_nx, self.cover_ny = cover_grid(world.width, world.height)
        self._index = build_wall_index(world)
        p = self.params
        self._sense_args = (*self._index.kernel_args(),)
        self._sense_consts = video_consts(p)
        self.n_games = 0
        self._allocate(0)

    # -- state ---------------------------------------------------------------------------

    def _allocate(self, g: int) -> None:
        self.n_games = g
        n = self.n_robots
        self.poses = np.zeros((g, n, 3))
        self.goals = np.zeros((g, 2, 2))
        self.start = np.zeros((g, n, 2))
        self.active = np.zeros(g, dtype=np.bool_)
        self.blocked = np.zeros((g, n), dtype=np.bool_)
        self.blocked_run = np.zeros((g, n), dtype=np.int32)
        self.immobilised = np.zeros((g, n), dtype=np.bool_)
        self.winner = np.full(g, -1, dtype=np.int32)
        self.steps = np.zeros(g, dtype=np.int32)
        self.reach = np.zeros((g, n))
        self.closest = np.zeros((g, n))
        self.visited = np.zeros((g, 2, self.cover_nx * self.cover_ny), dtype=np.bool_)
        self.cells = np.zeros((g, 2), dtype=np.int64)
        self.oor = np.zeros((g, n), dtype=np.int64)
        self.oor_graded = np.zeros((g, n))
        self.blocked_steps = np.zeros((g, n), dtype=np.int64)
        self.max_command = np.zeros((g, n))
        self.robot_steps = np.zeros((g, n), dtype=np.int64)
        self.inputs = np.ones((g, n, self.n_inputs))
        n_food = self._food.n_food if self._food is not None else 0
        self.food = np.zeros((g, n_food, 2))
        self.eaten = np.zeros((g, n_food), dtype=np.int32)  # the step eaten at, 0 not
        self.score = np.zeros((g, 2), dtype=np.int64)
        self.rngs: list[np.random.Generator] = []
        self._handles_of: list[np.random.Generator] = []
        self._handles: np.ndarray | None = None
        self._handles_distinct = False

    @property
    def done(self) -> np.ndarray:
        """bool ``(G,)``: the games that are over (a copy)."""
        return ~self.active

    def reset(self, placements: Placement | Sequence[Placement] | tuple[np.ndarray, np.ndarray],
              seeds: np.ndarray | Sequence[int] | Sequence[np.random.Generator],
              games: np.ndarray | None = None) -> np.ndarray:
        """Start games from their initial placements; return the observations.

        Args:
            placements: one :class:`~evbots.worlds.Placement` shared by every game, one per
                game, or a ``(robots (G, 4, 3), goals (G, 2, 2))`` pair of arrays (robots
                in the move order red0, green0, red1, green1; goals red then green).
            seeds: ``(G,)`` game seeds (whole numbers >= 0): all of game g's randomness
                comes from ``numpy.random.default_rng(seeds[g])``; or G ready-made
                Generators, used as they are (``play_matches`` passes the ones its
                controllers already hold).
            games: restart only these games (int indices or a bool mask) of the current
                batch, the others keep playing; None (default) starts a new batch of
                ``len(seeds)`` games.

        Returns:
            float64 ``(G, 4, n_inputs)`` team-view inputs of every robot (the stepper's
            buffer; ``n_inputs`` 150, or the task's: 154 for ``sound``, docs/tasks.md).
        """
        fresh = game_rngs(seeds)
        n = len(fresh)
        robots, goals = placement_arrays(placements, n, self.n_robots)
        if robots.shape[1] != self.n_robots and self._gather == 0.0:
            raise ValueError(f"placements: a game of the task {self.task.name} has "
                             f"{self.n_robots} robots, got {robots.shape[1]}")
        if games is None:
            if n > MAX_GAMES:
                raise ValueError(f"seeds: at most {MAX_GAMES} games per batch, got {n}")
            self._allocate(n)
            idx = np.arange(n)
        else:
            idx = np.asarray(games)
            if idx.dtype == np.bool_:
                if idx.shape != (self.n_games,):
                    raise ValueError(f"games: a mask must have shape ({self.n_games},)")
                idx = np.flatnonzero(idx)
            idx = idx.astype(np.int64)
            if idx.shape != (n,) or (n and (idx.min() < 0 or idx.max() >= self.n_games)):
                raise ValueError(f"games must be {n} indices in [0, {self.n_games}), one per seed")
            if np.unique(idx).size != n:
                raise ValueError("games: each game at most once")
        if self._gather > 0.0:
            self._flock_start(idx, robots, goals)
        else:
            self.poses[idx] = robots
            self.goals[idx] = goals
        if self._food is not None:
            self._forage_start(idx)
        self.start[idx] = self.poses[idx, :, :2]
        self.active[idx] = True
        self.blocked[idx] = False
        self.blocked_run[idx] = 0
        self.immobilised[idx] = False
        self.winner[idx] = -1
        self.steps[idx] = 0
        self.reach[idx] = 0.0
        self.closest[idx] = robot_goal_distance(self.poses[idx], self.goals[idx])
        self.visited[idx] = False
        self.cells[idx] = 0
        self._mark_cells(idx)  # the start cells
        self.oor[idx] = 0
        self.oor_graded[idx] = 0.0
        self.blocked_steps[idx] = 0
        self.max_command[idx] = 0.0
        self.robot_steps[idx] = 0
        self.inputs[idx] = 1.0
        if games is None:
            self.rngs = fresh
        else:
            for k, g in enumerate(idx.tolist()):
                self.rngs[g] = fresh[k]
        mask = np.zeros(self.n_games, dtype=np.bool_)
        mask[idx] = True
        if self._food is not None:
            self._sense_food(mask)
        elif self.reference:
            sense_inputs_reference(self.world, self.poses, self.goals, mask, self.params,
                                   out=self.inputs)
        elif games is None:
            # The public wrapper validates the state once; later calls use the kernel.
            sense_inputs(self._index, self.poses, self.goals, mask, self.params,
                         out=self.inputs)
        else:
            sense_inputs_batch(*self._sense_args, self.poses, self.goals, mask,
                               *self._sense_consts, self.inputs)
        self._sense_sound(mask)
        if self._sensor_noise > 0.0:
            self._sensor_noise_on(mask)
        self._sense_stall(mask)  # 0.0: blocked was reset
        self._sense_trail(mask)
        return self.inputs

    # -- one step ------------------------------------------------------------------------

    def check_commands(self, commands: np.ndarray) -> np.ndarray:
        """``commands`` as a C-contiguous float64 ``(G, 4, 2)`` array, or a ValueError
        naming what is wrong (shape, or the first NaN / infinite command)."""
        c = np.ascontiguousarray(commands, dtype=np.float64)
        n = self.n_robots
        if c.shape != (self.n_games, n, 2):
            order = "red0 green0 red1 green1" if n == N_ROBOTS else "red0 green0 red1 ..."
            raise ValueError(f"commands must have shape ({self.n_games}, {n}, 2) (games, robots "
                             f"{order}, left/right wheel), got {c.shape}")
        if not np.isfinite(c).all():
            g, r, _ = np.argwhere(~np.isfinite(c))[0]
            raise ValueError(f"commands: game {g} robot {robot_name(int(r))} has a non-finite "
                             f"wheel command {c[g, r].tolist()}")
        return c

    def step(self, commands: np.ndarray, outcome: bool = True, allow_nonfinite: bool = False
             ) -> tuple[np.ndarray, StepOutcome | None]:
        """Advance every running game by one step (module docstring).

        Args:
            commands: float64 ``(G, 4, 2)`` raw wheel commands (left, right) of every
                robot in the move order red0, green0, red1, green1; values beyond [-1, 1]
                are clipped by the motion model and counted as out of range (5.2); rows
                of finished games are ignored.
            outcome: False skips building the :class:`StepOutcome` (None is returned in
                its place; the state holds the same facts), for hot loops.
            allow_nonfinite: accept NaN and infinite commands (``play_matches`` does, for
                its controllers' own outputs): a NaN moves nothing and counts as the
                worst out-of-range command, an infinity is clipped like any command out of
                range. By default they are refused (module docstring).

        Returns:
            ``(observations (G, 4, n_inputs), StepOutcome)``.
        """
        if self.options.precision != "exact":  # the fused engine alone plays fast
            raise ValueError("Stepper.step: precision 'fast' runs only on the fused engine "
                             "(docs/speed.md, \"Fast precision\"); the step loop is exact")
        if allow_nonfinite:
            c = np.ascontiguousarray(commands, dtype=np.float64)
            if c.shape != (self.n_games, self.n_robots, 2):
                self.check_commands(c)  # raises, naming the shape
        else:
            c = self.check_commands(commands)
        running = self.active.copy()
        if running.any():
            self._advance(c, running)
        if not outcome:
            return self.inputs, None
        ended = running & ~self.active
        return self.inputs, StepOutcome(winner=self.winner.astype(np.int8), steps=self.steps.copy(),
                                        done=~self.active, ended=ended)

    def _advance(self, commands: np.ndarray, running: np.ndarray) -> None:
        """One step of the ``running`` games: the compiled per-game step of
        :mod:`evbots.game.step_rules` where it applies (:meth:`compiled_step`), else
        :meth:`_advance_reference`."""
        if self.compiled_step():
            advance_games(running, commands, self._sense_args, self._sense_consts,
                          self._sound, self.food_args(), self.motion_args(),
                          self.noise_args(), self.poses,
                          self.goals, self.start, self.active, self.blocked,
                          self.blocked_run, self.immobilised, self.winner, self.steps,
                          self.reach, self.closest, self.visited, self.cells,
                          self.cover_ny, self.oor, self.oor_graded, self.blocked_steps,
                          self.max_command, self.robot_steps, self.inputs, self.max_steps)
        else:
            self._advance_reference(commands, running)

    def _advance_reference(self, commands: np.ndarray, running: np.ndarray) -> None:
        """The rules of a step (:mod:`evbots.game.step_rules`, rules 1-8) in NumPy over
        all games at once: the reference they are checked against, and the path of the
        reference backend (NumPy motion and sensing) and of noise that the compiled step
        cannot draw game by game (:meth:`compiled_step`: NumPy's ``standard_normal``, or
        every game's motor noise before every game's sensor noise, as a generator shared
        by games needs)."""
        # Only running robots count (rows of finished games are zeroed first). A NaN
        # command (linear units can overflow to inf - inf) moves nothing (the motors read
        # it as 0) but counts as the worst out-of-range command.
        magnitude = np.where(np.isnan(commands), np.inf, np.abs(commands))
        if not running.all():
            magnitude[~running] = 0.0
        self.oor += (magnitude > 1.0).any(axis=2)
        self.oor_graded += (1.0 - 1.0 / np.maximum(magnitude, 1.0)).sum(axis=2)
        np.maximum(self.max_command, magnitude.max(axis=2), out=self.max_command)
        self.robot_steps += running[:, None]
        if self._motor_noise > 0.0:
            handles = self.noise_handles()
            if handles is None:
                moved = apply_motor_noise(commands, running, self.rngs, self._motor_noise)
            else:
                moved = motor_noise_batch(commands, running, handles, self._motor_noise)
        else:
            moved = commands
        p = self.params
        if self.reference:
            move_games_reference(self.world.walls, self._cell, self.poses, self.goals, moved,
                                 self.active, self.blocked, self.blocked_run, self.immobilised,
                                 self.winner, self._model, p, self._gather)
        else:
            move_games_kernel(self.world.walls, self._cell, self.poses, self.goals, moved,
                              self.active, self.blocked, self.blocked_run, self.immobilised,
                              self.winner, self._model, p.robot_radius, p.goal_radius,
                              p.wheel_base, p.v_max, p.dt, p.immobilised_steps, self._gather)
        if self._food is not None:  # eating, after the moves (step_rules rule 3)
            won = eat_reference(self.poses, self.food, self.eaten, self.score,
                                running & self.active, p.robot_radius + self._food.radius,
                                self.task.food_to_win(), self.steps + 1)
            self.winner[won >= 0] = won[won >= 0]
            self.active[won >= 0] = False
        self.steps[running] += 1
        self.blocked_steps += self.blocked & running[:, None]
        dist = np.hypot(self.poses[:, :, 0] - self.start[:, :, 0],
                        self.poses[:, :, 1] - self.start[:, :, 1])
        np.maximum(self.reach, dist, out=self.reach)
        np.minimum(self.closest, robot_goal_distance(self.poses, self.goals),
                   out=self.closest)
        self._mark_cells(np.flatnonzero(running))
        self.active &= self.steps < self.max_steps
        if self._food is not None:
            self._sense_food(running)
        elif self.reference:
            sense_inputs_reference(self.world, self.poses, self.goals, running, self.params,
                                   out=self.inputs)
        else:
            sense_inputs_batch(*self._sense_args, self.poses, self.goals, running,
                               *self._sense_consts, self.inputs)
        self._sense_sound(running)
        if self._sensor_noise > 0.0:
            self._sensor_noise_on(running)
        self._sense_stall(running)
        self._sense_trail(running)

    def _flock_start(self, idx: np.ndarray, robots: np.ndarray, goals: np.ndarray) -> None:
        """The flocking start of games ``idx`` from their placements (every robot at
        random, no goals: :mod:`evbots.worlds.flock`); placements that already hold the
        game's robots are played as given, goals included."""
        for k, g in enumerate(idx.tolist()):
            if robots.shape[1] == self.n_robots:
                self.poses[g] = robots[k]
                self.goals[g] = goals[k]
            else:
                self.poses[g], self.goals[g] = flock_start(
                    self.world, robots[k], goals[k], self.n_robots, self._gather,
                    self.params.robot_radius)

    def _forage_start(self, idx: np.ndarray) -> None:
        """The foraging start of games ``idx`` from their placements (in ``poses`` and
        ``goals``): teams as groups, no goals, the food (:mod:`evbots.worlds.forage`)."""
        f = self._food
        assert f is not None
        for g in idx.tolist():
            self.poses[g], self.goals[g], self.food[g] = forage_start(
                self.world, self.poses[g], self.goals[g], f.n_food, f.radius,
                f.group_radius, self.params.robot_radius)
        self.eaten[idx] = 0
        self.score[idx] = 0

    def _sense_food(self, games: np.ndarray) -> None:
        """The video inputs of the foraging task (the food its own block,
        :mod:`evbots.simulation.sensors.food`) of the robots of ``games`` (a bool mask)."""
        assert self._food is not None
        if self.reference:
            sense_food_reference(self.world, self.poses, self.goals, self.food, self.eaten,
                                 self._food.radius, games, self.params, out=self.inputs)
        else:
            sense_food_batch(*self._sense_args, self.poses, self.goals, self.food,
                             self.eaten, self._food.radius, games, *self._sense_consts,
                             self.inputs)

    def food_args(self) -> tuple:
        """The food argument of the compiled step
        (:func:`~evbots.game.step_rules.food_args`; no items without food)."""
        f = self._food
        return food_args(f.radius if f is not None else 0.0, self.task.food_to_win(),
                         self.food, self.eaten, self.score)

    def _sense_sound(self, games: np.ndarray) -> None:
        """The task's sound inputs (:mod:`evbots.simulation.sensors.sound`) of the robots
        of ``games`` (a bool mask), after the video inputs of their rows; nothing for a
        task without sound."""
        if self.task.sound is None:
            return
        if self.reference:
            sense_sound_reference(self.poses, self.goals, games, self.task.sound, self.inputs)
        else:
            sense_sound_batch(self.poses, self.goals, games, *self._sound, self.inputs)

    def _sense_stall(self, games: np.ndarray) -> None:
        """The task's stall input (:mod:`evbots.game.step_rules`, rule 8) of the robots of
        ``games`` (a bool mask): 1.0 where the robot's last move was blocked, else 0.0;
        written after the sensor noise, which it does not get. Nothing for a task without
        it."""
        if self._stall < 0:
            return
        self.inputs[games, :, self._stall] = self.blocked[games]

    def _sense_trail(self, games: np.ndarray) -> None:
        """The task's trail memory (:mod:`evbots.game.trail`;
        :mod:`evbots.game.step_rules`, rule 9) of the robots of ``games`` (a bool mask),
        from the ground their team has covered; after the noise, which it does not get.
        Nothing for a task without it."""
        if self._trail[0] < 0:
            return
        sense_trail_reference(self.poses, self.visited, games, self.cover_ny, self._trail,
                              self.inputs)

    def _mark_cells(self, games: np.ndarray) -> None:
        """Mark the cells the robots of ``games`` (indices) stand in as visited by their
        team, counting each cell the team had not visited; robot by robot in the move
        order, so two robots of a team in one cell count it once (the NumPy twin of
        :func:`evbots.game.step_rules.mark_game_cells`)."""
        code = cell_code(self.poses[games, :, 0], self.poses[games, :, 1], self.cover_nx,
                         self.cover_ny)
        for k in range(self.n_robots):
            team = k % 2
            new = ~self.visited[games, team, code[:, k]]
            self.visited[games, team, code[:, k]] = True
            self.cells[games, team] += new

    def compiled_step(self) -> bool:
        """Whether the compiled per-game step (:mod:`evbots.game.step_rules`) plays this
        batch's steps: the fast backend, and with noise, each game's generator one the
        compiled noise draws from (:meth:`noise_handles`) and no generator shared by two
        games (the NumPy step draws every game's motor noise, then every game's sensor
        noise; the per-game step draws game by game, which would hand a shared
        generator's numbers out in another order)."""
        if self.reference:
            return False
        if self._sensor_noise == 0.0 and self._motor_noise == 0.0:
            return True
        return self.noise_handles() is not None and self._handles_distinct

    def sound_args(self) -> tuple:
        """The sound arguments of the compiled step: the task's
        :func:`~evbots.simulation.sensors.sound.sound_consts` (``n`` 0: no sound)."""
        return self._sound

    def motion_args(self) -> tuple:
        """The motion arguments of the compiled step: ``(walls, cell, model, wheel_base,
        v_max, dt, immobilised_steps, gather_radius, stall, trail_i, trail_reach, trail_cos,
        trail_sin)`` (``gather_radius`` the flocking task's end, 0: none; ``stall`` the
        index of the stall input, -1: none, :mod:`evbots.game.step_rules` rule 8; the last
        four the trail memory's constants, :func:`~evbots.tasks.trail_model.trail_consts`,
        index -1: none, rule 9)."""
        p = self.params
        return (self.world.walls, self._cell, self._model, p.wheel_base, p.v_max, p.dt,
                p.immobilised_steps, self._gather, self._stall, *self._trail)

    def noise_args(self) -> tuple:
        """The noise arguments of the compiled step: ``(sensor sigma, motor sigma,
        handles)``, handles with no rows where there is no noise."""
        noisy = self._sensor_noise > 0.0 or self._motor_noise > 0.0
        handles = self.noise_handles() if noisy else None
        return (self._sensor_noise, self._motor_noise,
                handles if handles is not None else _NO_HANDLES)

    def noise_handles(self) -> np.ndarray | None:
        """The compiled noise's handles on ``rngs`` (:func:`evbots.game.noise.noise_handles`),
        or None where the NumPy functions draw the noise: the reference backend, or a
        generator the compiled noise does not take. Remade whenever ``rngs`` holds other
        generators (the stepper keeps the ones the handles point into)."""
        if self.reference:
            return None
        held = self._handles_of
        if len(held) != len(self.rngs) or any(
                a is not b for a, b in zip(held, self.rngs, strict=True)):
            self._handles_of = list(self.rngs)
            self._handles = noise_handles(self._handles_of)
            self._handles_distinct = (self._handles is not None and np.unique(
                self._handles[:, 0]).size == self._handles.shape[0])
        return self._handles

    def _sensor_noise_on(self, games: np.ndarray) -> None:
        handles = self.noise_handles()
        if handles is None:
            apply_sensor_noise(self.inputs, games, self.rngs, self._sensor_noise)
        else:
            sensor_noise_batch(self.inputs, games, handles, self._sensor_noise)

    # -- results -------------------------------------------------------------------------

    def team_summary(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Per game and team so far, unvalidated (fast): ``displacement (G, 2)`` (d of eq
        5.3), ``immobilised (G, 2)`` and the out-of-range fraction ``(G, 2)`` (5.2)."""
        # a team's robots are every second one (team of robot k: k % 2)
        reach = self.reach
        disp = np.stack([reach[:, 0::2].max(axis=1), reach[:, 1::2].max(axis=1)], axis=1)
        imm = self.immobilised
        immob = np.stack([imm[:, 0::2].any(axis=1), imm[:, 1::2].any(axis=1)], axis=1)
        oor = self.oor[:, 0::2].sum(axis=1), self.oor[:, 1::2].sum(axis=1)
        rs = self.robot_steps[:, 0::2].sum(axis=1), self.robot_steps[:, 1::2].sum(axis=1)
        oor_n = np.stack(oor, axis=1)
        rs_n = np.stack(rs, axis=1)
        frac = np.where(rs_n > 0, oor_n / np.maximum(rs_n, 1), 0.0)
        return disp, immob, frac

    def results(self) -> GameResults:
        """The :class:`~evbots.game.types.GameResults` of the games so far."""
        disp, immob, frac = self.team_summary()
        rs_all = self.robot_steps
        rs = np.stack([rs_all[:, 0::2].sum(axis=1), rs_all[:, 1::2].sum(axis=1)], axis=1)

        def share(per_robot: np.ndarray, per_step: int = 1) -> np.ndarray:
            total = per_robot[:, 0::2].sum(axis=1), per_robot[:, 1::2].sum(axis=1)
            return np.where(rs > 0, np.stack(total, axis=1) / np.maximum(per_step * rs, 1),
                            0.0)

        mc = self.max_command
        max_cmd = np.stack([mc[:, 0::2].max(axis=1), mc[:, 1::2].max(axis=1)], axis=1)
        # copies of the state arrays: GameResults freezes what it is given, and the games
        # may go on being stepped (results() read mid-game)
        return GameResults(winner=self.winner.astype(np.int8), steps=self.steps.copy(),
                           displacement=disp, immobilised=immob, out_of_range=frac,
                           out_of_range_graded=np.minimum(share(self.oor_graded, 2), 1.0),
                           blocked_share=share(self.blocked_steps), max_abs_command=max_cmd,
                           cells=self.cells.copy(), closest_goal=self.closest_goal(),
                           visited=self.visited.copy(), **self._food_results())

    def _food_results(self) -> dict[str, np.ndarray]:
        """The foraging task's fields of the results (none for other tasks)."""
        if self._food is None:
            return {}
        return {"food_eaten": self.score.copy(), "food": self.food.copy(),
                "food_eaten_at": self.eaten.copy()}

    def closest_goal(self) -> np.ndarray:
        """``(G, 2)`` per team the smallest distance of its robots to the goal it must
        capture over the games so far, the start included (``GameResults.closest_goal``)."""
        c = self.closest
        return np.stack([c[:, 0::2].min(axis=1), c[:, 1::2].min(axis=1)], axis=1)
