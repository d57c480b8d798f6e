"""What :meth:`evbots.game.stepper.Stepper.reset` takes, checked and put in one form: the
placements (dissertation 5.1: the robots' poses and the goals of every game) and one
random generator per game (the source of its noise and its controllers' randomness)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from evbots.simulation.collisions import N_ROBOTS
from evbots.worlds.placement import Placement

__all__ = ["game_rngs", "placement_arrays"]


def placement_arrays(placements: Placement | Sequence[Placement] | tuple[np.ndarray, np.ndarray],
                     n: int, n_robots: int = N_ROBOTS) -> tuple[np.ndarray, np.ndarray]:
    """``robots (n, 4, 3)`` (or ``(n, n_robots, 3)``: a task of other team sizes,
    docs/tasks.md), ``goals (n, 2, 2)`` from the forms
    :meth:`~evbots.game.stepper.Stepper.reset` takes."""
    if isinstance(placements, Placement):
        robots = np.broadcast_to(placements.robots, (n, *placements.robots.shape))
        goals = np.broadcast_to(placements.goals, (n, 2, 2))
    elif (isinstance(placements, tuple) and len(placements) == 2
          and not isinstance(placements[0], Placement)):
        robots = np.asarray(placements[0], dtype=np.float64)
        goals = np.asarray(placements[1], dtype=np.float64)
    else:
        pls = list(placements)
        if not all(isinstance(p, Placement) for p in pls):
            raise TypeError("placements must be a Placement, a sequence of Placements or a "
                            "(robots, goals) pair of arrays")
        if len(pls) != n:
            raise ValueError(f"placements: {len(pls)} placements for {n} seeds")
        robots = np.stack([p.robots for p in pls]) if pls else np.zeros((0, N_ROBOTS, 3))
        goals = np.stack([p.goals for p in pls]) if pls else np.zeros((0, 2, 2))
    if robots.shape not in ((n, N_ROBOTS, 3), (n, n_robots, 3)) or goals.shape != (n, 2, 2):
        size = "4" if n_robots == N_ROBOTS else f"4 or {n_robots}"
        raise ValueError(f"robots must be (G, {size}, 3) and goals (G, 2, 2), got {robots.shape}, "
                         f"{goals.shape}")
    if not (np.all(np.isfinite(robots)) and np.all(np.isfinite(goals))):
        raise ValueError("placements: robots and goals must be finite")
    return robots, goals


def game_rngs(seeds: np.ndarray | Sequence[int] | Sequence[np.random.Generator]
              ) -> list[np.random.Generator]:
    """One Generator per game from whole-number seeds, or the Generators as given."""
    if isinstance(seeds, (list, tuple)) and seeds and all(
            isinstance(s, np.random.Generator) for s in seeds):
        return list(seeds)
    arr = np.asarray(seeds)
    if arr.ndim != 1 or (arr.size and not np.issubdtype(arr.dtype, np.integer)):
        raise ValueError(f"seeds must be a 1-d sequence of whole numbers, got {seeds!r}")
    if arr.size and arr.min() < 0:
        raise ValueError("seeds must be >= 0")
    return [np.random.default_rng(int(s)) for s in arr]
