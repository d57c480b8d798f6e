"""Every figure a run directory's own data allow (``evbots plot DIR --out FIGDIR``).

See docs/figures.md.

:func:`plot_run` writes, into the output folder, whichever of these the run holds the data
for, and skips the rest with a one-line reason (returned through ``skipped`` and logged on
the ``evbots.figures`` logger):

============================  ===========  ===================================================
file                          figure       data
============================  ===========  ===================================================
``training.png``              Fig 5.2-5.5  ``run.sqlite`` generations
``network_size.png``          (docs/evolution.md)   ``run.sqlite`` generations and individuals
``diagnostics.png``           (7.3.1)      ``run.sqlite`` generations (docs/diagnostics.md)
``best_network.png``          Fig 4.7      ``run.sqlite`` best genome of the last generation
``fig5_1_training_worlds.png``  Fig 5.1    the run's worlds, when they are train1 … train7
``worlds.png``                             the run's worlds otherwise
``fig6_1_test_worlds.png``    Fig 6.1      the built-in testing worlds (always)
``fig6_2_populations.png``    Fig 6.2      ``sweep/fig6_2.json`` (several runs against kb)
``fig6_3_sweep.png``          Fig 6.3      ``sweep/fig6_3.json``
``fig6_4_final.png``          Fig 6.4      ``sweep/fig6_4.json``
============================  ===========  ===================================================

Only a directory that is not a run (no such folder, no ``config.json``, a bad
configuration) is an error: :class:`~evbots.evolution.run_dir.RunError`, one line.
"""

from __future__ import annotations

import functools
import logging
from collections.abc import Callable, Collection
from pathlib import Path

from evbots.evolution.run_dir import RunError, load_run_config
from evbots.figures.bars import FigureError, plot_final, plot_populations, plot_sweep
from evbots.figures.diagnostics import plot_diagnostics
from evbots.figures.networks_fig import plot_best_network, plot_network_sizes
from evbots.figures.thumbnails import plot_test_worlds, plot_training_worlds, plot_worlds
from evbots.figures.training import plot_training
from evbots.worlds import TRAINING_SEQUENCE, WorldError

__all__ = ["FigureError", "RunError", "FIGURE_FILES", "SWEEP_FILES", "plot_run"]

log = logging.getLogger("evbots.figures")

#: Output file of each figure of :func:`plot_run`.
FIGURE_FILES = {
    "training": "training.png",
    "network_size": "network_size.png",
    "diagnostics": "diagnostics.png",
    "best_network": "best_network.png",
    "training_worlds": "fig5_1_training_worlds.png",
    "worlds": "worlds.png",
    "test_worlds": "fig6_1_test_worlds.png",
    "populations": "fig6_2_populations.png",
    "sweep": "fig6_3_sweep.png",
    "final": "fig6_4_final.png",
}
#: Inputs of the chapter-6 bar figures, relative to the run directory.
SWEEP_FILES = {"populations": "sweep/fig6_2.json", "sweep": "sweep/fig6_3.json",
               "final": "sweep/fig6_4.json"}


def plot_run(run_dir: str | Path, out_dir: str | Path, *, proportions: bool = False,
             only: Collection[str] | None = None,
             skipped: list[str] | None = None) -> list[Path]:
    """Write every figure available from the run in ``run_dir`` into ``out_dir`` (created
    if needed); return the files written, in the order of the module table.

    Args:
        proportions: bar figures show shares of the games instead of counts.
        only: draw only these figures (keys of :data:`FIGURE_FILES`); default all.
        skipped: if given, receives one line per figure left out for want of data, and why
            (figures left out by ``only`` are not listed).

    Raises:
        RunError: ``run_dir`` is not a run directory.
        ValueError: ``only`` names an unknown figure.
        OSError: ``out_dir`` cannot be created.
    """
    run_dir, out_dir = Path(run_dir), Path(out_dir)
    wanted = set(FIGURE_FILES) if only is None else set(only)
    if wanted - set(FIGURE_FILES):
        raise ValueError(f"unknown figure(s) {', '.join(sorted(wanted - set(FIGURE_FILES)))}"
                         f"; known: {', '.join(FIGURE_FILES)}")
    config = load_run_config(run_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    notes = skipped if skipped is not None else []

    def attempt(key: str, make: Callable[[Path], Path],
                expected: tuple[type[Exception], ...]) -> None:
        if key not in wanted:
            return
        path = out_dir / FIGURE_FILES[key]
        try:
            written.append(make(path))
        except expected as exc:
            notes.append(f"{FIGURE_FILES[key]}: {exc}")
            log.info("skipped %s: %s", FIGURE_FILES[key], exc)
            return
        log.info("wrote %s", path)

    attempt("training", lambda p: plot_training(run_dir, p), (RunError,))
    attempt("network_size", lambda p: plot_network_sizes(run_dir, p), (RunError,))
    attempt("diagnostics", lambda p: plot_diagnostics(run_dir, p), (RunError,))
    attempt("best_network", lambda p: plot_best_network(run_dir, p), (RunError,))
    if list(config.worlds) == list(TRAINING_SEQUENCE):
        attempt("training_worlds", plot_training_worlds, (WorldError,))
    else:
        attempt("worlds", lambda p: plot_worlds(
            config.worlds, p, title=f"{config.name}: training world"
            + ("s" if len(config.worlds) > 1 else "")), (WorldError,))
    attempt("test_worlds", plot_test_worlds, (WorldError,))
    plots = {"populations": plot_populations, "sweep": plot_sweep, "final": plot_final}
    for key, rel in SWEEP_FILES.items():
        source = run_dir / rel
        if key not in wanted:
            continue
        if not source.is_file():
            notes.append(f"{FIGURE_FILES[key]}: no {rel}")
            log.info("skipped %s: no %s", FIGURE_FILES[key], rel)
            continue
        plot = plots[key]
        attempt(key, functools.partial(plot, source, proportions=proportions),
                (FigureError,))
    return written
