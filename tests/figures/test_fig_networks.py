"""Network figures: the size panels are the database's numbers; the drawing is the best
genome the database holds."""

from __future__ import annotations

import numpy as np
import pytest
from fig_data import png_size

from evbots.evolution.run import best_genome
from evbots.evolution.run_dir import RunError
from evbots.evolution.rundb import RunDB
from evbots.figures.networks_fig import (
    make_best_network_figure,
    make_network_size_figure,
    plot_best_network,
    read_network_sizes,
)


def test_network_size_panels_are_db_means_and_individual_extremes(tiny_run):
    with RunDB(tiny_run / "run.sqlite") as db:
        rows = db.generations()
        inds = db.individuals()
    fig = make_network_size_figure(read_network_sizes(tiny_run))
    for ax, col in zip(fig.axes, ("neurons", "connections"), strict=True):
        mean = ax.lines[0]
        assert list(mean.get_xdata()) == [r["generation"] for r in rows]
        np.testing.assert_array_equal(mean.get_ydata(), [r[f"{col}_mean"] for r in rows])
        band = ax.collections[0].get_paths()[0].vertices
        lo = [min(i[col] for i in inds if i["generation"] == g) for g in range(len(rows))]
        hi = [max(i[col] for i in inds if i["generation"] == g) for g in range(len(rows))]
        # fill_between's outline: the low edge forward, the high edge back
        assert set(map(float, band[:, 1])) == set(map(float, lo + hi))
        assert np.mean([i[col] for i in inds if i["generation"] == 0]) == rows[0][f"{col}_mean"]


def test_best_network_is_the_last_generations_fittest(tiny_run, tmp_path):
    gen, net = best_genome(tiny_run)
    assert gen == 7
    path = plot_best_network(tiny_run, tmp_path / "n.png")
    width, _ = png_size(path)
    assert width <= 1400
    fig = make_best_network_figure(net, title="t")
    s = net.summary()
    assert f"{s['feedforward']} feedforward + {s['feedback']} feedback" in fig.axes[0].get_title()
    assert fig.get_size_inches()[0] <= 11.5


def test_best_network_of_a_missing_generation_is_a_run_error(tiny_run, tmp_path):
    with pytest.raises(RunError, match="no best genome for generation 99"):
        plot_best_network(tiny_run, tmp_path / "n.png", generation=99)
