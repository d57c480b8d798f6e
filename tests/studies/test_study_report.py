"""The study report: across-seed statistics, factor tests, STUDY.md, figures, JSON."""

from __future__ import annotations

import json

import numpy as np
import pytest
from study_data import tiny_design_dict
from typer.testing import CliRunner

from evbots.cli.main import app
from evbots.studies.design import design_from_dict, design_toml
from evbots.studies.report import study_statistics
from evbots.studies.stats import adjust, mean_ci, paired_test
from evbots.studies.studydb import StudyDB

runner = CliRunner()
#: Win share of each condition's seeds (the four cells of Table 5.3).
SHARES = {"population1": [0.20, 0.25, 0.15, 0.20, 0.30, 0.10],
          "population2": [0.10, 0.05, 0.20, 0.15, 0.10, 0.05],
          "population3": [0.50, 0.55, 0.45, 0.60, 0.40, 0.50],
          "population4": [0.60, 0.70, 0.55, 0.65, 0.60, 0.50]}


def _synthetic_study(out):
    """A study directory whose evaluation rows are the SHARES above (240 games)."""
    design = design_from_dict(tiny_design_dict(
        conditions={p: {"preset": p} for p in SHARES}, common={}, seeds=6, generations=4,
        evaluate_generations=[2, 3], opponents=["kb"], worlds=["test3"]))
    out.mkdir()
    (out / "design.toml").write_text(design_toml(design))
    with StudyDB(out / "study.sqlite", create=True) as db:
        for name, shares in SHARES.items():
            for seed, share in zip(design.seeds, shares, strict=True):
                for g, scale in ((2, 0.5), (3, 0.9), (4, 1.0)):
                    wins = round(240 * share * scale)
                    db.write_unit(name, seed, {
                        "generation": g, "best_index": 0, "best_wins": 1,
                        "records": {"test3": {"kb": {"wins": wins, "losses": 240 - wins,
                                                     "draws": 0, "games": 240}}}})
    return design


def test_stats_helpers_use_scipy_and_handle_small_samples():
    mean, ci = mean_ci([0.1, 0.2, 0.3, 0.4, 0.5])
    assert mean == pytest.approx(0.3) and ci[0] < 0.3 < ci[1]
    assert mean_ci([0.4]) == (0.4, None)
    assert mean_ci([0.4, 0.4]) == (0.4, [0.4, 0.4])
    t = paired_test([0.1, 0.2, 0.3, 0.1, 0.2, 0.3])
    assert t["p"] == pytest.approx(2 / 64)  # exact: every sign pattern of 6 differences
    assert t["effect_size"] == pytest.approx(0.2 / 0.0894427, rel=1e-4)
    assert adjust([0.01, None, 0.04, 0.03]) == pytest.approx([0.03, None, 0.04, 0.04])


def test_report_finds_the_incremental_effect_and_no_opponent_effect(tmp_path):
    out = tmp_path / "s"
    _synthetic_study(out)
    stats = study_statistics(out)
    assert stats["complete"]
    c4 = stats["conditions"]["population4"]
    r = c4["worlds"]["test3"]["kb"]
    assert c4["seeds"] == 6 and len(r["per_seed"]) == 6
    assert r["win_share_mean"] == pytest.approx(
        sum(round(240 * s) / 240 for s in SHARES["population4"]) / 6)
    assert r["ci95"][0] < r["win_share_mean"] < r["ci95"][1]
    assert c4["factors"] == {"worlds": "incremental", "opponents": "random"}
    assert [p["generation"] for p in c4["sweep"]["test3"]["kb"]] == [2, 3, 4]
    tests = {t["effect"]: t for t in stats["tests"]}
    assert set(tests) == {"incremental_vs_single_world", "random_vs_constant_opponent",
                          "interaction"}
    inc = tests["incremental_vs_single_world"]
    expected = np.mean(np.add(SHARES["population3"], SHARES["population4"]) / 2
                       - np.add(SHARES["population1"], SHARES["population2"]) / 2)
    assert inc["difference"] == pytest.approx(expected, abs=0.005)
    assert inc["p"] == pytest.approx(2 / 64) and inc["effect_size"] > 2
    assert tests["random_vs_constant_opponent"]["p"] > 0.3
    assert tests["interaction"]["difference"] == pytest.approx(0.2, abs=0.02)
    assert all(t["p_adjusted"] >= t["p"] for t in stats["tests"])
    claims = {c["claim"]: c for c in stats["claims"]}
    pop2 = next(c for k, c in claims.items() if k.startswith("population2"))
    assert pop2["verdict"] == "supported"  # loses to kb (share well below a half)
    rise = next(c for k, c in claims.items() if "rises" in k)
    assert rise["verdict"].startswith("rise supported")


def test_write_report_and_cli_json_have_the_issue_shape(tmp_path):
    out = tmp_path / "s"
    _synthetic_study(out)
    res = runner.invoke(app, ["study", "report", str(out), "--json"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    rec = data["conditions"]["population1"]["worlds"]["test3"]["kb"]
    assert {"win_share_mean", "ci95", "per_seed"} <= set(rec)
    assert {"effect", "world", "opponent", "p", "p_adjusted", "effect_size"} <= \
        set(data["tests"][0])
    text = (out / "STUDY.md").read_text()
    assert "| population4 | test3 | kb | 6 |" in text and "incremental_vs_single_world" in text
    assert "103 of 240" in text
    for fig in ("fig6_2_kb.png", "fig6_3_kb.png", "training.png"):
        assert (out / "figures" / fig).read_bytes()[:4] == b"\x89PNG"


def test_report_of_a_directory_that_is_no_study_is_one_line_exit_2(tmp_path):
    res = runner.invoke(app, ["study", "report", str(tmp_path)])
    assert res.exit_code == 2 and "not a study directory" in res.stderr
