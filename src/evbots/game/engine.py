"""The game engine evolution plays through (dissertation 5.1, 5.3.2), and everything of
:mod:`evbots.game.matches` (:func:`play_matches`, :class:`GameRecord`, :class:`Outcome`,
the robot layout), re-exported so that ``evbots.game.engine`` stays the one name to import.

:data:`play_games` is the compiled engine: an :class:`~evbots.game.types.Engine`, that is a
:class:`~evbots.game.types.PlayFn` that declares its
:class:`~evbots.game.types.EngineCapabilities` (every robot-step's commands on request, a
placement per game, and its sensor probe, :func:`evbots.game.replay.probe_batch`). The run
loop asks an engine what it can do with :func:`~evbots.game.types.capabilities_of`, never
by its identity, so an injected plain function works the same way with none of them
(docs/architecture.md, the engine).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any

import numpy as np

from evbots.game.matches import GameRecord, Outcome, play_matches
from evbots.game.replay import probe_batch
from evbots.game.stepper import BACKENDS, N_ROBOTS, TEAM_OF_ROBOT
from evbots.game.types import EngineCapabilities, GameOptions, GameResults
from evbots.worlds.placement import Placement
from evbots.worlds.world import World

__all__ = ["BACKENDS", "N_ROBOTS", "TEAM_OF_ROBOT", "GameRecord", "Outcome", "play_matches",
           "CompiledEngine", "play_games"]


class CompiledEngine:
    """The evolution engine's :class:`~evbots.game.types.Engine` (module docstring):
    called like a :class:`~evbots.game.types.PlayFn`, it plays G games from one shared
    placement (one tournament, dissertation 5.3.2), or from a placement per game (robots
    ``(G, 4, 3)``, goals ``(G, 2, 2)``: several tournaments at once,
    :func:`~evbots.game.types.play_batches`), each team a network of the population
    (``blind``, ``activity``: see :func:`play_matches`; ``commands``: the results carry
    every robot-step's raw commands, from the record)."""

    capabilities = EngineCapabilities(records_commands=True, per_game_placements=True,
                                      sensor_probe=probe_batch)

    def __call__(self, networks: Sequence[Any], world: World, placement: Placement,
                 red_net: np.ndarray, green_net: np.ndarray, max_steps: int,
                 seeds: np.ndarray, *, options: GameOptions | None = None,
                 blind: np.ndarray | None = None, activity: bool = False,
                 commands: bool = False) -> GameResults:
        g = len(red_net)
        robots = np.broadcast_to(placement.robots, (g, N_ROBOTS, 3))
        goals = np.broadcast_to(placement.goals, (g, 2, 2))
        # play_matches looked up here, in this module, so that patching
        # evbots.game.engine.play_matches reaches the engine too (the tests' spies)
        out = play_matches(world, robots, goals, networks, red_net, green_net, max_steps,
                           seeds, options=options, blind=blind, activity=activity,
                           record_commands=commands)
        if commands:
            return dataclasses.replace(out.results, commands=out.commands)
        return out.results

    def __repr__(self) -> str:
        return "evbots.game.engine.play_games"


#: The compiled engine (:class:`CompiledEngine`): the default ``play_fn`` of every run.
play_games = CompiledEngine()
