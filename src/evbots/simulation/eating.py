"""Eating food on contact and the foraging end condition (dissertation 7.3.3; docs/tasks.md).

After the robots of a foraging game have moved (rule 3 of :mod:`evbots.game.step_rules`),
they eat, robot by robot in the move order (red0, green0, red1, green1), each item in
its index order:

* **Contact.** A robot eats every uneaten item whose centre lies within ``robot_radius +
  food_radius`` of the robot's centre (``dx² + dy² <= (robot_radius + food_radius)²``).
* **Once.** An eaten item is gone (not seen, not eaten again); where two robots touch
  one item in the same step, the first in the move order eats it (the tie rule).
* **Score and end** (mode 2's binary success, 7.3.3: "one or the other group has
  consumed 50% or more of the food"): each item adds one to the eater's team's score; the
  moment a team's score reaches ``need`` (:func:`~evbots.tasks.food_model.food_to_win`,
  5 of 10) the game ends with that team the winner and no later robot of the step eats.
  Both teams cannot win one game: the first to reach ``need`` in the move order does.

:func:`eat_game` is the compiled rule (one game), :func:`eat_reference` its plain twin
(every running game), which defines it.
"""

from __future__ import annotations

import numpy as np

from evbots._numba import kernel

__all__ = ["eat_game", "eat_reference"]


@kernel
def eat_game(poses_g, food_g, eaten_g, score_g, reach, need,
             step):  # pragma: no cover - compiled
    """The eating of step ``step`` (1 the first) of one game (module docstring):
    ``poses_g (R, 3)``, ``food_g (F, 2)``, ``eaten_g (F,)`` int32 (the step each item was
    eaten at, 0 not eaten: set to ``step``) and ``score_g (2,)`` updated in place;
    ``reach`` is ``robot_radius + food_radius``. Returns the winning team, or -1."""
    rr = reach * reach
    for k in range(poses_g.shape[0]):
        team = k % 2
        for i in range(food_g.shape[0]):
            if eaten_g[i] != 0:
                continue
            dx = poses_g[k, 0] - food_g[i, 0]
            dy = poses_g[k, 1] - food_g[i, 1]
            if dx * dx + dy * dy <= rr:
                eaten_g[i] = step
                score_g[team] += 1
                if score_g[team] >= need:
                    return team
    return -1


def eat_reference(poses: np.ndarray, food: np.ndarray, eaten: np.ndarray,
                  score: np.ndarray, running: np.ndarray, reach: float,
                  need: int, step: np.ndarray) -> np.ndarray:
    """The plain twin of :func:`eat_game` over the games with ``running[g]`` (``step (G,)``
    the step each plays): returns the winner of each game ``(G,)`` int (-1 none),
    ``eaten`` and ``score`` updated."""
    out = np.full(poses.shape[0], -1, dtype=np.int64)
    rr = reach * reach
    for g in np.flatnonzero(running).tolist():
        for k in range(poses.shape[1]):
            team = k % 2
            d2 = (poses[g, k, 0] - food[g, :, 0]) ** 2 + (poses[g, k, 1] - food[g, :, 1]) ** 2
            for i in np.flatnonzero((eaten[g] == 0) & (d2 <= rr)).tolist():
                eaten[g, i] = step[g]
                score[g, team] += 1
                if score[g, team] >= need:
                    out[g] = team
                    break
            if out[g] >= 0:
                break
    return out
