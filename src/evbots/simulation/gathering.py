"""The flocking task's end condition: a team gathered (dissertation 7.3.3; docs/tasks.md).

7.3.3: "many robots of two teams placed at random; the game is won when all robots of one
team have gathered within a predefined radius". A team is **gathered** when the centre of
every one of its robots (all of them: an immobilised robot counts, it is still in the
world) lies within ``radius`` (inclusive, ``<=``) of the team's centroid, the mean of its
robots' centres. Robots are in the move order red0, green0, red1, green1, ...; the team of
robot ``k`` is ``k % 2``, so team ``t``'s robots are ``t, t + 2, t + 4, ...``.

The check is made where the capture check is (:func:`evbots.simulation.collisions.move_game`,
rule 5 of its module docstring): after each robot's move, for that robot's team (a team's
gathering changes only when one of its robots moves); the first team found gathered in the
move order wins and the robots after it do not move that step. So ties resolve as a
capture's do: the team whose robot moves first in the order wins.

:func:`team_gathered` is compiled; :func:`team_gathered_reference` is its plain twin, the
same IEEE operations in the same order (tests/simulation/test_gathering.py).
"""

from __future__ import annotations

import numpy as np

from evbots._numba import kernel

__all__ = ["team_gathered", "team_gathered_reference"]


@kernel
def team_gathered(poses: np.ndarray, team: int, radius: float) -> bool:
    """Whether every robot of ``team`` in one game's ``poses (R, 3)`` lies within
    ``radius`` of the team's centroid (module docstring)."""
    n = 0
    sx = 0.0
    sy = 0.0
    for j in range(team, poses.shape[0], 2):
        sx += poses[j, 0]
        sy += poses[j, 1]
        n += 1
    cx = sx / n
    cy = sy / n
    r2 = radius * radius
    for j in range(team, poses.shape[0], 2):
        dx = poses[j, 0] - cx
        dy = poses[j, 1] - cy
        if dx * dx + dy * dy > r2:
            return False
    return True


def team_gathered_reference(poses: np.ndarray, team: int, radius: float) -> bool:
    """Plain twin of :func:`team_gathered`."""
    xs = [float(poses[j, 0]) for j in range(team, poses.shape[0], 2)]
    ys = [float(poses[j, 1]) for j in range(team, poses.shape[0], 2)]
    sx = 0.0
    sy = 0.0
    for x, y in zip(xs, ys, strict=True):
        sx += x
        sy += y
    cx = sx / len(xs)
    cy = sy / len(ys)
    return all((x - cx) * (x - cx) + (y - cy) * (y - cy) <= radius * radius
               for x, y in zip(xs, ys, strict=True))
