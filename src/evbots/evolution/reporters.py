"""Reporters: everything that watches a run hangs off its generation events (neat-python
``reporting.py`` style), instead of living in the loop.

A :class:`ReporterSet` fans the events out, in order, to its reporters:

* ``start(ctx)`` — the run (or a resumed run) begins at ``ctx.first_generation``;
* ``generation(record, state)`` — generation ``record.generation`` was played and scored
  and ``state`` (the next generation) was bred;
* ``end(state)`` — the run stops.

The run always installs :class:`DBReporter` then :class:`CheckpointReporter`, sharing one
:class:`BackgroundWriter` (in that order: a generation's rows are committed before the
checkpoint that moves past it, so on resume rows beyond the checkpoint are deleted and
recomputed), then :class:`ProgressReporter` unless quiet, then any reporters the caller
passes. Both write on the writer's thread while the next generation plays, so a reporter
after them that reads ``run.sqlite`` or ``checkpoint.bin`` in the same event may still
find the generation before (the writer cannot start generation g + 1's writes before that
reporter returns).
"""

from __future__ import annotations

import queue
import signal
import threading
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from evbots.evolution.checkpoint import (
    CHECKPOINT_NAME,
    EvolutionState,
    GenomePacker,
    config_identity,
    next_checkpoint_bytes,
    snapshot_path,
    write_checkpoint,
)
from evbots.evolution.genomes import GenomeOps
from evbots.evolution.record import GenerationRecord
from evbots.evolution.rundb import RunDB
from evbots.fileio import atomic_write, check_free_space
from evbots.progress import rich_progress

if TYPE_CHECKING:
    from evbots.evolution.config import EvolutionConfig

__all__ = ["RunContext", "Reporter", "ReporterSet", "BackgroundWriter", "DBReporter",
           "CheckpointReporter", "run_writers", "ProgressReporter", "RecordingReporter"]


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
        """Every reporter's ``end``, also after one raised (the progress bar stops when a
        write failed); then the first error is raised."""
        error: BaseException | None = None
        for r in self.reporters:
            try:
                r.end(state)
            except BaseException as exc:
                error = error or exc
        if error is not None:
            raise error


class BackgroundWriter:
    """The run's writes, one job at a time, in order, on one background thread, while the
    run plays on.

    Jobs are grouped by generation. The first job of generation g waits until every job
    of the generations before it has finished, so the run is never more than one
    generation ahead of its writes; the jobs of one generation run in the order they were
    submitted (the run's: ``run.sqlite`` rows, then the checkpoint). An error stops the
    writer: the jobs after it are dropped (no checkpoint is written past rows that failed)
    and the error is raised in the run's thread by the next generation's first
    :meth:`submit`, or by :meth:`wait` or :meth:`close`. ``background=False`` runs every
    job in the caller's thread at :meth:`submit`.
    """

    def __init__(self, background: bool = True) -> None:
        self.background = background
        self._jobs: queue.Queue[Callable[[], None] | None] = queue.Queue()
        self._thread: threading.Thread | None = None
        self._error: BaseException | None = None
        self._generation: int | None = None

    def submit(self, generation: int, job: Callable[[], None]) -> None:
        """Run ``job`` after every job submitted before it (the first job of a new
        generation first waits for the earlier generations' jobs)."""
        if generation != self._generation:
            self.wait()
            self._generation = generation
        if not self.background:
            job()
            return
        if self._thread is None:
            self._thread = threading.Thread(target=self._work, name="evbots-writer",
                                            daemon=True)
            self._thread.start()
        self._put(job)

    def _put(self, item: Callable[[], None] | None) -> None:
        """``Queue.put`` with SIGINT and SIGTERM held back in the main thread until it
        returns: their handlers raise (``KeyboardInterrupt``, ``Terminated``), and one
        raised inside ``put``, after the item is queued but before it is counted, would
        make the writer's ``task_done`` count one job too many (a ``ValueError`` in the
        writer thread instead of the one-line stop)."""
        held = {signal.SIGINT, signal.SIGTERM}
        if (threading.current_thread() is not threading.main_thread()
                or not hasattr(signal, "pthread_sigmask")):
            self._jobs.put(item)
            return
        old = signal.pthread_sigmask(signal.SIG_BLOCK, held)
        try:
            self._jobs.put(item)
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, old)

    def wait(self) -> None:
        """Wait until every submitted job has run; raise the first error of one."""
        if self._thread is not None:
            self._jobs.join()
        if self._error is not None:
            error, self._error = self._error, None
            raise error

    def close(self) -> None:
        """:meth:`wait`, then stop the thread (a later :meth:`submit` starts another)."""
        thread, self._thread = self._thread, None
        if thread is not None:
            self._put(None)
            thread.join()
        self._generation = None
        self.wait()

    def _work(self) -> None:
        while True:
            job = self._jobs.get()
            try:
                if job is None:
                    return
                if self._error is None:
                    job()
            except BaseException as exc:  # raised in the run's thread by wait()
                self._error = exc
            finally:
                self._jobs.task_done()


