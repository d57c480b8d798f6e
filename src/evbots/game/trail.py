"""The trail memory: where has my team been, just ahead of me (task ``ctf-trail``;
docs/tasks.md). evbots' own sensing, not the dissertation's.

**Map.** The 6-inch cells (:func:`~evbots.game.types.cell_code`: ``floor(x / 6)``,
``floor(y / 6)``, clipped to the grid) that the centres of a team's robots have occupied
so far in the game, start cells included: the ``visited`` grid the engine keeps for the
ground covered (:mod:`evbots.game.step_rules`, rule 5), read after the step's marking.

**Probes.** Robot ``k`` at ``(x, y)`` with heading ``h`` reads the map of its team at three
points ``reach`` inches from its centre, turned ``+angle`` (left, first), ``0`` (straight
ahead) and ``-angle`` (right) from the heading: with ``(cm, sm)`` = ``(cos a, sin a)``,
``(1, 0)``, ``(cos a, -sin a)``,

    px = x + reach * (cos h * cm - sin h * sm)
    py = y + reach * (sin h * cm + cos h * sm)

Each input is 1.0 where the probe's cell has been occupied by the team, else 0.0. The
inputs follow the video inputs (and precede the stall input, the last): indices 150, 151
and 152 in ``ctf-trail``. They get no sensor noise (memory, not a camera reading): like the
stall input they are written after the noise.

:func:`sense_robot_trail` is the compiled kernel the engine's step calls;
:func:`sense_trail_reference` is the plain twin that defines it, in Python's ``math`` (the
C library, as the motion and sound references), and the tests hold the two to the same
numbers.
"""

from __future__ import annotations

import math

import numpy as np

from evbots._numba import inline_kernel
from evbots.game.cells import cell_index
from evbots.game.types import cell_code

__all__ = ["sense_robot_trail", "sense_trail_reference"]


@inline_kernel
def sense_robot_trail(pose, k, visited, ny, index, reach, cos_a, sin_a,
                      out):  # pragma: no cover - compiled
    """The three trail readings of robot ``k`` (``pose (3,)``) of one game, its team's map
    ``visited[k % 2]`` (``visited (2, nx * ny)``), into ``out[index]`` (left),
    ``out[index + 1]`` (ahead) and ``out[index + 2]`` (right) (module docstring)."""
    nx = visited.shape[1] // ny
    c = math.cos(pose[2])
    s = math.sin(pose[2])
    team = k % 2
    for m in range(3):  # 0 left, 1 ahead, 2 right
        cm = 1.0 if m == 1 else cos_a
        sm = sin_a if m == 0 else (0.0 if m == 1 else -sin_a)
        px = pose[0] + reach * (c * cm - s * sm)
        py = pose[1] + reach * (s * cm + c * sm)
        out[index + m] = 1.0 if visited[team, cell_index(px, py, nx, ny)] else 0.0


def sense_trail_reference(poses: np.ndarray, visited: np.ndarray, games: np.ndarray,
                          ny: int, consts: tuple, out: np.ndarray) -> np.ndarray:
    """The plain twin of :func:`sense_robot_trail` for the robots of ``games`` (a bool
    mask over ``poses (G, R, 3)``; ``visited (G, 2, nx * ny)``, ``out (G, R, n_inputs)``),
    robot by robot in Python's ``math``; ``consts`` from
    :func:`~evbots.tasks.trail_model.trail_consts`. Returns ``out``."""
    index, reach, cos_a, sin_a = consts
    if index < 0:
        return out
    nx = visited.shape[2] // ny
    for g in np.flatnonzero(games).tolist():
        for k in range(poses.shape[1]):
            x, y, h = (float(v) for v in poses[g, k])
            c, s = math.cos(h), math.sin(h)
            probes = ((cos_a, sin_a), (1.0, 0.0), (cos_a, -sin_a))  # left, ahead, right
            px = np.array([x + reach * (c * cm - s * sm) for cm, sm in probes])
            py = np.array([y + reach * (s * cm + c * sm) for cm, sm in probes])
            seen = visited[g, k % 2, cell_code(px, py, nx, ny)]
            out[g, k, index:index + 3] = seen.astype(np.float64)
    return out
