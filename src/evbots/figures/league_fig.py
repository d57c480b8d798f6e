"""League rating against generation per condition: a continuous Fig 6.3.

Reads the curves of :func:`evbots.league.study.rating_curves`::

    {"conditions": {NAME: {"generations": [...], "mean": [...], "low": [...],
                           "high": [...], "per_seed": {"seed_K": [mu or None, ...]}}},
     "opponents": {"kb": mu, "kb-table": mu}}

One colour per condition: the across-seed mean (line and points), a band from the lowest
to the highest seed, each seed as a thin line; hand-coded opponents as dashed horizontal
lines. The y axis is the OpenSkill ``mu`` of the league (25 for a new entrant).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from matplotlib.ticker import MaxNLocator

from evbots.figures.style import plt, save

__all__ = ["plot_rating_by_generation"]


def plot_rating_by_generation(curves: dict[str, Any], path: str | Path,
                              title: str = "League rating against generation") -> Path:
    """Draw the figure to ``path`` (PNG) and return the path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, (name, c) in enumerate(sorted(curves["conditions"].items())):
        colour = colours[k % len(colours)]
        gens = c["generations"]
        ax.fill_between(gens, c["low"], c["high"], color=colour, alpha=0.2, lw=0)
        for values in c["per_seed"].values():
            pts = [(g, v) for g, v in zip(gens, values, strict=True) if v is not None]
            if pts:
                ax.plot(*zip(*pts, strict=True), color=colour, lw=0.6, alpha=0.5)
        ax.plot(gens, c["mean"], color=colour, lw=2.0, marker="o", ms=3,
                label=f"{name} ({c['seeds']} seed{'s' if c['seeds'] != 1 else ''})")
    styles = ("--", ":", "-.")
    for k, (name, mu) in enumerate(sorted(curves["opponents"].items())):
        ax.axhline(mu, color="black", ls=styles[k % len(styles)], lw=1.0, label=name)
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlabel("generation")
    ax.set_ylabel("league rating (OpenSkill mu)")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    save(fig, path)
    return path
