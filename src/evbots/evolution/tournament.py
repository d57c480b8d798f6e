"""Generational tournaments (dissertation 5.3.2).

Every individual i plays two games for score, the **reciprocal pair**: game ``2i`` with i
as red, game ``2i + 1`` with i as green. Only the focal individual's results count; the
opponent's side of the game is ignored. With P individuals a tournament is 2P games
(P = 40 → 80 games, at most 80 wins). All games of a tournament start from one shared
placement (drawn by the caller).

Opponent forms:

``constant``
    One individual c, drawn at random, is the opponent in every other individual's two
    games. c's own two games are against one other individual drawn at random (≠ c), the
    same in both games of its pair.
``random``
    A new opponent, other than the focal individual, is drawn independently for *every
    game* (so the two games of a pair usually have different opponents). This is the
    literal reading of 5.3.2 ("a new opponent was randomly selected for
    each game").
``random_pair``
    The other reading: one random opponent per individual, used for both games of its
    pair. Not used by any preset; kept so the two readings can be compared.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from evbots.evolution.config import OpponentForm
from evbots.evolution.fitness import (
    DRAW,
    LOSE,
    WIN,
    FitnessConstants,
    approach_displacement,
    coverage_displacement,
    path_displacement,
    win_quality,
)
from evbots.game.types import GameResults, cell_code, cover_grid
from evbots.simulation.params import SimParams
from evbots.worlds.world import World

__all__ = ["OpponentForm", "OPPONENT_FORMS", "Tournament", "build_tournament",
           "build_hall_tournament", "focal_outcomes", "focal_win_quality", "path_map"]

OPPONENT_FORMS: tuple[str, ...] = ("constant", "random", "random_pair")


@dataclass(frozen=True, eq=False)
class Tournament:
    """The games of one tournament, 2P of them.

    Attributes:
        red_net: (2P,) int64, the network playing red in each game.
        green_net: (2P,) int64, the network playing green.
        focal: (2P,) int64, whose score the game is (``focal[2i] = focal[2i+1] = i``).
        focal_team: (2P,) int8, the focal individual's team (0 red, 1 green): 0, 1, 0, 1…
    """

    red_net: np.ndarray
    green_net: np.ndarray
    focal: np.ndarray
    focal_team: np.ndarray

    @property
    def n_games(self) -> int:
        return int(self.red_net.shape[0])

    @property
    def population_size(self) -> int:
        return self.n_games // 2

    @property
    def opponent(self) -> np.ndarray:
        """(2P,) the focal individual's opponent in each game."""
        return np.where(self.focal_team == 0, self.green_net, self.red_net)


def _other_than(rng: np.random.Generator, excluded: np.ndarray, n: int) -> np.ndarray:
    """One uniform draw from ``range(n)`` minus ``excluded[k]``, for every k."""
    draw = rng.integers(0, n - 1, size=excluded.shape[0])
    return draw + (draw >= excluded)


