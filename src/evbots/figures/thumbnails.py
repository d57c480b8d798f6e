"""World thumbnails at one common scale: the training sequence of Fig 5.1 and the testing
worlds of Fig 6.1 (docs/figures.md).

Every panel is drawn at the same inches of paper per inch of world, so the sizes of the
worlds compare at a glance (train1 is 72 in across, train7 144 in): the panels' widths are
proportional to the worlds' widths and they stand on a common base line.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from matplotlib.figure import Figure

from evbots.figures.style import draw_walls, save
from evbots.worlds import TEST_WORLDS, TRAINING_SEQUENCE, World, load_world

__all__ = ["TEST_WORLD_LABELS", "make_thumbnails_figure", "plot_training_worlds",
           "plot_test_worlds", "plot_worlds"]

#: The testing worlds' names in Fig 6.3 (empty, simple, hard).
TEST_WORLD_LABELS = {"test1": "test1 (empty)", "test2": "test2 (simple)",
                     "test3": "test3 (hard)"}
#: Paper inches above the panels: their two-line titles and the figure's title.
_HEAD = 0.8
#: Paper inches below them.
_FOOT = 0.05


def _label(world: World) -> str:
    return f"{TEST_WORLD_LABELS.get(world.name, world.name)}\n{world.width:g} x {world.height:g} in"


def make_thumbnails_figure(worlds: Sequence[World | str], title: str | None = None,
                           width: float | None = None) -> Figure:
    """One row of world thumbnails at a common scale (Fig 5.1, 6.1); not saved.

    ``width`` is the figure's width in inches (default: about 3 in per 144-in world, within
    3.5-12 in); the panels share it in proportion to the worlds' widths. ``fig.axes[i]``
    shows ``worlds[i]`` with x and y limits equal to the world's size in inches.
    """
    ws = [w if isinstance(w, World) else load_world(w) for w in worlds]
    if not ws:
        raise ValueError("no worlds to draw")
    total = sum(w.width for w in ws)
    if width is None:
        width = min(max(3.2 * total / 144.0, 3.5), 12.0)
    gap = 0.12 * total / len(ws)  # blank space between panels, in world inches
    scale = width / (total + gap * (len(ws) - 1))  # paper inches per world inch
    tallest = max(w.height for w in ws)
    row = tallest * scale  # the row's height in paper inches
    height = row + _HEAD + _FOOT
    fig = Figure(figsize=(width, height))
    grid = fig.add_gridspec(1, 2 * len(ws) - 1,
                            width_ratios=[x for w in ws for x in (w.width, gap)][:-1],
                            left=0.0, right=1.0, bottom=_FOOT / height,
                            top=(_FOOT + row) / height, wspace=0.0)
    for i, w in enumerate(ws):
        ax = fig.add_subplot(grid[0, 2 * i])
        draw_walls(ax, w)
        # equal aspect in a column as wide as the world: the common scale; the panels
        # stand on the bottom of the row
        ax.set_anchor("S")
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_title(_label(w), fontsize=9)
    if title:
        fig.suptitle(title, fontsize=12, y=0.995, va="top")
    return fig


def plot_worlds(worlds: Sequence[World | str], path: str | Path, title: str | None = None,
                width: float | None = None) -> Path:
    """Write the thumbnails of ``worlds`` to ``path``."""
    path = Path(path)
    save(make_thumbnails_figure(worlds, title=title, width=width), path)
    return path


def plot_training_worlds(path: str | Path) -> Path:
    """Fig 5.1: the environmental-incremental sequence ``train1`` … ``train7``."""
    return plot_worlds(TRAINING_SEQUENCE, path,
                       title="Training worlds 1-7 of the incremental sequence (Fig 5.1)")


def plot_test_worlds(path: str | Path) -> Path:
    """Fig 6.1: the three testing worlds ``test1`` … ``test3``."""
    return plot_worlds(TEST_WORLDS, path, title="Testing worlds (Fig 6.1)")
