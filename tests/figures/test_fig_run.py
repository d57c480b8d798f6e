"""plot_run writes every figure a run directory has data for and says what it skipped."""

from __future__ import annotations

import shutil

import pytest
from fig_data import png_size, write_json

from evbots.evolution.run_dir import RunError
from evbots.figures.run_figures import FIGURE_FILES, plot_run

ALWAYS = ("training", "network_size", "diagnostics", "best_network", "training_worlds",
          "test_worlds")
BARS = ("populations", "sweep", "final")


@pytest.fixture(scope="module")
def with_sweeps(tiny_run, tmp_path_factory):
    """A copy of the tiny run with all three sweep files, and plot_run's output on it."""
    from fig_data import GENERATIONS, record

    run = tmp_path_factory.mktemp("plot") / "run"
    shutil.copytree(tiny_run, run)
    write_json(run / "sweep/fig6_3.json", {
        "against": "kb", "generations": list(GENERATIONS),
        "worlds": {w: [record(20 + 10 * i, 100) for i in range(4)]
                   for w in ("test1", "test2", "test3")}})
    write_json(run / "sweep/fig6_4.json", {
        "world": "test3", "final_generation": 450, "generations": list(GENERATIONS),
        "records": [record(120, 60) for _ in GENERATIONS]})
    write_json(run / "sweep/fig6_2.json", {
        "populations": {"population4": {"test1": record(100, 90), "test3": record(50, 90)}}})
    skipped: list[str] = []
    written = plot_run(run, run / "figs", skipped=skipped)
    return run, written, skipped


def test_plot_run_writes_every_figure_as_a_png_within_1400_px(with_sweeps):
    run, written, skipped = with_sweeps
    assert written == [run / "figs" / FIGURE_FILES[k] for k in ALWAYS + BARS]
    assert skipped == []
    for path in written:
        width, height = png_size(path)
        assert 300 <= width <= 1400 and 200 <= height <= 1400, path.name
    assert sorted(p.name for p in (run / "figs").iterdir()) == sorted(p.name for p in written)


def test_plot_run_without_sweeps_skips_the_bars_and_says_why(tiny_run, tmp_path):
    skipped: list[str] = []
    written = plot_run(tiny_run, tmp_path / "out", skipped=skipped)
    assert [p.name for p in written] == [FIGURE_FILES[k] for k in ALWAYS]
    assert skipped == [f"{FIGURE_FILES['populations']}: no sweep/fig6_2.json",
                       f"{FIGURE_FILES['sweep']}: no sweep/fig6_3.json",
                       f"{FIGURE_FILES['final']}: no sweep/fig6_4.json"]


def test_a_malformed_sweep_file_is_skipped_with_its_fault(tiny_run, tmp_path):
    run = tmp_path / "run"
    shutil.copytree(tiny_run, run)
    write_json(run / "sweep/fig6_4.json", {"world": "test3", "generations": [50]})
    skipped: list[str] = []
    written = plot_run(run, tmp_path / "out", only={"final", "sweep"}, skipped=skipped)
    assert written == []
    assert skipped == [f"{FIGURE_FILES['sweep']}: no sweep/fig6_3.json",
                       f"{FIGURE_FILES['final']}: {run / 'sweep/fig6_4.json'}: "
                       "'final_generation' must be an integer"]


def test_a_run_without_generations_still_gets_its_world_figures(tiny_run, tmp_path):
    run = tmp_path / "started"
    run.mkdir()
    shutil.copy(tiny_run / "config.json", run)
    skipped: list[str] = []
    written = plot_run(run, tmp_path / "out", skipped=skipped)
    assert [p.name for p in written] == [FIGURE_FILES["training_worlds"],
                                        FIGURE_FILES["test_worlds"]]
    assert skipped[0] == f"{FIGURE_FILES['training']}: {run}: no run.sqlite (the run has not " \
                         "started)"
    assert skipped[2] == f"{FIGURE_FILES['diagnostics']}: {run}: no run.sqlite (the run has " \
                         "not started)"
    assert skipped[3] == f"{FIGURE_FILES['best_network']}: {run}: no run.sqlite"


def test_a_single_world_run_draws_its_own_world(single_world_run, tmp_path):
    written = plot_run(single_world_run, tmp_path / "out", only={"worlds", "training_worlds"})
    assert [p.name for p in written] == [FIGURE_FILES["worlds"]]
    width, _ = png_size(tmp_path / "out" / FIGURE_FILES["worlds"])
    assert width <= 500  # one world: a thumbnail, not a poster


def test_only_draws_the_named_figures_and_refuses_unknown_names(tiny_run, tmp_path):
    written = plot_run(tiny_run, tmp_path / "out", only=["test_worlds", "training"])
    assert [p.name for p in written] == [FIGURE_FILES["training"], FIGURE_FILES["test_worlds"]]
    with pytest.raises(ValueError, match="unknown figure\\(s\\) bogus; known: training,"):
        plot_run(tiny_run, tmp_path / "out", only=["bogus"])


def test_a_directory_that_is_not_a_run_is_a_run_error(tmp_path):
    with pytest.raises(RunError, match="no config.json"):
        plot_run(tmp_path, tmp_path / "out")
    assert not (tmp_path / "out").exists()
