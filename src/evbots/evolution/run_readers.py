"""The readers of a finished or running run directory: :func:`best_genome` and
:func:`load_snapshot` (the evolved populations of dissertation 5.4-5.5, whose fittest
controllers 5.6 plays; docs/evolution.md). They read what :mod:`evbots.evolution.run`
writes (``run.sqlite``, ``populations/``) and never hold a writer."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from evbots.evolution.checkpoint import snapshot_path
from evbots.evolution.generation import genome_ops_for
from evbots.evolution.genomes import GenomeFormatError, GenomeOps
from evbots.evolution.run_dir import RunError, load_run_config
from evbots.evolution.rundb import DB_NAME, RunDB

__all__ = ["best_genome", "load_snapshot"]


def best_genome(run_dir: str | Path, generation: int | None = None,
                genome_ops: GenomeOps | None = None) -> tuple[int, Any]:
    """(generation, genome) of the fittest individual of ``generation`` (default: the last
    finished generation) of a run."""
    run_dir = Path(run_dir)
    config = load_run_config(run_dir)
    ops = genome_ops or genome_ops_for(config)
    if not (run_dir / DB_NAME).is_file():
        raise RunError(f"{run_dir}: no {DB_NAME}")
    with RunDB.open_read_only(run_dir / DB_NAME) as db:  # a read never holds a writer
        found = db.best_genome(generation)
    if found is None:
        which = "any generation" if generation is None else f"generation {generation}"
        raise RunError(f"{run_dir}: no best genome for {which}")
    try:
        return found[0], ops.loads(found[1])[0]
    except GenomeFormatError as exc:
        raise RunError(f"{run_dir}: {exc}") from None


def load_snapshot(run_dir: str | Path, generation: int,
                  genome_ops: GenomeOps | None = None) -> list[Any]:
    """The population snapshot of ``generation`` (a multiple of ``snapshot_interval``)."""
    run_dir = Path(run_dir)
    config = load_run_config(run_dir)
    ops = genome_ops or genome_ops_for(config)
    path = snapshot_path(run_dir, generation)
    if not path.is_file():
        raise RunError(f"{path}: no population snapshot for generation {generation}")
    try:
        return ops.loads(path.read_bytes())
    except GenomeFormatError as exc:
        raise RunError(f"{path}: {exc}") from None

