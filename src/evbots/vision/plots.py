"""Drawings of the vision pipeline: the image decomposition of Fig 4.3 (dissertation 4.2)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from evbots.simulation.params import OBJECT_TYPES, SENSOR_RANGE
from evbots.vision.decode import BLACK, GREEN, RED, DecodeResult

__all__ = ["CLASS_RGB", "decomposition_figure"]

#: Display colours of the pixel classes (other, black, red, green).
CLASS_RGB = np.array([[235, 235, 235], [0, 0, 0], [214, 39, 40], [44, 160, 44]], dtype=np.uint8)

_LABELS = {"wall": "walls (black, whole column)", "red_robot": "red robots (red below horizon)",
           "green_robot": "green robots (green below horizon)",
           "red_goal": "red goals (red above horizon)",
           "green_goal": "green goals (green above horizon)"}


def decomposition_figure(result: DecodeResult, path: str | Path, title: str = "",
                         max_range: float = SENSOR_RANGE) -> None:
    """Fig 4.3: the image, its pixel classes split at the horizon, and the five range
    vectors (closest per column, 60 = nothing) it decodes to."""
    # local: matplotlib takes 2 s to import, needed only here
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch

    from evbots.figures.style import TYPE_COLOURS, save

    img, classes, rays = result.image, result.classes, result.rays
    rows, cols = classes.shape
    hz = rows // 2
    fig = plt.figure(figsize=(10, 11))
    gs = fig.add_gridspec(7, 2, height_ratios=[2.6, 0.15, 1, 1, 1, 1, 1], hspace=0.6,
                          wspace=0.15, top=0.95, bottom=0.05)
    # Rows shown: those holding anything but backdrop and floor, padded (at least 40).
    busy = np.nonzero((classes != 0).any(axis=1))[0]
    lo, hi = (int(busy.min()), int(busy.max()) + 1) if busy.size else (hz, hz)
    pad = max(8, (40 - (hi - lo)) // 2)
    lo, hi = max(0, lo - pad), min(rows, hi + pad)
    crop = (f"rows {lo}-{hi - 1} of {rows}, stretched" if (lo, hi) != (0, rows)
            else f"{rows} rows")
    ax = fig.add_subplot(gs[0, 0])
    ax.imshow(img, interpolation="nearest", aspect="auto")
    ax.set_ylim(hi - 0.5, lo - 0.5)
    ax.axhline(hz - 0.5, color="yellow", lw=0.8, ls="--")
    ax.set_title(f"camera image ({crop}; horizon dashed)", fontsize=10)
    ax.set_xlabel("column k", fontsize=8)
    ax.set_ylabel("row", fontsize=8)
    ax.tick_params(labelsize=7)
    ax = fig.add_subplot(gs[0, 1])
    ax.imshow(CLASS_RGB[classes], interpolation="nearest", aspect="auto")
    ax.set_ylim(hi - 0.5, lo - 0.5)
    ax.axhline(hz - 0.5, color="blue", lw=0.8, ls="--")
    counts = {name: int((classes == c).sum()) for name, c in
              (("black", BLACK), ("red", RED), ("green", GREEN))}
    ax.set_title("pixel classes: " + ", ".join(f"{k} {v}" for k, v in counts.items()),
                 fontsize=10)
    ax.set_xlabel("column k", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.legend(handles=[Patch(facecolor=CLASS_RGB[i] / 255, edgecolor="grey", label=n)
                       for i, n in enumerate(("other", "black", "red", "green"))],
              loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=4, fontsize=8,
              frameon=False)
    k = np.arange(cols)
    for t, name in enumerate(OBJECT_TYPES):
        ax = fig.add_subplot(gs[2 + t, :])
        seen = rays[t] < max_range
        ax.bar(k[seen], rays[t, seen], width=1.0, color=TYPE_COLOURS[name],
               edgecolor="none")
        ax.bar(k[~seen], np.full((~seen).sum(), max_range), width=1.0, color="#f0f0f0",
               edgecolor="none")
        ax.set_xlim(-0.5, cols - 0.5)
        ax.set_ylim(0, max_range * 1.02)
        ax.set_ylabel("range (in)", fontsize=8)
        ax.set_title(f"{_LABELS[name]}: {int(seen.sum())} columns, nearest "
                     f"{rays[t].min():.1f} in", fontsize=9, loc="left")
        ax.tick_params(labelsize=7)
        if t == len(OBJECT_TYPES) - 1:
            ax.set_xlabel("column k = ray k (left to right, 0.3° apart)", fontsize=8)
    team = "red" if result.team == 0 else "green"
    fig.suptitle(title or f"Fig 4.3: image decomposition into range vectors ({team} observer; "
                 "light grey = nothing, 60 in)", fontsize=11, y=0.995)
    save(fig, path)
