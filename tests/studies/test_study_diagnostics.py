"""Studies with diagnostics (7.3.1) and a chosen initial-seed offset: the recorded values
are ``diagnose``'s for the evaluation's own games, written with the evaluation, reported
by median over seeds; a study without them writes what it wrote before."""

from __future__ import annotations

import sqlite3

import pytest
from study_data import OLD_WRITER, fig64_rows, study_rows, tiny_design_dict

from evbots.studies.design import DesignError, builtin_design, design_from_dict, design_toml
from evbots.studies.executors import SerialExecutor
from evbots.studies.markdown import study_markdown
from evbots.studies.report import study_statistics
from evbots.studies.run import run_study
from evbots.studies.studydb import StudyDB


def _run(design, out, **kw):
    return run_study(design, out, SerialExecutor(), progress=False, report=False, **kw)


def _diag_design(**over):
    """One condition, one seed, evaluated at 2 and 3 against kb-table in test1 from the
    seed-7 positions, 60-step games (so the best moves, sees and bumps)."""
    return design_from_dict(tiny_design_dict(**{
        "conditions": {"single": {"preset": "population1-sees"}}, "seeds": [1],
        "opponents": ["kb-table"], "pairs": 2, "evaluation_max_steps": 60,
        "evaluation_seed": 7, "diagnostics": True, **over}))


def _diag_rows(out):
    with StudyDB(out / "study.sqlite") as db:
        return db.diagnostics_rows()


def _tables(out):
    con = sqlite3.connect(out / "study.sqlite")
    try:
        return {r[0] for r in con.execute("SELECT name FROM sqlite_master WHERE type='table'")}
    finally:
        con.close()


def test_recorded_diagnostics_equal_a_direct_diagnose_call_on_the_evaluated_best(tmp_path):
    from evbots.evaluation.diagnose import diagnose
    from evbots.networks.files import load_networks

    out = tmp_path / "s"
    _run(_diag_design(), out)
    rows = _diag_rows(out)
    evals = {(r["generation"], r["world"], r["opponent"]): r for r in study_rows(out)}
    assert [(r["condition"], r["seed"], r["generation"], r["world"], r["opponent"])
            for r in rows] == [("single", 1, g, "test1", "kb-table") for g in (2, 3)]
    for r in rows:
        (best,) = load_networks(out / "runs/single/seed_1/best" /
                                f"best_{r['generation']:04d}.evb")
        d = diagnose(best, against="kb-table", world="test1", games=4, seed=7, max_steps=60)
        assert r == {"condition": "single", "seed": 1, "generation": r["generation"],
                     "world": "test1", "opponent": "kb-table", "games": 4,
                     **{k: d[k] for k in ("out_of_range_share", "max_abs_command",
                                          "blocked_share", "sensor_dependence")},
                     **{f"{side}_{k}": d[side][k] for side in ("sighted", "blind")
                        for k in ("wins", "losses", "draws")},
                     "homing_steps": d["homing_steps"], "coverage_100": d["coverage_100"],
                     **{f"opponent_{k}": d["opponent"][k]
                        for k in ("blocked_share", "homing_steps", "coverage_100")}}
        assert r["coverage_100"] >= 1 and r["opponent_coverage_100"] >= 1
        # the sighted games are the evaluation's games: the same record
        e = evals[(r["generation"], "test1", "kb-table")]
        assert (e["wins"], e["losses"], e["draws"], e["games"]) == \
            (r["sighted_wins"], r["sighted_losses"], r["sighted_draws"], 4)
        assert 0.0 < r["sensor_dependence"] <= 1.0 and r["max_abs_command"] <= 1.0
    assert _tables(out) == {"evaluations", "fig64", "diagnostics"}
    assert "diagnostics = true" in (out / "design.toml").read_text()


