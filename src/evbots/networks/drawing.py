"""Drawings of networks in the style of dissertation 4.5.2 (Figs 3.5, 4.7, 4.8).

Layout (:func:`network_layout`):

* the L inputs in one vertical column on the left (input 0 at the bottom);
* every other neuron placed horizontally by the *highest-numbered neuron it takes input
  from* (feedback sources included): the greater that number, the further right. Columns
  are the distinct values of that number, in increasing order, evenly spaced (so the
  picture keeps the text's order but not its gaps); a neuron without inputs goes in the
  first column;
* neurons sharing a column are stacked from bottom to top in their order in the network,
  centred on the middle, each with a slight offset to the right.

Lines: one per connection, width proportional to |weight|; blue for positive and red for
negative feedforward weights, violet / orange (dashed) for feedback connections. Units are
coloured by type; outputs are large and labelled L / R; a neuron with a delay shows it.
Rendering uses matplotlib's Agg backend (no display needed).
"""

from __future__ import annotations

import os

import numpy as np

from evbots.networks.genome import (
    BOUNDED,
    LINEAR,
    RADIAL,
    SIGMOID,
    STEP,
    UNIT_NAMES,
    Network,
)

__all__ = ["network_layout", "draw_network"]

_TYPE_COLOURS = {SIGMOID: "#2a9d8f", LINEAR: "#264653", STEP: "#e9c46a", RADIAL: "#9b5de5",
                 BOUNDED: "#e76f51"}


def network_layout(net: Network) -> tuple[np.ndarray, np.ndarray]:
    """Positions (N, 2) of the neurons and the highest input ``h`` of each (-1: none).

    Inputs sit at x = 0, y in [0, 1]. Other neurons at x = 1 + rank of ``h`` among the
    distinct values (plus 0.25 per stacking place / group size), y = 0.5 + (k - (g - 1)/2)
    * dy for the k-th of g neurons in the column.
    """
    N, L = net.n_neurons, net.n_inputs
    pos = np.zeros((N, 2))
    pos[:L, 1] = np.linspace(0.0, 1.0, L) if L > 1 else 0.5
    conn = net.mask[:, :N]
    h = np.full(N, -1, dtype=np.int64)
    has = conn.any(axis=1)
    h[has] = N - 1 - np.argmax(conn[has, ::-1], axis=1)
    others = np.arange(L, N)
    cols = np.unique(h[others])
    rank = np.searchsorted(cols, h[others])
    biggest = max(np.bincount(rank).max(), 1)
    dy = min(0.08, 0.9 / biggest)
    for c in range(cols.size):
        members = others[rank == c]  # ascending neuron order: bottom to top
        g = members.size
        for k, n in enumerate(members):
            pos[n, 0] = 1.0 + c + 0.25 * k / g
            pos[n, 1] = 0.5 + (k - (g - 1) / 2) * dy
    return pos, h


