"""The search criteria of a study's final bests (evbots.studies.criteria): computed from
what the study recorded, in study_statistics and STUDY.md, each bound on its edge."""

from __future__ import annotations

import pytest
from study_data import tiny_design_dict

from evbots.studies.criteria import condition_criteria
from evbots.studies.design import design_from_dict, design_toml
from evbots.studies.report import study_markdown, study_statistics
from evbots.studies.studydb import StudyDB

#: Per condition and seed: wins vs kb, (wins, losses) vs kb-table, homing, kb's homing,
#: coverage, kb's coverage, blocked share, sensor dependence.
GOOD = {1: (110, (90, 60), 20.0, 11.0, 38.0, 40.0, 0.05, 0.4),
        2: (104, (80, 70), 22.0, 12.0, 37.0, 41.0, 0.04, 0.5),
        3: (100, (70, 75), 24.0, 12.0, 36.0, 40.0, 0.03, 0.3)}
POOR = {1: (50, (40, 90), 30.0, 12.0, 25.0, 40.0, 0.20, 0.5),
        2: (40, (30, 95), 60.0, 12.0, 24.0, 42.0, 0.15, 0.2),
        3: (45, (50, 60), 45.0, 11.0, 30.0, 40.0, 0.10, 0.1)}


def _study(out, final=4):
    design = design_from_dict(tiny_design_dict(
        conditions={"good": {"preset": "population4"}, "poor": {"preset": "population4"}},
        common={}, seeds=[1, 2, 3], generations=final, evaluate_generations=[final],
        opponents=["kb", "kb-table"], worlds=["test3"], pairs=120, diagnostics=True,
        initial_seed_offset=0))
    out.mkdir()
    (out / "design.toml").write_text(design_toml(design))
    with StudyDB(out / "study.sqlite", create=True, diagnostics=True) as db:
        for name, values in (("good", GOOD), ("poor", POOR)):
            for seed, (w, (tw, tl), hom, kb_hom, cov, kb_cov, blk, dep) in values.items():
                kb = {"wins": w, "losses": 100, "draws": 140 - w, "games": 240}
                table = {"wins": tw, "losses": tl, "draws": 240 - tw - tl, "games": 240}

                def diag(rec, blk=blk, dep=dep, hom=hom, cov=cov, kb_hom=kb_hom,
                         kb_cov=kb_cov):
                    return {"games": 240, "out_of_range_share": 0.0, "max_abs_command": 1.0,
                            "blocked_share": blk, "sensor_dependence": dep,
                            "homing_steps": hom, "coverage_100": cov,
                            "opponent": {"blocked_share": 0.03, "homing_steps": kb_hom,
                                         "coverage_100": kb_cov},
                            "sighted": rec, "blind": rec}
                db.write_unit(name, seed, {
                    "generation": final, "best_index": 0, "best_wins": 1,
                    "records": {"test3": {"kb": kb, "kb-table": table}},
                    "diagnostics": {"test3": {"kb": diag(kb), "kb-table": diag(table)}}})


def test_a_best_that_searches_like_kb_passes_all_six_and_one_that_does_not_fails_each(
        tmp_path):
    _study(tmp_path / "s")
    crit = study_statistics(tmp_path / "s")["criteria"]
    good = {r["criterion"]: r for r in crit["good"]["criteria"]}
    assert [r["passed"] for r in good.values()] == [True] * 6
    assert good["wins_vs_kb"]["value"].startswith("104.7 (per seed 110, 104, 100)")
    assert good["beats_kb_table"]["value"] == "240 W / 205 L"
    assert good["homing"]["value"] == "22.0 / kb 12.0 = 1.83 x"
    assert good["coverage"]["value"] == "37.0 / kb 40.0 = 0.93 x"
    assert crit["good"]["all_passed"] is True
    poor = {r["criterion"]: r["passed"] for r in crit["poor"]["criteria"]}
    assert poor == {"wins_vs_kb": False, "beats_kb_table": False, "homing": False,
                    "coverage": False, "blocked": False, "sensor_dependence": False}
    assert crit["poor"]["all_passed"] is False
    text = study_markdown(study_statistics(tmp_path / "s"), [])
    assert "## Search criteria (final generation, test3)" in text
    assert "| good | 104.7 (per seed 110, 104, 100) (>= 103 of 240): **yes** |" in text
    assert text.count(" | **yes** |\n") == 1  # only good's "all six"


@pytest.mark.parametrize("key, value, passed", [
    ("blocked_share_median", 0.06, False), ("blocked_share_median", 0.0599, True),
    ("sensor_dependence_median", 0.3, True), ("sensor_dependence_median", 0.2999, False),
    ("homing_steps_median", 24.0, True), ("homing_steps_median", 24.01, False),
    ("coverage_100_median", 36.0, True), ("coverage_100_median", 35.99, False)])
def test_each_bound_sits_where_the_criteria_say(tmp_path, key, value, passed):
    _study(tmp_path / "s")
    stats = study_statistics(tmp_path / "s")
    point = stats["diagnostics"]["good"]["test3"]["kb"][-1]
    point["opponent_homing_steps_median"], point["opponent_coverage_100_median"] = 12.0, 40.0
    point[key] = value
    name = {"blocked_share_median": "blocked", "sensor_dependence_median":
            "sensor_dependence", "homing_steps_median": "homing",
            "coverage_100_median": "coverage"}[key]
    row = next(r for r in condition_criteria(stats, "good") if r["criterion"] == name)
    assert row["passed"] is passed


def test_criteria_a_design_cannot_measure_are_not_measured_and_a_failure_still_fails(
        tmp_path):
    _study(tmp_path / "s")
    stats = study_statistics(tmp_path / "s")
    for c in stats["conditions"].values():
        del c["worlds"]["test3"]["kb-table"]  # as if the design played kb alone
    stats["diagnostics"] = {}
    rows = {r["criterion"]: r["passed"] for r in condition_criteria(stats, "poor")}
    assert rows == {"wins_vs_kb": False, "beats_kb_table": None, "homing": None,
                    "coverage": None, "blocked": None, "sensor_dependence": None}
    assert condition_criteria(stats, "good")[0]["passed"] is True
