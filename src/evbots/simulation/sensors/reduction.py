"""From per-ray readings to range vectors and controller inputs (4.2, 4.4; docs/sensors.md).

Per observer, the ray caster gives ``dist[n_rays]`` and ``kind[n_rays]`` (see
:mod:`evbots.simulation.sensors.raycast`). From them:

* **Range vectors** ("rays", world colours), float64 ``(5, n_rays)``:
  ``rays[t, k] = dist[k]`` if ``kind[k] == t`` else ``max_range``, for the types
  ``[wall, red_robot, green_robot, red_goal, green_goal]``.
* **Team view** (4.4): a controller sees ``[wall, own robots, opponent robots, own goal,
  opponent goal]``; for a green observer (team 1) the red and green vectors swap.
* **Controller inputs** (4.2), float64 ``(5·n_groups,)``: block ``b`` (team-view type),
  group ``g`` holds ``min(rays_view[b, lo_g:hi_g]) / max_range`` with
  ``lo_g = floor(n_rays·g / n_groups)``, ``hi_g = floor(n_rays·(g+1) / n_groups)``. With the
  defaults (160 rays, 30 groups) these are the 150 inputs of the network:

  ========= ================= ==============================================
  inputs    block             meaning (each left to right across the view)
  ========= ================= ==============================================
  0-29      wall              nearest wall per group / 60
  30-59     own robots        nearest robot of the observer's team
  60-89     opponent robots   nearest robot of the other team
  90-119    own goal          the observer's own goal
  120-149   opponent goal     the goal to capture
  ========= ================= ==============================================

  1.0 means nothing of that type is seen in that group. Inputs lie in ``(0, 1]``: a
  reading of exactly 0 needs an object overlapping the observer's centre, which valid
  states exclude; as a guard, inputs are clamped below at :data:`MIN_INPUT`.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from evbots._numba import inline_kernel, kernel

__all__ = [
    "MIN_INPUT", "TEAM_VIEW", "group_bounds", "inputs_from_rays", "rays_by_type",
    "reduce_fan", "reduce_inputs", "reduce_inputs_reference", "team_view",
]

#: Lower clamp of every input (guard; unreachable in valid states).
MIN_INPUT = 2.0 ** -20
#: ``TEAM_VIEW[team, kind]`` = input block of a world-colour kind for an observer of
#: ``team`` (0 red, 1 green).
TEAM_VIEW = np.array([[0, 1, 2, 3, 4], [0, 2, 1, 4, 3]], dtype=np.int64)
TEAM_VIEW.setflags(write=False)


@lru_cache(maxsize=16)
def group_bounds(n_rays: int, n_groups: int) -> np.ndarray:
    """int64 ``(n_groups + 1,)`` (cached, read-only): group ``g`` is rays
    ``bounds[g] .. bounds[g+1]-1``, ``bounds[g] = floor(n_rays·g / n_groups)``."""
    if n_groups < 1 or n_rays < n_groups:
        raise ValueError(f"need 1 <= n_groups <= n_rays, got {n_groups} groups of "
                         f"{n_rays} rays")
    b = (n_rays * np.arange(n_groups + 1, dtype=np.int64)) // n_groups
    b.setflags(write=False)
    return b


def rays_by_type(dist: np.ndarray, kind: np.ndarray, max_range: float) -> np.ndarray:
    """float64 ``(5, n)`` range vectors in world colours from ``dist``/``kind``."""
    dist = np.asarray(dist, dtype=np.float64)
    kind = np.asarray(kind)
    out = np.full((5, dist.shape[-1]), float(max_range))
    for t in range(5):
        out[t] = np.where(kind == t, dist, max_range)
    return out


def team_view(rays: np.ndarray, team: int) -> np.ndarray:
    """Range vectors ``(5, n)`` reordered to ``[wall, own, opponent, own goal, opp goal]``."""
    order = [0, 1, 2, 3, 4] if team == 0 else [0, 2, 1, 4, 3]
    return np.asarray(rays)[order]


def inputs_from_rays(rays: np.ndarray, team: int, n_groups: int,
                     max_range: float) -> np.ndarray:
    """Reference reduction: world-colour ``(5, n_rays)`` rays → ``(5·n_groups,)`` inputs."""
    view = team_view(rays, team)
    bounds = group_bounds(view.shape[1], n_groups)
    red = np.stack([view[:, bounds[g]:bounds[g + 1]].min(axis=1) for g in range(n_groups)],
                   axis=1)
    return np.maximum(red.ravel() / max_range, MIN_INPUT)


def reduce_inputs_reference(dist: np.ndarray, kind: np.ndarray, team: int, n_groups: int,
                            max_range: float) -> np.ndarray:
    """Plain twin of :func:`reduce_inputs`: per-ray readings → team-view inputs."""
    return inputs_from_rays(rays_by_type(dist, kind, max_range), team, n_groups, max_range)


@kernel
def reduce_inputs(dist: np.ndarray, kind: np.ndarray, team: int, bounds: np.ndarray,
                  max_range: float, out: np.ndarray) -> None:
    """Compiled fused reduction of one observer's readings to inputs (no 5×n intermediate):
    :func:`reduce_fan` with a work row of its own.

    Args:
        dist: float64 ``(n_rays,)``; kind: int8 ``(n_rays,)`` (world colours, -1 none).
        team: observer's team (0 red, 1 green).
        bounds: int64 ``(n_groups + 1,)`` from :func:`group_bounds`.
        max_range: sensor range.
        out: float64 ``(5·n_groups,)`` output inputs in team view.
    """
    reduce_fan(dist, kind, team, bounds, max_range, out, np.empty(dist.shape[0]))


@inline_kernel
def reduce_fan(dist: np.ndarray, kind: np.ndarray, team: int, bounds: np.ndarray,
               max_range: float, out: np.ndarray, work: np.ndarray) -> None:
    """The compiled reduction (the reference's numbers: :func:`reduce_inputs_reference`),
    inlined into the engine's hot loop; ``work`` float64 ``(n_rays,)`` scratch. Most rays
    see a wall or nothing, a few a robot or a goal:

    * walls: each ray's wall reading (``max_range`` for another kind) into ``work``, a
      branch-free vector loop; each group's minimum in a register; one division per group;
    * robots and goals: their slots start at 1.0 (``max_range / max_range``), and each ray
      that sees one lowers its slot to ``max(dist / max_range, MIN_INPUT)``.

    The same numbers as dividing each slot's minimum: dividing by ``max_range > 0`` and
    the clamp are monotonic (correctly rounded division is), so the minimum of the divided
    readings is the divided minimum.

    ``out`` holds ``5·n_groups`` inputs, or ``6·n_groups`` where a sixth block sees food
    (kind 5, the foraging task: :mod:`evbots.simulation.sensors.food`)."""
    n = dist.shape[0]
    ng = bounds.shape[0] - 1
    mr = max_range
    for k in range(n):
        d = dist[k]
        work[k] = d if kind[k] == 0 else mr
    for g in range(ng):
        m = mr
        for k in range(np.uint64(bounds[g]), np.uint64(bounds[g + 1])):
            v = work[k]
            m = v if v < m else m
        out[g] = m
    for g in range(ng):
        out[g] = max(out[g] / mr, MIN_INPUT)
    for i in range(ng, out.shape[0]):
        out[i] = 1.0
    g = 0
    for k in range(n):
        kd = kind[k]
        if kd > 0:
            while bounds[g + 1] <= k:
                g += 1
            # team view; food (kind 5, the foraging task) has no team
            blk = kd if team == 0 or kd > 4 else ((kd - 1) ^ 1) + 1
            i = blk * ng + g
            q = max(dist[k] / mr, MIN_INPUT)
            out[i] = q if q < out[i] else out[i]
