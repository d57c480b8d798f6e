"""Grouped bars with 95 % intervals of the chapter-6 tournaments (Fig 6.2-6.4, docs/figures.md).

Every bar group is one tournament (240 games in the dissertation) and holds three bars, as
in the dissertation: the evaluated controller's wins (dark), its opponent's wins (shaded)
and the draws, games that reached the time limit (white). Error bars are the Wilson 95 %
intervals of the records (:mod:`evbots.evaluation.stats`), drawn as counts (interval x
games) or, with ``proportions=True``, as shares of the games.

A *record* (one tournament, from the evaluated controller's side)::

    {"games": 240, "wins": 103, "losses": 89, "draws": 48,
     "wins_ci95": [lo, hi], "losses_ci95": [lo, hi], "draws_ci95": [lo, hi]}

The three figures read these JSON forms (extra keys are ignored):

* Fig 6.2, :func:`make_populations_figure`: several runs' best against ``kb``::

      {"populations": {"population1": {"test1": record, "test2": record, ...}, ...}}

* Fig 6.3, :func:`make_sweep_figure` (``RUN/sweep/fig6_3.json``): the best of generations
  50, 150, … against ``kb`` in each test world::

      {"against": "kb", "generations": [50, 150, ...],
       "worlds": {"test1": [record per generation], ...}}

* Fig 6.4, :func:`make_final_figure` (``RUN/sweep/fig6_4.json``): the final generation's
  best against the best of each earlier generation, records from the *final* best's side::

      {"world": "test3", "final_generation": 650, "generations": [50, 150, ...],
       "records": [record per earlier generation]}

Where the dissertation's text states a value of the figure (Fig 6.3: population 4 in
test3 at generations 50 and 450), it is drawn as a marker labelled "Nelson 2003 (1 seed)"
and a caption says which values the text gives (:mod:`evbots.figures.reference`).

Malformed data raise :class:`FigureError` naming the file and the faulty field.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from evbots.figures.reference import (
    fig6_2_statement,
    fig6_3_counts,
    fig6_4_statement,
    mark,
    reference_handle,
    sweep_caption,
    wrap,
)
from evbots.figures.style import draw_walls, save
from evbots.figures.thumbnails import TEST_WORLD_LABELS
from evbots.worlds import WorldError, load_world

__all__ = ["FigureError", "OUTCOMES", "Record", "check_record", "load_json",
           "make_populations_figure", "make_sweep_figure", "make_final_figure",
           "plot_populations", "plot_sweep", "plot_final", "bar_values"]

#: The three outcomes of a record, in bar order.
OUTCOMES = ("wins", "losses", "draws")
#: Bar faces in the dissertation's style: dark, shaded, white.
_FACES = ("#27408b", "#a6a6a6", "#ffffff")
_BAR_WIDTH = 0.8

Record = dict[str, Any]


class FigureError(ValueError):
    """Figure data (a sweep or comparison JSON file) are malformed; the message says where."""


def load_json(path: str | Path) -> dict[str, Any]:
    """Read a JSON object from ``path``; :class:`FigureError` when that is impossible."""
    path = Path(path)
    try:
        data = json.loads(path.read_text())
    except OSError as exc:
        raise FigureError(f"{path}: cannot read ({exc.strerror or exc})") from None
    except json.JSONDecodeError as exc:
        raise FigureError(f"{path}: not JSON ({exc.msg}, line {exc.lineno})") from None
    if not isinstance(data, dict):
        raise FigureError(f"{path}: expected a JSON object")
    return data


def _is_int(x: Any) -> bool:
    return isinstance(x, int) and not isinstance(x, bool)


def check_record(rec: Any, where: str) -> Record:
    """Validate one tournament record (see the module docstring); return it.

    Raises:
        FigureError: a key is missing, a count is not a non-negative integer, the counts do
            not add up to ``games``, or an interval is not ``[lo, hi]`` in [0, 1].
    """
    if not isinstance(rec, Mapping):
        raise FigureError(f"{where}: expected a record object, got {type(rec).__name__}")
    for key in ("games", *OUTCOMES):
        if key not in rec:
            raise FigureError(f"{where}: missing {key!r}")
        if not _is_int(rec[key]) or rec[key] < 0:
            raise FigureError(f"{where}.{key}: expected a non-negative integer")
    if sum(rec[k] for k in OUTCOMES) != rec["games"]:
        raise FigureError(f"{where}: wins + losses + draws = "
                          f"{sum(rec[k] for k in OUTCOMES)}, games = {rec['games']}")
    for k in OUTCOMES:
        ci = rec.get(f"{k}_ci95")
        if (not isinstance(ci, Sequence) or isinstance(ci, str) or len(ci) != 2
                or not all(isinstance(v, int | float) for v in ci)
                or not 0.0 <= ci[0] <= ci[1] <= 1.0):
            raise FigureError(f"{where}.{k}_ci95: expected [low, high] with "
                              "0 <= low <= high <= 1")
    return dict(rec)


def bar_values(rec: Record, outcome: str, proportions: bool = False
               ) -> tuple[float, float, float]:
    """(height, interval low, interval high) of one bar: counts, or shares of the games."""
    n = rec["games"]
    lo, hi = rec[f"{outcome}_ci95"]
    if proportions:
        return (rec[outcome] / n if n else 0.0), float(lo), float(hi)
    return float(rec[outcome]), float(lo) * n, float(hi) * n


def _triplet(ax: Axes, x0: float, rec: Record, order: Sequence[str], proportions: bool,
             annotate: bool) -> None:
    """Three bars at x0, x0 + 1, x0 + 2: ``order``'s outcomes with their intervals."""
    for k, outcome in enumerate(order):
        h, lo, hi = bar_values(rec, outcome, proportions)
        # the interval always contains the count; clip last-bit rounding
        err = np.array([[max(h - lo, 0.0)], [max(hi - h, 0.0)]])
        ax.bar(x0 + k, h, width=_BAR_WIDTH, color=_FACES[k], edgecolor="black", lw=0.7,
               yerr=err, capsize=2.0, error_kw={"lw": 0.8, "capthick": 0.8}, zorder=3)
        if annotate:
            label = f"{h:.2f}" if proportions else f"{int(round(h))}"
            ax.annotate(label, (x0 + k, hi), xytext=(0, 2), textcoords="offset points",
                        ha="center", va="bottom", fontsize=6.5, zorder=4)


