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


#: Scale of the SHARES at generations 2, 3 and 4, by opponent: rising against kb, falling
#: against kb-table (when a study plays it).
SCALES = {"kb": ((2, 0.5), (3, 0.9), (4, 1.0)), "kb-table": ((2, 1.0), (3, 0.9), (4, 0.5))}


def _synthetic_study(out, opponents=("kb",)):
    """A study directory whose evaluation rows are the SHARES above (240 games)."""
    design = design_from_dict(tiny_design_dict(
        conditions={p: {"preset": p} for p in SHARES}, common={}, seeds=6, generations=4,
        evaluate_generations=[2, 3], opponents=list(opponents), worlds=["test3"],
        pairs=120))
    out.mkdir()
    (out / "design.toml").write_text(design_toml(design))
    with StudyDB(out / "study.sqlite", create=True) as db:
        for name, shares in SHARES.items():
            for seed, share in zip(design.seeds, shares, strict=True):
                for i, g in enumerate((2, 3, 4)):
                    records = {}
                    for opp in opponents:
                        wins = round(240 * share * SCALES[opp][i][1])
                        records[opp] = {"wins": wins, "losses": 240 - wins, "draws": 0,
                                        "games": 240}
                    db.write_unit(name, seed, {"generation": g, "best_index": 0,
                                               "best_wins": 1, "records": {"test3": records}})
                for g, earlier in ((2, 10 + seed), (3, 50 + 2 * seed)):
                    db.write_fig64(name, seed, _fig64_result(4, g, 100 - seed, earlier))
    return design


def _fig64_result(final_generation, generation, final_wins, earlier_wins, games=240):
    return {"final_generation": final_generation, "generation": generation, "world": "test3",
            "record": {"wins": final_wins, "losses": earlier_wins,
                       "draws": games - final_wins - earlier_wins, "games": games}}


def _fig64_study(out, generations, earlier, margins):
    """population4 only; ``margins[g]``: per seed (final wins, earlier wins)."""
    design = design_from_dict(tiny_design_dict(
        conditions={"population4": {"preset": "population4"}}, common={}, seeds=6,
        generations=generations, evaluate_generations=earlier, opponents=["kb-table"],
        worlds=["test1", "test3"], pairs=120))
    out.mkdir()
    (out / "design.toml").write_text(design_toml(design))
    with StudyDB(out / "study.sqlite", create=True) as db:
        for g, per_seed in margins.items():
            for seed, (fw, ew) in zip(design.seeds, per_seed, strict=True):
                db.write_fig64("population4", seed, _fig64_result(generations, g, fw, ew))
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


def test_claims_are_answered_against_each_hand_coded_opponent_with_the_one_sided_rise_test(
        tmp_path):
    out = tmp_path / "s"
    _synthetic_study(out, opponents=("kb", "kb-table"))
    claims = study_statistics(out)["claims"]
    by = {(c["source"], c.get("opponent"), c["claim"].split("'")[0]): c for c in claims}
    assert [c.get("opponent") for c in claims] == ["kb"] * 4 + ["kb-table"] * 4 + [None] * 2
    kb, table = by[("Fig 6.3", "kb", "population4")], by[("Fig 6.3", "kb-table", "population4")]
    assert "against kb in test3" in kb["claim"] and "against kb-table in" in table["claim"]
    # every seed rises against kb: the exact one-sided p of 6 positive differences is 1/64
    assert kb["rise_p"] == pytest.approx(1 / 64) and kb["verdict"].startswith("rise supported")
    assert "6 of 6 seeds rise" in kb["answer"]
    assert table["rise_p"] == pytest.approx(1.0) and table["verdict"] == "rise not shown"
    assert "0 of 6 seeds rise" in table["answer"]
    # population 1 loses to both (its shares are at most 0.3 of 240 games)
    assert by[("Fig 6.2", "kb", "population1")]["verdict"] == "contradicted"
    assert by[("Fig 6.2", "kb-table", "population1")]["verdict"] == "contradicted"


def test_fig64_statistics_put_population4_first_with_means_cis_and_every_seed(tmp_path):
    out = tmp_path / "s"
    _synthetic_study(out)
    f = study_statistics(out)["fig64"]
    assert list(f) == ["population4", "population1", "population2", "population3"]
    c = f["population4"]
    assert (c["world"], c["final_generation"], list(c["generations"])) == ("test3", 4,
                                                                           ["2", "3"])
    g3 = c["generations"]["3"]
    assert g3["final_wins_mean"] == pytest.approx(np.mean([100 - s for s in range(1, 7)]))
    assert g3["earlier_wins_mean"] == pytest.approx(np.mean([50 + 2 * s for s in range(1, 7)]))
    lo, hi = g3["ci95"]["earlier_wins"]
    assert lo < g3["earlier_wins_mean"] < hi and hi - lo < 12
    assert g3["per_seed"][0] == {"seed": 1, "final_wins": 99, "earlier_wins": 52,
                                 "draws": 89, "games": 240}
    assert len(g3["per_seed"]) == g3["n"] == 6 and g3["games"] == 240


