"""Networks of a run: the drawing of its best individual (Fig 3.8, 4.7 style, through
:func:`evbots.networks.drawing.draw_network`) and the growth of network size over the
generations (docs/evolution.md: neurons and connections per generation), docs/figures.md.

The "best individual" here is the fittest individual of a generation as the run database
records it (``best_genomes``, by default the last generation); the chapter-6 best, picked
by 30 intra-population tournaments, is ``evbots best``'s business.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from evbots.evolution.run_dir import RunError, load_run_config
from evbots.evolution.run_readers import best_genome
from evbots.evolution.rundb import DB_NAME, RunDB
from evbots.figures.style import save
from evbots.figures.training import run_database
from evbots.networks.drawing import draw_network

__all__ = ["NetworkSizes", "read_network_sizes", "make_network_size_figure",
           "plot_network_sizes", "make_best_network_figure", "plot_best_network"]

#: Widest network drawing, inches (1400 px at the house 110 dpi is 12.7 in).
_MAX_WIDTH = 11.5


@dataclass(frozen=True)
class NetworkSizes:
    """Per-generation network sizes of a run, index-aligned with ``generation``:
    the ``generations`` table's means and the ``individuals`` table's extremes."""

    generation: np.ndarray
    neurons_mean: np.ndarray
    neurons_min: np.ndarray
    neurons_max: np.ndarray
    connections_mean: np.ndarray
    connections_min: np.ndarray
    connections_max: np.ndarray
    title: str


def read_network_sizes(run_dir: str | Path) -> NetworkSizes:
    """Network sizes per generation from ``run.sqlite``.

    Raises:
        RunError: not a run directory, no database, or no generation recorded yet.
    """
    config, db_path = run_database(run_dir)
    with RunDB(db_path) as db:
        rows = db.generations(include_timing=False)
        ext = db.conn.execute(
            "SELECT generation, MIN(neurons), MAX(neurons), MIN(connections), "
            "MAX(connections) FROM individuals GROUP BY generation ORDER BY generation"
        ).fetchall()
    if not rows:
        raise RunError(f"{run_dir}: {DB_NAME} holds no generation yet")
    gen = np.array([r["generation"] for r in rows], dtype=np.int64)
    by_gen = {int(e[0]): e[1:] for e in ext}
    # a generation without individual rows (not written by evbots, but cheap to survive)
    # gets its mean as both extremes
    lims = np.array([by_gen.get(int(g), (r["neurons_mean"], r["neurons_mean"],
                                         r["connections_mean"], r["connections_mean"]))
                     for g, r in zip(gen, rows, strict=True)], dtype=float)
    return NetworkSizes(
        generation=gen,
        neurons_mean=np.array([r["neurons_mean"] for r in rows], dtype=float),
        neurons_min=lims[:, 0], neurons_max=lims[:, 1],
        connections_mean=np.array([r["connections_mean"] for r in rows], dtype=float),
        connections_min=lims[:, 2], connections_max=lims[:, 3],
        title=f"{config.name}: network size per generation")


def make_network_size_figure(data: NetworkSizes) -> Figure:
    """Two panels side by side: neurons and connections per network, the population mean
    (a line) within the population's range (a band). ``fig.axes[0]`` neurons,
    ``fig.axes[1]`` connections; each axes' first line is the mean."""
    fig = Figure(figsize=(11.0, 3.8))
    axes = fig.subplots(1, 2, sharex=True)
    g = data.generation
    panels = (
        (axes[0], data.neurons_mean, data.neurons_min, data.neurons_max,
         "neurons per network (inputs included)", "#2a9d8f"),
        (axes[1], data.connections_mean, data.connections_min, data.connections_max,
         "connections per network", "#1d4ed8"),
    )
    for ax, mean, lo, hi, label, colour in panels:
        ax.plot(g, mean, color=colour, lw=1.8, label="population mean")
        ax.fill_between(g, lo, hi, color=colour, alpha=0.18, lw=0, label="min-max")
        ax.set_ylabel(label)
        ax.set_xlabel("generation")
        ax.grid(alpha=0.3)
        ax.legend(loc="best", fontsize=8, frameon=False)
    fig.suptitle(data.title, fontsize=12)
    fig.tight_layout()
    return fig


def plot_network_sizes(run_dir: str | Path, path: str | Path) -> Path:
    """Write the network-size figure of the run in ``run_dir`` to ``path``."""
    path = Path(path)
    save(make_network_size_figure(read_network_sizes(run_dir)), path)
    return path


def make_best_network_figure(net: Any, title: str = "") -> Any:
    """The drawing of ``net`` by :func:`evbots.networks.drawing.draw_network`, at most
    11.5 in wide (the house figure width); returns the matplotlib Figure (not saved)."""
    fig = draw_network(net, title=title)
    w, h = fig.get_size_inches()
    if w > _MAX_WIDTH:
        fig.set_size_inches(_MAX_WIDTH, h * max(0.75, _MAX_WIDTH / w))
    return fig


def plot_best_network(run_dir: str | Path, path: str | Path,
                      generation: int | None = None) -> Path:
    """Draw the fittest individual of ``generation`` (default: the last one recorded) of
    the run in ``run_dir`` to ``path``.

    Raises:
        RunError: not a run directory, or no best genome for that generation.
    """
    config = load_run_config(run_dir)
    gen, net = best_genome(run_dir, generation)
    path = Path(path)
    save(make_best_network_figure(net, title=f"{config.name}: fittest network of "
                                             f"generation {gen}"), path)
    return path