def _style_value_axis(ax: Axes, proportions: bool, games: set[int], top: float) -> None:
    if proportions:
        ax.set_ylabel("share of games")
        ax.set_ylim(0, min(1.0, top * 1.12) + 0.02)
    else:
        n = f" (of {next(iter(games))})" if len(games) == 1 else ""
        ax.set_ylabel(f"games{n}")
        ax.set_ylim(0, top * 1.12 + 1)
    ax.grid(axis="y", alpha=0.3, zorder=0)
    ax.set_axisbelow(True)


def _legend(fig: Figure, labels: Sequence[str], reference: bool = False,
            anchor: float = 0.955) -> None:
    handles: list[Any] = [Patch(facecolor=f, edgecolor="black", label=lab)
                          for f, lab in zip(_FACES, labels, strict=True)]
    if reference:
        handles.append(reference_handle())
    fig.legend(handles=handles, loc="upper center", ncols=len(handles), frameon=False,
               fontsize=9, bbox_to_anchor=(0.5, anchor))


def _caption(fig: Figure, text: str, width_in: float) -> int:
    """Write ``text`` under the figure, wrapped to its width; return the number of lines."""
    wrapped = wrap(text, max(40, int(width_in * 17)))
    fig.text(0.01, 0.005, wrapped, ha="left", va="bottom", fontsize=7.5, color="#333333")
    return wrapped.count("\n") + 1


def _top(records: Sequence[Record], order: Sequence[str], proportions: bool) -> float:
    return max(bar_values(r, o, proportions)[2] for r in records for o in order)


def _world_label(name: str) -> str:
    return TEST_WORLD_LABELS.get(name, name)


