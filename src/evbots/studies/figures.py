"""Figures of a study (drawn from :func:`evbots.studies.report.study_statistics`).

* ``fig6_2_<opponent>.png`` - per test world, each condition's final win share: the mean
  over seeds with its 95 % bootstrap interval and every seed's point (Fig 6.2), the
  dissertation's single-seed value as a black cross where it gives one;
* ``fig6_3_<opponent>.png`` - win share over the evaluated generations, per world: the
  mean across seeds with a 95 % band, seeds as faint points (Fig 6.3), the dissertation's
  population-4 values in test3 as black crosses;
* ``fig6_4.png`` - per condition (population 4 first), the final best against the best of
  each earlier evaluated generation in the hardest world: the earlier best's wins (dark
  bars, as in the dissertation) and the final best's (light), means over seeds with 95 %
  bootstrap whiskers and every seed's point (Fig 6.4; the dissertation's text gives no
  counts to draw beside them);
* ``training.png`` - wins per tournament over generations, median and quartiles over seeds,
  one panel per condition (Fig 5.2-5.5).
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["draw_figures"]


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_-]+", "_", text).strip("_") or "opponent"


def _dissertation_points(stats: dict[str, Any]) -> dict[int, float]:
    d = stats["dissertation"]
    return {50: d["fig6_3_gen50_test3"]["wins"] / d["fig6_3_gen50_test3"]["games"],
            450: d["fig6_3_gen450_test3"]["wins"] / d["fig6_3_gen450_test3"]["games"]}


def _mark_precision(fig: Any, stats: dict[str, Any]) -> None:
    """A fast study's figures say so in their lower right corner, and so do those of a
    task other than ``ctf`` (an exact Capture the Flag study's are drawn as before;
    docs/speed.md, "Fast precision"; docs/tasks.md)."""
    precision = stats.get("precision", "exact")
    marks = [f"{precision} precision"] if precision != "exact" else []
    if "task" in stats:  # a task other than ctf (docs/tasks.md)
        marks.append(f"task {stats['task']}")
    if marks:
        fig.text(0.995, 0.005, ", ".join(marks), ha="right", va="bottom", fontsize=6)


def draw_figures(stats: dict[str, Any], folder: Path) -> list[str]:
    """Draw every figure into ``folder``; return the file names."""
    # local: matplotlib takes 2 s to import, needed only here
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    conds = list(stats["conditions"])
    if not conds:
        return []
    first = stats["conditions"][conds[0]]
    worlds = list(first["worlds"])
    opponents = list(first["worlds"][worlds[0]]) if worlds else []
    names: list[str] = []
    colours = plt.get_cmap("tab10")
    diss = _dissertation_points(stats)
    for opp in opponents:
        fig, axes = plt.subplots(1, len(worlds), figsize=(max(3.2 * len(worlds), 4.0), 3.6),
                                 squeeze=False, sharey=True)
        for ax, w in zip(axes[0], worlds, strict=True):
            for i, name in enumerate(conds):
                r = stats["conditions"][name]["worlds"][w][opp]
                if r["win_share_mean"] is None:
                    continue
                ax.bar(i, r["win_share_mean"], color=colours(i), alpha=0.6)
                if r["ci95"]:
                    lo, hi = r["ci95"]
                    ax.errorbar(i, r["win_share_mean"], yerr=[[r["win_share_mean"] - lo],
                                                              [hi - r["win_share_mean"]]],
                                color="k", capsize=4)
                pts = [p["win_share"] for p in r["per_seed"]]
                jitter = np.linspace(-0.2, 0.2, len(pts)) if len(pts) > 1 else [0.0]
                ax.scatter(i + np.asarray(jitter), pts, s=10, color="k", zorder=3)
                if name == "population4" and w == "test3" and opp == "kb" and \
                        stats["final_generation"] == 450:
                    ax.scatter([i + 0.35], [diss[450]], marker="x", color="k", s=40,
                               zorder=4, label="dissertation (1 seed)")
            ax.set_xticks(range(len(conds)), conds, rotation=45, ha="right", fontsize=7)
            ax.set_title(w)
            ax.set_ylim(0, 1)
        axes[0][0].set_ylabel(f"win share against {opp}")
        # two short lines: one world's panel is narrower than the sentence (it was clipped)
        fig.suptitle(f"Generation {stats['final_generation']} (Fig 6.2): bars the mean over "
                     "seeds,\nwhiskers its 95 % CI, dots the seeds", fontsize=8)
        _mark_precision(fig, stats)
        fig.tight_layout()
        name = f"fig6_2_{_slug(opp)}.png"
        fig.savefig(folder / name, dpi=110)
        plt.close(fig)
        names.append(name)

        fig, axes = plt.subplots(1, len(worlds), figsize=(3.4 * len(worlds), 3.2),
                                 squeeze=False, sharey=True)
        for ax, w in zip(axes[0], worlds, strict=True):
            for i, cname in enumerate(conds):
                pts = stats["conditions"][cname]["sweep"][w][opp]
                xs = [p["generation"] for p in pts if p["win_share_mean"] is not None]
                if not xs:
                    continue
                ms = [p["win_share_mean"] for p in pts if p["win_share_mean"] is not None]
                ax.plot(xs, ms, color=colours(i), label=cname, marker="o", ms=3)
                band = [(p["generation"], *p["ci95"]) for p in pts if p["ci95"]]
                if band:
                    bx, lo, hi = zip(*band, strict=True)
                    ax.fill_between(bx, lo, hi, color=colours(i), alpha=0.2)
                for p in pts:
                    ax.scatter([p["generation"]] * len(p["per_seed"]), p["per_seed"], s=4,
                               color=colours(i), alpha=0.4)
            if w == "test3" and opp == "kb" and "population4" in conds:
                ax.scatter(list(diss), list(diss.values()), marker="x", color="k", s=40,
                           zorder=4, label="dissertation pop. 4")
            ax.set_title(w)
            ax.set_xlabel("generation")
            ax.set_ylim(0, 1)
        axes[0][0].set_ylabel(f"win share against {opp}")
        axes[0][-1].legend(fontsize=6)
        _mark_precision(fig, stats)
        fig.tight_layout()
        name = f"fig6_3_{_slug(opp)}.png"
        fig.savefig(folder / name, dpi=110)
        plt.close(fig)
        names.append(name)

    if any(c["generations"] for c in stats.get("fig64", {}).values()):
        names.append(_draw_fig64(stats, folder, plt))

    n = len(conds)
    cols = min(n, 2)
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 2.8 * rows), squeeze=False,
                             sharey=True)
    for k, cname in enumerate(conds):
        ax = axes[k // cols][k % cols]
        t = stats["conditions"][cname]["training"]
        if t.get("generations"):
            x = np.arange(t["generations"])
            ax.plot(x, t["wins_median"], color=colours(k), lw=1)
            ax.fill_between(x, t["wins_q25"], t["wins_q75"], color=colours(k), alpha=0.3)
        ax.set_title(f"{cname} ({t['seeds']} seeds)", fontsize=9)
        ax.set_xlabel("generation")
        ax.set_ylabel("wins per tournament")
    for k in range(n, rows * cols):
        axes[k // cols][k % cols].axis("off")
    _mark_precision(fig, stats)
    fig.tight_layout()
    fig.savefig(folder / "training.png", dpi=110)
    plt.close(fig)
    names.append("training.png")
    return names


def _bar(ax: Any, x: float, mean: float | None, ci: list[float] | None, points: list[float],
         colour: str, label: str | None) -> None:
    if mean is None:
        return
    ax.bar(x, mean, width=0.38, color=colour, edgecolor="k", lw=0.5, label=label)
    if ci:
        ax.errorbar(x, mean, yerr=[[mean - ci[0]], [ci[1] - mean]], color="k", capsize=3)
    jitter = np.linspace(-0.1, 0.1, len(points)) if len(points) > 1 else [0.0]
    ax.scatter(x + np.asarray(jitter), points, s=8, color="k", zorder=3)


def _draw_fig64(stats: dict[str, Any], folder: Path, plt: Any) -> str:
    """``fig6_4.png``: one panel per condition, in the order of ``stats["fig64"]``."""
    fig64 = stats["fig64"]
    conds = list(fig64)
    cols = min(len(conds), 2)
    rows = (len(conds) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4.4 * cols, 3.0 * rows), squeeze=False,
                             sharey=True)
    for k, name in enumerate(conds):
        ax = axes[k // cols][k % cols]
        c = fig64[name]
        gens = list(c["generations"])
        for i, g in enumerate(gens):
            v = c["generations"][g]
            _bar(ax, i - 0.2, v["earlier_wins_mean"], v["ci95"]["earlier_wins"],
                 [p["earlier_wins"] for p in v["per_seed"]], "0.3",
                 "earlier best" if i == 0 else None)
            _bar(ax, i + 0.2, v["final_wins_mean"], v["ci95"]["final_wins"],
                 [p["final_wins"] for p in v["per_seed"]], "0.8",
                 f"best of {c['final_generation']}" if i == 0 else None)
        ax.set_xticks(range(len(gens)), gens)
        games = next(iter(c["generations"].values()))["games"] if gens else 0
        ax.set_ylim(0, games or 1)
        ax.set_title(f"{name}, {c['world']}", fontsize=9)
        ax.set_xlabel("earlier generation")
        ax.set_ylabel(f"wins of {games} games")
        if k == 0:
            ax.legend(fontsize=7)
    for k in range(len(conds), rows * cols):
        axes[k // cols][k % cols].axis("off")
    fig.suptitle("Final best against earlier bests (Fig 6.4): mean over seeds, 95 % CI, "
                 "seeds", fontsize=9)
    _mark_precision(fig, stats)
    fig.tight_layout()
    fig.savefig(folder / "fig6_4.png", dpi=110)
    plt.close(fig)
    return "fig6_4.png"