def test_a_diagnostics_table_from_before_the_search_columns_reads_and_reports_them_as_none(
        tmp_path):
    out = tmp_path / "s"
    _run(_diag_design(), out)
    con = sqlite3.connect(out / "study.sqlite")
    for c in ("homing_steps", "coverage_100", "opponent_blocked_share",
              "opponent_homing_steps", "opponent_coverage_100"):
        con.execute(f"ALTER TABLE diagnostics DROP COLUMN {c}")
    con.commit()
    con.close()
    rows = _diag_rows(out)
    assert len(rows) == 2 and all(r["homing_steps"] is None and r["coverage_100"] is None
                                  for r in rows)
    stats = study_statistics(out)
    point = stats["diagnostics"]["single"]["test1"]["kb-table"][0]
    assert point["coverage_100_median"] is None and point["blocked_share_median"] >= 0.0
    assert "| single | test1 | kb-table | 2 | - | - | - | - |" in study_markdown(stats, [])
    # opening it to write (a resumed study) adds the columns; the old rows stay NULL
    StudyDB(out / "study.sqlite", create=True, diagnostics=True).conn.close()
    assert _diag_rows(out) == rows


def test_an_evaluation_whose_diagnostics_rows_are_lost_is_done_again(tmp_path):
    out = tmp_path / "s"
    _run(_diag_design(), out)
    before = (study_rows(out), _diag_rows(out), fig64_rows(out))
    con = sqlite3.connect(out / "study.sqlite")
    con.execute("DELETE FROM diagnostics WHERE generation = 2")
    con.commit()
    con.close()
    st = _run(_diag_design(), out)
    assert st.units == 1 and st.evaluations_done == 2 and st.generations_played == 0
    assert (study_rows(out), _diag_rows(out), fig64_rows(out)) == before


def test_diagnose_and_evaluate_play_the_same_games_so_the_unit_checks_they_agree():
    """The unit's guard: diagnose's sighted record must be the evaluation's record."""
    from evbots.studies.units import _diagnostics

    ev = {"opponents": ["kb-table"], "worlds": ["test1"], "pairs": 2, "max_steps": 60,
          "seed": 7}
    from evbots.evaluation.tournament import evaluate

    rec = evaluate("kb", against="kb-table", worlds=["test1"], pairs=2, seed=7,
                   max_steps=60)["worlds"]["test1"]
    got = _diagnostics("kb", {"test1": {"kb-table": rec}}, ev)
    assert got["test1"]["kb-table"]["sighted"] == rec
    wrong = {**rec, "wins": rec["wins"] + 1, "losses": rec["losses"] - 1}
    with pytest.raises(RuntimeError, match="not the evaluation's games"):
        _diagnostics("kb", {"test1": {"kb-table": wrong}}, ev)


def test_a_study_without_diagnostics_writes_no_table_and_the_design_toml_of_before(tiny,
                                                                                 tmp_path):
    out = tmp_path / "s"
    _run(tiny, out, max_units=3)
    assert _tables(out) == {"evaluations", "fig64"}
    text = (out / "design.toml").read_text()
    # the file the writer gave before the new fields existed, plus them at their defaults
    before = (OLD_WRITER / "tomli_w_tiny_before_diagnostics.toml").read_text()
    assert text.replace("initial_seed_offset = 2002\ndiagnostics = false\n", "") == before
    assert study_statistics(out)["diagnostics"] == {}
    with StudyDB(out / "study.sqlite") as db:
        assert db.diagnostics_rows() == [] and db.diagnostics_done() == set()


@pytest.mark.parametrize("name", ["tomli_w_tiny_before_diagnostics.toml",
                                  "old_writer_tiny.toml"])
def test_a_stopped_study_with_a_design_toml_lacking_the_new_fields_resumes(name, tiny,
                                                                           tmp_path):
    out = tmp_path / "s"
    _run(tiny, out, max_units=2)
    old = (OLD_WRITER / name).read_text()
    assert "diagnostics" not in old and "initial_seed_offset" not in old
    (out / "design.toml").write_text(old)
    st = _run(tiny, out, max_units=1)
    assert st.units == 1 and (out / "design.toml").read_text() == old  # never rewritten