def _int_list(data: Mapping[str, Any], key: str, source: str) -> list[int]:
    v = data.get(key)
    if not isinstance(v, list) or not v or not all(_is_int(g) for g in v):
        raise FigureError(f"{source}: {key!r} must be a non-empty list of integers")
    return list(v)


def make_populations_figure(data: Mapping[str, Any], proportions: bool = False,
                            against: str = "kb", source: str = "Fig 6.2 data",
                            reference: bool = True) -> Figure:
    """Fig 6.2: each population's best against ``against`` in each test world.

    Super-groups are the populations (in the file's order), groups within them the worlds,
    each group the three bars of one tournament. ``fig.axes[0]`` holds the bars, in order
    population, world, outcome (wins, losses, draws). With ``reference`` (and ``against``
    kb) the caption under the bars says what 6.2 states: it gives no counts, so no
    dissertation marker is drawn (:mod:`evbots.figures.reference`).
    """
    pops = data.get("populations")
    if not isinstance(pops, Mapping) or not pops:
        raise FigureError(f"{source}: 'populations' must be a non-empty object")
    table: list[tuple[str, list[tuple[str, Record]]]] = []
    for p, worlds in pops.items():
        if not isinstance(worlds, Mapping) or not worlds:
            raise FigureError(f"{source}: populations.{p} must be a non-empty object of "
                              "world records")
        table.append((p, [(w, check_record(r, f"{source}: populations.{p}.{w}"))
                          for w, r in worlds.items()]))
    group_gap, pop_gap = 0.8, 1.6
    n_groups = sum(len(ws) for _, ws in table)
    fig = Figure(figsize=(min(12.0, 3.0 + 0.75 * n_groups * 1.3), 5.4))
    ax = fig.add_subplot(1, 1, 1)
    x, ticks, tick_labels, centres = 0.0, [], [], []
    all_records = [r for _, ws in table for _, r in ws]
    annotate = len(all_records) * 3 <= 48
    for p, ws in table:
        start = x
        for w, rec in ws:
            _triplet(ax, x, rec, OUTCOMES, proportions, annotate)
            ticks.append(x + 1.0)
            tick_labels.append(_world_label(w).replace(" (", "\n("))
            x += 3.0 + group_gap
        centres.append(((start + x - group_gap - 1.0) / 2.0, p))
        x += pop_gap - group_gap
    ax.set_xticks(ticks)
    ax.set_xticklabels(tick_labels, fontsize=8)
    for c, p in centres:
        ax.annotate(p, (c, 0), xycoords=("data", "axes fraction"), xytext=(0, -36),
                    textcoords="offset points", ha="center", va="top", fontsize=10,
                    fontweight="bold")
    ax.set_xlim(-1.0, x - pop_gap + 0.2)
    games = {r["games"] for r in all_records}
    _style_value_axis(ax, proportions, games, _top(all_records, OUTCOMES, proportions))
    _legend(fig, ("evolved wins", f"{against} wins", "draws"))
    fig.suptitle(f"Best of each population against {against} (Fig 6.2), 95 % intervals",
                 fontsize=12)
    bottom = 0.0
    if reference and against == "kb":
        lines = _caption(fig, "Nelson 2003 (1 seed per population) states no counts for "
                         f"Fig 6.2, so none are marked; its text (6.2): {fig6_2_statement()}.",
                         fig.get_figwidth())
        bottom = (0.1 + 0.14 * lines) / fig.get_figheight()
    fig.tight_layout(rect=(0, bottom, 1, 0.92))
    return fig


