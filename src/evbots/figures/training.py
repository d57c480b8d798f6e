"""Training curves of an evolution run in the three panels of Fig 5.2-5.5 (docs/figures.md).

The dissertation's training figures share one format (5.4): generation on every x axis;

* **top**: the bimodal fitness (eq 5.1-5.3) of the best, the mean and the worst individual
  of each generation, on one axis;
* **middle**: wins per tournament (a passive measure, at most 2 x population size) with its
  rolling mean (the value that moves an incremental run on, dissertation 5.3.1) and the threshold
  (18) as a dashed line;
* **bottom**: the world level per generation as a step plot: 1-7 for the training sequence
  ``train1`` … ``train7`` of Fig 5.1 (so an all-in-one ``train7`` run sits at 7, as in
  Fig 5.2, 5.3), otherwise the position in the run's own world list.

:func:`read_training` reads the curves from ``run.sqlite``; :func:`make_training_figure`
draws them and returns the Figure (tests look at its lines' data before it is saved);
:func:`plot_training` does both and writes the PNG.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from evbots.evolution.config import EvolutionConfig
from evbots.evolution.run_dir import RunError, load_run_config
from evbots.evolution.rundb import DB_NAME, RunDB
from evbots.figures.style import save
from evbots.worlds import TRAINING_SEQUENCE

__all__ = ["TrainingData", "read_training", "make_training_figure", "plot_training",
           "condition_label", "FIGURE_OF_PRESET"]

#: The training-data figure of each condition of Table 5.3 (every reading of it:
#: ``population4``, ``population4-sees``, ``population4-bounded``, ...).
FIGURE_OF_PRESET = {"population1": "Fig 5.2", "population2": "Fig 5.3",
                    "population3": "Fig 5.4", "population4": "Fig 5.5"}

_COLOURS = {"best": "#1f77b4", "mean": "#2ca02c", "worst": "#d62728",
            "wins": "#9e9e9e", "rolling": "#111111", "threshold": "#d62728",
            "world": "#6a3d9a"}

# legends outside the panels, on the right: they never hide a curve
_LEGEND = {"loc": "upper left", "bbox_to_anchor": (1.01, 1.0), "fontsize": 9,
           "frameon": False, "borderaxespad": 0.0}


@dataclass(frozen=True)
class TrainingData:
    """The per-generation columns of Fig 5.2-5.5, index-aligned with ``generation``."""

    generation: np.ndarray
    fitness_best: np.ndarray
    fitness_mean: np.ndarray
    fitness_worst: np.ndarray
    wins: np.ndarray
    wins_rolling: np.ndarray
    world: tuple[str, ...]
    world_level: np.ndarray
    level_names: tuple[str, ...]
    """Name of level 1, 2, …: the y tick labels of the bottom panel."""
    threshold: float
    max_wins: int
    incremental: bool
    title: str


def condition_label(config: EvolutionConfig) -> str:
    """The condition of Table 5.3 in words, e.g. 'incremental worlds, random opponent'."""
    if config.incremental and len(config.worlds) > 1:
        worlds = "incremental worlds"
    else:  # without incremental evolution the run stays in its first world
        worlds = f"single world {Path(config.worlds[0]).stem}"
    opponent = {"constant": "constant opponent", "random": "random opponent",
                "random_pair": "random opponent pairs"}.get(config.opponents,
                                                           str(config.opponents))
    return f"{worlds}, {opponent}"


def _levels(config: EvolutionConfig, names: list[str],
            index: np.ndarray) -> tuple[np.ndarray, tuple[str, ...]]:
    """World level 1-7 on the training sequence when every world is one of it, otherwise
    1 + the position in the run's world list."""
    if all(w in TRAINING_SEQUENCE for w in config.worlds):
        return (np.array([TRAINING_SEQUENCE.index(w) + 1 for w in names], dtype=np.int64),
                tuple(TRAINING_SEQUENCE))
    return index.astype(np.int64) + 1, tuple(Path(w).stem for w in config.worlds)


def run_database(run_dir: str | Path) -> tuple[EvolutionConfig, Path]:
    """A run's configuration and the path of its database (shared by the figures).

    Raises:
        RunError: not a run directory, or no database yet.
    """
    run_dir = Path(run_dir)
    config = load_run_config(run_dir)
    if not (run_dir / DB_NAME).is_file():
        raise RunError(f"{run_dir}: no {DB_NAME} (the run has not started)")
    return config, run_dir / DB_NAME


