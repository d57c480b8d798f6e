"""Per-generation diagnostics of a run (docs/diagnostics.md; dissertation 7.3.1, eq 5.2).

What :meth:`evbots.evolution.generation.Evolution.tell` records beside the fitness, from the
generation's own game results (every individual's own two games per tournament, the focal
view of :mod:`evbots.evolution.tournament`):

* ``oor_share``: population mean of the share of robot-steps with a wheel command out of
  range (either wheel, |command| > 1);
* ``blocked_share``: population mean of the share of robot-steps that were blocked;
* ``max_abs_command``: the largest |raw wheel command| in any game of the generation;
* ``m_term``, ``s_term``: each individual's m and s terms of eq 5.2, ``m x`` its mean
  out-of-range measure and ``s x`` its mean stuck measure over its games, in the readings
  the run's fitness uses (``fitness.out_of_range``, ``fitness.stuck``), so their spread
  across the population shows whether the terms can select for anything.

And, after scoring, :meth:`~evbots.evolution.generation.Evolution.step` measures the **sensor
dependence of the generation's fittest network** (:mod:`evbots.game.replay`): its own games
of every tournament of the generation (games ``2b`` as red and ``2b + 1`` as green) are
replayed on the blind stream, and the share of its robot-steps whose clipped commands
change from the commands as played is recorded. The engine's probe reads the commands as
played from the tournament's results (the run asks for them: ``GameBatch.record_commands``,
:func:`with_commands`) where the engine records them; elsewhere it plays the games again
with recording. That needs the real engine:
a *sensor probe* (:class:`SensorProbe`), which the engine declares as the ``sensor_probe``
of its :class:`~evbots.game.types.EngineCapabilities` (as
:data:`evbots.game.engine.play_games` does); without one (a plain function) the value is
None. The probe is a pure function of the games, so
runs stay deterministic and resume exact.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any, Protocol

import numpy as np

from evbots.evolution.fitness import FitnessConstants
from evbots.evolution.tournament import Tournament
from evbots.game.types import GameBatch, GameResults, PlayFn, capabilities_of

__all__ = ["SensorProbe", "population_measures", "sensor_probe_for",
           "fittest_sensor_dependence", "with_commands"]


class SensorProbe(Protocol):
    """Play ``games`` of ``batch`` again and count the focal team's robot-steps whose
    clipped commands change when it is fed the blind stream: ``(changed, robot_steps)``.

    When the engine records every robot-step's commands (its capabilities'
    ``records_commands``), the run asks for them (:func:`with_commands`) and passes the
    batch's results as ``results=``, so the probe need not play the games again; the probe
    of such an engine takes that argument (a probe of an engine that does not record
    commands is never given it)."""

    def __call__(self, networks: Sequence[Any], batch: GameBatch, games: np.ndarray,
                 focal_team: np.ndarray, results: GameResults | None = None
                 ) -> tuple[int, int]: ...


def _focal(tour: Tournament, per_team: np.ndarray) -> np.ndarray:
    """The focal team's value of each game, ``(P, 2)`` (focal-major game layout)."""
    g = np.arange(tour.n_games)
    return np.asarray(per_team)[g, tour.focal_team.astype(np.int64)].reshape(-1, 2)


def population_measures(tours: Sequence[Tournament], results: Sequence[GameResults],
                        constants: FitnessConstants) -> dict[str, Any]:
    """The generation's diagnostics from its results (module docstring)."""
    oor = np.mean([_focal(t, r.out_of_range) for t, r in zip(tours, results, strict=True)],
                  axis=0)
    blocked = np.mean([_focal(t, r.blocked_share)
                       for t, r in zip(tours, results, strict=True)], axis=0)
    oor_reading = np.mean([_focal(t, r.out_of_range_graded if constants.out_of_range ==
                                  "graded" else r.out_of_range)
                           for t, r in zip(tours, results, strict=True)], axis=0)
    stuck = np.mean([_focal(t, r.blocked_share if constants.stuck == "blocked_share"
                            else r.immobilised.astype(np.float64))
                     for t, r in zip(tours, results, strict=True)], axis=0)
    return {
        "oor_share": float(oor.mean()),
        "blocked_share": float(blocked.mean()),
        "max_abs_command": float(max(float(r.max_abs_command.max()) for r in results)),
        "m_term": constants.m * oor_reading.mean(axis=1),
        "s_term": constants.s * stuck.mean(axis=1),
    }


def sensor_probe_for(play_fn: PlayFn) -> SensorProbe | None:
    """The sensor probe that goes with a game engine (module docstring), or None: its
    capabilities' ``sensor_probe`` (:func:`evbots.game.types.capabilities_of`)."""
    return capabilities_of(play_fn).sensor_probe


def with_commands(play_fn: PlayFn, probe: SensorProbe | None,
                  batches: list[GameBatch]) -> list[GameBatch]:
    """The batches, asking the engine for every robot-step's commands when there is a probe
    to read them and the engine can give them (its capabilities' ``records_commands``, as
    :data:`evbots.game.engine.play_games`'s)."""
    if probe is None or not capabilities_of(play_fn).records_commands:
        return batches
    return [dataclasses.replace(b, record_commands=True) for b in batches]


def fittest_sensor_dependence(probe: SensorProbe, networks: Sequence[Any],
                              batches: Sequence[GameBatch], best: int,
                              results: Sequence[GameResults] | None = None) -> float | None:
    """Sensor dependence of individual ``best`` over its games of every tournament
    (``results``: the batches' results, for a probe that reads their commands)."""
    changed = total = 0
    games = np.array([2 * best, 2 * best + 1], dtype=np.int64)
    focal_team = np.array([0, 1], dtype=np.int64)
    for i, batch in enumerate(batches):
        if results is not None and results[i].commands is not None:  # with_commands asked
            c, n = probe(networks, batch, games, focal_team, results=results[i])
        else:
            c, n = probe(networks, batch, games, focal_team)
        changed, total = changed + c, total + n
    return changed / total if total else None
