"""Shared drawing helpers: the Agg backend, walls, discs and colours of every figure."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.axes import Axes  # noqa: E402

from evbots.worlds.world import World  # noqa: E402

TEAM_COLOURS = {"red": "#d62728", "green": "#2ca02c"}
TYPE_COLOURS = {"wall": "#444444", "red_robot": "#d62728", "green_robot": "#2ca02c",
                "red_goal": "#ff9896", "green_goal": "#98df8a"}


def draw_walls(ax: Axes, world: World, colour: str = "black") -> None:
    """Draw ``world``'s wall cells in world coordinates (inches, y up)."""
    rgba = np.zeros((*world.walls.shape, 4))
    rgba[world.walls] = matplotlib.colors.to_rgba(colour)
    ax.imshow(rgba, origin="lower", extent=(0, world.width, 0, world.height),
              interpolation="nearest", zorder=1)
    ax.set_xlim(0, world.width)
    ax.set_ylim(0, world.height)
    ax.set_aspect("equal")


def draw_disc(ax: Axes, x: float, y: float, r: float, colour: str, heading: float | None = None,
              zorder: int = 3, **kw) -> None:
    """A filled disc, with a heading tick when ``heading`` is given (radians)."""
    ax.add_patch(plt.Circle((x, y), r, facecolor=colour, edgecolor="black", lw=0.8,
                            zorder=zorder, **kw))
    if heading is not None:
        ax.plot([x, x + 1.6 * r * np.cos(heading)], [y, y + 1.6 * r * np.sin(heading)],
                color="black", lw=1.2, zorder=zorder + 1)


def save(fig: plt.Figure, path) -> None:
    """Save and close a figure."""
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)


def world_figure(world: World, path, title: str | None = None) -> None:
    """A single world thumbnail (Fig 5.1, 6.1 panels)."""
    size = 5.0 if world.width <= 200 else 8.0
    fig, ax = plt.subplots(figsize=(size, size))
    draw_walls(ax, world)
    ax.set_title(title or f"{world.name}: {world.width:g} x {world.height:g} in")
    ax.set_xlabel("x (in)")
    ax.set_ylabel("y (in)")
    save(fig, path)
