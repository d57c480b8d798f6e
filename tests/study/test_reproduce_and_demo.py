"""``evbots reproduce --quick`` and ``evbots demo`` end to end, scaled down (issues 5, 10)."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from evbots.cli.main import app

runner = CliRunner()


@pytest.mark.slow
def test_reproduce_quick_is_a_study_with_statistics_report_and_figures(tmp_path):
    out = tmp_path / "study"
    res = runner.invoke(app, ["reproduce", "--out", str(out), "--quick", "--seeds", "2",
                              "--executor", "serial", "--json"])
    assert res.exit_code == 0, res.output
    stats = json.loads(res.stdout)
    assert set(stats["conditions"]) == {"population1", "population2", "population3",
                                        "population4"}
    for cond in stats["conditions"].values():
        assert cond["seeds"] == 2
        for world in ("test1", "test3"):
            per_seed = cond["worlds"][world]["kb"]["per_seed"]
            assert [p["games"] for p in per_seed] == [4, 4]
    assert len(stats["tests"]) == 3 * 2  # three effects in two worlds against kb
    report = (out / "STUDY.md").read_text()
    assert "103 of 240" in report and "| population4 | test3 | kb | 2 |" in report
    # Fig 6.4: each run's best of generation 4 against its best of 2, in test3
    f64 = stats["fig64"]["population4"]
    assert list(stats["fig64"])[0] == "population4" and f64["world"] == "test3"
    assert [(p["seed"], p["games"]) for p in f64["generations"]["2"]["per_seed"]] == \
        [(1, 4), (2, 4)]
    assert "## The final best against earlier bests (Fig 6.4)" in report
    for fig in ("figures/fig6_2_kb.png", "figures/fig6_3_kb.png", "figures/fig6_4.png",
                "figures/training.png"):
        assert (out / fig).read_bytes()[:4] == b"\x89PNG", fig
    # All four conditions of one seed start from one identical initial population (5.3.3).
    snaps = {(out / "runs" / p / "seed_1" / "populations" / "gen_0000.bin").read_bytes()
             for p in stats["conditions"]}
    assert len(snaps) == 1
    # Started again with other seeds: another design, refused, nothing touched.
    again = runner.invoke(app, ["reproduce", "--out", str(out), "--quick", "--seeds", "3"])
    assert again.exit_code == 2 and "different study design" in again.stderr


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
    # the game figure is a game of the evaluation with no robot near the opponent goal
    assert "best_vs_kb_test3.png: evaluation position 0 of 2 (seed 1), game 0: the first " \
        "where no robot starts within sight" in " ".join(res.output.split())
    # A second demo run continues the same run instead of overwriting it.
    again = runner.invoke(app, ["demo", "--out", str(out), "--generations", "3", "--pairs", "2"])
    assert again.exit_code == 0 and "resuming" in again.output
