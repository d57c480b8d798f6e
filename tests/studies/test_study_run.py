"""The study driver: layout, resumability, executors, bad input (in this process)."""

from __future__ import annotations

import json

import pytest
from study_data import run_db_rows, run_dir_files, study_rows, tiny_design_dict
from typer.testing import CliRunner

from evbots.cli.main import app
from evbots.studies.design import design_from_dict, design_toml
from evbots.studies.executors import SerialExecutor
from evbots.studies.run import StudyError, checkpoint_generation, run_study

runner = CliRunner()


def _run(design, out, **kw):
    return run_study(design, out, SerialExecutor(), progress=False, report=False, **kw)


def test_study_writes_ordinary_run_directories_bests_and_one_row_per_evaluation(tiny,
                                                                               tmp_path):
    out = tmp_path / "s"
    status = _run(tiny, out)
    assert status.complete and status.runs == 4 and status.evaluations == 8
    assert status.generations_played == 4 * 3
    for c in ("single", "incremental"):
        for s in (1, 2):
            d = out / "runs" / c / f"seed_{s}"
            assert checkpoint_generation(d) == 3
            assert json.loads((d / "config.json").read_text())["seed"] == s
            assert sorted(p.name for p in (d / "best").iterdir()) == ["best_0002.evb",
                                                                      "best_0003.evb"]
            # only the evaluated generations' snapshots (and generation 0) are kept
            assert sorted(p.name for p in (d / "populations").iterdir()) == [
                "gen_0000.bin", "gen_0002.bin"]
    rows = study_rows(out)
    assert len(rows) == 4 * 2 * 1 * 1
    assert {(r["world"], r["opponent"], r["games"]) for r in rows} == {("test1", "idle", 2)}
    assert all(r["wins"] + r["losses"] + r["draws"] == 2 for r in rows)
    assert (out / "design.toml").read_text() == design_toml(tiny)
    # the same condition's seeds differ; the same seed's conditions share generation 0
    single = out / "runs" / "single"
    inc = out / "runs" / "incremental"
    assert (single / "seed_1/populations/gen_0000.bin").read_bytes() == \
        (inc / "seed_1/populations/gen_0000.bin").read_bytes()
    assert (single / "seed_1/populations/gen_0000.bin").read_bytes() != \
        (single / "seed_2/populations/gen_0000.bin").read_bytes()


def test_run_directories_work_with_the_existing_commands(tiny, tmp_path):
    out = tmp_path / "s"
    _run(tiny, out)
    run_dir = out / "runs" / "single" / "seed_1"
    res = runner.invoke(app, ["runs", "show", str(run_dir), "--json"])
    assert res.exit_code == 0, res.output
    assert [r["generation"] for r in json.loads(res.stdout)] == [0, 1, 2]
    res = runner.invoke(app, ["best", str(run_dir), "--tournaments", "1", "--json"])
    assert res.exit_code == 0, res.output
    assert json.loads(res.stdout)["genome"] == str(run_dir / "best" / "best_0003.evb")
    res = runner.invoke(app, ["evaluate", f"{run_dir}@2", "--against", "idle", "--pairs", "1",
                              "--max-steps", "5", "--json"])
    assert res.exit_code == 0, res.output


def test_a_study_stopped_after_some_units_ends_identical_to_an_uninterrupted_one(tiny,
                                                                                tmp_path):
    whole, parts = tmp_path / "whole", tmp_path / "parts"
    _run(tiny, whole)
    for budget in (1, 3, 2):
        st = _run(tiny, parts, max_units=budget)
        assert st.stopped and not st.complete
    final = _run(tiny, parts)
    assert final.complete and final.units < 12
    assert run_dir_files(parts) == run_dir_files(whole)
    assert run_db_rows(parts) == run_db_rows(whole)
    assert study_rows(parts) == study_rows(whole)
    # a finished study started again does nothing
    again = _run(tiny, parts)
    assert again.units == 0 and again.complete


def test_a_directory_holding_another_design_is_refused_untouched(tiny, tmp_path):
    out = tmp_path / "s"
    _run(tiny, out, max_units=1)
    before = run_dir_files(out)
    other = design_from_dict(tiny_design_dict(pairs=2))
    with pytest.raises(StudyError, match="holds a different study design"):
        _run(other, out)
    assert run_dir_files(out) == before


def test_a_foreign_non_empty_directory_is_refused(tiny, tmp_path):
    (tmp_path / "x.txt").write_text("mine")
    with pytest.raises(StudyError, match="holds no design.toml"):
        _run(tiny, tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["x.txt"]


def test_cli_bad_design_unknown_builtin_opponent_and_address_are_one_line_exit_2(tmp_path):
    bad = tmp_path / "d.toml"
    bad.write_text('seeds = 2\nbogus = 1\n[conditions.a]\npreset = "population1"\n')
    cases = [
        ([str(bad)], "d.toml: bogus: unknown key"),
        (["nelson2004"], "not a built-in design"),
        (["quick", "--executor", "local", "--address", "1.2.3.4:1"], "--address is for"),
        (["quick", "--executor", "threads"], "unknown executor"),
    ]
    for args, needle in cases:
        out = tmp_path / "o"
        res = runner.invoke(app, ["study", "run", *args, "--out", str(out)])
        assert res.exit_code == 2, (args, res.output)
        assert needle in res.stderr and len(res.stderr.strip().splitlines()) == 1
        assert not out.exists()
    opp = tmp_path / "opp.toml"
    text = design_toml(design_from_dict(tiny_design_dict(opponents=["no-such-controller"])))
    opp.write_text(text)
    res = runner.invoke(app, ["study", "run", str(opp), "--out", str(tmp_path / "o"),
                              "--executor", "serial"])
    assert res.exit_code == 2 and "no-such-controller" in res.stderr
    assert not (tmp_path / "o").exists()


@pytest.mark.slow
def test_a_study_killed_by_sigkill_mid_write_resumes_to_the_same_files(tiny, tmp_path):
    import os
    import signal
    import subprocess
    import sys
    import time

    whole = tmp_path / "whole"
    _run(tiny, whole)
    design_file = tmp_path / "tiny.toml"
    design_file.write_text(design_toml(tiny))
    out = tmp_path / "killed"
    env = dict(os.environ, EVBOTS_TEST_PAUSE_IN_WRITE="0.3", NUMBA_NUM_THREADS="1")
    proc = subprocess.Popen([sys.executable, "-m", "evbots.cli.main", "study", "run",
                             str(design_file), "--out", str(out), "--executor", "serial",
                             "--quiet"], env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    # kill while the second run's first chunk is being written (the pause holds each
    # atomic write open between its temporary file and the rename)
    target = out / "runs" / "single" / "seed_2"
    deadline = time.monotonic() + 600
    while time.monotonic() < deadline and not any(target.glob(".*.tmp-*")):
        assert proc.poll() is None, "the study ended before it could be killed"
        time.sleep(0.02)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert any(target.glob(".*.tmp-*"))
    final = _run(tiny, out)
    assert final.complete
    assert run_dir_files(out) == run_dir_files(whole)
    assert run_db_rows(out) == run_db_rows(whole)
    assert study_rows(out) == study_rows(whole)
