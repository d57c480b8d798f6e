"""Placements seen through the robots' own sensors (docs/worlds.md, docs/evolution.md):
whether a robot sees the opponent goal at step 0, and random placements (5.3.2) in which
none does. They sit above :mod:`evbots.worlds.placement`, which draws placements from the
world alone, because they sense the scene with the camera of
:mod:`evbots.simulation.sensors.video_compiled`."""

from __future__ import annotations

import numpy as np

from evbots.simulation.params import SimParams
from evbots.simulation.sensors.video_compiled import sense_inputs
from evbots.worlds.placement import Placement, PlacementError, random_placement
from evbots.worlds.world import World

__all__ = ["MAX_UNSEEN_TRIES", "opponent_goal_seen", "goal_unseen_placement"]


#: Placements drawn at most by :func:`goal_unseen_placement` before it gives up.
MAX_UNSEEN_TRIES = 1_000


def opponent_goal_seen(world: World, placement: Placement, turning: bool = False
                       ) -> np.ndarray:
    """bool ``(robots,)``: robot k sees the opponent goal at step 0 (its opponent-goal
    inputs, the last 30 of the 150 (docs/sensors.md), are not all 1.0, "nothing seen").

    With ``turning``, whether it would see it after turning on the spot to face it: the
    goal is within the sensor range and no wall or robot hides it, whatever the heading.
    """
    robots = placement.robots
    if turning:
        robots = robots.copy()
        goals = placement.goals[1 - np.arange(robots.shape[0]) % 2]  # the opponent goal
        robots[:, 2] = np.arctan2(goals[:, 1] - robots[:, 1], goals[:, 0] - robots[:, 0])
    params = SimParams()
    inputs = sense_inputs(world, robots[None], placement.goals[None], params=params,
                          parallel=False)
    return ~np.all(inputs[0, :, 4 * params.n_groups:] == 1.0, axis=1)


def goal_unseen_placement(world: World, rng: np.random.Generator, turning: bool = False
                          ) -> Placement:
    """A :func:`random_placement` in which no robot sees the opponent goal at step 0.

    Placements are drawn from ``rng`` until :func:`opponent_goal_seen` (with ``turning``)
    is False for every robot. A reading of 5.3.2 offered to evolution as an option
    (``placement = "goal_unseen"``, docs/evolution.md): a tournament then rewards finding
    the goal, not only homing on a goal already in view. With ``turning`` no robot could
    see it even by turning on the spot (``evbots play --placement out_of_sight``).

    Raises:
        PlacementError: no such placement in :data:`MAX_UNSEEN_TRIES` draws.
    """
    for _ in range(MAX_UNSEEN_TRIES):
        p = random_placement(world, rng)
        if not opponent_goal_seen(world, p, turning).any():
            return p
    what = " (even by turning)" if turning else ""
    raise PlacementError(f"world {world.name!r}: no placement with the opponent goals out of "
                         f"sight{what} in {MAX_UNSEEN_TRIES} draws")