class DBReporter(Reporter):
    """Writes every generation to ``run.sqlite`` (one transaction per generation): on
    ``writer``'s thread when one is given (the run's, shared with its
    :class:`CheckpointReporter`; the connection is then used by that thread only until
    ``end``), else in the caller's thread."""

    def __init__(self, db: RunDB, writer: BackgroundWriter | None = None) -> None:
        self.db = db
        self.writer = writer or BackgroundWriter(background=False)
        self.ops: GenomeOps | None = None
        self._best: tuple[Any, bytes] | None = None

    def start(self, ctx: RunContext) -> None:
        self.ops = ctx.ops

    def generation(self, record: GenerationRecord, state: EvolutionState) -> None:
        ops = self.ops
        assert ops is not None

        def job() -> None:
            best = record.best_genome
            # the best genome is often the same (immutable) object as the generation
            # before; jobs run one at a time, in order, so _best is the previous one's
            if self._best is None or self._best[0] is not best:
                self._best = (best, ops.dumps([best]))
            self.db.write_generation(record.row(), record.individual_rows(), self._best[1])

        self.writer.submit(record.generation, job)

    def end(self, state: EvolutionState) -> None:
        self.writer.close()


class CheckpointReporter(Reporter):
    """Writes ``checkpoint.bin`` after every generation and a population snapshot every
    ``snapshot_interval`` generations (docs/evolution.md).

    The writes (encoding, fsync) run on ``writer``'s thread (a :class:`BackgroundWriter`;
    by default one of its own) while the next generation plays, one write at a time, in
    order: generation g's write runs after the jobs submitted before it on the same
    writer (the run's :class:`DBReporter`: g's rows) and after the reporters before this
    one returned (a :class:`DBReporter` without a writer has committed g's rows by then),
    and the next generation's writes wait for it. So the order resume relies on holds
    (the rows of every generation before the checkpoint's are committed; rows beyond it
    are deleted and recomputed), and a run killed during a write still finds the previous
    checkpoint or the new one, never half of one (:func:`atomic_write`). ``end`` waits
    for the last write; an error in a write is raised at the next generation or at
    ``end``. Before writing, each job checks that the folder has room for its files
    (:func:`evbots.fileio.check_free_space`): too little is
    :class:`~evbots.fileio.NotEnoughSpace` and neither file is written.
    ``background=False`` (without a ``writer``) writes in the caller's thread.
    """

    def __init__(self, background: bool = True,
                 writer: BackgroundWriter | None = None) -> None:
        self.ctx: RunContext | None = None
        self.packer: GenomePacker | None = None
        self.writer = writer or BackgroundWriter(background)

    def start(self, ctx: RunContext) -> None:
        self.ctx = ctx
        self.packer = GenomePacker(ctx.ops)
        self.identity = config_identity(ctx.config)
        self._checkpoint_bytes = 0  # the last checkpoint's size, once one is written
        snapshot_path(ctx.run_dir, 0).parent.mkdir(exist_ok=True)

    def generation(self, record: GenerationRecord, state: EvolutionState) -> None:
        ctx = self.ctx
        assert ctx is not None
        snapshot = record.generation % ctx.config.snapshot_interval == 0
        genomes = record.population.genomes
        packer = self.packer
        identity = self.identity

        def job() -> None:
            if snapshot:  # room for it and the checkpoint after it, or neither is written
                data, path = ctx.ops.dumps(genomes), snapshot_path(ctx.run_dir,
                                                                  record.generation)
                ahead = self._checkpoint_bytes or next_checkpoint_bytes(
                    ctx.run_dir, ctx.ops, genomes[0], len(genomes))
                check_free_space(path, len(data) + ahead, f"{path.name} and {CHECKPOINT_NAME}")
                atomic_write(path, data)
            self._checkpoint_bytes = (write_checkpoint(ctx.run_dir, state, ctx.ops, packer,
                                                       identity)
                                      or self._checkpoint_bytes)

        self.writer.submit(record.generation, job)

    def end(self, state: EvolutionState) -> None:
        self.writer.close()


def run_writers(db: RunDB) -> tuple[list[Reporter], BackgroundWriter]:
    """A run's :class:`DBReporter` and :class:`CheckpointReporter`, in that order, on one
    shared :class:`BackgroundWriter` (the rows of g, then the checkpoint past g, while g + 1
    plays), and that writer."""
    writer = BackgroundWriter()
    return [DBReporter(db, writer), CheckpointReporter(writer=writer)], writer


class ProgressReporter(Reporter):
    """A rich progress bar: generation, world, wins (and rolling mean), seconds/generation,
    elapsed time and ETA."""

    def __init__(self, console: Any = None) -> None:
        self.console = console
        self.progress: Any = None
        self.task: Any = None

    def start(self, ctx: RunContext) -> None:
        self.progress = rich_progress(
            ["{task.fields[world]}", "wins {task.fields[wins]}", "{task.fields[speed]}"],
            bold=True, console=self.console)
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
