"""One game between two controllers, with its full record (``evbots play``; 5.6)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from evbots.game.engine import GameRecord, play_matches
from evbots.game.types import GameOptions
from evbots.worlds import Placement, World, random_placement

TEAM_NAMES = ("red", "green")


@dataclass
class PlayedGame:
    """A game played by :func:`play_one`: its world, result and record."""

    world: World
    seed: int
    max_steps: int
    winner: int
    steps: int
    displacement: np.ndarray
    immobilised: np.ndarray
    out_of_range: np.ndarray
    record: GameRecord
    task: str = "ctf"
    """The task played (docs/tasks.md)."""
    food: np.ndarray | None = None
    """``(F, 2)`` the foraging task's food items (their places), else None."""
    food_eaten_at: np.ndarray | None = None
    """``(F,)`` the step each item was eaten at (0: not eaten), else None."""
    food_eaten: np.ndarray | None = None
    """``(2,)`` the items each team ate (the foraging task's scores), else None."""

    def summary(self) -> dict[str, Any]:
        """The JSON of ``evbots play --json``."""
        return {
            "world": self.world.name,
            "seed": self.seed,
            "max_steps": self.max_steps,
            "winner": TEAM_NAMES[self.winner] if self.winner >= 0 else None,
            "steps": self.steps,
            "teams": {name: {"displacement": float(self.displacement[k]),
                             "immobilised": bool(self.immobilised[k]),
                             "out_of_range": float(self.out_of_range[k])}
                      for k, name in enumerate(TEAM_NAMES)},
        }


def play_one(world: World, red: Any, green: Any, seed: int = 0, max_steps: int = 400,
             options: GameOptions | None = None, placement: Placement | None = None,
             game_seed: int | None = None) -> PlayedGame:
    """Play one game from the placement drawn from ``seed`` (the game's seed too).

    ``placement`` replaces the drawn start positions and ``game_seed`` the game's own seed
    (its random draws: kb's rotations, random controllers, noise), for replaying a game of
    a tournament (:mod:`evbots.evaluation.example_game`); ``seed`` is then only a label.
    """
    if placement is None:
        placement = random_placement(world, np.random.default_rng(seed))
    own_seed = seed if game_seed is None else game_seed
    out = play_matches(world, placement.robots[None], placement.goals[None], [red, green],
                       np.array([0]), np.array([1]), max_steps,
                       np.array([own_seed], dtype=np.uint64), options=options, record=True)
    res = out.results
    steps = int(res.steps[0])
    rec = out.record
    assert rec is not None  # record=True
    rec = GameRecord(poses=rec.poses[:, : steps + 1], goals=rec.goals, inputs=None,
                     commands=rec.commands[:, :steps], blocked=rec.blocked[:, :steps])
    return PlayedGame(world=world, seed=seed, max_steps=max_steps, winner=int(res.winner[0]),
                      steps=steps, displacement=res.displacement[0],
                      immobilised=res.immobilised[0], out_of_range=res.out_of_range[0],
                      record=rec, task=options.task if options is not None else "ctf",
                      **_food_of(res))


def _food_of(res: Any) -> dict[str, np.ndarray]:
    """The foraging task's food of game 0 of ``res`` (none for other tasks)."""
    if res.food is None:
        return {}
    return {"food": res.food[0], "food_eaten_at": res.food_eaten_at[0],
            "food_eaten": res.food_eaten[0]}