def test_the_initial_seed_offset_sets_the_initial_population_seed():
    d = design_from_dict(tiny_design_dict(seeds=[101, 102], initial_seed_offset=0))
    cfg = d.run_config("single", 101)
    assert (cfg.seed, cfg.initial_population_seed) == (101, 101)
    assert d.condition_config("single").initial_population_seed == 1
    default = design_from_dict(tiny_design_dict(seeds=[101]))
    assert default.run_config("single", 101).initial_population_seed == 2103
    # the built-in designs are as they were
    for name in ("nelson2003", "quick"):
        b = builtin_design(name)
        assert (b.initial_seed_offset, b.diagnostics) == (2002, False)
    assert builtin_design("nelson2003").run_config("population2", 7).initial_population_seed \
        == 2009


@pytest.mark.parametrize("over, needle", [
    ({"initial_seed_offset": -1}, "initial_seed_offset:"),
    ({"initial_seed_offset": 2**62, "seeds": [2**62]}, "initial_seed_offset: "),
    ({"diagnostics": "yes"}, "diagnostics:"),
])
def test_bad_new_fields_are_one_line_naming_the_field(over, needle):
    with pytest.raises(DesignError) as exc:
        design_from_dict(tiny_design_dict(**over), source="d.toml")
    msg = str(exc.value)
    assert msg.startswith("d.toml: ") and needle in msg and "\n" not in msg


def test_a_design_with_the_new_fields_reads_back_equal(tmp_path):
    from evbots.studies.design import load_design

    d = design_from_dict(tiny_design_dict(initial_seed_offset=0, diagnostics=True))
    path = tmp_path / "design.toml"
    path.write_text(design_toml(d))
    assert load_design(path) == d
    assert load_design(path) != design_from_dict(tiny_design_dict())


def test_a_study_run_with_offset_0_is_the_run_of_the_same_seeds_made_directly(tmp_path):
    """Rounds 1 and 2 of the issue-16 experiment evolved config(seed = initial population
    seed = k) directly, under the variant's name; the study's run is the same run."""
    from evbots.evolution.config import config_from_dict
    from evbots.evolution.run import evolve
    from evbots.evolution.rundb import RunDB
    from evbots.game.engine import play_games

    common = {"population_size": 4, "max_steps": 15, "network": {"n_internal": 4}}
    design = design_from_dict(tiny_design_dict(
        conditions={"bounded": {"preset": "population4-sees"}}, common=common, seeds=[101],
        initial_seed_offset=0, generations=3, chunk_generations=2, evaluate_generations=[]))
    out = tmp_path / "s"
    _run(design, out)
    cfg = config_from_dict({"preset": "population4-sees", "name": "another-name", "seed": 101,
                            "initial_population_seed": 101, "generations": 3, **common})
    evolve(cfg, tmp_path / "direct", play_games, quiet=True)
    rows = []
    for d in (out / "runs/bounded/seed_101", tmp_path / "direct"):
        with RunDB.open_read_only(d / "run.sqlite") as db:
            rows.append((db.generations(include_timing=False), db.individuals()))
    assert rows[0] == rows[1] and len(rows[0][0]) == 3


def _synthetic(out):
    design = design_from_dict(tiny_design_dict(
        conditions={"a": {"preset": "population4-sees"}}, common={}, seeds=[101, 102, 103],
        generations=4, evaluate_generations=[2], opponents=["kb-table"], worlds=["test3"],
        pairs=120, diagnostics=True, initial_seed_offset=0))
    out.mkdir()
    (out / "design.toml").write_text(design_toml(design))
    values = {101: (0.6, 0.0, 0.10, 50, 10), 102: (0.2, 0.1, 0.30, 40, 35),
              103: (0.4, 0.05, 0.05, 70, 5)}
    # homing, coverage; the opponent's blocked share, homing, coverage (None: no won game)
    search = {101: (12.0, 40.0, 0.03, 11.0, 30.0), 102: (30.0, 28.0, 0.05, None, 32.0),
              103: (None, 34.0, 0.04, 15.0, 20.0)}
    with StudyDB(out / "study.sqlite", create=True, diagnostics=True) as db:
        for seed, (dep, oor, blk, wins, blind) in values.items():
            hom, cov, o_blk, o_hom, o_cov = search[seed]
            for g, scale in ((2, 0.5), (4, 1.0)):
                w = round(wins * scale)
                rec = {"wins": w, "losses": 100, "draws": 140 - w, "games": 240}
                db.write_unit("a", seed, {
                    "generation": g, "best_index": 0, "best_wins": 1,
                    "records": {"test3": {"kb-table": rec}},
                    "diagnostics": {"test3": {"kb-table": {
                        "games": 240, "out_of_range_share": oor, "max_abs_command": 1.0,
                        "blocked_share": blk * scale, "sensor_dependence": dep * scale,
                        "homing_steps": hom, "coverage_100": cov,
                        "opponent": {"blocked_share": o_blk, "homing_steps": o_hom,
                                     "coverage_100": o_cov},
                        "sighted": rec, "blind": {"wins": blind, "losses": 90,
                                                  "draws": 150 - blind, "games": 240}}}}})
    return design