def draw_network(
    net: Network,
    png: str | os.PathLike[str] | None = None,
    title: str = "",
    max_linewidth: float = 1.6,
    dpi: int = 150,
):
    """Draw ``net`` (layout of :func:`network_layout`); save to ``png`` if given.

    Returns the matplotlib Figure.
    """
    # local: matplotlib takes 2 s to import, needed only here
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib import pyplot as plt
    from matplotlib.collections import LineCollection
    from matplotlib.lines import Line2D

    N, L = net.n_neurons, net.n_inputs
    pos, _ = network_layout(net)
    n_idx, j_idx = np.nonzero(net.mask[:, :N])
    keep = n_idx != j_idx  # self connections have no length; marked on the unit instead
    w = net.weights[n_idx, j_idx]
    wmax = float(np.abs(w).max()) if w.size else 1.0
    width = max_linewidth * np.abs(w) / (wmax or 1.0)
    feedback = j_idx >= n_idx
    colours = np.where(
        feedback, np.where(w >= 0, "#7b2cbf", "#f77f00"), np.where(w >= 0, "#1d4ed8", "#dc2626")
    )
    span = max(float(pos[:, 0].max()), 1.0)
    fig, ax = plt.subplots(figsize=(min(8 + span * 0.1, 18), 8))
    from_input = j_idx < L
    # many input lines: thin and faint, so the internal structure stays visible
    input_alpha = float(np.clip(40.0 / max(from_input.sum(), 1) ** 0.75, 0.05, 0.4))
    layers = (
        (keep & from_input, "solid", input_alpha, 0.6),
        (keep & ~from_input & ~feedback, "solid", 0.45, 1.0),
        (keep & feedback, (0, (3, 2)), 0.5, 1.0),
    )
    for sel, style, alpha, scale in layers:
        segs = np.stack([pos[j_idx[sel]], pos[n_idx[sel]]], axis=1)
        ax.add_collection(
            LineCollection(
                list(segs),  # one (2, 2) segment each, the sequence its type names
                linewidths=width[sel] * scale,
                colors=colours[sel],
                alpha=alpha,
                linestyles=style,
            )
        )
    ax.scatter(pos[:L, 0], pos[:L, 1], s=6, c="#6b7280", zorder=3)
    others = np.arange(L, N)
    is_out = np.isin(others, net.outputs)
    for code, colour in _TYPE_COLOURS.items():
        sel = others[(net.types[others] == code) & ~is_out]
        if sel.size:
            ax.scatter(
                pos[sel, 0], pos[sel, 1], s=28, c=colour, edgecolors="k", linewidths=0.4, zorder=4
            )
    selfloop = others[net.mask[others, others]]
    ax.scatter(
        pos[selfloop, 0],
        pos[selfloop, 1],
        s=70,
        facecolors="none",
        edgecolors="#7b2cbf",
        linewidths=0.8,
        zorder=4,
    )
    for label, o in zip("LR", net.outputs, strict=True):
        ax.scatter(
            pos[o, 0],
            pos[o, 1],
            s=160,
            c=_TYPE_COLOURS[int(net.types[o])],
            edgecolors="k",
            linewidths=1.2,
            zorder=5,
        )
        ax.annotate(
            label,
            pos[o],
            color="white",
            ha="center",
            va="center",
            fontsize=8,
            fontweight="bold",
            zorder=6,
        )
    for n in others[net.delays[others] > 0]:
        ax.annotate(
            f"τ{int(net.delays[n])}",
            pos[n],
            xytext=(4, 4),
            textcoords="offset points",
            fontsize=6,
            zorder=6,
        )
    handles = [
        Line2D([], [], marker="o", ls="", color="#6b7280", markersize=4, label=f"input ({L})"),
        *[
            Line2D(
                [],
                [],
                marker="o",
                ls="",
                color=colour,
                markeredgecolor="k",
                label=f"{UNIT_NAMES[code]} ({int((net.types == code).sum())})",
            )
            for code, colour in _TYPE_COLOURS.items()
            if (net.types == code).any()
        ],
        Line2D([], [], color="#1d4ed8", label="feedforward +"),
        Line2D([], [], color="#dc2626", label="feedforward −"),
        Line2D([], [], color="#7b2cbf", ls="--", label="feedback +"),
        Line2D([], [], color="#f77f00", ls="--", label="feedback −"),
    ]
    ax.legend(
        handles=handles, loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=8, frameon=False
    )
    ax.set_xlim(-0.5, span + 0.8)
    ax.set_ylim(-0.05, 1.05)
    ax.set_xticks([])
    ax.set_yticks([])
    for side in ax.spines.values():
        side.set_visible(False)
    s = net.summary()
    ax.set_title(
        (f"{title}\n" if title else "")
        + f"{s['inputs']} inputs, {s['internal']} internal, 2 outputs; "
        f"{s['feedforward']} feedforward + {s['feedback']} feedback connections",
        fontsize=9,
    )
    ax.text(0.0, -0.04, "inputs", ha="center", va="top", fontsize=8, transform=ax.transData)
    fig.tight_layout()
    if png is not None:
        fig.savefig(png, dpi=dpi)
        plt.close(fig)
    return fig
