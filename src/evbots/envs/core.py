"""What the environments share: argument checks, episode seeds and the rewards (docs/rl.md).

:class:`Match` is a batch of games on the step API (:class:`evbots.game.stepper.Stepper`)
in which some robots are driven from outside (the learners) and the others, if any, by a
controller of :mod:`evbots.controllers` run inside (the opponent team), exactly as
:func:`evbots.game.engine.play_matches` runs it. The PettingZoo environment drives all four
robots from outside; the Gymnasium environments drive one team.

Rewards (per game and team, every step):

* **outcome**: +1 to the team that captures the opponent's flag and -1 to the other, in
  the step of the capture; 0 for a draw at the time limit and in every other step;
* **shaped** (optional, weight ``shaping``): the change over the step of the team's
  mode-1 fitness F1 of eq 5.2-5.3 computed on the game so far,
  ``F1 = -(alpha * max(0, D - d) + s * immobilised + m * oor)`` with D half the world's
  greatest dimension, d the team's largest distance from its start so far, immobilised
  whether a robot of the team has been immobilised, oor the fraction of the team's
  robot-steps so far with an out-of-range command, and the constants of
  :class:`evbots.evolution.fitness.FitnessConstants` (alpha = 1/D, s = m = 1). F1 starts
  at -1 (d = 0), so a game's shaped rewards add up to ``shaping * (F1_end + 1)``: the
  minimal-competence terms evolution uses when no game is won (5.2), as potential-based
  shaping.

Tasks (7.3.3, docs/tasks.md): every environment takes ``task=`` (``ctf``, the default, or
``sound``), :func:`resolve_options` puts it into the games' options, and the observation
spaces hold the task's inputs (:meth:`evbots.tasks.Task.n_inputs`: 150, or 154 for
``sound``: the 150 video inputs, then own goal left, right, opponent goal left, right
microphone, each in [0, 1]). The rewards are the same in every task (its end condition,
capture, gives the +1 / -1).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from typing import TYPE_CHECKING, Any

import numpy as np
from gymnasium import spaces

from evbots.controllers.errors import ControllerError
from evbots.controllers.registry import CONTROLLERS
from evbots.evaluation.controller_spec import parse_controller
from evbots.evolution.fitness import FitnessConstants, mode1_fitness
from evbots.game.stepper import N_ROBOTS, StepOutcome, Stepper, robot_name
from evbots.game.types import GameOptions
from evbots.networks.genome import Network
from evbots.tasks import DEFAULT_TASK, TaskError, get_task
from evbots.worlds import World, load_world, random_placement
from evbots.worlds.format import WorldError

if TYPE_CHECKING:
    from evbots.game.thinking import Thinkers

__all__ = ["TEAMS", "AGENTS", "Match", "resolve_world", "resolve_opponent", "resolve_team",
           "check_actions", "episode_placements", "SEED_LIMIT", "STATE_SIZE", "state_space",
           "global_state", "resolve_dtype", "resolve_steps", "resolve_options",
           "task_inputs", "agents_of", "state_size", "team_robots"]

TEAMS = ("red", "green")
#: PettingZoo agent names in the engine's move order (robot k is on team k % 2).
AGENTS = ("red_0", "green_0", "red_1", "green_1")
#: Episode seeds are drawn below this bound.
SEED_LIMIT = 2**63
#: Robots of each team in the move order.
TEAM_ROBOTS = (np.array([0, 2]), np.array([1, 3]))
#: Length of the global state (:func:`global_state`): 4 robots x (x, y, cos, sin), 2 goals
#: x (x, y), the elapsed share of the time limit.
STATE_SIZE = 4 * 4 + 2 * 2 + 1


def agents_of(n_robots: int) -> tuple[str, ...]:
    """The agent names of a game of ``n_robots`` robots, in the move order: :data:`AGENTS`
    for four, ``red_0, green_0, ..., red_3, green_3`` in the flocking task (docs/tasks.md)."""
    return tuple(robot_name(k) for k in range(n_robots))


def team_robots(n_robots: int, team: int) -> np.ndarray:
    """The robots of ``team`` (0 red, 1 green) in the move order: every second one."""
    return np.arange(team, n_robots, 2)


def state_size(n_robots: int) -> int:
    """Length of the global state of a game of ``n_robots`` robots (:data:`STATE_SIZE`
    for four)."""
    return 4 * n_robots + 2 * 2 + 1
#: Observation and action dtypes an environment may be asked for.
DTYPES = {"float64": np.float64, "float32": np.float32}


def resolve_dtype(dtype: Any) -> type:
    """``float64`` (default) or ``float32``, as a NumPy type; ValueError naming ``dtype``."""
    try:
        name = np.dtype(dtype).name
    except TypeError:
        name = None
    if name not in DTYPES:
        raise ValueError(f"dtype: expected float64 or float32, got {dtype!r}")
    return DTYPES[name]


def resolve_steps(max_steps: int | None, max_cycles: int | None) -> int:
    """The time limit from ``max_steps`` or its PettingZoo alias ``max_cycles`` (one
    environment step is one cycle: all four robots act once); both given must agree."""
    if max_cycles is None:
        return 400 if max_steps is None else max_steps
    if max_steps is not None and max_steps != max_cycles:
        raise ValueError(f"max_cycles ({max_cycles!r}) and max_steps ({max_steps!r}) are the "
                         f"same limit: give one of them")
    return max_cycles


def state_space(dtype: type = np.float64, n_robots: int = N_ROBOTS) -> Any:
    """``Box(-1, 1, (21,))`` (:func:`state_size` of other robot counts): the global state
    of :func:`global_state`."""
    return spaces.Box(-1.0, 1.0, (state_size(n_robots),), dtype)


def global_state(stepper: Stepper, dtype: type = np.float64) -> np.ndarray:
    """The whole game as one vector per game, ``(G, 21)``, for centralised critics.

    Robots in the move order red0, green0, red1, green1: ``x / width, y / height,
    cos(heading), sin(heading)``; then the red and the green goal: ``x / width, y /
    height``; then ``steps / max_steps``. Every entry is in [-1, 1]; the frame is the
    world's (not a team view)."""
    w = stepper.world
    g = stepper.n_games
    n = stepper.n_robots
    out = np.empty((g, state_size(n)), dtype=np.float64)
    p = stepper.poses
    robots = out[:, :4 * n].reshape(g, n, 4)
    robots[:, :, 0] = p[:, :, 0] / w.width
    robots[:, :, 1] = p[:, :, 1] / w.height
    robots[:, :, 2] = np.cos(p[:, :, 2])
    robots[:, :, 3] = np.sin(p[:, :, 2])
    goals = out[:, 4 * n:4 * n + 4].reshape(g, 2, 2)
    goals[:, :, 0] = stepper.goals[:, :, 0] / w.width
    goals[:, :, 1] = stepper.goals[:, :, 1] / w.height
    out[:, 4 * n + 4] = stepper.steps / stepper.max_steps
    np.clip(out, -1.0, 1.0, out=out)
    return out.astype(dtype, copy=False)


