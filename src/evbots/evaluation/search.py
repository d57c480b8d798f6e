"""Does a team search? Homing, coverage and what blocks it, for both teams of recorded
games (docs/diagnostics.md#search, #blocked-by; dissertation 6.1, 5.6, 4.3).

Measures of how a team goes and finds the opponent's goal, computed from the engine's
record of real games (:class:`~evbots.game.engine.GameRecord`: poses, commands, blocked
flags, and the inputs its controllers received), all games at once with NumPy, no loop
over steps:

``homing_steps``   per won game: the steps from the team's **first sight** of the
                   opponent goal to its capture, both counted. First sight is the first
                   step whose inputs show the opponent goal to either of the team's robots
                   (any of its 30 opponent-goal inputs, 120-149 of the team view, below
                   1.0); the capture is the game's last step. With steps numbered from 1,
                   a team that first sees the goal at step k and captures it at step m
                   homes for ``m - k + 1`` steps. A won game in which the team never saw
                   the goal has none (it is left out of the median and counted apart).
``coverage_100``   per game: the distinct 6-inch cells the team's robots occupy in the
                   first 100 steps, the **union of both robots** (a cell two robots cross
                   counts once): the cells of their centres at the start and after each
                   of steps 1-100 (a game that ends earlier contributes its final cells).
                   The grid is anchored at the world's origin, the corner ``(0, 0)`` of
                   cell (0, 0): cell ``(floor(x / 6), floor(y / 6))`` with x, y in inches.
``blocked_by``     per game and team: its blocked robot-steps (``GameRecord.blocked``)
                   by what blocked them, ``wall`` / ``teammate`` / ``opponent`` / ``goal``,
                   and by phase, ``searching`` (before the team's first sight) or
                   ``homing`` (from first sight on). The record does not say what blocked
                   a move, so the engine's collision rule is re-tested on it
                   (:mod:`evbots.simulation.collisions`, dissertation 4.3; docs/motion.md):
                   a blocked robot stays where it was, and the move that blocked it is the
                   first of its tries (step lengths dt, dt/2, ...) no longer than one cell;
                   that try's disc is tested against the robots as the mover saw them
                   (those earlier in the move order after their move, later ones before
                   theirs), both goals (a robot collides with its own; the opponent's it
                   captures first) and the wall cells, with the engine's strict
                   inequalities. An overlap with an opponent counts first, then a
                   teammate, a goal, a wall; a try that overlaps nothing is
                   ``unexplained`` (none without motor noise: the record holds the raw
                   commands, before the noise the motors got).
``blocked_streaks`` per team: the lengths of its robots' runs of consecutive blocked
                   steps (a run cut by the game's end counted as far as it went).

:func:`summarise` takes the medians (homing over the team's won games with a sight;
coverage over all games) beside the team's ``blocked_share``; :func:`blocked_by_shares`
the blocked_by counts as shares of the team's robot-steps. :func:`search_diagnostics`
plays the chapter-6 evaluation games of a controller against an opponent and returns them
for both teams (``evbots diagnose`` reports the same, from the same games).
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from evbots.evaluation.tournament import evaluation_games, resolve
from evbots.game.types import COVERAGE_CELL, team_of_robot
from evbots.limits import check_max_steps
from evbots.simulation.params import SimParams

__all__ = ["BLOCKERS", "COVERAGE_STEPS", "COVERAGE_CELL", "OPPONENT_GOAL", "PHASES",
           "RECORD_CHUNK", "MoveRule", "SearchAccumulator", "blocked_by", "blocked_by_shares",
           "blocked_streaks", "first_sight", "homing_steps", "coverage", "last_tries",
           "recorded_chunks", "summarise", "search_diagnostics"]

#: Steps of the coverage window.
COVERAGE_STEPS = 100
#: The opponent-goal block of a robot's 150 team-view inputs.
OPPONENT_GOAL = slice(120, 150)
#: Games recorded at a time with their inputs (about 77 MB of inputs at 400 steps).
RECORD_CHUNK = 40
#: What blocked a move: the last axis of :func:`blocked_by`.
BLOCKERS = ("wall", "teammate", "opponent", "goal", "unexplained")
#: Before / from the team's first sight of the opponent goal: the phase axis.
PHASES = ("searching", "homing")


def first_sight(inputs: np.ndarray, steps: np.ndarray) -> np.ndarray:
    """int64 ``(G, 2)``: per game and team, the first step index (0-based) whose inputs
    show the opponent goal to either of the team's robots, or -1 (never, within the
    game's ``steps``).

    Args:
        inputs: ``(G, T, 4, n)`` recorded team-view inputs (n = 150), or ``(G, T, 4)`` bool
            "opponent goal seen" flags already reduced.
        steps: ``(G,)`` steps played.
    """
    seen = inputs if inputs.ndim == 3 else \
        np.asarray((inputs[..., OPPONENT_GOAL] < 1.0).any(axis=3))
    g, t = seen.shape[:2]
    alive = np.arange(t)[None, :] < np.asarray(steps)[:, None]
    out = np.full((g, 2), -1, dtype=np.int64)
    for k in (0, 1):
        team = seen[:, :, team_of_robot(seen.shape[2]) == k].any(axis=2) & alive
        hit = team.any(axis=1)
        out[hit, k] = team[hit].argmax(axis=1)
    return out


def homing_steps(sight: np.ndarray, steps: np.ndarray, winner: np.ndarray) -> np.ndarray:
    """float64 ``(G, 2)``: per game and team, ``steps - first sight`` (the steps from first
    sight to capture, both counted) for the winning team when it saw the goal, NaN for the
    others (a loser, a draw, a win without a sight)."""
    steps = np.asarray(steps, dtype=np.int64)
    winner = np.asarray(winner, dtype=np.int64)
    won = winner[:, None] == np.arange(2)[None, :]
    ok = won & (sight >= 0)
    return np.where(ok, steps[:, None] - sight, np.nan).astype(np.float64)


def coverage(poses: np.ndarray, n_steps: int = COVERAGE_STEPS,
             cell: float = COVERAGE_CELL) -> np.ndarray:
    """int64 ``(G, 2)``: per game and team, the distinct ``cell``-inch cells (grid anchored
    at the world origin) of the team's two robot centres over pose rows ``0 .. n_steps``
    (the start and after each of the first ``n_steps`` steps; a record's rows past a
    game's end repeat its final poses)."""
    rows = poses[:, :n_steps + 1, :, :2]
    ij = np.floor(rows / cell).astype(np.int64)
    # one integer per cell (worlds are far smaller than 2**20 cells on a side)
    code = (ij[..., 0] << 20) + ij[..., 1]  # (G, R, 4)
    out = np.empty((poses.shape[0], 2), dtype=np.int64)
    for k in (0, 1):
        mine = team_of_robot(code.shape[2]) == k
        c = np.sort(code[:, :, mine].reshape(poses.shape[0], -1), axis=1)
        out[:, k] = 1 + (np.diff(c, axis=1) != 0).sum(axis=1)
    return out


@dataclass(frozen=True)
class MoveRule:
    """What the engine's collision rule needs of a world: its ``walls`` (``walls[j, i]``),
    ``cell`` size (inches), the motion ``model`` (``nelson2003`` or ``exact``) and the
    robots' ``params`` (radii, speed, step length)."""

    walls: np.ndarray
    cell: float
    model: str = "nelson2003"
    params: SimParams = field(default_factory=SimParams)

    @classmethod
    def of(cls, world: Any, model: str = "nelson2003") -> MoveRule:
        return cls(np.asarray(world.walls, dtype=bool), float(world.cell_size), model)


def last_tries(x: np.ndarray, y: np.ndarray, heading: np.ndarray, commands: np.ndarray,
               rule: MoveRule) -> tuple[np.ndarray, np.ndarray]:
    """``(x, y)`` of the move a blocked robot tried last: the first of step lengths
    ``dt, dt/2, ...`` whose displacement is at most one cell (the halving of
    :func:`~evbots.simulation.collisions.move_robot`, ``MAX_HALVINGS`` at most), for
    robots at ``x, y, heading`` (``(N,)``) with raw ``commands (N, 2)`` (clipped here,
    NaN as 0); the displacement of :func:`~evbots.simulation.motion.pose_delta_reference`,
    in NumPy."""
    # local: they load Numba (1 s), needed only here
    from evbots.simulation.collisions import MAX_HALVINGS
    from evbots.simulation.motion import model_code

    p = rule.params
    c = np.nan_to_num(np.asarray(commands, dtype=np.float64), nan=0.0)
    left, right = np.clip(c[:, 0], -1.0, 1.0), np.clip(c[:, 1], -1.0, 1.0)
    step = np.full(x.shape, float(p.dt))
    dx, dy = np.zeros_like(x), np.zeros_like(x)
    todo = np.ones(x.shape, dtype=bool)
    for _ in range(MAX_HALVINGS + 1):
        if not todo.any():
            break
        ex, ey, dist = _pose_delta(left[todo], right[todo], heading[todo], step[todo],
                                   model_code(rule.model), p)
        final = dist <= rule.cell
        at = np.flatnonzero(todo)[final]
        dx[at], dy[at] = ex[final], ey[final]
        todo[at] = False
        step[todo] *= 0.5
    return x + dx, y + dy


def _pose_delta(left: np.ndarray, right: np.ndarray, heading: np.ndarray, dt: np.ndarray,
                model: int, p: SimParams) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(dx, dy, distance)`` of eq 4.2 (``model`` 0) or the exact arc, elementwise."""
    ld, rd = left * p.v_max * dt, right * p.v_max * dt
    mean = 0.5 * (rd + ld)
    if model == 0:
        alpha = np.arcsin(np.clip((rd - ld) / p.wheel_base, -1.0, 1.0))
        direction, length = heading + alpha, mean
    else:
        half = 0.5 * (rd - ld) / p.wheel_base
        safe = np.where(half == 0.0, 1.0, half)
        length = np.where(half == 0.0, mean, mean * (np.sin(safe) / safe))
        direction = heading + half
    return length * np.cos(direction), length * np.sin(direction), np.abs(length)


def _disc_hits_walls(walls: np.ndarray, cell: float, x: np.ndarray, y: np.ndarray,
                     r: float) -> np.ndarray:
    """:func:`~evbots.simulation.geometry.disc_overlaps_walls` elementwise: any wall
    cell (cells outside the grid are walls) strictly closer than ``r`` to ``(x, y)``."""
    h, w = walls.shape
    m = int(np.floor(2 * r / cell)) + 2  # cells a disc's bounding box spans, at most
    i = np.floor((x - r) / cell).astype(np.int64)[:, None] + np.arange(m)  # (N, m)
    j = np.floor((y - r) / cell).astype(np.int64)[:, None] + np.arange(m)
    i_ok = i <= np.floor((x + r) / cell).astype(np.int64)[:, None]
    j_ok = j <= np.floor((y + r) / cell).astype(np.int64)[:, None]
    ddx = np.maximum(np.maximum(i * cell - x[:, None], 0.0), x[:, None] - (i * cell + cell))
    ddy = np.maximum(np.maximum(j * cell - y[:, None], 0.0), y[:, None] - (j * cell + cell))
    inside = (0 <= i[:, None, :]) & (i[:, None, :] < w) & (0 <= j[:, :, None]) & \
        (j[:, :, None] < h)
    wall = ~inside | walls[np.clip(j, 0, h - 1)[:, :, None], np.clip(i, 0, w - 1)[:, None, :]]
    near = ddx[:, None, :] ** 2 + ddy[:, :, None] ** 2 < r * r
    return (wall & near & i_ok[:, None, :] & j_ok[:, :, None]).any(axis=(1, 2))


def blocked_by(poses: np.ndarray, blocked: np.ndarray, commands: np.ndarray,
               goals: np.ndarray, sight: np.ndarray, steps: np.ndarray,
               rule: MoveRule) -> np.ndarray:
    """int64 ``(G, 2, 2, 5)``: per game, team, phase (:data:`PHASES`: 0 searching, 1
    homing) and blocker (:data:`BLOCKERS`: wall, teammate, opponent, goal,
    unexplained), the team's blocked robot-steps within the game's ``steps`` (module
    docstring).

    Args:
        poses: ``(G, T + 1, R, 3)``, blocked: ``(G, T, R)`` bool, commands: ``(G, T, R,
            2)`` raw, goals: ``(G, 2, 2)``, of the record; sight: ``(G, 2)`` of
            :func:`first_sight` (-1: never, so every blocked step searching); steps:
            ``(G,)`` steps played; rule: the world's :class:`MoveRule`.
    """
    g, t, n = blocked.shape
    alive = np.arange(t)[None, :, None] < np.asarray(steps)[:, None, None]
    gi, ti, ki = np.nonzero(blocked & alive)
    here = poses[gi, ti, ki]
    nx, ny = last_tries(here[:, 0], here[:, 1], here[:, 2], commands[gi, ti, ki], rule)
    r, gr = rule.params.robot_radius, rule.params.goal_radius
    k = np.arange(n)
    earlier = k[None, :] < ki[:, None]  # (N, R): moved before the mover, seen after
    seen = np.where(earlier[..., None], poses[gi, ti + 1, :, :2], poses[gi, ti, :, :2])
    hit = (nx[:, None] - seen[..., 0]) ** 2 + (ny[:, None] - seen[..., 1]) ** 2 < (2 * r) ** 2
    hit &= k[None, :] != ki[:, None]
    mate = k[None, :] % 2 == ki[:, None] % 2
    goal = ((nx[:, None] - goals[gi, :, 0]) ** 2 + (ny[:, None] - goals[gi, :, 1]) ** 2
            < (r + gr) ** 2).any(axis=1)
    wall = _disc_hits_walls(rule.walls, rule.cell, nx, ny, r)
    kind = np.select([(hit & ~mate).any(axis=1), (hit & mate).any(axis=1), goal, wall],
                     [2, 1, 3, 0], default=4)
    team = ki % 2
    first = np.asarray(sight)[gi, team]
    phase = ((first >= 0) & (ti >= first)).astype(np.int64)
    nb = len(BLOCKERS)
    code = ((gi * 2 + team) * 2 + phase) * nb + kind
    return np.bincount(code, minlength=g * 4 * nb).reshape(g, 2, 2, nb).astype(np.int64)


def blocked_streaks(blocked: np.ndarray, steps: np.ndarray) -> list[np.ndarray]:
    """[team 0's, team 1's] int64 lengths of every run of consecutive blocked steps of a
    robot within its game's ``steps`` (``blocked (G, T, R)``), in game, robot, step
    order."""
    g, t, n = blocked.shape
    alive = np.arange(t)[None, :, None] < np.asarray(steps)[:, None, None]
    b = np.moveaxis(blocked & alive, 2, 1).reshape(g * n, t).astype(np.int8)
    edge = np.diff(np.pad(b, ((0, 0), (1, 1))), axis=1)
    row, start = np.nonzero(edge == 1)
    _, end = np.nonzero(edge == -1)  # row-major: each run's end follows its start
    team = row % n % 2
    return [(end - start)[team == k].astype(np.int64) for k in (0, 1)]


def blocked_by_shares(counts: np.ndarray, robot_steps: int) -> dict[str, float]:
    """``{"wall", "teammate", "opponent", "goal", "unexplained", "searching", "homing"}``:
    a team's blocked robot-steps ``counts (2, 5)`` (phase, blocker; summed over games) by blocker
    and by phase, as shares of its ``robot_steps`` (each group sums to its
    ``blocked_share``)."""
    rs = max(int(robot_steps), 1)
    c = np.asarray(counts)
    by_kind = {name: int(c[:, i].sum()) / rs for i, name in enumerate(BLOCKERS)}
    return {**by_kind, **{name: int(c[i].sum()) / rs for i, name in enumerate(PHASES)}}


def summarise(homing: np.ndarray, cover: np.ndarray, blocked: np.ndarray,
              robot_steps: np.ndarray, winner: np.ndarray) -> list[dict[str, Any]]:
    """Per team (0, 1 of the columns), ``{"homing_steps", "homing_games", "wins_unseen",
    "coverage_100", "blocked_share"}``: the median homing over won games with a sight
    (None without one), their number, the won games without a sight, the median coverage
    over all games, and blocked robot-steps / robot-steps.

    Args:
        homing, cover: ``(G, 2)`` of :func:`homing_steps`, :func:`coverage`.
        blocked, robot_steps: ``(2,)`` totals per team.
        winner: ``(G,)``: 0, 1 or -1 (draw).
    """
    out = []
    for k in (0, 1):
        h = homing[:, k][~np.isnan(homing[:, k])]
        won = int((np.asarray(winner) == k).sum())
        out.append({"homing_steps": float(np.median(h)) if h.size else None,
                    "homing_games": int(h.size), "wins_unseen": won - int(h.size),
                    "coverage_100": float(np.median(cover[:, k])) if cover.size else None,
                    "blocked_share": float(blocked[k]) / max(int(robot_steps[k]), 1)})
    return out


def recorded_chunks(world: Any, robots: np.ndarray, goals: np.ndarray, seeds: np.ndarray,
                    focal_team: np.ndarray, controllers: Sequence[Any], max_steps: int,
                    options: Any = None, record_inputs: bool = True,
                    backend: str = "fast") -> Iterator[tuple[int, int, Any]]:
    """Play evaluation games recorded, :data:`RECORD_CHUNK` at a time: yields
    ``(a, b, out)`` for games ``a..b-1``, ``out`` the engine's
    :class:`~evbots.game.matches.Outcome` with its record (and the inputs, unless
    ``record_inputs`` is false). ``controllers[0]`` (CTRL) plays team ``focal_team[g]`` of
    game g, ``controllers[1]`` the other; the arrays are those of
    :func:`~evbots.evaluation.tournament.evaluation_games`. Chunks bound the record's
    memory (about 77 MB of inputs for 40 games of 400 steps)."""
    # local: it loads Numba (1 s), needed only here
    from evbots.game.engine import play_matches

    games = len(focal_team)
    red = np.asarray(focal_team, dtype=np.int64)
    for a in range(0, games, RECORD_CHUNK):
        b = min(games, a + RECORD_CHUNK)
        yield a, b, play_matches(world, robots[a:b], goals[a:b], controllers, red[a:b],
                                 1 - red[a:b], max_steps, seeds[a:b], options=options,
                                 record=True, record_inputs=record_inputs, backend=backend)


def search_diagnostics(ctrl: Any, against: Any = "kb", world: str = "test3",
                       pairs: int = 120, seed: int = 1, max_steps: int = 400,
                       options: Any = None) -> dict[str, Any]:
    """Homing, coverage and blocked share of CTRL and its opponent in the evaluation games
    (:mod:`evbots.evaluation.tournament`: position ``i`` of ``seed`` played twice, CTRL red
    in game ``2i`` and green in ``2i + 1``; with seed 1 the chapter-6 games).

    Args:
        ctrl, against: controller specs (``kb``, ``kb-table``, a network file, a run
            directory, ``python:...``) or controller objects.
        world: a world name or file; pairs: positions (games = 2 x pairs).
        seed: positions and game seeds; max_steps: the time limit.

    Returns:
        ``{"controller", "against", "world", "pairs", "games", "seed", "max_steps",
        "wins", "losses", "draws"`` (CTRL's), ``"controller_search": {...}, "against_search":
        {...}`` (each as :func:`summarise`), ``"controller_blocked_by": {...},
        "against_blocked_by": {...}}`` (each as
        :meth:`SearchAccumulator.blocked_by_summary`).

    Raises:
        ValueError: pairs below 1, a negative seed, ``max_steps`` out of 1..10 000
            (:func:`evbots.limits.check_max_steps`); ControllerError /
            WorldError from the specs.
    """
    # local: it loads Numba (1 s), needed only here
    from evbots.worlds import load_world

    if pairs < 1 or seed < 0:
        raise ValueError(f"need pairs >= 1 and seed >= 0, got {pairs}, {seed}")
    max_steps = check_max_steps(max_steps)
    focal, label = resolve(ctrl)
    opponent, opp_label = resolve(against)
    w = load_world(world)
    games = 2 * pairs
    robots, goals, seeds, focal_team = evaluation_games(w, world, pairs, seed)
    model = (options.motion_model if options is not None else "nelson2003")
    acc = SearchAccumulator(games, MoveRule.of(w, model))
    for a, b, out in recorded_chunks(w, robots, goals, seeds, focal_team, [focal, opponent],
                                     max_steps, options):
        acc.add(a, out.record, out.results, focal_team[a:b])
    ctrl_s, opp_s = acc.summary()
    ctrl_b, opp_b = acc.blocked_by_summary()
    wl = acc.winner_focal
    return {"controller": label, "against": opp_label, "world": world, "pairs": pairs,
            "games": games, "seed": seed, "max_steps": max_steps,
            "wins": int((wl == 1).sum()), "losses": int((wl == 0).sum()),
            "draws": int((wl < 0).sum()), "controller_search": ctrl_s,
            "against_search": opp_s, "controller_blocked_by": ctrl_b,
            "against_blocked_by": opp_b}


class SearchAccumulator:
    """Homing, coverage and blocked counts of CTRL (the *focal* side) and its opponent,
    gathered chunk by chunk from recorded games in which CTRL plays team ``focal_team[g]``
    (so the per-team columns are turned into CTRL / opponent columns). Given the world's
    :class:`MoveRule` (``rule``), it also gathers :func:`blocked_by` counts
    (``blocked_kinds (2, 2, 5)``: column, phase, blocker) and :func:`blocked_streaks`
    (``streaks``: per column, a list of arrays)."""

    def __init__(self, games: int, rule: MoveRule | None = None) -> None:
        self.rule = rule
        self.blocked_kinds = np.zeros((2, 2, len(BLOCKERS)), dtype=np.int64)
        self.streaks: list[list[np.ndarray]] = [[], []]
        self.homing_robot_steps = np.zeros(2, dtype=np.int64)
        self.homing = np.full((games, 2), np.nan)
        self.cover = np.zeros((games, 2), dtype=np.int64)
        self.blocked = np.zeros(2, dtype=np.int64)
        self.robot_steps = np.zeros(2, dtype=np.int64)
        # 1: CTRL won, 0: the opponent won, -1: draw
        self.winner_focal = np.full(games, -1, dtype=np.int64)

    def add(self, a: int, record: Any, results: Any, focal_team: np.ndarray) -> None:
        """Chunk of games ``a, a + 1, ...``: its record (with inputs) and results."""
        steps = np.asarray(results.steps, dtype=np.int64)
        winner = np.asarray(results.winner, dtype=np.int64)
        g, t = record.blocked.shape[:2]
        b = a + g
        sight = first_sight(record.inputs, steps)
        h = homing_steps(sight, steps, winner)
        c = coverage(record.poses, min(COVERAGE_STEPS, t))
        # column 0: CTRL's team, column 1: the opponent's
        rows = np.arange(g)
        ft = np.asarray(focal_team, dtype=np.int64)
        self.homing[a:b, 0], self.homing[a:b, 1] = h[rows, ft], h[rows, 1 - ft]
        self.cover[a:b, 0], self.cover[a:b, 1] = c[rows, ft], c[rows, 1 - ft]
        self.winner_focal[a:b] = np.where(winner < 0, -1, (winner == ft).astype(np.int64))
        alive = np.arange(t)[None, :] < steps[:, None]
        focal_robot = team_of_robot(record.blocked.shape[2])[None, :] == ft[:, None]
        for col, mine in ((0, focal_robot), (1, ~focal_robot)):
            mask = alive[:, :, None] & mine[:, None, :]
            self.blocked[col] += int((record.blocked & mask).sum())
            self.robot_steps[col] += int(mask.sum())
        if self.rule is not None:
            kinds = blocked_by(record.poses, record.blocked, record.commands, record.goals,
                               sight, steps, self.rule)
            self.blocked_kinds[0] += kinds[rows, ft].sum(axis=0)
            self.blocked_kinds[1] += kinds[rows, 1 - ft].sum(axis=0)
            # robot-steps from first sight on: the team's robots times the steps left
            per_team = record.blocked.shape[2] // 2
            homing = np.where(sight >= 0, steps[:, None] - sight, 0) * per_team
            self.homing_robot_steps[0] += int(homing[rows, ft].sum())
            self.homing_robot_steps[1] += int(homing[rows, 1 - ft].sum())
            for team in (0, 1):
                chosen = ft == team  # games in which CTRL is this team
                for col, games in ((0, chosen), (1, ~chosen)):
                    runs = blocked_streaks(record.blocked[games], steps[games])
                    self.streaks[col].append(runs[team])

    def summary(self) -> list[dict[str, Any]]:
        """[CTRL's, the opponent's] :func:`summarise` (CTRL's win is team 0 here)."""
        winner = np.where(self.winner_focal < 0, -1, 1 - self.winner_focal)
        return summarise(self.homing, self.cover, self.blocked, self.robot_steps, winner)

    def blocked_by_summary(self) -> list[dict[str, Any]]:
        """[CTRL's, the opponent's] :func:`blocked_by_shares`, with ``streak_median``: the
        median length of the side's blocked streaks (None without one),
        ``step_streak_median``: the median over its blocked robot-steps of the length of
        the streak each belongs to (long when a few pinned robots make most of the blocked
        steps, short when they come in brief scrapes), and ``homing_time``: the share of
        its robot-steps from first sight on (so ``homing / homing_time`` is the blocked
        rate while homing). Needs ``rule``."""
        out = []
        for col in (0, 1):
            runs = (np.concatenate(self.streaks[col]) if self.streaks[col]
                    else np.zeros(0, dtype=np.int64))
            rs = max(int(self.robot_steps[col]), 1)
            out.append({**blocked_by_shares(self.blocked_kinds[col], self.robot_steps[col]),
                        "streak_median": float(np.median(runs)) if runs.size else None,
                        "step_streak_median": (float(np.median(np.repeat(runs, runs)))
                                               if runs.size else None),
                        "homing_time": int(self.homing_robot_steps[col]) / rs})
        return out
