"""Evolution runs: :func:`evolve`, :func:`resume` and :func:`advance_runs` (dissertation
5.3-5.4; docs/evolution.md, docs/limits.md).

They drive the generation loop (:class:`~evbots.evolution.generation.Evolution`, ask and
tell) with an injected game engine (``play_fn``, see :mod:`evbots.game.types`) and write
the run directory::

    DIR/config.json              the resolved EvolutionConfig
    DIR/run.sqlite               one row per generation (+ individuals, best genomes)
    DIR/checkpoint.bin           the state after the last finished generation
    DIR/populations/gen_0000.bin population snapshots, every snapshot_interval (<= 50)

Generation g's rows are committed before the checkpoint that moves past g is written; on
resume every row from the checkpoint's generation on is deleted and recomputed, so a run
killed at any moment resumes to exactly the database an uninterrupted run writes. Both
are written by one background thread while generation g + 1 plays
(:class:`~evbots.evolution.reporters.BackgroundWriter`: g's rows, then the checkpoint,
and g + 1's writes start only after them), so a killed run's database ends at the
checkpoint's generation or the one before it.

The loop itself is :mod:`evbots.evolution.generation`, the readers of a run's best genomes
and snapshots :mod:`evbots.evolution.run_readers`; their public names are importable from
here too.
"""

from __future__ import annotations

import contextlib
import dataclasses
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

from evbots.evolution.checkpoint import (
    CheckpointError,
    EvolutionState,
    config_identity,
    read_checkpoint,
)
from evbots.evolution.config import (
    ConfigError,
    EvolutionConfig,
    config_from_dict,
)
from evbots.evolution.generation import (
    Evolution,
    WorldLoader,
    _default_world_loader,
    genome_ops_for,
)
from evbots.evolution.genomes import GenomeOps
from evbots.evolution.lock import write_lock
from evbots.evolution.lockstep import step_together
from evbots.evolution.reporters import (
    ProgressReporter,
    Reporter,
    ReporterSet,
    RunContext,
    run_writers,
)
from evbots.evolution.run_dir import (
    CONFIG_NAME,
    RunError,
    check_space,
    has_files,
    load_run_config,
    make_dir,
    write_config,
)
from evbots.evolution.run_readers import best_genome, load_snapshot
from evbots.evolution.rundb import DB_NAME, RunDB
from evbots.fileio import remove_temporaries
from evbots.game.types import PlayFn

__all__ = ["Evolution", "evolve", "resume", "advance_runs", "RunTarget", "genome_ops_for",
           "best_genome", "load_snapshot", "CONFIG_NAME"]


@dataclasses.dataclass
class _Job:
    """A run being driven: its Evolution, directory and target generation count."""

    evo: Evolution
    run_dir: Path
    target: int
    discard_later: bool = False


@contextlib.contextmanager
def _reporting(job: _Job, reporters: Sequence[Reporter], quiet: bool
               ) -> Iterator[ReporterSet]:
    """The run's reporters (its database and checkpoint writers first), started on its
    ``run.sqlite`` after the checks against its checkpoint, ended however the drive ends."""
    evo, run_dir = job.evo, job.run_dir
    with RunDB(run_dir / DB_NAME, create=True) as db:
        done = db.last_generation()
        done = -1 if done is None else done
        g = evo.state.generation
        if done < g - 1:
            raise RunError(f"{run_dir}: run.sqlite ends at generation {done} but the "
                           f"checkpoint is at generation {g}")
        if done > g + 1 and not job.discard_later:
            # a run killed between a generation's rows and its checkpoint has at most the
            # rows of generation g (both are written on a background thread, the rows of g
            # then the checkpoint past g, while g + 1 plays, reporters.BackgroundWriter;
            # runs of evbots before it wrote the rows in the run's thread and could also
            # leave those of g + 1); more means the checkpoint is older than the records
            raise RunError(f"{run_dir}: run.sqlite holds generations up to {done} but the "
                           f"checkpoint continues from generation {g}; refusing to delete "
                           f"generations {g}-{done} (resume --discard-later replays them)")
        db.truncate(g)
        writers, _ = run_writers(db)  # the rows of g, then the checkpoint past g, in order
        rs = ReporterSet(writers + ([] if quiet else [ProgressReporter()]) + list(reporters))
        rs.start(RunContext(run_dir=run_dir, config=evo.config, ops=evo.ops,
                            first_generation=evo.state.generation, target=job.target))
        try:
            yield rs
        finally:
            rs.end(evo.state)


