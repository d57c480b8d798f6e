"""One writer per study (issue 25): ``evbots study run`` holds the study folder's lock for
its whole life and the lock of each of its run folders, so a second driver, or a
``resume`` of one of its runs, is one line and exit 2, and a study whose run another
process writes is refused too (docs/limits.md)."""

from __future__ import annotations

from study_data import run_dir_files, tiny_design_dict
from typer.testing import CliRunner

from evbots.cli.main import app
from evbots.evolution.lock import LOCK_NAME, is_locked, write_lock
from evbots.studies.design import design_from_dict, design_toml
from evbots.studies.executors import SerialExecutor
from evbots.studies.layout import run_dir_of
from evbots.studies.run import run_study

runner = CliRunner()


def _design_file(tmp_path, **over):
    d = design_from_dict(
        tiny_design_dict(
            **{"conditions": {"single": {"preset": "population1"}}, "seeds": [1], **over}
        )
    )
    path = tmp_path / "design.toml"
    path.write_text(design_toml(d))
    return d, path


def test_a_second_study_driver_is_refused_in_one_line_and_writes_nothing(tmp_path):
    d, design = _design_file(tmp_path)
    out = tmp_path / "study"
    run_study(d, out, SerialExecutor(), progress=False, report=False, max_units=1)
    before = run_dir_files(out)
    with write_lock(out, "study"):  # the first driver, still running
        res = runner.invoke(
            app, ["study", "run", str(design), "--out", str(out), "--quiet", "--executor", "serial"]
        )
    assert res.exit_code == 2, res.output
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in res.output
    assert lines[0].startswith(f"error: {out}: another evbots process is writing this study")
    assert run_dir_files(out) == before


def test_a_study_into_a_new_folder_that_another_driver_locked_is_refused(tmp_path):
    _, design = _design_file(tmp_path)
    out = tmp_path / "study"
    out.mkdir()
    with write_lock(out, "study"):  # the other driver took the new folder first
        res = runner.invoke(
            app, ["study", "run", str(design), "--out", str(out), "--quiet", "--executor", "serial"]
        )
    assert res.exit_code == 2 and "another evbots process is writing this study" in res.stderr
    assert sorted(p.name for p in out.iterdir()) == [LOCK_NAME]  # no design.toml of its own


def test_the_driver_holds_the_study_lock_and_every_run_lock_while_it_runs(tmp_path):
    d, _ = _design_file(tmp_path, seeds=[1, 2])
    out = tmp_path / "study"
    seen = []

    class Watching(SerialExecutor):
        def submit(self, fn, *args):
            seen.append((is_locked(out), [is_locked(run_dir_of(out, "single", s)) for s in (1, 2)]))
            return super().submit(fn, *args)

    st = run_study(d, out, Watching(), progress=False, report=False)
    assert st.complete
    assert all(study for study, _ in seen)
    # a run's folder is locked from its first chunk on: both once their first chunks ran
    assert seen[0][1] == [False, False] and seen[-1][1] == [True, True]
    assert not is_locked(out) and not is_locked(run_dir_of(out, "single", 1))


def test_resume_of_a_run_of_a_study_being_written_is_refused(tmp_path):
    d, _ = _design_file(tmp_path)
    out = tmp_path / "study"
    run_dir = run_dir_of(out, "single", 1)
    answers = []

    class ResumingMidway(SerialExecutor):
        def submit(self, fn, *args):
            if (run_dir / "config.json").is_file() and not answers:
                answers.append(runner.invoke(app, ["resume", str(run_dir), "--quiet"]))
            return super().submit(fn, *args)

    assert run_study(d, out, ResumingMidway(), progress=False, report=False).complete
    res = answers[0]
    assert res.exit_code == 2, res.output
    assert f"{run_dir}: another evbots process is writing this run" in res.stderr


def test_a_study_whose_run_another_process_writes_is_refused_and_writes_nothing(tmp_path):
    d, design = _design_file(tmp_path)
    out = tmp_path / "study"
    run_study(d, out, SerialExecutor(), progress=False, report=False, max_units=1)
    before = run_dir_files(out)
    with write_lock(run_dir_of(out, "single", 1), "run"):  # an evbots resume of that run
        res = runner.invoke(
            app, ["study", "run", str(design), "--out", str(out), "--quiet", "--executor", "serial"]
        )
    assert res.exit_code == 2, res.output
    assert "another evbots process is writing this run" in res.stderr
    assert len(res.stderr.strip().splitlines()) == 1
    assert run_dir_files(out) == before
    assert (
        runner.invoke(
            app, ["study", "run", str(design), "--out", str(out), "--quiet", "--executor", "serial"]
        ).exit_code
        == 0
    )