def read_training(run_dir: str | Path) -> TrainingData:
    """The training curves of the run in ``run_dir`` (its ``config.json`` and ``run.sqlite``).

    Raises:
        RunError: not a run directory, no database, or no generation recorded yet.
    """
    config, db_path = run_database(run_dir)
    with RunDB(db_path) as db:
        rows = db.generations(include_timing=False)
    if not rows:
        raise RunError(f"{run_dir}: {DB_NAME} holds no generation yet")

    def col(name: str, dtype: type = float) -> np.ndarray:
        return np.array([r[name] for r in rows], dtype=dtype)

    names = [r["world"] for r in rows]
    level, level_names = _levels(config, names, col("world_index", int))
    fig = FIGURE_OF_PRESET.get(config.name.split("-", 1)[0])
    title = f"{config.name}: {condition_label(config)}" + (f" ({fig})" if fig else "")
    return TrainingData(
        generation=col("generation", int), fitness_best=col("fitness_best"),
        fitness_mean=col("fitness_mean"), fitness_worst=col("fitness_worst"),
        wins=col("wins"), wins_rolling=col("wins_rolling"), world=tuple(names),
        world_level=level, level_names=level_names, threshold=float(config.threshold),
        max_wins=2 * config.population_size, incremental=config.incremental, title=title)


def make_training_figure(data: TrainingData, title: str | None = None) -> Figure:
    """The three panels of Fig 5.2-5.5 for ``data`` (not saved; see :func:`plot_training`).

    Axes, top to bottom: ``fig.axes[0]`` fitness (lines labelled best, mean, worst),
    ``fig.axes[1]`` wins (wins per tournament, rolling mean, threshold),
    ``fig.axes[2]`` world level (a step line, ``where="post"``).
    """
    fig = Figure(figsize=(11.0, 8.0))
    axes = fig.subplots(3, 1, sharex=True, gridspec_kw={"height_ratios": [3, 3, 2]})
    g = data.generation
    ax = axes[0]
    ax.plot(g, data.fitness_best, color=_COLOURS["best"], lw=1.6, label="best")
    ax.plot(g, data.fitness_mean, color=_COLOURS["mean"], lw=1.4, label="mean")
    ax.plot(g, data.fitness_worst, color=_COLOURS["worst"], lw=1.0, label="worst")
    ax.set_ylabel("bimodal fitness")
    ax.legend(**_LEGEND)
    ax.grid(alpha=0.3)

    ax = axes[1]
    ax.plot(g, data.wins, color=_COLOURS["wins"], lw=1.0, label="wins per tournament")
    ax.plot(g, data.wins_rolling, color=_COLOURS["rolling"], lw=1.8, label="rolling mean")
    ax.axhline(data.threshold, color=_COLOURS["threshold"], ls="--", lw=1.2,
               label=f"threshold {data.threshold:g}")
    top = max(float(np.max(data.wins)), data.threshold) * 1.15 + 1.0
    ax.set_ylim(0, min(top, data.max_wins + 1.0))
    ax.set_ylabel("wins per tournament")
    ax.legend(**_LEGEND)
    ax.grid(alpha=0.3)

    ax = axes[2]
    ax.step(g, data.world_level, where="post", color=_COLOURS["world"], lw=1.8,
            label="world level")
    ax.legend(**_LEGEND)
    n = len(data.level_names)
    ax.set_ylim(0.5, n + 0.5)
    ax.set_yticks(np.arange(1, n + 1))
    if n <= 10:
        ax.set_yticklabels([f"{i} {name}" if name != str(i) else str(i)
                            for i, name in enumerate(data.level_names, start=1)], fontsize=8)
    ax.set_ylabel("world level")
    ax.set_xlabel("generation")
    ax.grid(alpha=0.3)
    ax.set_xlim(float(g[0]), float(g[-1]) if g.size > 1 else float(g[0]) + 1.0)

    fig.suptitle(title or data.title, fontsize=12)
    fig.align_ylabels(axes)
    fig.tight_layout()
    return fig


def plot_training(run_dir: str | Path, path: str | Path) -> Path:
    """Write the Fig 5.2-5.5 training figure of the run in ``run_dir`` to ``path``."""
    path = Path(path)
    save(make_training_figure(read_training(run_dir)), path)
    return path