def _drive(jobs: Sequence[_Job], play_fn: PlayFn, reporters: Sequence[Reporter],
           quiet: bool) -> list[EvolutionState]:
    """Step every run below its target, one generation of all of them at a time
    (:func:`~evbots.evolution.lockstep.step_together`), each record to its own reporters;
    a run at its target drops out. The runs' final states, in order."""
    with contextlib.ExitStack() as stack:
        sets = [stack.enter_context(_reporting(job, reporters, quiet)) for job in jobs]
        while True:
            live = [k for k, job in enumerate(jobs) if job.evo.state.generation < job.target]
            if not live:
                break
            records = step_together([jobs[k].evo for k in live], play_fn)
            for k, record in zip(live, records, strict=True):
                sets[k].generation(record, jobs[k].evo.state)
    return [job.evo.state for job in jobs]


def _check_worlds(config: EvolutionConfig, loader: WorldLoader) -> None:
    for name in config.worlds:
        try:
            loader(name)
        except Exception as exc:  # a world error of any kind is a config error here
            raise RunError(f"world {name!r}: {exc}") from None


def evolve(config: EvolutionConfig, out_dir: str | Path, play_fn: PlayFn,
           generations: int | None = None, reporters: Sequence[Reporter] = (), *,
           quiet: bool = False, genome_ops: GenomeOps | None = None,
           world_loader: WorldLoader | None = None) -> EvolutionState:
    """Start a run in the new (or empty) directory ``out_dir`` and evolve it.

    Args:
        config: the resolved configuration (saved as ``config.json``).
        play_fn: the game engine (:data:`evbots.game.types.PlayFn`).
        generations: stop when this many generations have been played in total
            (default ``config.generations``); written into the saved config as its
            ``generations``, so a later :func:`resume` continues to the same length.
        reporters: extra reporters, after the database, checkpoint and progress ones.
        quiet: no progress bar.
        genome_ops: genome operations (default: the real networks with the config's rates).
        world_loader: maps world names to worlds (default :func:`evbots.worlds.load_world`).

    Raises:
        RunError: ``out_dir`` exists and is not empty, or a world cannot be loaded.
        LockError: another process is writing ``out_dir`` (:mod:`evbots.evolution.lock`).
        evbots.fileio.NotEnoughSpace: the folder has no room for the first checkpoint
            (checked before anything is written), or, later, for a checkpoint.
    """
    with _started(config, out_dir, generations, genome_ops, world_loader) as job:
        return _drive([job], play_fn, reporters, quiet)[0]


@contextlib.contextmanager
def _started(config: EvolutionConfig, out_dir: str | Path, generations: int | None,
             genome_ops: GenomeOps | None, world_loader: WorldLoader | None
             ) -> Iterator[_Job]:
    """A new run in ``out_dir`` (:func:`evolve`'s checks, its config written), under the
    run's write lock until the block ends."""
    run_dir = Path(out_dir)
    config = _with_generations(config, generations)
    if run_dir.exists() and not run_dir.is_dir():
        raise RunError(f"{run_dir}: a file is in the way (the run needs a new directory)")
    if run_dir.is_dir() and has_files(run_dir):
        raise RunError(f"{run_dir}: already exists and is not empty; refusing to overwrite "
                       "it (use resume to continue a run)")
    loader = world_loader or _default_world_loader
    _check_worlds(config, loader)
    ops = genome_ops or genome_ops_for(config)
    state = Evolution.initial_state(config, ops)
    check_space(run_dir, config, ops, state)
    make_dir(run_dir)
    with write_lock(run_dir, "run"):
        # checked again under the lock: two starts into one new directory both passed
        # the check above, only the one holding the lock may go on
        remove_temporaries(run_dir)  # a start killed while writing config.json
        if has_files(run_dir):
            raise RunError(f"{run_dir}: already exists and is not empty; refusing to "
                           "overwrite it (use resume to continue a run)")
        write_config(run_dir, config)
        yield _Job(Evolution(config, ops, state, loader), run_dir, config.generations)


def _with_generations(config: EvolutionConfig, generations: int | None) -> EvolutionConfig:
    """``config`` with ``generations`` (validated like every config), or as it is."""
    if generations is None or generations == config.generations:
        return config
    try:
        return config_from_dict({**config.to_json(), "generations": generations},
                                source="generations")
    except ConfigError as exc:
        raise RunError(str(exc)) from None