def test_report_gives_medians_over_seeds_means_of_wins_and_every_seeds_values(tmp_path):
    out = tmp_path / "s"
    _synthetic(out)
    stats = study_statistics(out)
    pts = stats["diagnostics"]["a"]["test3"]["kb-table"]
    assert [p["generation"] for p in pts] == [2, 4] and all(p["n"] == 3 for p in pts)
    final = pts[1]
    assert final["sensor_dependence_median"] == pytest.approx(0.4)
    assert final["out_of_range_share_median"] == pytest.approx(0.05)
    assert final["blocked_share_median"] == pytest.approx(0.10)
    assert final["sighted_wins_mean"] == pytest.approx(160 / 3)
    assert final["blind_wins_mean"] == pytest.approx(50 / 3)
    assert pts[0]["sensor_dependence_median"] == pytest.approx(0.2)
    assert [p["seed"] for p in final["per_seed"]] == [101, 102, 103]
    # search medians over the seeds that have a value
    assert final["homing_steps_median"] == 21.0 and final["coverage_100_median"] == 34.0
    assert final["opponent_homing_steps_median"] == 13.0
    assert final["opponent_blocked_share_median"] == pytest.approx(0.04)
    assert final["opponent_coverage_100_median"] == 30.0
    assert final["per_seed"][1] == {"seed": 102, "sensor_dependence": 0.2,
                                    "out_of_range_share": 0.1, "blocked_share": 0.3,
                                    "max_abs_command": 1.0, "homing_steps": 30.0,
                                    "coverage_100": 28.0, "opponent_blocked_share": 0.05,
                                    "opponent_homing_steps": None,
                                    "opponent_coverage_100": 32.0,
                                    "sighted": {"wins": 40, "losses": 100, "draws": 100},
                                    "blind": {"wins": 35, "losses": 90, "draws": 115}}
    assert stats["complete"] is False  # the Fig 6.4 rows are missing
    text = study_markdown(stats, [])
    assert "## Diagnostics: does the best see, stay in range, avoid collisions? (7.3.1)" \
        in text
    assert "| a | test3 | kb-table | 4 | 3 | 240 | 0.400 | 0.050 | 0.100 | 53.3 | 16.7 |" \
        in text
    assert "| a | test3 | kb-table | 4 | 102 | 0.200 | 0.100 | 0.300 | 1 | 40-100-100 | " \
        "35-90-115 |" in text
    assert "| a | test3 | kb-table | 4 | 21.0 | 13.0 | 34.0 | 30.0 | 0.100 | 0.040 |" in text


def test_a_diagnostics_study_is_incomplete_without_its_diagnostics_rows(tmp_path):
    out = tmp_path / "s"
    _synthetic(out)
    with StudyDB(out / "study.sqlite") as db:
        for seed in (101, 102, 103):
            db.write_fig64("a", seed, {"final_generation": 4, "generation": 2,
                                       "world": "test3", "record": {
                                           "wins": 1, "losses": 1, "draws": 238,
                                           "games": 240}})
    assert study_statistics(out)["complete"] is True
    con = sqlite3.connect(out / "study.sqlite")
    con.execute("DELETE FROM diagnostics WHERE seed = 103 AND generation = 4")
    con.commit()
    con.close()
    stats = study_statistics(out)
    assert stats["complete"] is False
    assert stats["diagnostics"]["a"]["test3"]["kb-table"][1]["n"] == 2
