"""Figures of the chapter-3 experiments (docs/figures.md; dissertation Fig 3.4, 3.8, 3.9, 3.10).

Every function draws from the run's own data and saves one PNG (Agg backend, through
:mod:`evbots.figures.style`).
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence

import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure

from evbots.figures.reference import FIG3_4_STATEMENT, wrap
from evbots.figures.style import draw_disc, draw_walls, plt, save
from evbots.worlds import load_world
from evbots.worlds.world import World

__all__ = [
    "CONTROLLER_COLOURS",
    "CONTROLLER_LABELS",
    "distance_bars_figure",
    "make_distance_bars_figure",
    "fitness_figure",
    "long_runs_figure",
    "paths_figure",
    "record_figure",
    "time_delay_network_figure",
    "training_error_figure",
    "wall_encounter_figure",
]

CONTROLLER_LABELS = {"rule_based": "rule-based", "random": "random", "trained": "trained network"}
CONTROLLER_COLOURS = {"rule_based": "#4c72b0", "random": "#c44e52", "trained": "#55a868"}
_WORLD_TITLES = {"empty": "Empty World", "maze": "Maze World", "aggregate": "Aggregate World"}

PathLike = str | os.PathLike[str]


def training_error_figure(errors: Sequence[float], path: PathLike) -> None:
    """The training error (mean of eq 3.6) before training and after each epoch (log y)."""
    e = np.asarray(errors, dtype=float)
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    ax.semilogy(np.arange(e.size), e, color="#4c72b0", lw=1.8)
    ax.set_xlabel("epoch (one mutation per training example)")
    ax.set_ylabel("training error E (mean squared, eq 3.6)")
    ax.set_title(f"Imitation training: E from {e[0]:.3g} to {e[-1]:.3g}")
    ax.grid(True, which="both", alpha=0.3)
    save(fig, path)


def make_distance_bars_figure(distance: Mapping[str, Mapping[str, Mapping[str, float]]],
                              reference: bool = True) -> Figure:
    """Fig 3.4: mean distance travelled with standard deviations, one panel per world.

    ``distance[controller][world]`` holds ``mean`` and ``std`` (in). With ``reference``, a
    caption says what 3.1.5 states of Fig 3.4: no distances, so no dissertation marker is
    drawn (:data:`evbots.figures.reference.FIG3_4_STATEMENT`). ``fig.axes[k]`` is world
    ``k``'s panel, its bars in the controllers' order.
    """
    controllers = list(distance)
    worlds = list(next(iter(distance.values())))
    width = 4.0 * len(worlds)
    fig = Figure(figsize=(width, 4.2 + (0.5 if reference else 0.0)))
    axes = fig.subplots(1, len(worlds), squeeze=False)[0]
    for ax, w in zip(axes, worlds, strict=True):
        means = [distance[c][w]["mean"] for c in controllers]
        stds = [distance[c][w]["std"] for c in controllers]
        x = np.arange(len(controllers))
        ax.bar(x, means, yerr=stds, capsize=6,
               color=[CONTROLLER_COLOURS.get(c, "grey") for c in controllers],
               edgecolor="black", lw=0.8)
        ax.set_xticks(x, [CONTROLLER_LABELS.get(c, c) for c in controllers], rotation=15)
        ax.set_title(_WORLD_TITLES.get(w, w))
        ax.set_ylabel("distance travelled (in)")
        ax.set_ylim(bottom=0)
        ax.grid(True, axis="y", alpha=0.3)
    fig.suptitle("Mean distance travelled (± 1 s.d.), 10 robots × 3 simulations")
    bottom = 0.0
    if reference:
        text = wrap(FIG3_4_STATEMENT, int(width * 17))
        fig.text(0.01, 0.005, text, ha="left", va="bottom", fontsize=7.5, color="#333333")
        bottom = (0.1 + 0.14 * len(text.splitlines())) / fig.get_figheight()
    fig.tight_layout(rect=(0, bottom, 1, 1))
    return fig


def distance_bars_figure(distance: Mapping[str, Mapping[str, Mapping[str, float]]],
                         path: PathLike, reference: bool = True) -> None:
    """Write :func:`make_distance_bars_figure` (Fig 3.4) to ``path``."""
    save(make_distance_bars_figure(distance, reference), path)


def _draw_paths(ax, world: World, poses: np.ndarray, colour: str, dots: bool = False) -> None:
    draw_walls(ax, world)
    for k in range(poses.shape[1]):
        ax.plot(poses[:, k, 0], poses[:, k, 1], ":" if dots else "-", color=colour,
                lw=0.9 if not dots else 1.4, alpha=0.8, zorder=2)
        draw_disc(ax, poses[-1, k, 0], poses[-1, k, 1], 3.0, colour, heading=poses[-1, k, 2],
                  zorder=3)
        ax.plot(poses[0, k, 0], poses[0, k, 1], "x", color="black", ms=4, zorder=4)


def paths_figure(trajectories: Mapping[str, Mapping[str, Sequence]], path: PathLike) -> None:
    """Paths of the first test simulation: rows controllers, columns worlds.

    Crosses mark the starts, discs the final poses (with heading ticks).
    """
    controllers = list(trajectories)
    worlds = list(next(iter(trajectories.values())))
    fig, axes = plt.subplots(len(controllers), len(worlds),
                             figsize=(3.6 * len(worlds), 3.6 * len(controllers)),
                             squeeze=False)
    for i, c in enumerate(controllers):
        for j, w in enumerate(worlds):
            ax = axes[i, j]
            traj = trajectories[c][w][0]
            _draw_paths(ax, load_world(w), traj.poses, CONTROLLER_COLOURS.get(c, "grey"))
            d = traj.distance().mean()
            ax.set_title(f"{CONTROLLER_LABELS.get(c, c)}, {w}: {traj.steps} steps\n"
                         f"mean distance {d:.0f} in", fontsize=9)
            ax.set_xticks([])
            ax.set_yticks([])
    fig.tight_layout()
    save(fig, path)


def record_figure(world: World, trajectory, path: PathLike) -> None:
    """The training record: the rule-based wanderer's paths during the recorded steps."""
    fig, ax = plt.subplots(figsize=(5.5, 5.5))
    _draw_paths(ax, world, trajectory.poses, CONTROLLER_COLOURS["rule_based"])
    ax.set_title(f"Training record: {trajectory.poses.shape[1]} robots × {trajectory.steps} "
                 f"steps in {world.name}")
    ax.set_xlabel("x (in)")
    ax.set_ylabel("y (in)")
    save(fig, path)


