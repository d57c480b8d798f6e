"""World thumbnails (Fig 5.1, 6.1) share one scale, so world sizes compare."""

from __future__ import annotations

import pytest
from fig_data import png_size
from matplotlib.backends.backend_agg import FigureCanvasAgg

from evbots.figures.thumbnails import (
    make_thumbnails_figure,
    plot_test_worlds,
    plot_training_worlds,
)
from evbots.worlds import TRAINING_SEQUENCE, load_world


def test_training_worlds_share_one_scale_and_one_base_line():
    worlds = [load_world(n) for n in TRAINING_SEQUENCE]
    fig = make_thumbnails_figure(worlds)
    FigureCanvasAgg(fig).draw()  # applies the equal aspects
    w_in, h_in = fig.get_size_inches()
    boxes = [ax.get_position() for ax in fig.axes]
    per_inch = [b.width * w_in / w.width for b, w in zip(boxes, worlds, strict=True)]
    assert max(per_inch) == pytest.approx(min(per_inch), rel=1e-6)
    tall = [b.height * h_in / w.height for b, w in zip(boxes, worlds, strict=True)]
    assert tall == pytest.approx(per_inch, rel=1e-6)
    assert [b.y0 for b in boxes] == pytest.approx([boxes[0].y0] * 7, abs=1e-9)
    # train7 (144 in) is twice as wide as train1 (72 in) on paper
    assert boxes[6].width / boxes[0].width == pytest.approx(2.0, rel=1e-6)


def test_each_panel_shows_its_whole_world_with_its_name_and_size():
    fig = make_thumbnails_figure(["train1", "test3"])
    assert [ax.get_xlim() for ax in fig.axes] == [(0.0, 72.0), (0.0, 144.0)]
    assert [ax.get_ylim() for ax in fig.axes] == [(0.0, 72.0), (0.0, 144.0)]
    assert [ax.get_title() for ax in fig.axes] == ["train1\n72 x 72 in",
                                                  "test3 (hard)\n144 x 144 in"]


def test_fig_5_1_and_6_1_are_pngs_within_1400_px(tmp_path):
    for path in (plot_training_worlds(tmp_path / "a.png"), plot_test_worlds(tmp_path / "b.png")):
        width, height = png_size(path)
        assert 800 <= width <= 1400 and 250 <= height <= 600


def test_no_worlds_is_an_error():
    with pytest.raises(ValueError, match="no worlds"):
        make_thumbnails_figure([])
