"""The study driver: layout, resumability, executors, bad input (in this process)."""

from __future__ import annotations

import json

import pytest
from study_data import (
    OLD_WRITER,
    fig64_rows,
    make_old_study,
    run_db_rows,
    run_dir_files,
    study_rows,
    tiny_design_dict,
)
from typer.testing import CliRunner

from evbots.cli.main import app
from evbots.studies.design import design_from_dict, design_toml
from evbots.studies.executors import SerialExecutor
from evbots.studies.layout import StudyError, checkpoint_generation
from evbots.studies.run import run_study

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
    # Fig 6.4: every run's final best (3) against its earlier best (2) in the last world
    assert status.fig64 == status.fig64_done == 4
    f64 = fig64_rows(out)
    assert [(r["condition"], r["seed"], r["final_generation"], r["generation"], r["world"],
             r["games"]) for r in f64] == [(c, s, 3, 2, "test1", 2)
                                           for c in ("incremental", "single") for s in (1, 2)]
    assert all(r["final_wins"] + r["earlier_wins"] + r["draws"] == 2 for r in f64)


def test_fig64_rows_are_the_evaluation_tournament_of_the_final_best_against_the_earlier(
        tmp_path):
    """The unit plays the kb games' tournament (evaluate), the final best as the evaluated
    side; 30-step games in the open test world so that the games are decided."""
    from evbots.evaluation.tournament import evaluate
    from evbots.networks.files import load_networks

    design = design_from_dict(tiny_design_dict(
        conditions={"single": {"preset": "population1-sees"}}, seeds=[1], worlds=["test3", "test1"],
        pairs=3, evaluation_max_steps=120))
    assert design.fig64_world == "test1" and design.fig64_generations == [2]
    out = tmp_path / "s"
    _run(design, out)
    (row,) = fig64_rows(out)
    best = out / "runs" / "single" / "seed_1" / "best"
    (final,), (earlier,) = load_networks(best / "best_0003.evb"), \
        load_networks(best / "best_0002.evb")
    rec = evaluate(final, against=earlier, worlds=["test1"], pairs=3, seed=1,
                   max_steps=120)["worlds"]["test1"]
    assert (row["final_wins"], row["earlier_wins"], row["draws"], row["games"]) == \
        (rec["wins"], rec["losses"], rec["draws"], 6)
    mirror = evaluate(earlier, against=final, worlds=["test1"], pairs=3, seed=1,
                      max_steps=120)["worlds"]["test1"]
    assert rec["wins"] + rec["losses"] > 0 or mirror["wins"] + mirror["losses"] > 0


@pytest.mark.slow
def test_a_study_written_before_fig64_is_continued_by_the_fig64_units_alone(tiny, tmp_path):
    import shutil

    whole, old = tmp_path / "whole", tmp_path / "old"
    _run(tiny, whole)
    shutil.copytree(whole, old)
    make_old_study(old)
    old_design = (old / "design.toml").read_text()
    assert old_design == (OLD_WRITER / "old_writer_tiny.toml").read_text() != \
        design_toml(tiny)
    before = run_dir_files(old)
    from evbots.studies.report import study_statistics

    partial = study_statistics(old)  # an old study.sqlite (no fig64 table) still reads
    assert not partial["complete"]
    assert partial["fig64"]["single"]["generations"]["2"]["n"] == 0
    st = run_study(tiny, old, SerialExecutor(), progress=False)
    assert st.complete and st.units == 4 and st.fig64_done == 4
    assert st.generations_played == 0 and st.evaluations_done == 8
    assert fig64_rows(old) == fig64_rows(whole) and study_rows(old) == study_rows(whole)
    after = run_dir_files(old)
    assert (old / "design.toml").read_text() == old_design  # never rewritten
    assert {k: v for k, v in after.items() if k in before} == before
    assert sorted(set(after) - set(before)) == ["STUDY.md"] + sorted(
        k for k in after if k.startswith("figures/"))
    assert "## The final best against earlier bests (Fig 6.4)" in (old / "STUDY.md").read_text()
    assert not list(old.rglob("*-wal")) and not list(old.rglob("*-shm"))  # report reads only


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
    assert st.fig64_done == 1  # stopped between the Fig 6.4 units of different runs
    final = _run(tiny, parts)
    assert final.complete and final.units == 4 * 2 + 4 * 2 + 4 - (1 + 3 + 2)
    assert run_dir_files(parts) == run_dir_files(whole)
    assert run_db_rows(parts) == run_db_rows(whole)
    assert study_rows(parts) == study_rows(whole)
    assert fig64_rows(parts) == fig64_rows(whole)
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
    bad.write_text('seeds = 2\nbogus = 1\n[conditions.a]\npreset = "population1-sees"\n')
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
@pytest.mark.parametrize("runs_per_call", [1, 2])
def test_a_study_killed_by_sigkill_mid_write_resumes_to_the_same_files(tiny, tmp_path,
                                                                      runs_per_call):
    """With two runs per unit too: the kill falls between the two runs' files of one
    unit, and the continued study (one run per unit) ends with the same files."""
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
                             "--quiet", "--runs-per-call", str(runs_per_call)], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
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