def resolve_world(world: str | World) -> World:
    """A World from a built-in name, a world file or a World; ValueError naming ``world``."""
    if isinstance(world, World):
        return world
    if not isinstance(world, str):
        raise ValueError(f"world: expected a world name, file or World, got {world!r}")
    try:
        return load_world(world)
    except WorldError as exc:
        raise ValueError(f"world: {exc}") from None


def resolve_options(options: GameOptions | None, task: str | None) -> GameOptions | None:
    """The games' options with the environment's ``task`` (None: the options' own, ``ctf``
    without options); ValueError naming ``task`` for an unknown task or one that differs
    from ``options.task``. Capture the Flag without options stays None (the games the
    environments always played)."""
    if task is None:
        return options
    try:
        get_task(task)
    except TaskError as exc:
        raise ValueError(f"task: {exc}") from None
    if options is not None and options.task not in (DEFAULT_TASK, task):
        raise ValueError(f"task: {task!r} differs from options.task {options.task!r}: "
                         "give one of them")
    if options is None and task == DEFAULT_TASK:
        return None
    return replace(options or GameOptions(), task=task)


def task_inputs(options: GameOptions | None) -> int:
    """The robots' inputs in the options' task (150 for ``ctf``, 154 for ``sound``)."""
    return get_task((options or GameOptions()).task).n_inputs()