def fitness_figure(best: Sequence[float], mean: Sequence[float], worst: Sequence[float],
                   path: PathLike) -> None:
    """Tactile evolution: best, mean and worst fitness (eq 3.16) per generation."""
    g = np.arange(len(best))
    fig, ax = plt.subplots(figsize=(7.0, 4.2))
    ax.plot(g, worst, color="#c44e52", lw=0.8, label="worst")
    ax.plot(g, mean, color="#dd8452", lw=1.2, label="mean")
    ax.plot(g, best, color="#4c72b0", lw=1.8, label="best")
    ax.axhline(0.0, color="black", lw=0.6)
    ax.set_xlabel("generation")
    ax.set_ylabel("fitness F (eq 3.16)")
    ax.set_title("Tactile maze wandering: fitness per generation")
    ax.legend(loc="upper left", ncol=3)
    ax.grid(True, alpha=0.3)
    save(fig, path)


def long_runs_figure(world_runs: Sequence[tuple[World, np.ndarray, str]],
                     path: PathLike) -> None:
    """Fig 3.9: long runs of the best tactile controller, dotted paths, final poses.

    ``world_runs`` holds ``(world, poses (T + 1, 1, 3), title)`` per panel.
    """
    fig, axes = plt.subplots(1, len(world_runs), figsize=(4.6 * len(world_runs), 4.9),
                             squeeze=False)
    for ax, (world, poses, title) in zip(axes[0], world_runs, strict=True):
        _draw_paths(ax, world, poses, "#4c72b0", dots=True)
        ax.set_title(title, fontsize=9)
        ax.set_xticks([])
        ax.set_yticks([])
    fig.tight_layout()
    save(fig, path)


