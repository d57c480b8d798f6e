"""The search criteria of a study's final bests (evbots.studies.criteria): computed from
what the study recorded, in study_statistics and STUDY.md, each bound on its edge."""

from __future__ import annotations

import numpy as np
import pytest
from study_data import search_study as _study

from evbots.studies.criteria import condition_criteria, criteria_markdown
from evbots.studies.markdown import study_markdown
from evbots.studies.report import study_statistics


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


def test_a_study_that_measures_none_of_the_six_has_no_search_criteria_section(tmp_path):
    """As a flocking study (no goals, opponents flocker and random): no row of dashes."""
    from evbots.studies.criteria import search_criteria
    _study(tmp_path / "s")
    stats = study_statistics(tmp_path / "s")
    for c in stats["conditions"].values():
        for opp in ("kb", "kb-table"):
            del c["worlds"]["test3"][opp]
    stats["diagnostics"] = {}
    stats["criteria"] = search_criteria(stats)
    assert criteria_markdown(stats) == []
    stats["diagnostics"] = study_statistics(tmp_path / "s")["diagnostics"]
    stats["criteria"] = search_criteria(stats)
    assert criteria_markdown(stats)[0] == "## Search criteria (final generation, test3)"


def test_the_fig_6_2_title_of_a_one_world_study_is_not_clipped(tmp_path):
    """The figure's outermost pixel columns stay white: a title wider than a one-world
    panel used to run off its right edge."""
    import matplotlib.image

    from evbots.studies.figures import draw_figures

    _study(tmp_path / "s", final=650)  # a three-digit generation, as in round 5
    draw_figures(study_statistics(tmp_path / "s"), tmp_path / "f")
    for opp in ("kb", "kb-table"):
        img = matplotlib.image.imread(tmp_path / "f" / f"fig6_2_{opp}.png")[..., :3]
        edges = np.concatenate([img[:, :2], img[:, -2:], img[:2], img[-2:]], axis=None)
        assert edges.min() > 0.95, opp