def resolve_opponent(opponent: Any, n_inputs: int | None = None) -> Any:
    """A controller from a spec string (``kb``, ``random``, ``idle``, ``sound-homer``, a
    genome file, a run directory ..., :mod:`evbots.evaluation.controller_spec`) that can
    play robots of ``n_inputs`` inputs (default: Capture the Flag's), or a controller
    object (checked by the engine)."""
    if isinstance(opponent, str):
        try:
            return parse_controller(opponent).resolve(
                n_inputs=task_inputs(None) if n_inputs is None else n_inputs)
        except ControllerError as exc:
            raise ValueError(f"opponent: {exc}") from None
    if isinstance(opponent, Network) or hasattr(opponent, "act_batch") or (
            hasattr(opponent, "act") and hasattr(opponent, "reset")):
        return opponent
    raise ValueError(f"opponent: expected a controller spec (kb, random, idle, FILE, RUN "
                     f"...) or a controller, got {type(opponent).__name__}")


def resolve_team(team: str, allow_alternate: bool = False) -> str:
    """``team`` checked: ``red``, ``green`` (or ``alternate`` where allowed)."""
    known = (*TEAMS, "alternate") if allow_alternate else TEAMS
    if team not in known:
        raise ValueError(f"team: expected one of {', '.join(known)}, got {team!r}")
    return team


