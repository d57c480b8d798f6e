"""The dissertation's stated values on Fig 6.2, 6.3 and 3.4: markers where the text gives
numbers, captions saying which it gives (docs/figures.md, "The dissertation's values")."""

from __future__ import annotations

import numpy as np
from fig_data import record

from evbots.figures.bars import make_populations_figure, make_sweep_figure
from evbots.figures.reference import LABEL, fig6_3_counts
from evbots.studies.claims import DISSERTATION


def _reference_lines(ax):
    return [ln for ln in ax.lines if ln.get_label() == LABEL]


def _caption(fig) -> str:
    return " ".join(t.get_text() for t in fig.texts).replace("\n", " ")


def _sweep(gens, against="kb"):
    return {"against": against, "generations": list(gens),
            "worlds": {w: [record(20 + 10 * i, 100 - 5 * i) for i in range(len(gens))]
                       for w in ("test1", "test2", "test3")}}


def test_fig6_3_values_are_the_texts_counts_from_the_one_table():
    # 6.3: "At generation 50 ... win 14 games ... the Knowledge-based controller won 139
    # games. At generation 450 ... winning 103 games to the Knowledge-based's 89."
    assert fig6_3_counts() == {("test3", 50): {"wins": 14, "losses": 139, "games": 240},
                               ("test3", 450): {"wins": 103, "losses": 89, "games": 240}}
    assert DISSERTATION["fig6_3_gen450_test3"]["wins"] == 103  # the same table, not a copy


def test_sweep_marks_the_dissertation_on_the_wins_bars_of_generations_50_and_450():
    fig = make_sweep_figure(_sweep([50, 150, 250, 350, 450]))
    assert _reference_lines(fig.axes[0]) == [] and _reference_lines(fig.axes[1]) == []
    lines = _reference_lines(fig.axes[2])  # test3
    assert len(lines) == 2
    # generation 50 is column 0 (bars at x 0, 1, 2), generation 450 column 4 (x 16, 17, 18)
    assert [list(ln.get_xdata()) for ln in lines] == [[0.0, 1.0], [16.0, 17.0]]
    assert [list(ln.get_ydata()) for ln in lines] == [[14.0, 139.0], [103.0, 89.0]]
    assert lines[0].get_marker() == "D"
    assert [t.get_text() for t in fig.legends[0].get_texts()] == \
        ["evolved wins", "kb wins", "draws", LABEL]
    # the value axis reaches the dissertation's 139 although our bars stay below 100
    assert fig.axes[2].get_ylim()[1] > 139
    caption = _caption(fig)
    assert "14 wins to kb's 139" in caption and "103 wins to kb's 89" in caption
    assert "no draws" in caption and "Not in this sweep" not in caption


def test_sweep_as_proportions_marks_shares_of_240():
    fig = make_sweep_figure(_sweep([50, 450]), proportions=True)
    (a, b) = _reference_lines(fig.axes[2])
    np.testing.assert_allclose(list(a.get_ydata()) + list(b.get_ydata()),
                               [14 / 240, 139 / 240, 103 / 240, 89 / 240])


def test_sweep_without_those_generations_marks_nothing_and_says_so():
    fig = make_sweep_figure(_sweep([7]))
    assert all(_reference_lines(ax) == [] for ax in fig.axes)
    assert LABEL not in [t.get_text() for t in fig.legends[0].get_texts()]
    assert "Not in this sweep: test3 generation 50, test3 generation 450" in _caption(fig)


def test_sweep_against_another_opponent_marks_nothing():
    fig = make_sweep_figure(_sweep([50, 450], against="random"))
    assert all(_reference_lines(ax) == [] for ax in fig.axes)
    assert "against kb only" in _caption(fig)


def test_sweep_reference_off_draws_neither_markers_nor_caption():
    fig = make_sweep_figure(_sweep([50, 450]), reference=False)
    assert all(_reference_lines(ax) == [] for ax in fig.axes) and "Nelson" not in _caption(fig)


def test_populations_figure_has_no_markers_and_quotes_the_text(populations_data):
    fig = make_populations_figure(populations_data)
    assert _reference_lines(fig.axes[0]) == []
    caption = _caption(fig)
    assert "states no counts for Fig 6.2" in caption
    assert DISSERTATION["fig6_2"] in caption
    other = make_populations_figure(populations_data, against="random")
    assert "Nelson" not in _caption(other)


def test_fig3_4_draws_the_distances_and_says_the_text_gives_none():
    from evbots.experiments.figures import make_distance_bars_figure

    distance = {c: {w: {"mean": 100.0 * (i + 1) + j, "std": 5.0} for j, w in
                    enumerate(("empty", "maze", "aggregate"))}
                for i, c in enumerate(("rule_based", "random", "trained"))}
    fig = make_distance_bars_figure(distance)
    heights = [[p.get_height() for p in ax.patches] for ax in fig.axes]
    assert heights == [[100.0, 200.0, 300.0], [101.0, 201.0, 301.0], [102.0, 202.0, 302.0]]
    assert all(_reference_lines(ax) == [] for ax in fig.axes)
    caption = _caption(fig)
    assert "states no distances for Fig 3.4, so none are drawn" in caption
    assert "as far as the rule base" in caption


def test_final_figure_has_no_markers_and_quotes_the_text(final_data):
    from evbots.figures.bars import make_final_figure

    fig = make_final_figure(final_data)
    assert _reference_lines(fig.axes[0]) == []
    caption = _caption(fig)
    assert "states no win counts for Fig 6.4" in caption
    assert DISSERTATION["fig6_4"]["text"] in caption
    assert "Nelson" not in _caption(make_final_figure({**final_data, "world": "test1"}))
