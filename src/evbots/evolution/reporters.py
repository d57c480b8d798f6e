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

import threading
from collections.abc import Callable, Sequence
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
        self._best: tuple[Any, bytes] | None = None

    def start(self, ctx: RunContext) -> None:
        self.ops = ctx.ops

    def generation(self, record: GenerationRecord, state: EvolutionState) -> None:
        assert self.ops is not None
        best = record.best_genome
        # the best genome is often the same (immutable) object as the generation before
        if self._best is None or self._best[0] is not best:
            self._best = (best, self.ops.dumps([best]))
        self.db.write_generation(record.row(), record.individual_rows(), self._best[1])


class CheckpointReporter(Reporter):
    """Writes ``checkpoint.bin`` after every generation and a population snapshot every
    ``snapshot_interval`` generations (docs/evolution.md).

    The writes (encoding, fsync) run on a background thread while the next generation
    plays, one write at a time, in order: generation g's write starts only after the
    reporters before this one (the database) have committed g's rows, and the next
    generation's write waits for it. So the order resume relies on holds (the rows of
    every generation before the checkpoint's are committed; rows beyond it are deleted
    and recomputed), and a run killed during a write still finds the previous checkpoint
    or the new one, never half of one (:func:`atomic_write`). ``end`` waits for the last
    write; an error in a write is raised at the next generation or at ``end``.
    ``background=False`` writes in the caller's thread.
    """

    def __init__(self, background: bool = True) -> None:
        self.ctx: RunContext | None = None
        self.packer: GenomePacker | None = None
        self.background = background
        self._thread: threading.Thread | None = None
        self._error: BaseException | None = None

    def start(self, ctx: RunContext) -> None:
        self.ctx = ctx
        self.packer = GenomePacker(ctx.ops)
        self.identity = config_identity(ctx.config)
        snapshot_path(ctx.run_dir, 0).parent.mkdir(exist_ok=True)

    def _wait(self) -> None:
        if self._thread is not None:
            self._thread.join()
            self._thread = None
        if self._error is not None:
            error, self._error = self._error, None
            raise error

    def _run(self, job: Callable[[], None]) -> None:
        try:
            job()
        except BaseException as exc:  # raised in the run's thread by _wait
            self._error = exc

    def generation(self, record: GenerationRecord, state: EvolutionState) -> None:
        ctx = self.ctx
        assert ctx is not None
        self._wait()
        snapshot = record.generation % ctx.config.snapshot_interval == 0
        genomes = record.population.genomes
        packer = self.packer
        identity = self.identity

        def job() -> None:
            if snapshot:
                atomic_write(snapshot_path(ctx.run_dir, record.generation),
                             ctx.ops.dumps(genomes))
            write_checkpoint(ctx.run_dir, state, ctx.ops, packer, identity)

        if not self.background:
            job()
            return
        self._thread = threading.Thread(target=self._run, args=(job,),
                                        name="evbots-checkpoint")
        self._thread.start()

    def end(self, state: EvolutionState) -> None:
        self._wait()


class ProgressReporter(Reporter):
    """A rich progress bar: generation, world, wins (and rolling mean), seconds/generation,
    elapsed time and ETA."""

    def __init__(self, console: Any = None) -> None:
        self.console = console
        self.progress: Any = None
        self.task: Any = None

    def start(self, ctx: RunContext) -> None:
        from rich.progress import (
            BarColumn,
            MofNCompleteColumn,
            Progress,
            TextColumn,
            TimeElapsedColumn,
            TimeRemainingColumn,
        )

        self.progress = Progress(
            TextColumn("[bold]{task.description}"), BarColumn(), MofNCompleteColumn(),
            TextColumn("{task.fields[world]}"), TextColumn("wins {task.fields[wins]}"),
            TextColumn("{task.fields[speed]}"), TextColumn("elapsed"), TimeElapsedColumn(),
            TextColumn("ETA"), TimeRemainingColumn(), console=self.console, transient=False)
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