def check_actions(actions: Any, shape: tuple[int, ...], name: str) -> np.ndarray:
    """``actions`` as float64 of ``shape``, or a ValueError naming ``name`` (shape, NaN)."""
    try:
        a = np.asarray(actions, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: not numbers: {actions!r}") from None
    if a.shape != shape:
        raise ValueError(f"{name}: expected shape {shape}, got {a.shape}")
    if not np.isfinite(a).all():
        raise ValueError(f"{name}: NaN or infinite wheel command in {a.tolist()}")
    return a


def episode_placements(world: World, seeds: Sequence[int]) -> list[Any]:
    """The placement of each episode seed: :func:`evbots.worlds.random_placement` with
    ``numpy.random.default_rng(seed)``, as ``evbots play --seed`` draws it."""
    return [random_placement(world, np.random.default_rng(int(s))) for s in seeds]


class Match:
    """G games on the step API; learner robots driven from outside, the rest by ``opponent``.

    Args:
        world: the world.
        n_games: G.
        max_steps: time limit (a draw).
        learner_team: ``(G,)`` int, the learners' team in each game (0 red, 1 green), or
            None: all four robots are driven from outside.
        opponent: the opponent team's controller (with ``learner_team``).
        options, backend: as :class:`~evbots.game.stepper.Stepper`.
        shaping: weight of the shaped reward (module docstring); 0 = outcome only.
    """

    def __init__(self, world: World, n_games: int, max_steps: int, *,
                 learner_team: np.ndarray | None = None, opponent: Any = None,
                 options: GameOptions | None = None, backend: str = "fast",
                 shaping: float = 0.0, constants: FitnessConstants | None = None) -> None:
        if not (isinstance(max_steps, (int, np.integer)) and max_steps >= 1):
            raise ValueError(f"max_steps: expected a whole number >= 1, got {max_steps!r}")
        shaping = float(shaping)
        if not np.isfinite(shaping) or shaping < 0:
            raise ValueError(f"shaping: expected a finite weight >= 0, got {shaping}")
        self.world = world
        self.n_games = int(n_games)
        self.max_steps = int(max_steps)
        self.shaping = shaping
        self.constants = constants or FitnessConstants(stuck="immobilised")
        self.half_dimension = world.greatest_dimension / 2.0
        self.stepper = Stepper(world, self.max_steps, options=options, backend=backend)
        n = self.stepper.n_robots  # 4, or two teams of the task's size (docs/tasks.md)
        self.opponent = opponent
        g = self.n_games
        self._rows = np.arange(g)[:, None]
        if learner_team is None:
            self.learner = np.broadcast_to(np.arange(n), (g, n))
        else:
            team = np.asarray(learner_team, dtype=np.int64)
            self.learner = np.stack([team_robots(n, int(k)) for k in team]) if g else \
                np.zeros((0, n // 2), dtype=np.int64)
        self.learner_team = learner_team
        self._commands = np.zeros((g, n, 2))
        self._thinkers: Thinkers | None = None
        self._f1 = np.zeros((g, 2))

    def _mode1(self) -> np.ndarray:
        """F1 of eq 5.3 per game and team on the games so far, ``(G, 2)``."""
        disp, immob, frac = self.stepper.team_summary()
        g = self.n_games
        f1 = mode1_fitness(np.repeat(disp.reshape(-1, 1), 2, axis=1),
                           np.repeat(immob.reshape(-1, 1), 2, axis=1),
                           np.repeat(frac.reshape(-1, 1), 2, axis=1),
                           self.half_dimension, self.constants)
        return f1.reshape(g, 2)

    def reset(self, seeds: Sequence[int], games: np.ndarray | None = None) -> np.ndarray:
        """(Re)start games (all, or ``games``) from the episode ``seeds``; observations
        ``(G, 4, n_inputs)`` (the stepper's buffer; 150 inputs in ``ctf``)."""
        pls = episode_placements(self.world, seeds)
        if games is None:
            rngs = [np.random.default_rng(int(s)) for s in seeds]
            if self.learner_team is not None:
                # local: it loads the compiled network (0.06 s), needed only here
                from evbots.game.thinking import Thinkers

                # Learner robots run "idle" inside (zeros), overwritten by the actions. The
                # controllers take the generators before the first sensing (as in
                # play_matches), so a game here is the game play_matches plays.
                robot_ctrl = np.zeros((self.n_games, self.stepper.n_robots), dtype=np.int64)
                robot_ctrl[self._rows, self.learner] = 1
                self._thinkers = Thinkers([self.opponent, CONTROLLERS["idle"]], robot_ctrl,
                                          rngs, self.max_steps, self.stepper.params,
                                          reference=self.stepper.reference,
                                          n_inputs=self.stepper.n_inputs)
            obs = self.stepper.reset(pls, rngs)
        else:
            games = np.asarray(games, dtype=np.int64)
            obs = self.stepper.reset(pls, seeds, games=games)
            if self._thinkers is not None:
                self._thinkers.reset_games(games, self.stepper.rngs)
        if self.shaping > 0.0:
            self._f1 = self._mode1()
        return obs

    def learner_view(self, obs: np.ndarray) -> np.ndarray:
        """The learners' rows of ``obs``: ``(G, 2, n_inputs)`` (or ``(G, 4, n_inputs)``), a
        copy."""
        if self.learner_team is None:
            return obs.copy()
        return obs[self._rows, self.learner]

    def step(self, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, StepOutcome]:
        """One step; ``actions (G, n_learners, 2)`` already checked by the caller.

        Returns:
            observations ``(G, 4, n_inputs)`` (the stepper's buffer), rewards ``(G, 2)`` per
            team, the step's outcome.
        """
        st = self.stepper
        if self._thinkers is not None:
            commands = self._thinkers.act(st.inputs, st.active, st.steps)
        else:
            commands = self._commands
        commands[self._rows, self.learner] = actions
        obs, out = st.step(commands)
        assert out is not None  # outcome=True (the default) gives the step's outcome
        rewards = np.zeros((self.n_games, 2))
        won = out.ended & (out.winner >= 0)
        if won.any():
            w = out.winner[won].astype(np.int64)
            rewards[won, w] = 1.0
            rewards[won, 1 - w] = -1.0
        if self.shaping > 0.0:
            f1 = self._mode1()
            rewards += self.shaping * (f1 - self._f1)
            self._f1 = f1
        return obs, rewards, out