def make_sweep_figure(data: Mapping[str, Any], proportions: bool = False,
                      source: str = "fig6_3.json", thumbnails: bool = True,
                      reference: bool = True) -> Figure:
    """Fig 6.3: the best of successive generations against ``data["against"]``, one row of
    bars per test world (groups by generation), the world's thumbnail at the row's left.

    With ``reference``, the counts the dissertation's text states for Fig 6.3 (population
    4 against kb in test3 at generations 50 and 450, :func:`~evbots.figures.reference.
    fig6_3_counts`) are drawn as markers on the evolved-wins and kb-wins bars of the
    generations this sweep has, and a caption says which are marked and which the text
    does not give.

    ``fig.axes[i]`` is the bar axes of the i-th world (thumbnail axes follow them); the
    dissertation's markers are the lines of a bar axes labelled
    :data:`~evbots.figures.reference.LABEL`.
    """
    gens = _int_list(data, "generations", source)
    against = str(data.get("against", "kb"))
    worlds = data.get("worlds")
    if not isinstance(worlds, Mapping) or not worlds:
        raise FigureError(f"{source}: 'worlds' must be a non-empty object")
    rows: list[tuple[str, list[Record]]] = []
    for w, recs in worlds.items():
        if not isinstance(recs, list) or len(recs) != len(gens):
            n = len(recs) if isinstance(recs, list) else "no list of"
            raise FigureError(f"{source}: worlds.{w}: {n} records for {len(gens)} generations")
        rows.append((w, [check_record(r, f"{source}: worlds.{w}[{i}]")
                         for i, r in enumerate(recs)]))
    # the dissertation's stated counts that fall on this sweep: (row, column, counts)
    counts = fig6_3_counts() if reference and against == "kb" else {}
    marks = [(i, j, counts[(w, g)]) for i, (w, _) in enumerate(rows)
             for j, g in enumerate(gens) if (w, g) in counts]
    all_records = [r for _, rs in rows for r in rs]
    top = _top(all_records, OUTCOMES, proportions)
    for _, _, c in marks:
        scale = c["games"] if proportions else 1
        top = max(top, c["wins"] / scale, c["losses"] / scale)
    games = {r["games"] for r in all_records}
    width = min(12.5, 4.0 + 0.95 * len(gens) * (1.0 if len(gens) > 3 else 1.4))
    caption = sweep_caption([(rows[i][0], gens[j]) for i, j, _ in marks], against) \
        if reference else ""
    caption_lines = len(wrap(caption, max(40, int(width * 17))).splitlines())
    bottom_in = 0.55 + (0.14 * caption_lines + 0.1 if caption else 0.0)
    height = 1.0 + 2.6 * len(rows) + bottom_in - 0.55
    fig = Figure(figsize=(width, height))
    # columns in inches: thumbnail 1.0, the value axis' labels 0.85, bars the rest
    grid = fig.add_gridspec(len(rows), 3, width_ratios=[1.0, 0.85, 0.96 * width - 1.85],
                            wspace=0.0)
    bar_axes: list[Axes] = []
    for i, _ in enumerate(rows):
        share = bar_axes[0] if bar_axes else None
        bar_axes.append(fig.add_subplot(grid[i, 2], sharex=share, sharey=share))
    annotate = len(gens) * 3 <= 36
    for ax, (w, recs) in zip(bar_axes, rows, strict=True):
        for j, rec in enumerate(recs):
            _triplet(ax, 4.0 * j, rec, OUTCOMES, proportions, annotate)
        _style_value_axis(ax, proportions, games, top)
        ax.set_title(_world_label(w), fontsize=10, loc="left")
        ax.tick_params(labelbottom=False)
    for i, j, c in marks:
        scale = c["games"] if proportions else 1
        mark(bar_axes[i], [4.0 * j, 4.0 * j + 1.0], [c["wins"] / scale, c["losses"] / scale])
    last = bar_axes[-1]
    last.set_xticks([4.0 * j + 1.0 for j in range(len(gens))])
    last.set_xticklabels([str(g) for g in gens])
    last.tick_params(labelbottom=True)
    last.set_xlabel("generation of the best individual")
    last.set_xlim(-1.0, 4.0 * len(gens) - 1.0)
    if thumbnails:
        for i, (w, _) in enumerate(rows):
            try:
                world = load_world(w)
            except WorldError:
                continue  # a world file that moved: the row keeps its name only
            tax = fig.add_subplot(grid[i, 0])
            draw_walls(tax, world)
            tax.set_xticks([])
            tax.set_yticks([])
            tax.set_anchor("W")
    _legend(fig, ("evolved wins", f"{against} wins", "draws"), reference=bool(marks),
            anchor=1.0 - 0.45 / height)
    fig.suptitle(f"Best of each generation against {against} in the test worlds (Fig 6.3)",
                 fontsize=12)
    if caption:
        _caption(fig, caption, width)
    fig.subplots_adjust(top=1.0 - 0.95 / height, bottom=bottom_in / height,
                        left=0.02, right=0.98, hspace=0.35)
    return fig


