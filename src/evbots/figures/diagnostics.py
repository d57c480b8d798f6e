"""The per-generation diagnostics of a run (docs/diagnostics.md; dissertation 7.3.1), six
panels over the generations:

=====  ==================================================================================
axes   what
=====  ==================================================================================
0      out-of-range share and blocked-step share (population means), 0-1
1      sensor dependence of the fittest network and the mode-2 share, 0-1
2      the largest |raw wheel command| of the generation (log scale)
3      the m and s terms of eq 5.2 across the population: min-max bands and std lines
4      network sizes: mean and fittest neurons (left), mean connections (right axis)
5      mean neuron age (left) and distinct lineages (right axis)
=====  ==================================================================================

A database written before the diagnostic columns existed has None there: those panels say
"not recorded" instead of drawing (the others still draw). :func:`read_diagnostics` reads
the columns, :func:`make_diagnostics_figure` draws them and returns the Figure (tests look
at its lines), :func:`plot_diagnostics` writes the PNG.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from evbots.evolution.run_dir import RunError
from evbots.evolution.rundb import DB_NAME, RunDB
from evbots.figures.style import save
from evbots.figures.training import condition_label, run_database

__all__ = ["DIAGNOSTIC_SERIES", "Diagnostics", "read_diagnostics", "make_diagnostics_figure",
           "plot_diagnostics"]

#: The ``generations`` columns the figure draws.
DIAGNOSTIC_SERIES = ("oor_share", "blocked_share", "sensor_dependence", "mode2_share",
                     "max_abs_command", "m_term_min", "m_term_max", "m_term_std",
                     "s_term_min", "s_term_max", "s_term_std", "neurons_mean",
                     "best_neurons", "connections_mean", "neuron_age_mean",
                     "distinct_lineages")

_LEGEND = {"loc": "upper left", "bbox_to_anchor": (1.12, 1.0), "fontsize": 8,
           "frameon": False, "borderaxespad": 0.0}


@dataclass(frozen=True)
class Diagnostics:
    """Per-generation series (NaN where a generation did not record one)."""

    generation: np.ndarray
    series: dict[str, np.ndarray]
    title: str

    def has(self, name: str) -> bool:
        return bool(np.isfinite(self.series[name]).any())


def read_diagnostics(run_dir: str | Path) -> Diagnostics:
    """The diagnostic series of the run in ``run_dir``.

    Raises:
        RunError: not a run directory, no database, or no generation recorded yet.
    """
    config, db_path = run_database(run_dir)
    with RunDB(db_path) as db:
        rows = db.generations(include_timing=False)
    if not rows:
        raise RunError(f"{run_dir}: {DB_NAME} holds no generation yet")
    series = {k: np.array([np.nan if r[k] is None else float(r[k]) for r in rows])
              for k in DIAGNOSTIC_SERIES}
    return Diagnostics(generation=np.array([r["generation"] for r in rows]), series=series,
                       title=f"{config.name}: {condition_label(config)}, diagnostics")


def _missing(ax: Axes) -> None:
    ax.text(0.5, 0.5, "not recorded in this run", transform=ax.transAxes, ha="center",
            va="center", color="#777777")


def make_diagnostics_figure(data: Diagnostics, title: str | None = None) -> Figure:
    """The six panels of the module table for ``data`` (not saved)."""
    fig = Figure(figsize=(10.0, 10.0))
    axes = fig.subplots(3, 2, sharex=True).reshape(-1)
    g, s = data.generation, data.series

    def lines(ax: Axes, names: list[tuple[str, str, str]], ylabel: str,
              unit_range: bool = False) -> None:
        drawn = False
        for key, label, colour in names:
            if data.has(key):
                ax.plot(g, s[key], color=colour, lw=1.3, label=label)
                drawn = True
        if not drawn:
            _missing(ax)
        if unit_range:
            ax.set_ylim(-0.03, 1.03)
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        if drawn:
            ax.legend(**_LEGEND)

    lines(axes[0], [("oor_share", "out-of-range share", "#d62728"),
                    ("blocked_share", "blocked share", "#ff7f0e")], "share of robot-steps",
          unit_range=True)
    lines(axes[1], [("sensor_dependence", "sensor dependence (fittest)", "#1f77b4"),
                    ("mode2_share", "mode-2 share", "#2ca02c")], "share", unit_range=True)
    ax = axes[2]
    if data.has("max_abs_command"):
        ax.semilogy(g, np.maximum(s["max_abs_command"], 1e-3), color="#9467bd", lw=1.3,
                    label="largest |raw command|")
        ax.axhline(1.0, color="#777777", ls="--", lw=1.0, label="motor range 1")
        ax.legend(**_LEGEND)
    else:
        _missing(ax)
    ax.set_ylabel("|command|")
    ax.grid(alpha=0.3)
    ax = axes[3]
    drawn = False
    for term, colour in (("m_term", "#d62728"), ("s_term", "#8c564b")):
        if data.has(f"{term}_min"):
            ax.fill_between(g, s[f"{term}_min"], s[f"{term}_max"], color=colour, alpha=0.2,
                            label=f"{term[0]} term min-max")
            ax.plot(g, s[f"{term}_std"], color=colour, lw=1.3, label=f"{term[0]} term std")
            drawn = True
    if drawn:
        ax.legend(**_LEGEND)
    else:
        _missing(ax)
    ax.set_ylabel("eq 5.2 penalty term")
    ax.grid(alpha=0.3)
    lines(axes[4], [("neurons_mean", "neurons (mean)", "#1f77b4"),
                    ("best_neurons", "neurons (fittest)", "#17becf")], "neurons")
    right = axes[4].twinx()
    right.plot(g, s["connections_mean"], color="#7f7f7f", lw=1.0, ls=":",
               label="connections (mean, right)")
    right.set_ylabel("connections")
    right.legend(loc="lower left", bbox_to_anchor=(1.12, 0.0), fontsize=8, frameon=False)
    lines(axes[5], [("neuron_age_mean", "neuron age (mean)", "#bcbd22")], "generations")
    right = axes[5].twinx()
    right.step(g, s["distinct_lineages"], where="post", color="#111111", lw=1.0,
               label="distinct lineages (right)")
    right.set_ylabel("lineages")
    right.legend(loc="lower left", bbox_to_anchor=(1.12, 0.0), fontsize=8, frameon=False)
    for ax in axes[4:]:
        ax.set_xlabel("generation")
    fig.suptitle(title or data.title, fontsize=12)
    fig.tight_layout()
    return fig


def plot_diagnostics(run_dir: str | Path, path: str | Path) -> Path:
    """Write the diagnostics figure of the run in ``run_dir`` to ``path``."""
    path = Path(path)
    save(make_diagnostics_figure(read_diagnostics(run_dir)), path)
    return path