def test_fig64_claim_rise_then_plateau_is_supported_when_the_late_bests_match_the_final(
        tmp_path):
    # final 650: generation 50 and 250 lose clearly (rising margin), 450 and 550 on a par
    margins = {50: [(150, 20), (140, 25), (160, 15), (155, 20), (145, 30), (150, 22)],
               250: [(110, 60), (100, 70), (120, 55), (105, 65), (115, 60), (108, 66)],
               450: [(80, 85), (90, 78), (82, 84), (86, 80), (79, 88), (88, 81)],
               550: [(84, 80), (80, 86), (90, 83), (83, 87), (85, 79), (81, 84)]}
    _fig64_study(tmp_path / "s", 650, [50, 250, 450, 550], margins)
    stats = study_statistics(tmp_path / "s")
    claim = next(c for c in stats["claims"] if c["source"] == "Fig 6.4")
    assert (claim["rise"], claim["plateau"], claim["verdict"]) == ("supported", "supported",
                                                                    "supported")
    assert "rho" in claim["answer"] and "generation 550" in claim["answer"]


def test_fig64_claim_names_a_final_that_still_beats_450_and_a_study_ending_at_450(tmp_path):
    late = [(120, 60), (118, 62), (125, 55), (119, 61), (122, 58), (121, 57)]
    early = [(200, 5), (190, 10), (195, 8), (198, 2), (192, 9), (197, 4)]
    _fig64_study(tmp_path / "a", 650, [50, 450], {50: early, 450: late})
    a = next(c for c in study_statistics(tmp_path / "a")["claims"] if c["source"] == "Fig 6.4")
    assert (a["rise"], a["plateau"]) == ("supported", "contradicted")
    assert a["verdict"] == "rise supported, plateau contradicted"
    _fig64_study(tmp_path / "b", 450, [50], {50: early})
    b = next(c for c in study_statistics(tmp_path / "b")["claims"] if c["source"] == "Fig 6.4")
    assert (b["rise"], b["plateau"]) == ("supported", "not testable")
    assert "ends at generation 450" in b["answer"]
    # the earliest best beating the final one contradicts the rise
    _fig64_study(tmp_path / "c", 450, [50], {50: [(w, f) for f, w in early]})
    c = next(c for c in study_statistics(tmp_path / "c")["claims"] if c["source"] == "Fig 6.4")
    assert c["rise"] == "contradicted"


def test_a_study_database_without_the_fig64_table_still_reads(tmp_path):
    import sqlite3

    out = tmp_path / "s"
    _synthetic_study(out)
    con = sqlite3.connect(out / "study.sqlite")
    con.execute("DROP TABLE fig64")
    con.commit()
    con.close()
    stats = study_statistics(out)
    assert not stats["complete"]
    assert stats["conditions"]["population4"]["worlds"]["test3"]["kb"]["per_seed"]
    assert all(v["n"] == 0 and v["final_wins_mean"] is None
               for c in stats["fig64"].values() for v in c["generations"].values())
    claim = next(c for c in stats["claims"] if c["source"] == "Fig 6.4")
    assert claim["verdict"] == "no data"
    with StudyDB(out / "study.sqlite") as db:  # reading never adds the table
        assert not db.has_fig64() and db.fig64_rows() == [] and db.fig64_done() == set()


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
    g = data["fig64"]["population4"]
    assert list(data["fig64"])[0] == "population4"
    assert {"world", "final_generation", "generations"} <= set(g)
    assert {"final_wins_mean", "earlier_wins_mean", "ci95", "per_seed"} <= \
        set(g["generations"]["2"])
    assert "## The final best against earlier bests (Fig 6.4)" in text
    assert "| population4 | 2 | 6 | 240 | 96.5 [95.2, 97.8] | 13.5 [" in text
    assert "its text gives no win counts" in text
    for fig in ("fig6_2_kb.png", "fig6_3_kb.png", "fig6_4.png", "training.png"):
        assert (out / "figures" / fig).read_bytes()[:4] == b"\x89PNG"


def test_report_of_a_directory_that_is_no_study_is_one_line_exit_2(tmp_path):
    res = runner.invoke(app, ["study", "report", str(tmp_path)])
    assert res.exit_code == 2 and "not a study directory" in res.stderr
