"""The bimodal relative competitive fitness (dissertation 5.2, eq 5.1-5.3, Table 5.1).

**Higher fitness is better**, everywhere in :mod:`evbots.evolution` (stated once, here).

For individual p with its two reciprocal games (one as red, one as green, dissertation 5.3.2):

* F₂ (the aggregate success/failure mode, Table 5.1) from the pair of outcomes:
  win-win 3, win-draw 1, win-lose 0.5, draw-draw / draw-lose / lose-lose 0.
* F₁ (the minimal-competence mode, eq 5.2-5.3) = the mean over the two games of
  ``-(α·max(0, D − d) + s·immobilised + m·oor)`` with D half the world's greatest dimension,
  d the team's largest displacement from the start, α = 1/D, s = 1, m = 1 and oor the
  out-of-range fraction; so F₁ ∈ [−3, 0] (decisions in docs/evolution.md).
* F = F₂ if F₂ > 0 else F₁ (eq 5.1, "dependent exclusive-or").
* Optionally (not the dissertation's; both weights 0 by default) mode 2 sees how the wins
  were made: F₂ · (1 + w_t·q_t − w_b·q_b), with q_t the mean over the pair's won games of
  the share of the time limit left at the capture and q_b the mean blocked share of the
  winning team in them (:func:`win_quality`; docs/evolution.md, "Quick and clean wins").
  The factor stays positive (w_b < 1), so it never moves an individual out of mode 2.
* Optionally (not the dissertation's; ``displacement = "coverage"``) d reads the ground
  the team covered, D · min(1, cells / C) (:func:`coverage_displacement`; docs/evolution.md,
  "Ground covered as d").
* Optionally (not the dissertation's; ``displacement = "approach"``) d reads the team's
  progress toward the goal it must capture, D · min(1, max(0, r_start − r_min) / D)
  (:func:`approach_displacement`; docs/evolution.md, "Progress toward the goal as d").

Everything is vectorised over the population: arrays have a leading axis P and the two
games of an individual on axis 1 (column 0 its game as red, column 1 its game as green).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from evbots.evolution.config import FitnessConfig
from evbots.game.types import COVERAGE_CELL

__all__ = ["WIN", "DRAW", "LOSE", "FitnessConstants", "Fitness", "mode2_points",
           "mode1_fitness", "coverage_displacement", "approach_displacement",
           "path_displacement", "win_quality",
           "bimodal_fitness", "mean_fitness", "mean_mode1"]

#: Outcome codes of a game from the focal individual's point of view.
WIN, DRAW, LOSE = 1, 0, -1


#: The constants of eq 5.2-5.3 and Table 5.1: the same class as
#: :class:`evbots.evolution.config.FitnessConfig`, their one definition (fields, defaults,
#: bounds, descriptions), under the name the fitness functions have always used. Its
#: ``stuck`` default is the configuration's, ``"blocked_share"``; a caller that means the
#: immobilised flag (eq 5.2 read literally) says ``stuck="immobilised"``. The functions
#: below read only the numbers (``win_*``, ``alpha``, ``s``, ``m``), never ``stuck``,
#: ``out_of_range`` or ``ties``: which measures they get is the caller's choice
#: (:func:`evbots.evolution.tournament.focal_outcomes`).
FitnessConstants = FitnessConfig


@dataclass(frozen=True, eq=False)
class Fitness:
    """Fitness of every individual of one tournament.

    Attributes:
        fitness: (P,) float64, F of eq 5.1.
        mode2: (P,) bool, True where F₂ > 0 decided (mode 2), False where F₁ did.
        f1: (P,) float64, F₁ (computed for everyone, used where ``mode2`` is False).
        f2: (P,) float64, F₂.
        wins: (P,) int64, games won by the individual (0, 1 or 2).
    """

    fitness: np.ndarray
    mode2: np.ndarray
    f1: np.ndarray
    f2: np.ndarray
    wins: np.ndarray


def _check_pairs(name: str, a: np.ndarray) -> np.ndarray:
    if a.ndim != 2 or a.shape[1] != 2:
        raise ValueError(f"{name} must have shape (P, 2), got {a.shape}")
    return a


def mode2_points(outcome: np.ndarray, constants: FitnessConstants = FitnessConstants()
                 ) -> np.ndarray:
    """F₂ of Table 5.1 from the outcome codes ``(P, 2)`` of each reciprocal pair."""
    outcome = _check_pairs("outcome", np.asarray(outcome))
    if np.any((outcome < LOSE) | (outcome > WIN)):
        raise ValueError("outcome codes must be WIN (1), DRAW (0) or LOSE (-1)")
    wins = (outcome == WIN).sum(axis=1)
    draws = (outcome == DRAW).sum(axis=1)
    return np.select(
        [wins == 2, (wins == 1) & (draws == 1), wins == 1],
        [constants.win_win, constants.win_draw, constants.win_lose],
        default=0.0,
    ).astype(np.float64)


def mode1_fitness(displacement: np.ndarray, immobilised: np.ndarray, out_of_range: np.ndarray,
                  half_dimension: float, constants: FitnessConstants = FitnessConstants()
                  ) -> np.ndarray:
    """F₁ of eq 5.2-5.3: mean over the pair of ``-(α·max(0, D − d) + s·imm + m·oor)``.

    Args:
        displacement: (P, 2) d of the focal team in each of its two games.
        immobilised: (P, 2) whether a robot of the focal team was immobilised (or, with
            ``constants.stuck == "blocked_share"``, its blocked share in [0, 1]).
        out_of_range: (P, 2) the focal team's out-of-range measure in [0, 1].
        half_dimension: D, half the world's greatest dimension (inches).
    """
    if not half_dimension > 0:
        raise ValueError(f"D must be > 0, got {half_dimension}")
    d = _check_pairs("displacement", np.asarray(displacement, dtype=np.float64))
    imm = _check_pairs("immobilised", np.asarray(immobilised, dtype=np.float64))
    oor = _check_pairs("out_of_range", np.asarray(out_of_range, dtype=np.float64))
    alpha = 1.0 / half_dimension if constants.alpha is None else constants.alpha
    penalty = (alpha * np.maximum(0.0, half_dimension - d) + constants.s * imm
               + constants.m * oor)
    return -penalty.mean(axis=1)


def coverage_displacement(cells: np.ndarray, half_dimension: float, max_steps: int,
                          v_max: float, dt: float) -> np.ndarray:
    """d of eq 5.3 read as ground covered (``displacement = "coverage"``, not the
    dissertation's reading): ``D · min(1, cells / C)``.

    ``cells`` are the distinct 6-inch cells the team's robot centres occupied over the game
    (``GameResults.cells``), C = ``max_steps · v_max · dt / 6`` the cells one robot driving
    straight at full speed enters in the time limit (146.67 for 220 steps at 4 in a step).
    With α = 1/D, mode 1's term α·max(0, D − d) is then 1 − min(1, cells / C): it keeps
    rewarding exploration long after the farthest distance has saturated at D."""
    full = max_steps * v_max * dt / COVERAGE_CELL
    if not (half_dimension > 0 and full > 0):
        raise ValueError(f"D and max_steps * v_max * dt must be > 0, got {half_dimension}, "
                         f"{max_steps} * {v_max} * {dt}")
    return half_dimension * np.minimum(1.0, np.asarray(cells, dtype=np.float64) / full)


def approach_displacement(start: np.ndarray, closest: np.ndarray,
                          half_dimension: float) -> np.ndarray:
    """d of eq 5.3 read as progress toward the goal to capture (``displacement =
    "approach"``, not the dissertation's reading): ``D · min(1, max(0, r_start − r_min) /
    D)``.

    ``start`` is r_start, the smallest distance from the centre of either robot of the
    team to the centre of the opponent goal at the start of the game
    (:func:`evbots.game.types.goal_distance` of the placement); ``closest`` r_min, the
    smallest such distance over every step of the game, the start included
    (``GameResults.closest_goal``), so r_min ≤ r_start and d ∈ [0, D]. With α = 1/D,
    mode 1's term α·max(0, D − d) is then 1 − min(1, (r_start − r_min) / D): a losing team
    that drove at the goal and nearly got there is charged less than one that stood back,
    where the farthest distance from the start rewards both alike once it has saturated
    at D (about 18 full-speed steps)."""
    if not half_dimension > 0:
        raise ValueError(f"D must be > 0, got {half_dimension}")
    gain = np.maximum(0.0, np.asarray(start, dtype=np.float64)
                      - np.asarray(closest, dtype=np.float64))
    return half_dimension * np.minimum(1.0, gain / half_dimension)


def path_displacement(visited: np.ndarray, cell_distance: np.ndarray, farthest: np.ndarray,
                      half_dimension: float) -> np.ndarray:
    """d of eq 5.3 read as how far the team got around the walls (``displacement =
    "path"``, not the dissertation's reading): ``D · min(1, p / P)``.

    ``visited`` ``(G, 2, cells)`` are the 6-inch cells each team's robot centres occupied
    (``GameResults.visited``); ``cell_distance`` ``(2, cells)`` each cell's path distance
    around the walls from the nearer of the team's start positions
    (:func:`evbots.evolution.tournament.path_map`; every game of a tournament starts from its
    one placement), so p is the farthest the team got by path; ``farthest`` ``(2,)`` P,
    the farthest any point of the world lies by path from those starts. Unlike the
    straight-line distance, which saturates at D after about 18 full-speed steps, p keeps
    growing as a team leaves its room through the doorways."""
    if not half_dimension > 0:
        raise ValueError(f"D must be > 0, got {half_dimension}")
    v = np.asarray(visited, dtype=bool)
    dist = np.where(np.isfinite(cell_distance), cell_distance, 0.0)  # (2, cells)
    reached = np.where(v, dist[None], 0.0).max(axis=2)  # (G, 2)
    far = np.asarray(farthest, dtype=np.float64)
    share = np.where(far > 0, reached / np.where(far > 0, far, 1.0), 0.0)
    return half_dimension * np.minimum(1.0, share)


def win_quality(outcome: np.ndarray, time_left: np.ndarray, blocked: np.ndarray,
                constants: FitnessConstants) -> np.ndarray:
    """The mode-2 factor ``1 + w_t·q_t − w_b·q_b`` of each individual, shape ``(P,)``.

    Args:
        outcome: (P, 2) outcome codes of the reciprocal pair.
        time_left: (P, 2) the share of the time limit left when each game ended, in [0, 1].
        blocked: (P, 2) the focal team's blocked share in each game, in [0, 1].

    q_t and q_b are means over the pair's won games; an individual without a win gets 1
    (its F₂ is 0 whatever the factor).
    """
    won = _check_pairs("outcome", np.asarray(outcome)) == WIN
    n = won.sum(axis=1)
    safe = np.maximum(n, 1)
    q_t = np.where(won, _check_pairs("time_left", np.asarray(time_left, np.float64)),
                   0.0).sum(axis=1) / safe
    q_b = np.where(won, _check_pairs("blocked", np.asarray(blocked, np.float64)),
                   0.0).sum(axis=1) / safe
    return 1.0 + constants.win_speed * q_t - constants.win_blocked * q_b


def bimodal_fitness(outcome: np.ndarray, displacement: np.ndarray, immobilised: np.ndarray,
                    out_of_range: np.ndarray, half_dimension: float,
                    constants: FitnessConstants = FitnessConstants(),
                    quality: np.ndarray | None = None) -> Fitness:
    """F(p) = F₂(p) ⊕ F₁(p) of eq 5.1 for a whole population (arrays ``(P, 2)``).

    ``quality`` is :func:`win_quality`'s factor, required when ``constants`` weighs wins;
    it multiplies F₂ after mode 2 has been decided by F₂ > 0.
    """
    f2 = mode2_points(outcome, constants)
    if constants.weighs_wins:
        if quality is None:
            raise ValueError("win_speed / win_blocked need the win quality of every pair")
        f2 = f2 * quality
    f1 = mode1_fitness(displacement, immobilised, out_of_range, half_dimension, constants)
    mode2 = f2 > 0
    wins = (np.asarray(outcome) == WIN).sum(axis=1).astype(np.int64)
    return Fitness(fitness=np.where(mode2, f2, f1), mode2=mode2, f1=f1, f2=f2, wins=wins)


def mean_fitness(parts: list[Fitness]) -> tuple[np.ndarray, np.ndarray]:
    """Fitness integration over several tournaments (dissertation 7.2.2): the mean F and
    the fraction of tournaments in which each individual was scored by mode 2."""
    if not parts:
        raise ValueError("need at least one tournament")
    fit = np.mean([p.fitness for p in parts], axis=0)
    mode2 = np.mean([p.mode2 for p in parts], axis=0)
    return fit, mode2


def mean_mode1(parts: list[Fitness]) -> np.ndarray:
    """F₁ integrated over several tournaments as F is (:func:`mean_fitness`): the mean F₁
    of every individual (the tie key of ``ties = "mode1"``)."""
    if not parts:
        raise ValueError("need at least one tournament")
    return np.mean([p.f1 for p in parts], axis=0)
