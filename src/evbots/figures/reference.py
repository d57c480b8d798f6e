"""The dissertation's own values on our figures (docs/figures.md, "The dissertation's values").

Nelson (2003) ran each condition once, so its numbers are one seed's; they are drawn as
distinct markers labelled :data:`LABEL` wherever the *text* states a number for a figure we
draw, and every such figure carries a caption saying which of its values the text gives
and which it does not. Nothing is read off the dissertation's pictures.

The numbers come from the one table of dissertation values in the code,
:data:`evbots.studies.claims.DISSERTATION` (the study report compares against the same
entries); this module only selects from it:

* **Fig 6.3** (6.3): population 4 in test3 ("Hard") against the knowledge-based controller,
  the best of generation 50 won 14 games to kb's 139, the best of generation 450 won 103
  to 89. The text gives no draws, no other generation and no other world. (It says "14
  games out of 250"; every tournament of 6.3 has 240 games, which the table keeps.)
* **Fig 6.2** (6.2): no counts at all, only statements (:func:`fig6_2_statement`).
* **Fig 6.4** (6.3): no win counts, only statements (:func:`fig6_4_statement`).
* **Fig 3.4** (3.1.4-3.1.5): no distances at all, only statements (:data:`FIG3_4_STATEMENT`).
"""

from __future__ import annotations

import re
import textwrap
from collections.abc import Iterable, Mapping
from typing import Any

from matplotlib.axes import Axes
from matplotlib.lines import Line2D

__all__ = ["LABEL", "MARKER", "FIG3_4_STATEMENT", "fig6_3_counts", "fig6_2_statement",
           "fig6_4_statement",
           "reference_handle", "mark", "sweep_caption", "wrap"]

#: Legend text of every dissertation marker.
LABEL = "Nelson 2003 (1 seed)"
#: Marker style of the dissertation's values: a black-edged orange diamond, unlike any bar.
MARKER: dict[str, Any] = {"marker": "D", "markersize": 7.5, "markerfacecolor": "#ff8c00",
                          "markeredgecolor": "black", "markeredgewidth": 1.0,
                          "linestyle": "none", "zorder": 7}
#: What 3.1.5 says of Fig 3.4; the text states no distance (so no marker is drawn).
FIG3_4_STATEMENT = ("Nelson 2003 (1 run) states no distances for Fig 3.4, so none are "
                    "drawn; its text (3.1.5): all three controllers moved in Empty World; "
                    "in Maze World the trained network travelled as far as the rule base, "
                    "with a larger s.d.; in Aggregate World less far than the rule base but "
                    "significantly farther than random; random robots became stuck very "
                    "quickly in both.")

_SWEEP_KEY = re.compile(r"^fig6_3_gen(\d+)_(\w+)$")


def _table() -> Mapping[str, Any]:
    # local: it loads evolution.config's models (0.8 s), needed only here
    from evbots.studies.claims import DISSERTATION

    return DISSERTATION


def fig6_3_counts() -> dict[tuple[str, int], dict[str, int]]:
    """The Fig 6.3 counts the text states, ``{(world, generation): {"wins", "losses",
    "games"}}``: the evolved best's wins and kb's wins in one tournament of ``games`` (240,
    6.3). Draws are not stated, so they are not returned."""
    out: dict[tuple[str, int], dict[str, int]] = {}
    for key, value in _table().items():
        m = _SWEEP_KEY.match(key)
        if m and isinstance(value, Mapping):
            out[(m.group(2), int(m.group(1)))] = {k: int(value[k]) for k in
                                                  ("wins", "losses", "games") if k in value}
    return out


def fig6_2_statement() -> str:
    """What 6.2 says of Fig 6.2 (the text gives no counts)."""
    return str(_table()["fig6_2"])


def fig6_4_statement() -> str | None:
    """What 6.3 says of Fig 6.4 (no win counts), or None if the table has no entry."""
    entry = _table().get("fig6_4")
    return str(entry["text"]) if isinstance(entry, Mapping) and entry.get("text") else None


def reference_handle() -> Line2D:
    """A legend handle for the dissertation's markers."""
    return Line2D([], [], label=LABEL, **MARKER)


def mark(ax: Axes, xs: Iterable[float], ys: Iterable[float]) -> Line2D:
    """Draw dissertation values at ``(xs, ys)`` as one line of markers labelled
    :data:`LABEL`; return it (tests read its data back)."""
    (line,) = ax.plot(list(xs), list(ys), label=LABEL, **MARKER)
    return line


def sweep_caption(drawn: Iterable[tuple[str, int]], against: str) -> str:
    """The caption of Fig 6.3: which of the text's values are marked, and which are not."""
    counts = fig6_3_counts()
    if against != "kb":
        return (f"Nelson 2003 gives Fig 6.3 values against kb only; none are marked on "
                f"this sweep against {against}.")
    stated = "; ".join(f"{w} generation {g}: {c['wins']} wins to kb's {c['losses']}"
                       for (w, g), c in sorted(counts.items()))
    drawn = set(drawn)
    missing = [f"{w} generation {g}" for (w, g) in sorted(counts) if (w, g) not in drawn]
    text = (f"{LABEL}, population 4, 240 games, text of 6.3: {stated}. "
            "It states no draws and no other generation or world, so only these are marked.")
    if missing:
        text += f" Not in this sweep: {', '.join(missing)}."
    return text


def wrap(text: str, width: int) -> str:
    """``text`` broken into lines of at most ``width`` characters (figure captions)."""
    return "\n".join(textwrap.wrap(text, width, break_on_hyphens=False))
