"""A run directory's files beside the loop that writes them (:mod:`evbots.evolution.run`;
docs/evolution.md, docs/limits.md): its saved configuration, the room for the next
checkpoint, and the error that says a directory cannot be created, read or resumed."""

from __future__ import annotations

import json
from pathlib import Path

from evbots.evolution.checkpoint import CHECKPOINT_NAME, EvolutionState, next_checkpoint_bytes
from evbots.evolution.config import ConfigError, EvolutionConfig, load_config
from evbots.evolution.genomes import GenomeOps
from evbots.evolution.lock import LOCK_NAME
from evbots.fileio import atomic_write, check_free_space

__all__ = ["CONFIG_NAME", "RunError", "check_space", "has_files", "load_run_config",
           "make_dir", "write_config"]

CONFIG_NAME = "config.json"


class RunError(RuntimeError):
    """A run directory cannot be created, read or resumed; the message says why."""


def check_space(run_dir: Path, config: EvolutionConfig, ops: GenomeOps,
                 state: EvolutionState) -> None:
    """Room in the run's folder for its next checkpoint, and for the population snapshot
    written beside it when the next generation has one, before anything is written
    (:class:`evbots.fileio.NotEnoughSpace`; docs/limits.md)."""
    pop = state.population
    # the hall of fame's genomes are in the checkpoint too (at most hall_of_fame.size)
    needed = next_checkpoint_bytes(run_dir, ops, pop.genomes[0],
                                   len(pop) + config.hall_of_fame.size)
    if state.generation % config.snapshot_interval == 0:
        needed *= 2
    check_free_space(run_dir / CHECKPOINT_NAME, needed, CHECKPOINT_NAME)


def write_config(run_dir: Path, config: EvolutionConfig) -> None:
    atomic_write(run_dir / CONFIG_NAME,
                 (json.dumps(config.to_json(), indent=2) + "\n").encode())


def has_files(run_dir: Path) -> bool:
    """Whether ``run_dir`` holds anything but the lock file and killed writes' temporaries."""
    return any(p.name != LOCK_NAME and not (p.name.startswith(".") and ".tmp-" in p.name)
               for p in run_dir.iterdir())


def make_dir(run_dir: Path) -> None:
    try:
        run_dir.mkdir(parents=True, exist_ok=True)
    except FileExistsError:
        raise RunError(f"{run_dir}: a file is in the way of the run directory or one of "
                       "its parents") from None
    except OSError as exc:
        raise RunError(f"{run_dir}: cannot create the run directory "
                       f"({exc.strerror or exc})") from None


def load_run_config(run_dir: str | Path) -> EvolutionConfig:
    """The saved configuration of a run directory; :class:`RunError` if it is not a run."""
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise RunError(f"{run_dir}: no such run directory")
    if not (run_dir / CONFIG_NAME).is_file():
        raise RunError(f"{run_dir}: not an evbots run directory (no {CONFIG_NAME})")
    try:
        return load_config(run_dir / CONFIG_NAME, legacy=True)
    except ConfigError as exc:
        raise RunError(f"bad run configuration: {exc}") from None
