"""A game of the evaluation worth drawing (``evbots demo``'s game figure; docs/figures.md).

The evaluation tournament (:mod:`evbots.evaluation.tournament`) plays ``pairs`` fixed
positions per world. A drawing of one of its games shows a real game when no robot starts
within sight of the opponent goal: a robot that can see it at step 0 often just drives
there, and the drawing is a few steps long (the first demo drew a 6-step game of that
kind).

**Decision.** The example is position ``i``, the first of the evaluation's positions in
which no robot starts within sight of the opponent goal: none would see it even by turning
on the spot to face it (it is beyond the 60-in sensor range or hidden by a wall or robot;
:func:`evbots.simulation.sight.opponent_goal_seen` with ``turning``). The heading alone is
not enough: seed 0's placement in test3 has a red robot 31 in from the green goal, facing
away from it, which the heading-bound test of ``placement = "goal_unseen"`` passes. If every
position has a robot within sight, the position with the fewest such robots (the first of
them). The game drawn is the tournament's game ``2i``
(the evaluated controller red) replayed with the same start and the same game seed, so
its outcome is the one the evaluation counted.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from evbots.evaluation.tournament import evaluation_placements, evaluation_seeds
from evbots.game.single import PlayedGame, play_one
from evbots.game.types import GameOptions
from evbots.simulation.sight import opponent_goal_seen
from evbots.worlds import Placement

__all__ = ["ExampleGame", "example_position", "evaluation_game"]


@dataclass(frozen=True)
class ExampleGame:
    """A replayed evaluation game and why it was chosen.

    Attributes:
        game: the game (evaluated controller red).
        position: its position among the world's evaluation positions (0-based).
        game_index: its index in the world's tournament (``2 * position``).
        seeing: robots within sight of the opponent goal at step 0 (0 unless every position
            has one).
        pairs, seed: the tournament's positions and seed.
    """

    game: PlayedGame
    position: int
    game_index: int
    seeing: int
    pairs: int
    seed: int

    def describe(self) -> str:
        """``evaluation position 3 of 120 (seed 1), game 6: the first where no robot
        starts within sight of the opponent goal``."""
        why = ("the first where no robot starts within sight of the opponent goal"
               if self.seeing == 0 else
               f"every position has a robot within sight of the opponent goal; {self.seeing} "
               "here, the fewest")
        return (f"evaluation position {self.position} of {self.pairs} (seed {self.seed}), "
                f"game {self.game_index}: {why}")


def example_position(world: Any, pairs: int = 120, seed: int = 1) -> tuple[int, int]:
    """(position, robots seeing the opponent goal there) of the example (module docstring)."""
    robots, goals = evaluation_placements(world, pairs, seed)
    best, fewest = 0, robots.shape[1] + 1
    for i in range(pairs):
        seeing = int(opponent_goal_seen(world, Placement(robots[i], goals[i]),
                                        turning=True).sum())
        if seeing < fewest:
            best, fewest = i, seeing
        if seeing == 0:
            break
    return best, fewest


def evaluation_game(ctrl: Any, against: Any, world: Any, world_name: str, pairs: int = 120,
                    seed: int = 1, max_steps: int = 400,
                    options: GameOptions | None = None) -> ExampleGame:
    """Replay the example game of ``ctrl`` (red) against ``against`` in ``world``: the
    tournament's game ``2i`` at :func:`example_position` ``i``, recorded for drawing."""
    position, seeing = example_position(world, pairs, seed)
    robots, goals = evaluation_placements(world, pairs, seed)
    game_seed = int(evaluation_seeds(world_name, 2 * pairs, seed)[2 * position])
    game = play_one(world, ctrl, against, seed=seed, max_steps=max_steps, options=options,
                    placement=Placement(np.array(robots[position]), np.array(goals[position])),
                    game_seed=game_seed)
    return ExampleGame(game, position, 2 * position, seeing, pairs, seed)
