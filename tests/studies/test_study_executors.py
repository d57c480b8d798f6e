"""The executor never changes a number: serial, local process pool and Ray write the same
study (tests with a local ``ray.init(num_cpus=2)``)."""

from __future__ import annotations

import pytest
from study_data import (
    clock_free_db_bytes,
    fig64_rows,
    run_db_rows,
    run_dir_files,
    study_rows,
    tiny_design_dict,
)
from typer.testing import CliRunner

from evbots.cli.main import app
from evbots.studies.design import design_from_dict
from evbots.studies.executors import LocalExecutor, SerialExecutor
from evbots.studies.markdown import study_markdown
from evbots.studies.report import study_statistics
from evbots.studies.run import run_study

runner = CliRunner()


def _design():
    return design_from_dict(tiny_design_dict(conditions={"single": {"preset": "population1"}},
                                             seeds=[1, 2]))


def _same_study(a, b, scratch):
    assert run_dir_files(a) == run_dir_files(b)
    assert run_db_rows(a) == run_db_rows(b)
    assert study_rows(a) == study_rows(b)
    assert fig64_rows(a) == fig64_rows(b) and len(fig64_rows(a)) == 2
    for db in sorted(a.glob("runs/*/*/run.sqlite")):
        rel = db.relative_to(a)
        assert clock_free_db_bytes(db, scratch / "a" / rel) == \
            clock_free_db_bytes(b / rel, scratch / "b" / rel)


@pytest.mark.slow
def test_local_process_pool_writes_the_same_study_as_serial(tmp_path):
    d = _design()
    run_study(d, tmp_path / "serial", SerialExecutor(), progress=False, report=False)
    with LocalExecutor(2) as ex:
        st = run_study(d, tmp_path / "local", ex, progress=False, report=False)
    assert st.complete
    _same_study(tmp_path / "serial", tmp_path / "local", tmp_path / "scratch")


@pytest.mark.slow
def test_a_fast_study_writes_the_same_study_on_serial_and_the_local_pool(tmp_path):
    """Fast precision (docs/speed.md): deterministic whatever the executor, the games
    played fast (the exact study's numbers differ), and STUDY.md says so."""
    fast = _design().model_copy(update={"precision": "fast"})
    run_study(fast, tmp_path / "serial", SerialExecutor(), progress=False, report=False)
    with LocalExecutor(2) as ex:  # spawned workers, one Numba thread each
        assert run_study(fast, tmp_path / "local", ex, progress=False, report=False).complete
    _same_study(tmp_path / "serial", tmp_path / "local", tmp_path / "scratch")
    assert "Precision: `fast`" in study_markdown(study_statistics(tmp_path / "local"), [])
    run_study(_design(), tmp_path / "exact", SerialExecutor(), progress=False, report=False)
    assert run_db_rows(tmp_path / "exact") != run_db_rows(tmp_path / "local")
    assert "Precision:" not in study_markdown(study_statistics(tmp_path / "exact"), [])


@pytest.fixture(scope="module")
def local_ray():
    ray = pytest.importorskip("ray")
    # Ray gives its raylet a fixed 30 s to register; on a loaded machine that can pass,
    # so start-up is tried a few times
    for attempt in range(3):
        try:
            ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False,
                     configure_logging=False)
            break
        except Exception:
            ray.shutdown()
            if attempt == 2:
                raise
    yield ray
    ray.shutdown()


@pytest.mark.slow
def test_ray_writes_the_same_study_as_the_local_pool(tmp_path, local_ray):
    from evbots.studies.executors import RayExecutor

    d = _design()
    with LocalExecutor(2) as ex:
        run_study(d, tmp_path / "local", ex, progress=False, report=False)
    ray_ex = RayExecutor()
    assert ray_ex.workers == 2
    st = run_study(d, tmp_path / "ray", ray_ex, progress=False, report=False)
    assert st.complete and st.units == 2 * 2 + 2 * 2 + 2
    _same_study(tmp_path / "local", tmp_path / "ray", tmp_path / "scratch")


@pytest.mark.slow
def test_an_unreachable_ray_address_is_one_line_exit_2(tmp_path):
    out = tmp_path / "o"
    res = runner.invoke(app, ["study", "run", "quick", "--out", str(out), "--executor", "ray",
                              "--address", "127.0.0.1:1"])
    assert res.exit_code == 2
    assert "127.0.0.1:1: Ray cluster unreachable" in res.stderr
    assert len(res.stderr.strip().splitlines()) == 1 and not out.exists()


@pytest.mark.slow
def test_bench_study_section_reports_runs_per_hour_for_one_and_all_workers():
    from evbots.bench import SECTIONS, bench_study

    assert SECTIONS["study"] is bench_study
    r = bench_study(generations=1, runs_per_worker=1, workers=2)
    assert r["runs_per_hour_1_worker"] > 0 and r["runs_per_hour_all_workers"] > 0
    assert r["scaling"] == pytest.approx(r["runs_per_hour_all_workers"]
                                         / r["runs_per_hour_1_worker"])
    # study runs of 450 generations, from the measured pace of 1-generation runs
    assert r["precision"] == "exact"
    assert r["runs_450_per_hour_1_worker"] == pytest.approx(r["runs_per_hour_1_worker"] / 450)
    assert r["runs_per_hour_1_worker_grouped"] > 0
    assert r["grouped_over_alone"] == pytest.approx(r["runs_per_hour_1_worker_grouped"]
                                                    / r["runs_per_hour_1_worker"])


_COMPILE_IN_A_WORKER = '''
import numba  # the driver imported Numba first, as the evbots script does

from evbots.studies.executors import LocalExecutor


def compile_now():
    @numba.njit(cache=False)
    def twice(x):
        return 2 * x
    return int(twice(21)), numba.get_num_threads()


if __name__ == "__main__":
    ex = LocalExecutor(workers=1)
    try:
        print(ex.result(ex.submit(compile_now)))
    finally:
        ex.close()
'''


def test_a_local_worker_compiles_when_its_main_imported_numba_first(tmp_path):
    """A spawned worker imports the driver's ``__main__`` (the ``evbots`` script, which
    imports Numba) before its initialiser runs; the one-thread set-up must then leave
    NUMBA_NUM_THREADS as Numba read it, or Numba's next compile in the worker refuses
    ("Cannot set NUMBA_NUM_THREADS to a different value once the threads have been
    launched"): a cold cache made every study on a fresh machine fail at its first unit."""
    import os
    import subprocess
    import sys

    script = tmp_path / "driver.py"
    script.write_text(_COMPILE_IN_A_WORKER)
    env = {**os.environ, "NUMBA_NUM_THREADS": "2"}
    out = subprocess.run([sys.executable, str(script)], capture_output=True, text=True,
                         env=env, timeout=300, cwd=tmp_path)
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.stdout.strip() == "(42, 1)"
