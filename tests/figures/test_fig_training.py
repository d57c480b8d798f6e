"""The training figure of Fig 5.2-5.5 plots exactly the run database's columns."""

from __future__ import annotations

import json
import shutil

import numpy as np
import pytest
from fig_data import png_size

from evbots.evolution.run_dir import RunError
from evbots.evolution.rundb import RunDB
from evbots.figures.training import make_training_figure, plot_training, read_training
from evbots.worlds import TRAINING_SEQUENCE


def db_rows(run):
    with RunDB(run / "run.sqlite") as db:
        return db.generations()


def test_training_lines_are_the_db_columns(tiny_run):
    rows = db_rows(tiny_run)
    fig = make_training_figure(read_training(tiny_run))
    top, middle, bottom = fig.axes
    gens = [r["generation"] for r in rows]
    assert gens == list(range(8))
    for line, col in zip(top.lines, ("fitness_best", "fitness_mean", "fitness_worst"),
                         strict=True):
        assert list(line.get_xdata()) == gens
        np.testing.assert_array_equal(line.get_ydata(), [r[col] for r in rows])
    assert [ln.get_label() for ln in top.lines] == ["best", "mean", "worst"]
    wins, rolling, threshold = middle.lines
    np.testing.assert_array_equal(wins.get_ydata(), [r["wins"] for r in rows])
    np.testing.assert_array_equal(rolling.get_ydata(), [r["wins_rolling"] for r in rows])
    assert list(threshold.get_ydata()) == [1.0, 1.0]  # the run's threshold, not 18
    assert threshold.get_linestyle() == "--"


def test_world_panel_is_a_step_plot_of_the_training_levels(tiny_run):
    rows = db_rows(tiny_run)
    (step,) = make_training_figure(read_training(tiny_run)).axes[2].lines
    levels = [TRAINING_SEQUENCE.index(r["world"]) + 1 for r in rows]
    assert step.get_drawstyle() == "steps-post"
    assert list(step.get_ydata()) == levels
    # the fixture's low threshold makes the run climb: the panel really has steps
    assert levels[0] == 1 and levels[-1] > 2 and levels == sorted(levels)


def test_all_in_one_run_sits_at_level_7_and_names_its_condition(single_world_run):
    data = read_training(single_world_run)
    assert list(data.world_level) == [7, 7, 7]
    assert data.title == "population1-sees: single world train7, constant opponent (Fig 5.2)"


def test_title_names_preset_condition_and_figure(tiny_run):
    fig = make_training_figure(read_training(tiny_run))
    assert fig._suptitle.get_text() == \
        "population4-sees: incremental worlds, random opponent (Fig 5.5)"


def test_plot_training_writes_a_png_within_1400_px(tiny_run, tmp_path):
    path = plot_training(tiny_run, tmp_path / "t.png")
    width, height = png_size(path)
    assert 800 <= width <= 1400 and 500 <= height <= 1100


def test_not_a_run_directory_is_a_run_error(tmp_path):
    with pytest.raises(RunError, match="no such run directory"):
        read_training(tmp_path / "missing")
    with pytest.raises(RunError, match="no config.json"):
        read_training(tmp_path)


def test_run_without_database_or_generations_is_a_run_error(tiny_run, tmp_path):
    run = tmp_path / "started"
    run.mkdir()
    shutil.copy(tiny_run / "config.json", run)
    with pytest.raises(RunError, match="no run.sqlite"):
        read_training(run)
    RunDB(run / "run.sqlite", create=True).close()
    with pytest.raises(RunError, match="no generation yet"):
        read_training(run)
    assert json.loads((run / "config.json").read_text())["name"] == "population4-sees"