def wall_encounter_figure(world: World, poses: np.ndarray, contact: np.ndarray,
                          released: int, settled: int, path: PathLike,
                          title: str = "") -> None:
    """Fig 3.10: close-up of a wall encounter.

    Args:
        poses: (T + 1, 3) one robot's poses over the window (first pose before contact).
        contact: (T + 1,) bool, some whisker touching at that pose.
        released: index into ``poses`` of the first pose out of contact after the
            encounter; settled: index from which the commands are steady again.

    Light dots: poses in whisker contact; dark dots: poses after contact is lost and
    before the commands settle; small grey dots: the rest of the path.
    """
    fig, ax = plt.subplots(figsize=(6.0, 6.0))
    draw_walls(ax, world)
    ax.plot(poses[:, 0], poses[:, 1], ":", color="grey", lw=1.2, zorder=2)
    after = np.zeros(len(poses), dtype=bool)
    after[released:max(settled, released)] = True
    contact = contact & ~after
    ax.plot(poses[~contact & ~after, 0], poses[~contact & ~after, 1], ".", color="grey",
            ms=5, zorder=3, label="path")
    ax.plot(poses[contact, 0], poses[contact, 1], "o", color="#f2b134", mec="black", ms=7,
            zorder=4, label="in whisker contact")
    ax.plot(poses[after, 0], poses[after, 1], "o", color="#1f3b73", mec="black", ms=7,
            zorder=4, label="after contact, before steady commands")
    first = int(np.flatnonzero(contact)[0]) if contact.any() else 0
    draw_disc(ax, poses[first, 0], poses[first, 1], 3.0, "#bbbbbb", heading=poses[first, 2],
              zorder=1, alpha=0.6)
    pad = 8.0
    ax.set_xlim(poses[:, 0].min() - pad, poses[:, 0].max() + pad)
    ax.set_ylim(poses[:, 1].min() - pad, poses[:, 1].max() + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x (in)")
    ax.set_ylabel("y (in)")
    ax.set_title(title or "Wall encounter")
    ax.legend(loc="best", fontsize=8)
    save(fig, path)


def time_delay_network_figure(panels: Sequence[tuple[object, str]], path: PathLike) -> None:
    """Fig 3.8: layered time-delay networks, before and after evolution.

    ``panels`` holds ``(TimeDelayNetwork, title)``. Neurons are drawn in layers (inputs
    left, outputs right); every evolvable connection is a line from its real source (the
    neuron behind a delay-line unit) to its consumer, offset vertically by its delay level
    t, width ∝ |w|, blue positive / red negative; lighter for larger t.
    """
    fig, axes = plt.subplots(1, len(panels), figsize=(6.5 * len(panels), 5.6), squeeze=False)
    for ax, (tdn, title) in zip(axes[0], panels, strict=True):
        _draw_tdn(ax, tdn)
        ax.set_title(title, fontsize=10)
    fig.tight_layout()
    save(fig, path)


def _draw_tdn(ax, tdn) -> None:
    net = tdn.network
    N = net.n_neurons
    layer = np.asarray(tdn.layer)
    real = np.arange(N)
    for d in np.flatnonzero(layer < 0):  # delay-line unit: its single fixed source
        real[d] = int(np.flatnonzero(net.mask[d, :N])[0])
    n_layers = int(layer.max())
    pos = np.zeros((N, 2))
    for m in range(n_layers + 1):
        members = np.flatnonzero(layer == m)
        ys = np.linspace(0.0, 1.0, members.size + 2)[1:-1]
        pos[members, 0] = m
        pos[members, 1] = ys
    dst, src = np.nonzero(tdn.evolvable[:, :N])
    w = net.weights[dst, src]
    t = np.asarray(tdn.level_t)[dst, src].astype(float)
    T = max(float(t.max()), 1.0)
    wmax = float(np.abs(w).max()) or 1.0
    a = pos[real[src]].copy()
    b = pos[dst].copy()
    a[:, 1] += 0.012 * t
    b[:, 1] += 0.012 * t
    recur = real[src] >= dst
    base = np.where(w >= 0, 0, 1)
    rgb = np.array([[0.11, 0.31, 0.85], [0.86, 0.15, 0.15]])[base]
    alpha = 0.85 - 0.55 * t / T
    colours = np.column_stack([rgb, alpha])
    segs = np.stack([a, b], axis=1)
    ax.add_collection(LineCollection(list(segs[~recur]), colors=colours[~recur],
                                     linewidths=0.3 + 2.7 * np.abs(w[~recur]) / wmax))
    for (x0, y0), (x1, y1), c, lw in zip(a[recur], b[recur], colours[recur],
                                         0.3 + 2.7 * np.abs(w[recur]) / wmax, strict=True):
        ax.annotate("", xy=(x1, y1), xytext=(x0, y0),
                    arrowprops={"arrowstyle": "-", "color": c, "lw": lw,
                                "connectionstyle": "arc3,rad=0.4"})
    names = {0: "input", n_layers: "output"}
    for m in range(n_layers + 1):
        members = np.flatnonzero(layer == m)
        ax.scatter(pos[members, 0], pos[members, 1], s=170, zorder=3,
                   c="#f2b134" if m == 0 else ("#264653" if m == n_layers else "#2a9d8f"),
                   edgecolors="black")
        ax.text(m, -0.06, names.get(m, f"hidden {m}"), ha="center", va="top", fontsize=9)
    labels = ["−60°", "−30°", "0°", "30°", "60°"]
    inputs = np.flatnonzero(layer == 0)
    if inputs.size == len(labels):
        for k, i in enumerate(inputs):
            ax.text(pos[i, 0] - 0.08, pos[i, 1], labels[k], ha="right", va="center",
                    fontsize=8)
    outs = net.outputs
    for k, o in enumerate(outs):
        ax.text(pos[o, 0] + 0.08, pos[o, 1], "LR"[k], ha="left", va="center", fontsize=10,
                weight="bold")
    ax.set_xlim(-0.45, n_layers + 0.3)
    ax.set_ylim(-0.12, 1.05)
    ax.axis("off")
    ax.text(0.0, 1.02, f"{int(tdn.evolvable.sum())} evolvable weights; delay levels "
            f"t = 0..{int(T)} offset upwards and lighter", fontsize=8, transform=ax.transData)