def make_final_figure(data: Mapping[str, Any], proportions: bool = False,
                      source: str = "fig6_4.json", reference: bool = True) -> Figure:
    """Fig 6.4: the final generation's best against the best of earlier generations.

    The records are from the final best's side; bars per earlier generation g are, in the
    dissertation's order, g's wins (the record's ``losses``, dark), the final best's wins
    (``wins``, shaded) and the draws.
    """
    gens = _int_list(data, "generations", source)
    final = data.get("final_generation")
    if not _is_int(final):
        raise FigureError(f"{source}: 'final_generation' must be an integer")
    world = str(data.get("world", "test3"))
    recs = data.get("records")
    if not isinstance(recs, list) or len(recs) != len(gens):
        n = len(recs) if isinstance(recs, list) else "no list of"
        raise FigureError(f"{source}: {n} records for {len(gens)} generations")
    records = [check_record(r, f"{source}: records[{i}]") for i, r in enumerate(recs)]
    order = ("losses", "wins", "draws")
    fig = Figure(figsize=(min(12.0, 3.5 + 1.1 * len(gens)), 4.8))
    ax = fig.add_subplot(1, 1, 1)
    for j, rec in enumerate(records):
        _triplet(ax, 4.0 * j, rec, order, proportions, annotate=len(gens) <= 14)
    ax.set_xticks([4.0 * j + 1.0 for j in range(len(gens))])
    ax.set_xticklabels([str(g) for g in gens])
    ax.set_xlabel("earlier generation")
    ax.set_xlim(-1.0, 4.0 * len(gens) - 1.0)
    _style_value_axis(ax, proportions, {r["games"] for r in records},
                      _top(records, order, proportions))
    _legend(fig, ("earlier best wins", f"generation {final} best wins", "draws"))
    fig.suptitle(f"Final best (generation {final}) against earlier bests in "
                 f"{_world_label(world)} (Fig 6.4)", fontsize=12)
    bottom = 0.0
    statement = fig6_4_statement() if reference and world == "test3" else None
    if statement:
        lines = _caption(fig, "Nelson 2003 (population 4, 1 seed, generations 50-550 "
                         "against 650) states no win counts for Fig 6.4, so none are "
                         f"marked; its text (6.3): {statement}.", fig.get_figwidth())
        bottom = (0.1 + 0.14 * lines) / fig.get_figheight()
    fig.tight_layout(rect=(0, bottom, 1, 0.91))
    return fig


def _data(source: str | Path | Mapping[str, Any]) -> tuple[Mapping[str, Any], str]:
    if isinstance(source, Mapping):
        return source, "data"
    return load_json(source), str(source)


def plot_populations(source: str | Path | Mapping[str, Any], path: str | Path,
                     proportions: bool = False, reference: bool = True) -> Path:
    """Write Fig 6.2 from a JSON file (or its already-read object) to ``path``."""
    data, name = _data(source)
    save(make_populations_figure(data, proportions, source=name, reference=reference), path)
    return Path(path)


def plot_sweep(source: str | Path | Mapping[str, Any], path: str | Path,
               proportions: bool = False, reference: bool = True) -> Path:
    """Write Fig 6.3 from ``sweep/fig6_3.json`` (or its object) to ``path``, with the
    dissertation's stated values (``reference``)."""
    data, name = _data(source)
    save(make_sweep_figure(data, proportions, source=name, reference=reference), path)
    return Path(path)


def plot_final(source: str | Path | Mapping[str, Any], path: str | Path,
               proportions: bool = False, reference: bool = True) -> Path:
    """Write Fig 6.4 from ``sweep/fig6_4.json`` (or its object) to ``path``."""
    data, name = _data(source)
    save(make_final_figure(data, proportions, source=name, reference=reference), path)
    return Path(path)
