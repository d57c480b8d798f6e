"""``evbots reproduce --quick`` and ``evbots demo`` end to end, scaled down (issue 5)."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from evbots.cli.main import app

runner = CliRunner()


@pytest.mark.slow
def test_reproduce_quick_writes_report_summary_and_figures(tmp_path):
    out = tmp_path / "study"
    res = runner.invoke(app, ["reproduce", "--out", str(out), "--quick", "--json"])
    assert res.exit_code == 0, res.output
    summary = json.loads(res.stdout)
    assert set(summary["populations"]) == {"population1", "population2", "population3",
                                           "population4"}
    for pop in summary["populations"].values():
        for world in ("test1", "test2", "test3"):
            r = pop["against_kb"][world]
            assert r["games"] == 6 and r["wins"] + r["losses"] + r["draws"] == 6
    assert summary["sweep"]["fig6_3"]["generations"][-1] == 6
    report = (out / "REPORT.md").read_text()
    assert "103 to 89" in report and "| population4 |" in report
    for fig in ("figures/fig6_2.png", "figures/population4/training.png",
                "figures/population4/fig6_3_sweep.png", "figures/population4/fig6_4_final.png"):
        assert (out / fig).read_bytes()[:4] == b"\x89PNG", fig
    # All four conditions start from one identical initial population (5.3.3).
    snaps = {(out / p / "populations" / "gen_0000.bin").read_bytes()
             for p in summary["populations"]}
    assert len(snaps) == 1


@pytest.mark.slow
def test_demo_runs_evolution_evaluation_and_figures(tmp_path):
    out = tmp_path / "demo"
    res = runner.invoke(app, ["demo", "--out", str(out), "--generations", "3", "--pairs", "2"])
    assert res.exit_code == 0, res.output
    report = json.loads((out / "evaluation.json").read_text())
    assert set(report["worlds"]) == {"test1", "test2", "test3"}
    assert all(r["games"] == 4 for r in report["worlds"].values())
    assert (out / "figures" / "training.png").exists()
    assert (out / "figures" / "best_vs_kb_test3.png").exists()
    assert "best of generation" in res.output and "kb wins" in res.output
    # A second demo run continues the same run instead of overwriting it.
    again = runner.invoke(app, ["demo", "--out", str(out), "--generations", "3", "--pairs", "2"])
    assert again.exit_code == 0 and "resuming" in again.output
