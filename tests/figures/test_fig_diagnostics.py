"""The diagnostics figure draws the run database's diagnostic columns, and says "not
recorded" for a database written before they existed."""

from __future__ import annotations

import shutil
import sqlite3

import numpy as np
from fig_data import png_size

from evbots.evolution.rundb import DIAGNOSTIC_COLUMNS, RunDB
from evbots.figures.diagnostics import (
    make_diagnostics_figure,
    plot_diagnostics,
    read_diagnostics,
)


def _line(ax, label):
    return next(ln for ln in ax.lines if ln.get_label() == label)


def test_panels_are_the_databases_diagnostics(tiny_run, tmp_path):
    with RunDB(tiny_run / "run.sqlite") as db:
        rows = db.generations()
    fig = make_diagnostics_figure(read_diagnostics(tiny_run))
    ax = fig.axes
    gens = [r["generation"] for r in rows]
    for i, key, label in ((0, "oor_share", "out-of-range share"),
                          (0, "blocked_share", "blocked share"),
                          (1, "sensor_dependence", "sensor dependence (fittest)"),
                          (1, "mode2_share", "mode-2 share"),
                          (3, "m_term_std", "m term std"),
                          (4, "best_neurons", "neurons (fittest)")):
        ln = _line(ax[i], label)
        assert list(ln.get_xdata()) == gens
        np.testing.assert_array_equal(ln.get_ydata(), [float(r[key]) for r in rows])
    assert all(0.0 <= r["sensor_dependence"] <= 1.0 for r in rows)  # the real engine's probe
    big = _line(ax[2], "largest |raw command|").get_ydata()
    np.testing.assert_array_equal(big, [max(r["max_abs_command"], 1e-3) for r in rows])
    path = plot_diagnostics(tiny_run, tmp_path / "d.png")
    w, h = png_size(path)
    assert 300 <= w <= 1400 and 200 <= h <= 1400


def test_an_old_database_draws_not_recorded_panels(tiny_run, tmp_path):
    run = tmp_path / "run"
    shutil.copytree(tiny_run, run)
    con = sqlite3.connect(run / "run.sqlite")
    for name, _ in DIAGNOSTIC_COLUMNS:
        con.execute(f"ALTER TABLE generations DROP COLUMN {name}")
    con.commit()
    con.close()
    fig = make_diagnostics_figure(read_diagnostics(run))
    texts = [[t.get_text() for t in a.texts] for a in fig.axes[:4]]
    assert texts[0] == texts[2] == texts[3] == ["not recorded in this run"]
    assert [ln.get_label() for ln in fig.axes[1].lines] == ["mode-2 share"]  # still kept
