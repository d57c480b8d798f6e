"""Several runs, one engine call per generation (docs/speed.md, "Several runs per call").

:func:`step_together` advances the same generation of several
:class:`~evbots.evolution.run.Evolution` objects (the runs of a study: one design, other
seeds or conditions) as :meth:`Evolution.step <evbots.evolution.run.Evolution.step>` does
for each alone, but plays all their tournaments in one engine call: their networks are
concatenated (run k's network i is network ``offset[k] + i`` of the call), their batches
shifted by the offsets and merged by :func:`~evbots.game.types.play_batches`, and every
run is told its own results. A game depends only on its own networks, placement, seed and
options (:class:`~evbots.game.types.PlayFn`), so every run's records, states and
checkpoints are the same bytes as when it runs alone (tests/evolution/test_together.py);
what changes is that the fused kernel can fill its 8-lane blocks across more games.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Sequence
from typing import Any

from evbots.evolution.diagnostics import fittest_sensor_dependence, sensor_probe_for, with_commands
from evbots.game.types import GameBatch, PlayFn, play_batches

__all__ = ["step_together"]


def _shifted(batch: GameBatch, offset: int) -> GameBatch:
    """``batch`` with its networks numbered from ``offset``."""
    return dataclasses.replace(batch, red_net=batch.red_net + offset,
                               green_net=batch.green_net + offset)


def step_together(runs: Sequence[Any], play_fn: PlayFn) -> list[Any]:
    """One generation of every run in ``runs`` (``Evolution`` objects), their games in as
    few engine calls as :func:`~evbots.game.types.play_batches` can make; each run's
    :class:`~evbots.evolution.record.GenerationRecord`, as its ``step`` returns it
    (``seconds``: the wall-clock time of the whole call, shared)."""
    t0 = time.perf_counter()
    probe = sensor_probe_for(play_fn)
    networks: list[Any] = []
    asked, shifted, spans = [], [], []
    for evo in runs:
        genomes = evo.networks()
        batches = with_commands(play_fn, probe, evo.ask())
        first = len(shifted)
        shifted += [_shifted(b, len(networks)) for b in batches]
        spans.append((first, len(shifted)))
        asked.append((genomes, batches))
        networks += genomes
    results = play_batches(play_fn, networks, shifted)
    records = []
    for evo, (genomes, batches), (a, b) in zip(runs, asked, spans, strict=True):
        mine = results[a:b]
        record = evo.tell(mine)
        if probe is not None:
            record = dataclasses.replace(record, sensor_dependence=fittest_sensor_dependence(
                probe, genomes, batches, record.best_index, mine))
        records.append(record)
    seconds = time.perf_counter() - t0
    return [dataclasses.replace(r, seconds=seconds) for r in records]
