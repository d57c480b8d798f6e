"""Reporters: everything that watches a run hangs off its generation events (neat-python
``reporting.py`` style), instead of living in the loop.

A :class:`ReporterSet` fans the events out, in order, to its reporters:

* ``start(ctx)`` — the run (or a resumed run) begins at ``ctx.first_generation``;
* ``generation(record, state)`` — generation ``record.generation`` was played and scored
  and ``state`` (the next generation) was bred;
* ``end(state)`` — the run stops.

The run always installs :class:`DBReporter` then :class:`CheckpointReporter` (in that order:
a generation's rows are committed before the checkpoint that moves past it, so on resume
rows beyond the checkpoint are deleted and recomputed), then :class:`ProgressReporter`
unless quiet, then any reporters the caller passes.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from evbots.evolution.checkpoint import (
    EvolutionState,
    GenomePacker,
    atomic_write,
    config_identity,
    snapshot_path,
    write_checkpoint,
)
from evbots.evolution.genomes import GenomeOps
from evbots.evolution.rundb import RunDB

if TYPE_CHECKING:
    from evbots.evolution.config import EvolutionConfig
    from evbots.evolution.run import GenerationRecord

__all__ = ["RunContext", "Reporter", "ReporterSet", "DBReporter", "CheckpointReporter",
           "ProgressReporter", "RecordingReporter"]


@dataclass(frozen=True)
class RunContext:
    """What reporters know about the run."""

    run_dir: Path
    config: EvolutionConfig
    ops: GenomeOps
    first_generation: int
    target: int


class Reporter:
    """Base reporter: every event is a no-op."""

    def start(self, ctx: RunContext) -> None:
        pass

    def generation(self, record: GenerationRecord, state: EvolutionState) -> None:
        pass

    def end(self, state: EvolutionState) -> None:
        pass


class ReporterSet(Reporter):
    """Fans every event out to its reporters, in order."""

    def __init__(self, reporters: Sequence[Reporter] = ()) -> None:
        self.reporters = list(reporters)

    def add(self, reporter: Reporter) -> None:
        self.reporters.append(reporter)

    def start(self, ctx: RunContext) -> None:
        for r in self.reporters:
            r.start(ctx)

    def generation(self, record: GenerationRecord, state: EvolutionState) -> None:
        for r in self.reporters:
            r.generation(record, state)

    def end(self, state: EvolutionState) -> None:
        for r in self.reporters:
            r.end(state)


class DBReporter(Reporter):
    """Writes every generation to ``run.sqlite`` (one transaction per generation)."""

    def __init__(self, db: RunDB) -> None:
        self.db = db
        self.ops: GenomeOps | None = None

    def start(self, ctx: RunContext) -> None:
        self.ops = ctx.ops

    def generation(self, record: GenerationRecord, state: EvolutionState) -> None:
        assert self.ops is not None
        self.db.write_generation(record.row(), record.individual_rows(),
                                 self.ops.dumps([record.best_genome]))


class CheckpointReporter(Reporter):
    """Writes ``checkpoint.bin`` after every generation and a population snapshot every
    ``snapshot_interval`` generations (SPEC 9.6)."""

    def __init__(self) -> None:
        self.ctx: RunContext | None = None
        self.packer: GenomePacker | None = None

    def start(self, ctx: RunContext) -> None:
        self.ctx = ctx
        self.packer = GenomePacker(ctx.ops)
        self.identity = config_identity(ctx.config)
        snapshot_path(ctx.run_dir, 0).parent.mkdir(exist_ok=True)

    def generation(self, record: GenerationRecord, state: EvolutionState) -> None:
        ctx = self.ctx
        assert ctx is not None
        if record.generation % ctx.config.snapshot_interval == 0:
            atomic_write(snapshot_path(ctx.run_dir, record.generation),
                         ctx.ops.dumps(record.population.genomes))
        write_checkpoint(ctx.run_dir, state, ctx.ops, self.packer, self.identity)


class ProgressReporter(Reporter):
    """A rich progress bar: generation, world, wins (and rolling mean), seconds/generation."""

    def __init__(self, console: Any = None) -> None:
        self.console = console
        self.progress: Any = None
        self.task: Any = None

    def start(self, ctx: RunContext) -> None:
        from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn

        self.progress = Progress(
            TextColumn("[bold]{task.description}"), BarColumn(), MofNCompleteColumn(),
            TextColumn("{task.fields[world]}"), TextColumn("wins {task.fields[wins]}"),
            TextColumn("{task.fields[speed]}"), console=self.console, transient=False)
        self.progress.start()
        self.task = self.progress.add_task(ctx.config.name, total=ctx.target,
                                           completed=ctx.first_generation, world="",
                                           wins="", speed="")

    def generation(self, record: GenerationRecord, state: EvolutionState) -> None:
        self.progress.update(self.task, completed=record.generation + 1, world=record.world,
                             wins=f"{record.wins:g} (avg {record.wins_rolling:.1f})",
                             speed=f"{record.seconds:.2f} s/gen")

    def end(self, state: EvolutionState) -> None:
        if self.progress is not None:
            self.progress.stop()


class RecordingReporter(Reporter):
    """Keeps every record in memory (for notebooks and tests)."""

    def __init__(self) -> None:
        self.records: list[GenerationRecord] = []
        self.starts: list[RunContext] = []

    def start(self, ctx: RunContext) -> None:
        self.starts.append(ctx)

    def generation(self, record: GenerationRecord, state: EvolutionState) -> None:
        self.records.append(record)
