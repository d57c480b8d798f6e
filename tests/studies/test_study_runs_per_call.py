"""Several runs per run unit (``run_study(runs_per_call=K)``, ``study run --runs-per-call``):
the study's files are the bytes of a study run one run per unit, resumed or not, in
fewer units and fewer engine calls."""

from __future__ import annotations

import pytest
from study_data import fig64_rows, run_db_rows, run_dir_files, study_rows, tiny_design_dict
from typer.testing import CliRunner

from engine_calls import count_engine_calls
from evbots.cli.main import app
from evbots.studies.design import design_from_dict
from evbots.studies.executors import SerialExecutor
from evbots.studies.layout import StudyError
from evbots.studies.run import run_groups, run_study


def _run(design, out, **kw):
    return run_study(design, out, SerialExecutor(), progress=False, report=False, **kw)


def _same_study(a, b) -> None:
    assert run_dir_files(a) == run_dir_files(b)
    assert run_db_rows(a) == run_db_rows(b)
    assert study_rows(a) == study_rows(b)
    assert fig64_rows(a) == fig64_rows(b)


def test_run_groups_join_runs_with_the_same_chunk_end_in_the_study_order():
    idle = [("a", 2), ("b", 2), ("c", 4), ("d", 2), ("e", 4), ("f", 2), ("g", 2)]
    assert run_groups(idle, 1) == [([r], e) for r, e in idle]
    assert run_groups(idle, 3) == [(["a", "b", "d"], 2), (["c", "e"], 4), (["f", "g"], 2)]
    assert run_groups(idle, 64) == [(["a", "b", "d", "f", "g"], 2), (["c", "e"], 4)]
    assert run_groups([], 4) == []


def test_a_study_of_four_runs_per_unit_writes_the_files_of_one_run_per_unit(
        tiny, tmp_path, monkeypatch):
    calls = count_engine_calls(monkeypatch)
    alone = _run(tiny, tmp_path / "alone")
    alone_calls = len(calls)
    calls.clear()
    together = _run(tiny, tmp_path / "together", runs_per_call=4)
    assert alone.complete and together.complete
    # 4 runs of 3 generations in chunks ending at 2 and 3: 8 run units alone, 2 together
    assert alone.units - together.units == 8 - 2
    assert together.generations_played == alone.generations_played == 4 * 3
    # the four runs' games (one world, the same options) share every generation's call
    assert alone_calls - len(calls) == 4 * 3 - 3
    _same_study(tmp_path / "alone", tmp_path / "together")


def test_a_grouped_study_stopped_and_continued_equals_an_uninterrupted_one(tiny, tmp_path):
    """Stopped after 1, then 2 units, with other group sizes each time (a unit of 3 runs
    leaves one run behind, which a later call advances with others or alone)."""
    whole, parts = tmp_path / "whole", tmp_path / "parts"
    _run(tiny, whole)
    for budget, k in ((1, 3), (2, 2)):
        st = _run(tiny, parts, max_units=budget, runs_per_call=k)
        assert st.stopped and not st.complete
    final = _run(tiny, parts, runs_per_call=4)
    assert final.complete
    _same_study(whole, parts)


def test_a_grouped_study_of_incremental_runs_moving_apart_equals_one_run_per_unit(tmp_path):
    """Two conditions whose worlds move at different paces (threshold 0: a move after
    every ``min_stay`` generations) and a hall of fame in one of them."""
    design = design_from_dict(tiny_design_dict(
        conditions={"fast": {"preset": "population4", "threshold": 0.0, "min_stay": 1},
                    "slow": {"preset": "population4", "threshold": 0.0, "min_stay": 2,
                             "hall_of_fame": {"size": 2, "interval": 1}}},
        common={"population_size": 4, "max_steps": 15, "network": {"n_internal": 3}},
        generations=4, evaluate_generations=[2]))
    _run(design, tmp_path / "alone")
    _run(design, tmp_path / "together", runs_per_call=4)
    _same_study(tmp_path / "alone", tmp_path / "together")
    rows = run_db_rows(tmp_path / "together")
    assert len(rows) == 4 and all(len(r[0]) == 4 for r in rows.values())


def test_runs_per_call_out_of_range_is_refused_in_one_line(tiny, tmp_path):
    with pytest.raises(StudyError, match="runs_per_call must be between 1 and 64, got 0"):
        _run(tiny, tmp_path / "s", runs_per_call=0)
    assert not (tmp_path / "s").exists()
    res = CliRunner().invoke(app, ["study", "run", "quick", "--out", str(tmp_path / "o"),
                                   "--runs-per-call", "65"])
    assert res.exit_code == 2 and "--runs-per-call" in res.output
    assert not (tmp_path / "o").exists()