def _reciprocal_pairs(focal: np.ndarray, opponent: np.ndarray) -> Tournament:
    """The tournament of games ``2i`` (focal as red) and ``2i + 1`` (focal as green)."""
    focal_team = np.tile(np.array([0, 1], dtype=np.int8), focal.shape[0] // 2)
    red = np.where(focal_team == 0, focal, opponent).astype(np.int64)
    green = np.where(focal_team == 0, opponent, focal).astype(np.int64)
    return Tournament(red_net=red, green_net=green, focal=focal, focal_team=focal_team)


def build_tournament(population_size: int, form: OpponentForm,
                     rng: np.random.Generator) -> Tournament:
    """Draw the opponents of one tournament (dissertation 5.3.2) from ``rng``."""
    p = int(population_size)
    if p < 2:
        raise ValueError(f"a tournament needs at least 2 individuals, got {p}")
    focal = np.repeat(np.arange(p, dtype=np.int64), 2)
    if form == "constant":
        c = int(rng.integers(0, p))
        opp_of = np.full(p, c, dtype=np.int64)
        opp_of[c] = _other_than(rng, np.array([c]), p)[0]
        opponent = np.repeat(opp_of, 2)
    elif form == "random":
        opponent = _other_than(rng, focal, p)
    elif form == "random_pair":
        opponent = np.repeat(_other_than(rng, np.arange(p), p), 2)
    else:
        raise ValueError(f"unknown opponent form {form!r}; known: {', '.join(OPPONENT_FORMS)}")
    return _reciprocal_pairs(focal, opponent)


def build_hall_tournament(population_size: int, hall_size: int,
                          rng: np.random.Generator, first: int | None = None) -> Tournament:
    """A tournament against guests of the population, the hall of fame or the trainers:
    individual i plays its reciprocal pair against guest k_i, drawn uniformly from
    ``rng`` among ``hall_size``; guest k is network ``first + k`` of the batch (``first``
    default ``population_size``: the hall of fame follows the population; docs/evolution.md,
    "Hall of fame" and "Training opponents that search")."""
    p, h = int(population_size), int(hall_size)
    if p < 1 or h < 1:
        raise ValueError(f"a hall tournament needs individuals and hall members, got {p}, {h}")
    start = p if first is None else int(first)
    if start < p:
        raise ValueError(f"guests start at network {start}, inside the population of {p}")
    focal = np.repeat(np.arange(p, dtype=np.int64), 2)
    opponent = np.repeat(start + rng.integers(0, h, size=p), 2).astype(np.int64)
    return _reciprocal_pairs(focal, opponent)


def focal_outcomes(tournament: Tournament, results: GameResults,
                   constants: FitnessConstants | None = None, *,
                   half_dimension: float | None = None, max_steps: int | None = None,
                   params: SimParams | None = None, start_goal: np.ndarray | None = None,
                   path_map: tuple[np.ndarray, np.ndarray] | None = None
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The focal individuals' view of a tournament, each array shaped (P, 2).

    ``constants`` chooses the readings of eq 5.2's s and m terms (``stuck``: immobilised
    flag or blocked share; ``out_of_range``: any-wheel share or graded) and of d
    (``displacement``: the farthest distance, or the ground covered,
    :func:`~evbots.evolution.fitness.coverage_displacement`, which needs D
    ``half_dimension``, the games' ``max_steps`` and ``params``' v_max and dt, default
    :class:`~evbots.simulation.params.SimParams`; or the progress toward the goal to
    capture, :func:`~evbots.evolution.fitness.approach_displacement`, which needs D
    ``half_dimension``, ``start_goal``, each team's start distance to that goal, ``(G,
    2)`` or ``(2,)`` for a placement shared by every game
    (:func:`evbots.game.types.goal_distance` of the placement), and the results'
    ``closest_goal``); or how far the team got around the walls,
    :func:`~evbots.evolution.fitness.path_displacement`, which needs D ``half_dimension``,
    ``path_map`` (each team's 6-inch cell distances from its starts, ``(2, cells)``, and
    the farthest, ``(2,)``: :func:`path_map` of the placement)
    and the results' ``visited``; default the immobilised flag, the any-wheel share and
    the farthest distance.

    Returns:
        outcome codes (WIN/DRAW/LOSE), displacement d, the stuck measure and the
        out-of-range measure of the focal team; column 0 is the game as red, 1 as green.
    """
    constants = constants or FitnessConstants(stuck="immobilised")
    if results.n_games != tournament.n_games:
        raise ValueError(f"{results.n_games} results for {tournament.n_games} games")
    g = np.arange(tournament.n_games)
    team = tournament.focal_team.astype(np.int64)
    outcome = np.where(results.winner == -1, DRAW,
                       np.where(results.winner == team, WIN, LOSE)).astype(np.int8)
    p = tournament.population_size
    d = results.displacement
    if constants.displacement == "coverage":
        if half_dimension is None or max_steps is None:
            raise ValueError("displacement = 'coverage' needs half_dimension and max_steps")
        motion = params or SimParams()
        d = coverage_displacement(results.cells, half_dimension, max_steps, motion.v_max,
                                  motion.dt)
    elif constants.displacement == "approach":
        d = _approach(results, half_dimension, start_goal)
    elif constants.displacement == "path":
        if half_dimension is None or path_map is None or results.visited is None:
            raise ValueError("displacement = 'path' needs half_dimension, path_map and "
                             "GameResults.visited (evbots.game.engine.play_games)")
        d = path_displacement(results.visited, path_map[0], path_map[1], half_dimension)
    # games are laid out focal-major (2i, 2i + 1), so a reshape gives (P, 2)
    return (outcome.reshape(p, 2),
            d[g, team].reshape(p, 2),
            _stuck(results, constants.stuck)[g, team].reshape(p, 2),
            _out_of_range(results, constants.out_of_range)[g, team].reshape(p, 2))


def focal_win_quality(tournament: Tournament, results: GameResults, outcome: np.ndarray,
                      max_steps: int, constants: FitnessConstants) -> np.ndarray:
    """The mode-2 factor of every focal individual (:func:`evbots.evolution.fitness.win_quality`):
    how quickly (the share of ``max_steps`` left when the game ended) and how cleanly (the
    focal team's blocked share) its wins were made; ``outcome`` is
    :func:`focal_outcomes`' first array. Shape (P,)."""
    p = tournament.population_size
    g = np.arange(tournament.n_games)
    team = tournament.focal_team.astype(np.int64)
    time_left = 1.0 - results.steps.astype(np.float64) / float(max_steps)
    blocked = results.blocked_share[g, team]
    return win_quality(outcome, time_left.reshape(p, 2), blocked.reshape(p, 2), constants)


def path_map(world: World, robots: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """What ``fitness.displacement = "path"`` reads of one placement (``robots (R, 3)``,
    team ``k % 2``; every game of a tournament starts from it): for each team, the path
    distance around the walls (:mod:`evbots.worlds.paths`) from the nearer of its robots'
    starts to each 6-inch cell of :func:`~evbots.game.types.cell_code`'s grid, the smallest
    over the 1-inch cells a robot fits on inside it (``inf``: none reached), ``(2, nx ·
    ny)``; and the farthest finite one in the world, ``(2,)``."""
    # local: SciPy's graph code, needed only under this reading
    from evbots.worlds.paths import path_distances

    nx, ny = cover_grid(world.width, world.height)
    c = world.cell_size
    cells, farthest = np.full((2, nx * ny), np.inf), np.zeros(2)
    for team in (0, 1):
        dist = np.min([path_distances(world, float(x), float(y))
                       for x, y in robots[team::2, :2]], axis=0)  # 1-inch cells
        jj, ii = np.nonzero(np.isfinite(dist))
        if jj.size:
            farthest[team] = dist[jj, ii].max()
            # each 1-inch cell by its centre
            np.minimum.at(cells[team], cell_code((ii + 0.5) * c, (jj + 0.5) * c, nx, ny),
                          dist[jj, ii])
    return cells, farthest


def _approach(results: GameResults, half_dimension: float | None,
              start_goal: np.ndarray | None) -> np.ndarray:
    """d of every game and team under ``displacement = "approach"``, ``(G, 2)``."""
    if half_dimension is None or start_goal is None:
        raise ValueError("displacement = 'approach' needs half_dimension and start_goal")
    if results.closest_goal is None:
        raise ValueError("displacement = 'approach' needs GameResults.closest_goal: an "
                         "engine that measures it (evbots.game.engine.play_games)")
    start = np.broadcast_to(np.asarray(start_goal, dtype=np.float64), (results.n_games, 2))
    return approach_displacement(start, results.closest_goal, half_dimension)


def _stuck(results: GameResults, reading: str) -> np.ndarray:
    return results.blocked_share if reading == "blocked_share" else results.immobilised


def _out_of_range(results: GameResults, reading: str) -> np.ndarray:
    return results.out_of_range_graded if reading == "graded" else results.out_of_range
