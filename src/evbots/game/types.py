"""The contract between evolution and the game engine (dissertation 5.1, 5.3.2).

Evolution never plays a game itself: it builds a batch of G games that share one world and
one initial :class:`~evbots.worlds.Placement` (one set of initial positions per tournament,
dissertation 5.3.2), hands it to an injected :data:`PlayFn`, and reads back a :class:`GameResults`.

=================  ==============  ========================================================
argument / field   shape, dtype    meaning
=================  ==============  ========================================================
``networks``       sequence        the population; ``red_net``/``green_net`` index into it
``world``          World           the maze every game of the batch is played in
``placement``      Placement       robots (4, 3) in move order [red0, green0, red1, green1],
                                   goals (2, 2) red then green; shared by every game
``red_net``        (G,) int64      network driving both red robots of game g
``green_net``      (G,) int64      network driving both green robots of game g
``max_steps``      int             draw at this many steps (220 in training, 5.6)
``seeds``          (G,) uint64     game g's own seed (noise, random controllers); derived
                                   from (run seed, generation, tournament, game id) only
``options``        GameOptions     motion model and noise levels (keyword, docs/motion.md)
-----------------  --------------  --------------------------------------------------------
``winner``         (G,) int8       -1 draw, 0 red won, 1 green won
``steps``          (G,) int32      steps played (``max_steps`` for a draw)
``displacement``   (G, 2) float64  per team (0 red, 1 green): the largest distance any robot
                                   of the team reached from its own start (d of eq 5.3)
``immobilised``    (G, 2) bool     any robot of the team immobilised (docs/motion.md)
``out_of_range``   (G, 2) float64  fraction of the team's robot-steps with an out-of-range
                                   wheel command (m of eq 5.2)
``out_of_range_graded`` (G, 2)     mean over the team's robot-steps and both wheels of
                  float64          ``1 - 1/max(1, |command|)``: 0 in range, 0.5 at twice the
                                   range, towards 1 far out (the graded m reading)
``blocked_share``  (G, 2) float64  fraction of the team's robot-steps that were blocked
                                   (the "stuck by any means" reading of s, 5.2)
``max_abs_command`` (G, 2)         largest |raw wheel command| of the team in the game
                  float64          (a diagnostic, 7.3.1)
``cells``          (G, 2) int64    distinct 6-inch cells (``floor(x/6), floor(y/6)``, grid
                                   anchored at the world origin) that the centres of the
                                   team's two robots occupied over the game, start cells
                                   included, a cell both robots crossed once (the ground
                                   covered; ``fitness.displacement = "coverage"``)
``closest_goal``   (G, 2) float64  the smallest distance from the centre of a robot of the
                  or None          team to the centre of the goal it must capture (the
                                   opponent's) over the game, the start included
                                   (:func:`goal_distance`; ``fitness.displacement =
                                   "approach"``); None from an engine that does not
                                   measure it (not zeros: 0 would read as a capture)
``activity_min``   (G, 2, K)       only when asked for (``activity=True``, below): the
``activity_max``   float64 or None smallest / largest output of each neuron of the team's
                                   network over its robot-steps (K = the most neurons of
                                   the batch's networks; +inf / -inf past a network's end;
                                   :mod:`evbots.networks.activity`, 7.3.4)
=================  ==============  ========================================================

An engine whose capabilities say ``per_game_placements`` (:class:`EngineCapabilities`, as
:data:`evbots.game.engine.play_games`'s do) also takes a ``placement`` whose robots are
``(G, 4, 3)`` and goals ``(G, 2, 2)``, game g starting from row g: :func:`play_batches`
then plays several batches in one call. A plain function declares nothing
(:func:`capabilities_of`) and is played batch by batch.

An engine asked for activity records (``play_fn(..., activity=True)``, sent by
:func:`play_batch` only for a batch with ``record_activity``) must fill ``activity_min`` and
``activity_max``; engines that cannot need not take the keyword.

Teams are homogeneous (5.3.3): one network is copied onto both robots of a team.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Literal, Protocol, TypeGuard, get_args, runtime_checkable

import numpy as np

from evbots.limits import check_max_steps
from evbots.tasks import MAX_ROBOTS_PER_TEAM

if TYPE_CHECKING:
    from evbots.worlds import Placement, World

__all__ = [
    "DRAW",
    "COVERAGE_CELL",
    "cell_code",
    "team_of_robot",
    "robot_goal_distance",
    "goal_distance",
    "RED",
    "GREEN",
    "MotionModel",
    "is_motion_model",
    "Precision",
    "is_precision",
    "GameOptions",
    "GameBatch",
    "GameResults",
    "GameResultsError",
    "PlayFn",
    "Engine",
    "EngineCapabilities",
    "NO_CAPABILITIES",
    "capabilities_of",
    "play_batch",
    "play_batches",
]

#: ``GameResults.winner`` codes; team index 0 is red, 1 is green.
DRAW, RED, GREEN = -1, 0, 1

MotionModel = Literal["nelson2003", "exact"]
#: The engine's arithmetic (docs/speed.md, "Fast precision").
Precision = Literal["exact", "fast"]


def is_motion_model(name: str) -> TypeGuard[MotionModel]:
    """Whether ``name`` (a command-line value, say) names one of the motion models."""
    return name in get_args(MotionModel)


def is_precision(name: str) -> TypeGuard[Precision]:
    """Whether ``name`` (a command-line value, say) names one of the precisions."""
    return name in get_args(Precision)


class GameResultsError(ValueError):
    """A game engine returned results of the wrong shape, dtype or range."""


@dataclass(frozen=True)
class GameOptions:
    """Simulation options of a batch that are not part of a game's identity (docs/motion.md).

    Attributes:
        motion_model: ``nelson2003`` (eq 4.2, default) or ``exact`` (exact arc).
        sensor_noise: standard deviation of the multiplicative Gaussian noise on every
            sensor reading (0 = none, 0.15 in transfer tests, 5.7).
        motor_noise: the same on every wheel command.
        precision: ``exact`` (default: float64, the reference's numbers bit for bit) or
            ``fast`` (float32 networks, fast-math kernels, the fused engine only; not
            bit-reproducible across processors or against the reference; docs/speed.md,
            "Fast precision").
        task: the task played (:mod:`evbots.tasks`, docs/tasks.md): ``ctf`` (Capture the
            Flag, default), ``sound`` (homing on sound, 7.3.3: 4 sound inputs after the
            150 video inputs, the sensor noise on them too), ``forage`` (group foraging,
            7.3.3: food eaten on contact, a food block of 30 inputs after the 150),
            ``flock`` (flocking, 7.3.3) or ``ctf-stall`` (Capture the Flag with a stall
            input after the 150: 1.0 when the robot's last move was blocked, no sensor
            noise on it) or ``ctf-trail`` (``ctf-stall`` with three trail-memory inputs
            before the stall input); checked by the engine.
    """

    motion_model: MotionModel = "nelson2003"
    sensor_noise: float = 0.0
    motor_noise: float = 0.0
    precision: Precision = "exact"
    task: str = "ctf"

    def __post_init__(self) -> None:
        if self.precision not in ("exact", "fast"):
            raise ValueError(f"precision must be 'exact' or 'fast', got {self.precision!r}")
        if not isinstance(self.task, str):
            raise ValueError(f"task must be a task name, got {self.task!r}")


@dataclass(frozen=True, eq=False)
class GameBatch:
    """G games in one world from one shared placement (one tournament, dissertation 5.3.2)."""

    world: World
    placement: Placement
    red_net: np.ndarray
    green_net: np.ndarray
    seeds: np.ndarray
    max_steps: int
    options: GameOptions = field(default_factory=GameOptions)
    record_activity: bool = False
    """Ask the engine for neuron activity records (``mutation.protect_inactive``, 7.3.4)."""
    record_commands: bool = False
    """Ask the engine for every robot-step's raw wheel commands (``GameResults.commands``):
    the sensor probe reads the fittest network's from them instead of playing its games
    again (:mod:`evbots.evolution.diagnostics`)."""

    def __post_init__(self) -> None:
        for name, dtype in (("red_net", np.int64), ("green_net", np.int64),
                            ("seeds", np.uint64)):
            a = np.ascontiguousarray(getattr(self, name), dtype=dtype)
            a.flags.writeable = False
            object.__setattr__(self, name, a)
        g = self.red_net.shape
        if len(g) != 1 or self.green_net.shape != g or self.seeds.shape != g:
            raise ValueError("red_net, green_net and seeds must be 1-d of one length, got "
                             f"{self.red_net.shape}, {self.green_net.shape}, {self.seeds.shape}")
        object.__setattr__(self, "max_steps", check_max_steps(self.max_steps))

    @property
    def n_games(self) -> int:
        return int(self.red_net.shape[0])


#: Fields of :class:`GameResults` an engine may leave out (then zeros).
_OPTIONAL_ZERO = ("out_of_range_graded", "blocked_share", "max_abs_command", "cells")
#: Their default: None, replaced by zeros in ``GameResults.__post_init__``.
_FILLED_IN: Any = None
#: Side of the cells of ``GameResults.cells`` in inches (as ``evaluation.search.coverage``).
COVERAGE_CELL = 6.0


@dataclass(frozen=True, eq=False)
class GameResults:
    """Per-game outcomes of one batch (dissertation 5.1). Arrays are validated and read-only."""

    winner: np.ndarray
    steps: np.ndarray
    displacement: np.ndarray
    immobilised: np.ndarray
    out_of_range: np.ndarray
    # the four of _OPTIONAL_ZERO may be left out: __post_init__ fills in zeros, so each
    # holds an array once the results exist (the default's Any says so to the checker)
    out_of_range_graded: np.ndarray = _FILLED_IN
    blocked_share: np.ndarray = _FILLED_IN
    max_abs_command: np.ndarray = _FILLED_IN
    cells: np.ndarray = _FILLED_IN
    closest_goal: np.ndarray | None = None
    """``(G, 2)`` the team's closest approach to the goal it must capture (module
    docstring), or None: not measured (an engine that predates it, a test's fake)."""
    activity_min: np.ndarray | None = None
    activity_max: np.ndarray | None = None
    commands: np.ndarray | None = None
    """``(G, T, 4, 2)`` raw wheel commands of every robot-step (rows past a game's end
    zeros) when the batch asked for them (``GameBatch.record_commands``), else None."""
    food_eaten: np.ndarray | None = None
    """``(G, 2)`` int64 the food items each team ate, the team scores of the foraging task
    (docs/tasks.md), else None."""
    food: np.ndarray | None = None
    """``(G, F, 2)`` the foraging task's food items (their places), else None."""
    food_eaten_at: np.ndarray | None = None
    """``(G, F)`` int32 the step each item was eaten at (0: not eaten), else None."""
    visited: np.ndarray | None = None
    """``(G, 2, nx · ny)`` bool: the 6-inch cells (:func:`cell_code`) the centres of each
    team's robots occupied over the game, start cells included (``cells`` counts them),
    or None: not kept (an engine that predates it, a test's fake)."""

    def __post_init__(self) -> None:
        spec: dict[str, Any] = {"winner": np.int8, "steps": np.int32,
                                "displacement": np.float64, "immobilised": np.bool_,
                                "out_of_range": np.float64, "out_of_range_graded": np.float64,
                                "blocked_share": np.float64, "max_abs_command": np.float64,
                                "cells": np.int64}
        for name in _OPTIONAL_ZERO:  # engines that do not measure them report zeros
            if getattr(self, name) is None:
                object.__setattr__(self, name, np.zeros(np.shape(self.out_of_range)))
        for name, dtype in spec.items():
            a = np.ascontiguousarray(getattr(self, name), dtype=dtype)
            a.flags.writeable = False
            object.__setattr__(self, name, a)
        g = self.winner.shape[0] if self.winner.ndim == 1 else -1
        if g < 0 or self.steps.shape != (g,):
            raise GameResultsError(f"winner and steps must be (G,), got {self.winner.shape}, "
                                   f"{self.steps.shape}")
        for name in ("displacement", "immobilised", "out_of_range", *_OPTIONAL_ZERO):
            if getattr(self, name).shape != (g, 2):
                raise GameResultsError(f"{name} must be ({g}, 2), got "
                                       f"{getattr(self, name).shape}")
        if np.any((self.winner < DRAW) | (self.winner > GREEN)):
            raise GameResultsError("winner must be -1 (draw), 0 (red) or 1 (green)")
        if not np.all(np.isfinite(self.displacement)) or np.any(self.displacement < 0):
            raise GameResultsError("displacement must be finite and >= 0")
        for name in ("out_of_range", "out_of_range_graded", "blocked_share"):
            a = getattr(self, name)
            if np.any(~((a >= 0) & (a <= 1))):
                raise GameResultsError(f"{name} must be a fraction in [0, 1]")
        if np.any(~(self.max_abs_command >= 0)):
            raise GameResultsError("max_abs_command must be >= 0 (not NaN)")
        if np.any(self.cells < 0):
            raise GameResultsError("cells must be >= 0")
        self._check_closest_goal(g)
        self._check_activity(g)
        if self.food_eaten is not None:
            f = np.ascontiguousarray(self.food_eaten, dtype=np.int64)
            if f.shape != (g, 2) or np.any(f < 0):
                raise GameResultsError(f"food_eaten must be ({g}, 2) counts >= 0, got "
                                       f"{f.shape}")
            f.flags.writeable = False
            object.__setattr__(self, "food_eaten", f)
        if self.visited is not None:
            v = np.ascontiguousarray(self.visited, dtype=np.bool_)
            if v.ndim != 3 or v.shape[:2] != (g, 2):
                raise GameResultsError(f"visited must be ({g}, 2, cells), got {v.shape}")
            v.flags.writeable = False
            object.__setattr__(self, "visited", v)
        if self.commands is not None:
            c = np.ascontiguousarray(self.commands, dtype=np.float64)
            # robots: 4, or two teams of a task's size (docs/tasks.md)
            if c.ndim != 4 or c.shape[0] != g or c.shape[3] != 2 or c.shape[2] % 2 \
                    or not 2 <= c.shape[2] <= 2 * MAX_ROBOTS_PER_TEAM:
                raise GameResultsError(f"commands must be ({g}, T, 4, 2), got {c.shape}")
            c.flags.writeable = False
            object.__setattr__(self, "commands", c)

    def _check_closest_goal(self, g: int) -> None:
        if self.closest_goal is None:
            return
        a = np.ascontiguousarray(self.closest_goal, dtype=np.float64)
        if a.shape != (g, 2):
            raise GameResultsError(f"closest_goal must be ({g}, 2), got {a.shape}")
        if not np.all(np.isfinite(a)) or np.any(a < 0):
            raise GameResultsError("closest_goal must be finite and >= 0")
        a.flags.writeable = False
        object.__setattr__(self, "closest_goal", a)

    def _check_activity(self, g: int) -> None:
        lo, hi = self.activity_min, self.activity_max
        if lo is None and hi is None:
            return
        if lo is None or hi is None:
            raise GameResultsError("activity_min and activity_max come together")
        lo = np.ascontiguousarray(lo, dtype=np.float64)
        hi = np.ascontiguousarray(hi, dtype=np.float64)
        if lo.ndim != 3 or lo.shape[:2] != (g, 2) or hi.shape != lo.shape:
            raise GameResultsError(f"activity_min and activity_max must be ({g}, 2, K), got "
                                   f"{lo.shape}, {hi.shape}")
        if np.isnan(lo).any() or np.isnan(hi).any():
            raise GameResultsError("activity records must not be NaN")
        for name, a in (("activity_min", lo), ("activity_max", hi)):
            a.flags.writeable = False
            object.__setattr__(self, name, a)

    @property
    def n_games(self) -> int:
        return int(self.winner.shape[0])


class PlayFn(Protocol):
    """A game engine: play every game of a batch and return its :class:`GameResults`.

    Must be a pure function of its arguments: game g's outcome depends only on the two
    networks, the world, the placement, ``max_steps``, ``seeds[g]`` and ``options``, never on
    G, the order of the games, threads or processes (docs/limits.md).

    Any such callable will do (a plain function included); an engine that can do more says
    so in its :class:`EngineCapabilities` (:class:`Engine`, :func:`capabilities_of`).
    """

    def __call__(self, networks: Sequence[Any], world: World, placement: Placement,
                 red_net: np.ndarray, green_net: np.ndarray, max_steps: int,
                 seeds: np.ndarray, *, options: GameOptions = ...) -> GameResults: ...


@dataclass(frozen=True)
class EngineCapabilities:
    """What an engine can do beyond the :class:`PlayFn` contract; the defaults are what a
    plain function offers: nothing more (docs/architecture.md, the engine)."""

    records_commands: bool = False
    """It takes ``commands=True`` and returns every robot-step's raw wheel commands
    (``GameResults.commands``; asked for by ``GameBatch.record_commands``)."""
    per_game_placements: bool = False
    """It takes a ``placement`` with robots ``(G, 4, 3)`` and goals ``(G, 2, 2)``, game g
    starting from row g, so :func:`play_batches` plays several batches in one call."""
    sensor_probe: Callable[..., tuple[int, int]] | None = None
    """The probe that measures the sensor dependence of its games
    (:class:`evbots.evolution.diagnostics.SensorProbe`), or None: not measured. With
    ``records_commands`` it also takes ``results=``, the batch's results with their
    commands, and need not play the games again."""


#: The capabilities of an engine that declares none.
NO_CAPABILITIES = EngineCapabilities()


@runtime_checkable
class Engine(PlayFn, Protocol):
    """A :class:`PlayFn` that declares its :class:`EngineCapabilities`, as the compiled
    engine :data:`evbots.game.engine.play_games` does."""

    capabilities: EngineCapabilities


def capabilities_of(play_fn: PlayFn) -> EngineCapabilities:
    """What ``play_fn`` can do: its ``capabilities`` when it is an :class:`Engine`, else
    :data:`NO_CAPABILITIES` (a plain function)."""
    caps = getattr(play_fn, "capabilities", None)
    if caps is None:
        return NO_CAPABILITIES
    if not isinstance(caps, EngineCapabilities):
        raise TypeError(f"the game engine's capabilities must be EngineCapabilities, got "
                        f"{type(caps).__name__}")
    return caps


def play_batch(play_fn: PlayFn, networks: Sequence[Any], batch: GameBatch) -> GameResults:
    """Play ``batch`` with ``play_fn`` and check the answer's shape against the batch."""
    extra: dict[str, bool] = {"activity": True} if batch.record_activity else {}
    if batch.record_commands:
        extra["commands"] = True
    res = play_fn(networks, batch.world, batch.placement, batch.red_net, batch.green_net,
                  batch.max_steps, batch.seeds, options=batch.options, **extra)
    if not isinstance(res, GameResults):
        raise GameResultsError(f"the game engine returned {type(res).__name__}, "
                               "not GameResults")
    if res.n_games != batch.n_games:
        raise GameResultsError(f"the game engine returned {res.n_games} results for "
                               f"{batch.n_games} games")
    if batch.record_activity and res.activity_min is None:
        raise GameResultsError("the game engine returned no neuron activity records "
                               "(activity-based protection needs an engine that records "
                               "them, such as evbots.game.engine.play_games)")
    if batch.record_commands and res.commands is None:
        raise GameResultsError("the game engine returned no commands (the batch asked "
                               "for them: record_commands)")
    return res


def play_batches(play_fn: PlayFn, networks: Sequence[Any],
                 batches: Sequence[GameBatch]) -> list[GameResults]:
    """Play ``batches`` (a generation's tournaments) and return each one's results, as
    ``[play_batch(play_fn, networks, b) for b in batches]`` does, in fewer engine calls:
    batches with the same world object, ``max_steps``, options and record flags are played
    in one call when the engine takes per-game placements (its capabilities'
    ``per_game_placements``: :func:`capabilities_of`), and
    the answer is cut back per batch. One call lets the engine fill its work across the
    tournaments (the fused kernel's 8-lane blocks hold more robots of one network:
    :mod:`evbots.game.order`, docs/speed.md); the numbers are the same, as a game depends
    only on its own networks, placement, seed and options (:class:`PlayFn`)."""
    if not capabilities_of(play_fn).per_game_placements or len(batches) < 2:
        return [play_batch(play_fn, networks, b) for b in batches]
    groups: dict[tuple, list[int]] = {}
    for i, b in enumerate(batches):
        key = (id(b.world), b.max_steps, b.options, b.record_activity, b.record_commands)
        groups.setdefault(key, []).append(i)
    out: dict[int, GameResults] = {}  # by batch index; every index lies in one group
    for idx in groups.values():
        part = [batches[i] for i in idx]
        if len(part) == 1:
            out[idx[0]] = play_batch(play_fn, networks, part[0])
            continue
        res = play_batch(play_fn, networks, _merged(part))
        a = 0
        for i, b in zip(idx, part, strict=True):
            out[i] = _cut(res, a, a + b.n_games, _activity_width(networks, b, res))
            a += b.n_games
    return [out[i] for i in range(len(batches))]


def _merged(batches: Sequence[GameBatch]) -> GameBatch:
    """One batch of the games of ``batches`` (compatible), each from its own placement."""
    # local: it loads Numba (1 s), needed only here
    from evbots.worlds.placement import Placement

    first = batches[0]
    robots = np.concatenate([np.broadcast_to(b.placement.robots, (b.n_games, 4, 3))
                             for b in batches])
    goals = np.concatenate([np.broadcast_to(b.placement.goals, (b.n_games, 2, 2))
                            for b in batches])
    return GameBatch(world=first.world, placement=Placement(robots=robots, goals=goals),
                     red_net=np.concatenate([b.red_net for b in batches]),
                     green_net=np.concatenate([b.green_net for b in batches]),
                     seeds=np.concatenate([b.seeds for b in batches]),
                     max_steps=first.max_steps, options=first.options,
                     record_activity=first.record_activity,
                     record_commands=first.record_commands)


def _activity_width(networks: Sequence[Any], batch: GameBatch, res: GameResults) -> int:
    """K of ``batch``'s own activity records: the most neurons of its networks."""
    if res.activity_min is None:
        return 0
    used = np.unique(np.concatenate([batch.red_net, batch.green_net]))
    return max(int(getattr(networks[int(c)], "n_neurons", 0)) for c in used)


def _cut(res: GameResults, a: int, b: int, width: int) -> GameResults:
    """Games ``a .. b - 1`` of ``res`` (activity records ``width`` neurons wide)."""
    fields: dict[str, Any] = {}
    for f in dataclasses.fields(res):
        v = getattr(res, f.name)
        if v is not None:
            v = v[a:b, :, :width] if f.name in ("activity_min", "activity_max") else v[a:b]
        fields[f.name] = v
    return GameResults(**fields)


def team_of_robot(n_robots: int) -> np.ndarray:
    """int64 ``(n_robots,)``: the team of each robot in the move order, ``k % 2`` (0 red,
    1 green): red0, green0, red1, green1, ... in Capture the Flag's 4 robots and in two
    teams of a task's size (docs/tasks.md)."""
    return np.arange(n_robots) % 2


def cover_grid(width: float, height: float) -> tuple[int, int]:
    """``(nx, ny)``: the 6-inch cells of :func:`cell_code`'s grid over a world ``width`` x
    ``height`` inches, its far edges included (a centre on them stays inside)."""
    return (int(np.floor(width / COVERAGE_CELL)) + 1, int(np.floor(height / COVERAGE_CELL)) + 1)


def cell_code(x: np.ndarray, y: np.ndarray, nx: int, ny: int) -> np.ndarray:
    """int64 index ``i * ny + j`` of the 6-inch cell ``(i, j) = (floor(x / 6), floor(y /
    6))`` of each centre (grid anchored at the world origin, as
    :func:`evbots.evaluation.search.coverage`), clipped to the ``nx`` x ``ny`` grid of the
    world's extent (a centre never leaves it)."""
    i = np.clip(np.floor(x / COVERAGE_CELL).astype(np.int64), 0, nx - 1)
    j = np.clip(np.floor(y / COVERAGE_CELL).astype(np.int64), 0, ny - 1)
    return i * ny + j


def robot_goal_distance(robots: np.ndarray, goals: np.ndarray) -> np.ndarray:
    """``(..., 4)`` distance from the centre of each robot (``robots (..., 4, 3)`` in the
    move order red0, green0, red1, green1) to the centre of the goal it must capture, the
    opponent's (``goals (..., 2, 2)`` red then green: robot k's is ``goals[..., 1 - k %
    2]``), as ``np.hypot(x - gx, y - gy)``: the one definition of the measure that the
    step rules (:func:`evbots.game.step_rules.advance_game`) repeat per robot."""
    robots = np.asarray(robots, dtype=np.float64)
    opponent = 1 - np.arange(robots.shape[-2]) % 2  # [1, 0, 1, 0, ...]
    target = np.asarray(goals, dtype=np.float64)[..., opponent, :]
    return np.hypot(robots[..., 0] - target[..., 0], robots[..., 1] - target[..., 1])


def goal_distance(robots: np.ndarray, goals: np.ndarray) -> np.ndarray:
    """``(..., 2)`` per team (0 red, 1 green) the smaller of its two robots'
    :func:`robot_goal_distance`: at a placement, the start distance r_start of
    ``fitness.displacement = "approach"`` (the engine's ``GameResults.closest_goal`` is
    its smallest value over the game)."""
    d = robot_goal_distance(robots, goals)
    return d.reshape(*d.shape[:-1], -1, 2).min(axis=-2)  # robots (R, 2): team min