def resume(out_dir: str | Path, play_fn: PlayFn, generations: int | None = None,
           reporters: Sequence[Reporter] = (), *, quiet: bool = False,
           genome_ops: GenomeOps | None = None,
           world_loader: WorldLoader | None = None,
           discard_later: bool = False) -> EvolutionState:
    """Continue the run in ``out_dir`` from its last checkpoint to ``generations`` in total
    (default: the saved config's ``generations``).

    The checkpoint must carry this run's identity (:func:`~evbots.evolution.checkpoint.
    config_identity`). The rows of the checkpoint's own generation (a run killed after
    committing them, before the checkpoint) are recomputed; rows of later generations
    mean the checkpoint is older than the database and are deleted and replayed only with
    ``discard_later``.

    Raises:
        RunError: not a run directory, a corrupt checkpoint, or an inconsistent database.
        LockError: another process is writing the run (:mod:`evbots.evolution.lock`).
        evbots.fileio.NotEnoughSpace: the folder has no room for the next checkpoint
            (checked before anything is written), or, later, for a checkpoint.
    """
    with _resumed(out_dir, generations, genome_ops, world_loader, discard_later) as job:
        return _drive([job], play_fn, reporters, quiet)[0]


@contextlib.contextmanager
def _resumed(out_dir: str | Path, generations: int | None, genome_ops: GenomeOps | None,
             world_loader: WorldLoader | None, discard_later: bool) -> Iterator[_Job]:
    """The run in ``out_dir`` at its checkpoint (:func:`resume`'s checks, its new length
    written), under the run's write lock until the block ends."""
    run_dir = Path(out_dir)
    load_run_config(run_dir)
    with write_lock(run_dir, "run"):
        config = load_run_config(run_dir)
        loader = world_loader or _default_world_loader
        ops = genome_ops or genome_ops_for(config)
        remove_temporaries(run_dir)
        if (run_dir / "populations").is_dir():
            remove_temporaries(run_dir / "populations")
        try:
            state = read_checkpoint(run_dir, ops, config_identity(config))
        except CheckpointError as exc:
            raise RunError(str(exc)) from None
        if state is None:  # killed before the first checkpoint: start again, identically
            state = Evolution.initial_state(config, ops)
        check_space(run_dir, config, ops, state)
        longer = _with_generations(config, generations)
        if longer is not config:  # the new length is the run's: a later resume keeps it
            write_config(run_dir, longer)
            config = longer
        yield _Job(Evolution(config, ops, state, loader), run_dir, config.generations,
                   discard_later)


@dataclasses.dataclass(frozen=True)
class RunTarget:
    """One run of :func:`advance_runs`: ``run_dir`` advanced to ``generations`` in total,
    started from ``config`` (a new or empty directory, as :func:`evolve`) or, without one,
    continued from its checkpoint (as :func:`resume`)."""

    run_dir: Path
    generations: int
    config: EvolutionConfig | None = None


def _shared(loader: WorldLoader) -> WorldLoader:
    """``loader`` remembering what it loaded: runs given it share their world objects, so
    their batches can share an engine call (:func:`~evbots.game.types.play_batches`
    merges batches of one world object only)."""
    loaded: dict[str, Any] = {}

    def load(name: str) -> Any:
        if name not in loaded:
            loaded[name] = loader(name)
        return loaded[name]

    return load


def advance_runs(targets: Sequence[RunTarget], play_fn: PlayFn, *,
                 world_loader: WorldLoader | None = None) -> list[EvolutionState]:
    """Advance several runs together, quietly: each generation of the runs below their
    targets in one :func:`~evbots.evolution.lockstep.step_together` (one engine call where
    their batches are compatible), every run's files the bytes that :func:`evolve` or
    :func:`resume` of it alone writes (docs/speed.md, "Several runs per call"). Every
    run is checked and locked before any plays; the runs' final states, in order.

    Raises: what :func:`evolve` and :func:`resume` raise, for the first run that fails.
    """
    loader = _shared(world_loader or _default_world_loader)
    with contextlib.ExitStack() as stack:
        jobs = [stack.enter_context(
            _started(t.config, t.run_dir, t.generations, None, loader) if t.config is not None
            else _resumed(t.run_dir, t.generations, None, loader, False)) for t in targets]
        return _drive(jobs, play_fn, (), quiet=True)

