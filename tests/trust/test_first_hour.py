"""First-hour conveniences (issue 12): --version, runs show --last, runs export --csv."""

from __future__ import annotations

import csv
import json

from typer.testing import CliRunner

from evbots import __version__
from evbots.cli.main import app

runner = CliRunner()


def invoke(*args):
    return runner.invoke(app, [str(a) for a in args])


def test_version():
    res = invoke("--version")
    assert res.exit_code == 0 and res.output.strip() == f"evbots {__version__}"


def test_runs_show_last_and_export_csv(tmp_path, tiny, fake_engine):
    run = tmp_path / "run"
    assert invoke("evolve", "--config", tiny, "--out", run, "--quiet",
                  "--generations", 3).exit_code == 0
    shown = json.loads(invoke("runs", "show", run, "--json", "--last", 2).output)
    assert [x["generation"] for x in shown] == [1, 2]
    out = tmp_path / "gens.csv"
    res = invoke("runs", "export", run, "--csv", out)
    assert res.exit_code == 0, res.output
    rows = list(csv.DictReader(out.open()))
    assert [int(r["generation"]) for r in rows] == [0, 1, 2]
    full = json.loads(invoke("runs", "show", run, "--json").output)
    assert float(rows[2]["fitness_best"]) == full[2]["fitness_best"]
    assert json.loads(rows[0]["mutations"]) == full[0]["mutations"]
    again = invoke("runs", "export", run, "--csv", out)
    assert again.exit_code == 2 and "refusing to overwrite" in again.output


def test_mp4_without_the_video_extra_is_one_line(tmp_path, monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "imageio_ffmpeg", None)  # as if not installed
    res = invoke("play", "--world", "test1", "--red", "kb", "--green", "idle",
                 "--max-steps", "3", "--video", tmp_path / "g.mp4")
    assert res.exit_code == 2, res.output
    assert "MP4 needs the video extra" in res.output and not (tmp_path / "g.mp4").exists()


def test_evaluate_shows_progress_on_stderr_and_keeps_stdout_json():
    res = invoke("evaluate", "kb", "--against", "idle", "--worlds", "test1,test2",
                 "--pairs", 1, "--max-steps", 5, "--json")
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert sorted(data["worlds"]) == ["test1", "test2"]
    assert data["worlds"]["test1"]["games"] == 2


def test_parquet_without_the_extra_is_one_line_naming_it_and_writes_nothing(
        tmp_path, tiny, fake_engine, monkeypatch):
    import sys

    import pytest

    if "pyarrow" not in sys.modules:
        monkeypatch.setitem(sys.modules, "pyarrow", None)  # as if not installed
    else:  # pragma: no cover - pyarrow installed: the extra is there
        pytest.skip("pyarrow is installed")
    run = tmp_path / "run"
    assert invoke("evolve", "--config", tiny, "--out", run, "--quiet",
                  "--generations", 2).exit_code == 0
    res = invoke("runs", "export", run, "--csv", tmp_path / "g.csv",
                 "--parquet", tmp_path / "g.parquet")
    assert res.exit_code == 2
    assert res.output.strip() == ("error: --parquet needs the parquet extra (pip install "
                                  "'evbots[parquet]', i.e. pyarrow); --csv needs nothing")
    assert not (tmp_path / "g.csv").exists() and not (tmp_path / "g.parquet").exists()


def test_the_parquet_extra_is_declared_with_a_floor_and_pinned_in_the_constraints():
    import tomllib
    from pathlib import Path

    root = Path(__file__).parents[2]
    meta = tomllib.loads((root / "pyproject.toml").read_text())
    extra = meta["project"]["optional-dependencies"]["parquet"]
    assert extra == ["pyarrow>=26.0.1"]
    assert "pyarrow==26.0.1" in (root / "constraints.txt").read_text().splitlines()
