"""Several runs' generations in one engine call (docs/speed.md, "Several runs per call").

:func:`step_together` advances the current generation of several
:class:`~evbots.evolution.generation.Evolution` objects (the runs of a study: one design, other
seeds or conditions) as :meth:`Evolution.step <evbots.evolution.generation.Evolution.step>` does
for one, which is :func:`step_together` of a single run: every run is asked for its
generation, their networks are concatenated (run k's network i is network
``offset[k] + i`` of the call, :func:`merged_networks`), their batches numbered from the
offsets (:func:`shifted`) and played through :func:`~evbots.game.types.play_batches`,
which plays compatible batches (one world object, ``max_steps``, options, record flags) in
one engine call and the others apart, and every run is told its own results
(:func:`spans`). A game depends only on its own networks, placement, seed and options
(:class:`~evbots.game.types.PlayFn`), so every run's records, states and checkpoints are
the bytes it gets alone (tests/evolution/test_lockstep.py).

Runs share a call only where their batches share the world *object*: give them one
world loader (:func:`evbots.evolution.run.advance_runs` does).
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Sequence
from typing import Any, Protocol

from evbots.evolution.asked import Asked
from evbots.evolution.diagnostics import (
    fittest_sensor_dependence,
    sensor_probe_for,
    with_commands,
)
from evbots.evolution.record import GenerationRecord
from evbots.game.types import GameBatch, GameResults, PlayFn, play_batches

__all__ = ["Steppable", "shifted", "merged_networks", "spans", "step_together"]


class Steppable(Protocol):
    """What :func:`step_together` needs of a run (an ``Evolution``)."""

    def networks(self) -> tuple[Any, ...]: ...

    def ask(self) -> Asked: ...

    def tell(self, asked: Asked, results: Sequence[GameResults]) -> GenerationRecord: ...


def shifted(batch: GameBatch, offset: int) -> GameBatch:
    """``batch`` with its networks numbered from ``offset`` (itself at offset 0)."""
    if offset == 0:
        return batch
    return dataclasses.replace(batch, red_net=batch.red_net + offset,
                               green_net=batch.green_net + offset)


def merged_networks(networks: Sequence[Sequence[Any]]) -> tuple[tuple[Any, ...], list[int]]:
    """The runs' networks one after another, and each run's offset into them."""
    offsets: list[int] = []
    out: list[Any] = []
    for nets in networks:
        offsets.append(len(out))
        out += nets
    return tuple(out), offsets


def spans(counts: Sequence[int]) -> list[tuple[int, int]]:
    """``(first, end)`` of each run's batches in the concatenated list, from their
    counts."""
    out, a = [], 0
    for n in counts:
        out.append((a, a + n))
        a += n
    return out


def step_together(runs: Sequence[Steppable], play_fn: PlayFn) -> list[GenerationRecord]:
    """One generation of every run of ``runs``, their games in as few engine calls as
    :func:`~evbots.game.types.play_batches` can make; each run's
    :class:`~evbots.evolution.record.GenerationRecord` with its fittest network's sensor
    dependence (the engine's probe, on the run's own networks and batches) and
    ``seconds``, the wall-clock time of the whole step shared by the runs."""
    t0 = time.perf_counter()
    probe = sensor_probe_for(play_fn)
    genomes = [evo.networks() for evo in runs]
    asked = [evo.ask() for evo in runs]
    batches = [with_commands(play_fn, probe, list(a)) for a in asked]
    networks, offsets = merged_networks(genomes)
    played = play_batches(play_fn, networks, [shifted(b, off) for bs, off in
                                              zip(batches, offsets, strict=True) for b in bs])
    records = []
    for k, (a, b) in enumerate(spans([len(bs) for bs in batches])):
        results = played[a:b]
        record = runs[k].tell(asked[k], results)
        if probe is not None:
            record = dataclasses.replace(record, sensor_dependence=fittest_sensor_dependence(
                probe, genomes[k], batches[k], record.best_index, results))
        records.append(record)
    seconds = time.perf_counter() - t0
    return [dataclasses.replace(r, seconds=seconds) for r in records]
