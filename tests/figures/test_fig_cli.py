"""Smoke tests of the evbots plot command."""

from __future__ import annotations

import typer
from typer.testing import CliRunner

from evbots.cli.plot_cmd import plot
from evbots.figures.run_figures import FIGURE_FILES

app = typer.Typer()
app.command("plot")(plot)
app.command("other")(lambda: None)  # two commands: the app keeps its sub-command names
runner = CliRunner()


def test_plot_prints_the_files_written_and_the_skipped_ones(tiny_run, tmp_path):
    out = tmp_path / "figs"
    r = runner.invoke(app, ["plot", str(tiny_run), "--out", str(out),
                            "--only", "training, sweep,test_worlds"])
    assert r.exit_code == 0, r.output
    assert r.stdout.splitlines() == [str(out / FIGURE_FILES["training"]),
                                     str(out / FIGURE_FILES["test_worlds"])]
    assert r.stderr == f"skipped: {FIGURE_FILES['sweep']}: no sweep/fig6_3.json\n"
    assert sorted(p.name for p in out.iterdir()) == sorted(
        [FIGURE_FILES["training"], FIGURE_FILES["test_worlds"]])


def test_plot_of_a_bad_directory_is_one_line_and_status_2(tmp_path):
    r = runner.invoke(app, ["plot", str(tmp_path / "nope"), "--out", str(tmp_path / "o")])
    assert r.exit_code == 2
    assert r.stderr == f"error: {tmp_path / 'nope'}: no such run directory\n"
    assert r.stdout == ""


def test_plot_into_an_unwritable_place_is_one_line_and_status_2(tiny_run, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    r = runner.invoke(app, ["plot", str(tiny_run), "--out", str(blocker / "figs")])
    assert r.exit_code == 2
    assert r.stderr.startswith(f"error: {blocker / 'figs'}: cannot write figures")
    assert len(r.stderr.splitlines()) == 1


def test_plot_only_unknown_figure_is_one_line_and_status_2(tiny_run, tmp_path):
    r = runner.invoke(app, ["plot", str(tiny_run), "--out", str(tmp_path / "o"),
                            "--only", "training,nope"])
    assert r.exit_code == 2
    assert r.stderr.startswith("error: --only: unknown figure(s) nope; known: training,")
    assert not (tmp_path / "o").exists()
