"""The bars of Fig 6.2-6.4 are the records' counts with their Wilson intervals."""

from __future__ import annotations

import copy

import numpy as np
import pytest
from fig_data import GENERATIONS, bars, png_size, record, write_json

from evbots.figures.bars import (
    FigureError,
    check_record,
    load_json,
    make_final_figure,
    make_populations_figure,
    make_sweep_figure,
    plot_final,
    plot_populations,
    plot_sweep,
)


def expected(rec, order=("wins", "losses", "draws"), proportions=False):
    n = rec["games"]
    scale = 1.0 if proportions else n
    return [((rec[o] / n) if proportions else rec[o], rec[f"{o}_ci95"][0] * scale,
             rec[f"{o}_ci95"][1] * scale) for o in order]


def test_sweep_bars_are_the_records_counts_and_intervals(sweep_data):
    fig = make_sweep_figure(sweep_data)
    for k, world in enumerate(("test1", "test2", "test3")):
        want = [b for rec in sweep_data["worlds"][world] for b in expected(rec)]
        np.testing.assert_allclose(bars(fig.axes[k]), want, rtol=0, atol=1e-9)
        assert fig.axes[k].get_title(loc="left").startswith(world)
    labels = [t.get_text() for t in fig.axes[2].get_xticklabels()]
    assert labels == [str(g) for g in GENERATIONS]
    # a thumbnail of each built-in test world beside its row
    assert len(fig.axes) == 6 and fig.axes[5].get_xlim() == (0.0, 144.0)


def test_sweep_bars_as_proportions_are_shares_of_the_games(sweep_data):
    fig = make_sweep_figure(sweep_data, proportions=True)
    want = [b for rec in sweep_data["worlds"]["test3"] for b in expected(rec, proportions=True)]
    np.testing.assert_allclose(bars(fig.axes[2]), want, rtol=0, atol=1e-12)
    assert fig.axes[2].get_ylabel() == "share of games"


def test_intervals_contain_their_bars(sweep_data):
    for height, lo, hi in bars(make_sweep_figure(sweep_data).axes[0]):
        assert lo <= height <= hi


def test_final_figure_puts_the_earlier_bests_wins_first(final_data):
    fig = make_final_figure(final_data)
    want = [b for rec in final_data["records"]
            for b in expected(rec, order=("losses", "wins", "draws"))]
    np.testing.assert_allclose(bars(fig.axes[0]), want, rtol=0, atol=1e-9)
    legend = [t.get_text() for t in fig.legends[0].get_texts()]
    assert legend == ["earlier best wins", "generation 450 best wins", "draws"]
    assert "test3" in fig._suptitle.get_text()


def test_populations_figure_orders_bars_by_population_world_outcome(populations_data):
    fig = make_populations_figure(populations_data)
    want = [b for worlds in populations_data["populations"].values()
            for rec in worlds.values() for b in expected(rec)]
    np.testing.assert_allclose(bars(fig.axes[0]), want, rtol=0, atol=1e-9)
    names = [t.get_text() for t in fig.axes[0].texts if t.get_text().startswith("population")]
    assert names == ["population1", "population4"]


@pytest.mark.parametrize(("change", "message"), [
    (lambda r: r.pop("draws"), "missing 'draws'"),
    (lambda r: r.update(wins=r["wins"] + 1), "wins \\+ losses \\+ draws = 241, games = 240"),
    (lambda r: r.update(wins_ci95=[0.5, 0.2]), "wins_ci95: expected \\[low, high\\]"),
    (lambda r: r.update(losses=-1, draws=r["draws"] + r["losses"] + 1), "losses: expected"),
    (lambda r: r.update(games=240.0), "games: expected a non-negative integer"),
])
def test_malformed_record_names_the_faulty_field(sweep_data, change, message):
    bad = copy.deepcopy(sweep_data)
    change(bad["worlds"]["test2"][1])
    with pytest.raises(FigureError, match=f"worlds.test2\\[1\\].*{message}"):
        make_sweep_figure(bad)


def test_record_count_must_match_the_generations(sweep_data, final_data):
    sweep_data["worlds"]["test1"].pop()
    with pytest.raises(FigureError, match="worlds.test1: 3 records for 4 generations"):
        make_sweep_figure(sweep_data)
    final_data["generations"] = []
    with pytest.raises(FigureError, match="'generations' must be a non-empty list"):
        make_final_figure(final_data)
    with pytest.raises(FigureError, match="'populations' must be a non-empty object"):
        make_populations_figure({"populations": {}})


def test_check_record_accepts_a_record_of_the_evaluation():
    from evbots.evaluation.stats import wilson_interval

    rec = record(103, 89)
    assert check_record(rec, "x") == rec
    assert rec["wins_ci95"] == pytest.approx(wilson_interval(103, 240), abs=1e-12)


def test_load_json_reports_unreadable_and_non_object_files(tmp_path):
    with pytest.raises(FigureError, match="cannot read"):
        load_json(tmp_path / "missing.json")
    (tmp_path / "bad.json").write_text("{bad")
    with pytest.raises(FigureError, match="bad.json: not JSON"):
        load_json(tmp_path / "bad.json")
    (tmp_path / "list.json").write_text("[1, 2]")
    with pytest.raises(FigureError, match="expected a JSON object"):
        load_json(tmp_path / "list.json")


def test_plot_functions_read_files_and_write_pngs(tmp_path, sweep_data, final_data,
                                                  populations_data):
    out = [plot_sweep(write_json(tmp_path / "s.json", sweep_data), tmp_path / "s.png"),
           plot_final(write_json(tmp_path / "f.json", final_data), tmp_path / "f.png"),
           plot_populations(populations_data, tmp_path / "p.png", proportions=True)]
    for path in out:
        width, height = png_size(path)
        assert 600 <= width <= 1400 and 300 <= height <= 1200
