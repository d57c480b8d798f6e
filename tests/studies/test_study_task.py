"""A study's task (7.3.3, docs/tasks.md): every run, evaluation, diagnostic and Fig 6.4
tournament plays it; recorded only when it is not ctf; a bad task is refused."""

from __future__ import annotations

import json

import pytest
from study_data import fig64_rows, run_db_rows, run_dir_files, study_rows, tiny_design_dict
from typer.testing import CliRunner

from evbots.cli.main import app
from evbots.controllers import ControllerError
from evbots.networks.files import load_networks
from evbots.studies.design import (
    DesignError,
    builtin_design,
    design_from_dict,
    design_toml,
    load_design,
)
from evbots.studies.executors import SerialExecutor
from evbots.studies.layout import StudyError
from evbots.studies.markdown import study_markdown
from evbots.studies.report import study_statistics
from evbots.studies.run import run_study
from evbots.studies.studydb import StudyDB
from evbots.studies.task_claims import task_rise_claims

runner = CliRunner()


def _sound(**over):
    data = {"task": "sound", "conditions": {"homing": {"preset": "population4"}},
            "opponents": ["sound-homer", "random"], "pairs": 2, "diagnostics": True}
    return design_from_dict(tiny_design_dict(**{**data, **over}))


def _run(design, out, **kw):
    return run_study(design, out, SerialExecutor(), progress=False, report=False, **kw)


def test_a_sound_study_plays_sound_records_it_and_resumes_to_the_same_files(tmp_path):
    design = _sound()
    whole, parts = tmp_path / "whole", tmp_path / "parts"
    assert _run(design, whole).complete
    # recorded: design.toml, study.sqlite, every run's config.json, the statistics
    assert load_design(whole / "design.toml").task == "sound"
    with StudyDB(whole / "study.sqlite") as db:
        assert db.task() == "sound"
    for cfg in whole.glob("runs/*/*/config.json"):
        assert json.loads(cfg.read_text())["task"] == "sound"
    stats = study_statistics(whole)
    assert stats["task"] == "sound"
    assert "Task: `sound` (dissertation 7.3.3" in study_markdown(stats, [])
    rises = [c for c in stats["claims"] if c["source"] == "7.3.3"]
    assert [c["claim"] for c in rises] == [
        f"homing's wins against {o} in test1 rise from generation 2 to 3 (task sound)"
        for o in ("sound-homer", "random")]
    # the bests are networks of the sound task's 154 inputs
    bests = sorted(whole.glob("runs/homing/*/best/best_*.evb"))
    assert len(bests) == 2 * 2  # 2 seeds x generations 2 and 3
    assert {load_networks(p)[0].n_inputs for p in bests} == {154}
    # sound-homer and random were played in every evaluation, with diagnostics
    rows = study_rows(whole)
    assert {r["opponent"] for r in rows} == {"sound-homer", "random"}
    assert all(r["games"] == 4 for r in rows)
    # stopped after some units and continued: the same files as the uninterrupted study
    for budget in (1, 2, 3):
        assert _run(design, parts, max_units=budget).stopped
    assert _run(design, parts).complete
    assert run_dir_files(parts) == run_dir_files(whole)
    assert run_db_rows(parts) == run_db_rows(whole)
    assert study_rows(parts) == study_rows(whole)
    assert fig64_rows(parts) == fig64_rows(whole)


def test_a_sound_study_s_games_differ_from_the_same_study_in_ctf(tmp_path):
    sound = _sound(diagnostics=False, opponents=["random"])
    ctf = design_from_dict(tiny_design_dict(
        conditions={"homing": {"preset": "population4-sees"}}, opponents=["random"], pairs=2))
    _run(sound, tmp_path / "s")
    _run(ctf, tmp_path / "c")
    assert run_db_rows(tmp_path / "s") != run_db_rows(tmp_path / "c")
    with StudyDB(tmp_path / "c" / "study.sqlite") as db:
        assert db.task() == "ctf" and not db._has("settings")


def test_a_ctf_design_writes_no_task_anywhere():
    design = design_from_dict(tiny_design_dict())
    assert design.task == "ctf"
    assert "task" not in design_toml(design)
    assert "task" not in design.run_config("single", 1).to_json()
    assert design_from_dict(tiny_design_dict(task="ctf")) == design


@pytest.mark.parametrize(("over", "needle"), [
    ({"task": "flocking"}, "task: Value error, unknown task 'flocking'; known: ctf, sound, forage"),
    ({"task": "sound", "conditions": {"a": {"preset": "population1", "task": "ctf"}}},
     "conditions.a.task: 'ctf' is not the study's task 'sound'"),
    ({"task": "ctf", "common": {"task": "sound"}},
     "common.task: 'sound' is not the study's task 'ctf'"),
    ({"conditions": {"a": {"preset": "population1"}, "b": {"preset": "population1-sees"}}},
     "the conditions play different tasks (a: ctf-stall, b: ctf); a study plays one task"),
    ({"task": 3}, "task: Input should be a valid string"),
])
def test_a_bad_or_conflicting_task_is_refused_naming_the_field(over, needle):
    with pytest.raises(DesignError, match="^d.toml: ") as err:
        design_from_dict(tiny_design_dict(**over), source="d.toml")
    assert needle in str(err.value)


def test_a_design_without_a_task_plays_its_presets_task_and_a_given_task_wins(tmp_path):
    default = builtin_design("nelson2003")
    assert default.task == "ctf-stall"  # the default design's presets (docs/evolution.md)
    assert {default.run_config(c, 3).task for c in default.conditions} == {"ctf-stall"}
    assert 'task = "ctf-stall"' in design_toml(default)
    path = tmp_path / "design.toml"
    path.write_text(design_toml(default))
    assert load_design(path) == default
    sees = design_from_dict(tiny_design_dict(conditions={"a": {"preset": "population4-sees"}}))
    assert sees.task == "ctf" and "task" not in design_toml(sees)
    given = design_from_dict(tiny_design_dict(task="ctf",
                                              conditions={"a": {"preset": "population4"}}))
    cfg = given.run_config("a", 1)
    assert (cfg.task, cfg.tournaments_per_generation) == ("ctf", 3)


def test_a_condition_naming_the_study_s_own_task_is_accepted():
    design = design_from_dict(tiny_design_dict(
        task="sound", conditions={"a": {"preset": "population1", "task": "sound"}}))
    assert design.run_config("a", 1).task == "sound"


def test_an_opponent_that_cannot_play_the_study_s_task_is_refused_before_anything(tmp_path):
    ctf = design_from_dict(tiny_design_dict(opponents=["sound-homer"]))
    with pytest.raises(ControllerError, match="takes 154 inputs, a robot has 150"):
        _run(ctf, tmp_path / "o")
    assert not (tmp_path / "o").exists()


def test_cli_a_bad_task_is_one_line_exit_2(tmp_path):
    bad = tmp_path / "d.toml"
    bad.write_text('seeds = 2\ntask = "foraging"\n[conditions.a]\npreset = "population1"\n')
    res = runner.invoke(app, ["study", "run", str(bad), "--out", str(tmp_path / "o")])
    assert res.exit_code == 2
    assert len(res.stderr.strip().splitlines()) == 1
    assert "d.toml: task: " in res.stderr and "unknown task 'foraging'" in res.stderr
    assert not (tmp_path / "o").exists()


def _rec(wins, games=240):
    return {"wins": wins, "losses": 0, "draws": games - wins, "games": games}


def test_the_rise_claim_is_a_one_sided_wilcoxon_test_over_seeds():
    design = design_from_dict(tiny_design_dict(
        task="sound", seeds=5, generations=450, evaluate_generations=[50],
        conditions={"p4": {"preset": "population4"}}, opponents=["sound-homer"],
        worlds=["test3"]))
    up = {(("p4", 50, "test3", "sound-homer")): {s: _rec(10) for s in range(1, 6)},
          (("p4", 450, "test3", "sound-homer")): {s: _rec(10 + s) for s in range(1, 6)}}
    (claim,) = task_rise_claims(design, up)
    assert claim["claim"] == ("p4's wins against sound-homer in test3 rise from generation "
                              "50 to 450 (task sound)")
    assert claim["rise_p"] == pytest.approx(1 / 32) and claim["verdict"] == "supported"
    assert claim["answer"] == ("mean wins 10.0 -> 13.0 of 240, 5 of 5 seeds rise, "
                               "one-sided Wilcoxon p = 0.0312")
    mixed = {**up, ("p4", 450, "test3", "sound-homer"): {
        s: _rec(10 + (1 if s % 2 else -1)) for s in range(1, 6)}}
    (claim,) = task_rise_claims(design, mixed)
    assert claim["verdict"] == "rise not shown" and claim["rise_p"] > 0.05
    one = design.model_copy(update={"evaluate_generations": []})
    assert task_rise_claims(one, up) == []


def test_a_forage_study_plays_forage_and_its_bests_have_180_inputs(tmp_path):
    design = design_from_dict(tiny_design_dict(
        task="forage", conditions={"foraging": {"preset": "population4"}},
        opponents=["forager", "kb"], pairs=2, diagnostics=True))
    assert _run(design, tmp_path / "s").complete
    assert load_design(tmp_path / "s" / "design.toml").task == "forage"
    for cfg in (tmp_path / "s").glob("runs/*/*/config.json"):
        assert json.loads(cfg.read_text())["task"] == "forage"
    bests = sorted((tmp_path / "s").glob("runs/foraging/*/best/best_*.evb"))
    assert bests and {load_networks(p)[0].n_inputs for p in bests} == {180}
    rows = study_rows(tmp_path / "s")
    assert {r["opponent"] for r in rows} == {"forager", "kb"}
    with pytest.raises(ControllerError, match="takes 154 inputs, a robot has 180"):
        _run(design_from_dict(tiny_design_dict(
            task="forage", conditions={"f": {"preset": "population4"}},
            opponents=["sound-homer"], pairs=2)), tmp_path / "bad")


def test_a_flocking_study_plays_flock_and_records_it_in_every_run(tmp_path):
    design = design_from_dict(tiny_design_dict(
        task="flock", conditions={"flocking": {"preset": "population4"}},
        opponents=["flocker", "kb"], pairs=2, diagnostics=True))
    assert _run(design, tmp_path / "s").complete
    assert load_design(tmp_path / "s" / "design.toml").task == "flock"
    configs = list((tmp_path / "s").glob("runs/*/*/config.json"))
    assert configs and all(json.loads(c.read_text())["task"] == "flock" for c in configs)
    bests = sorted((tmp_path / "s").glob("runs/flocking/*/best/best_*.evb"))
    assert bests and {load_networks(p)[0].n_inputs for p in bests} == {150}
    assert {r["opponent"] for r in study_rows(tmp_path / "s")} == {"flocker", "kb"}


def test_a_study_of_the_earlier_presets_meaning_is_refused_naming_what_changed(tmp_path):
    # a study begun when population1 meant today's population1-sees (ctf, one tournament),
    # continued under the new default: the design files read the same, the runs do not
    made = design_from_dict(tiny_design_dict(conditions={"a": {"preset": "population1-sees"}},
                                             seeds=1, generations=2, evaluate_generations=[]))
    out = tmp_path / "s"
    _run(made, out, max_units=1)
    later = design_from_dict(tiny_design_dict(conditions={"a": {"preset": "population1"}},
                                              seeds=1, generations=2, evaluate_generations=[]))
    (out / "design.toml").write_text(design_toml(later))  # as the earlier evbots wrote it
    with pytest.raises(StudyError) as err:
        _run(later, out)
    message = str(err.value)
    assert message.startswith(f"{out / 'runs' / 'a' / 'seed_1'}: its config.json is not the "
                              "design's configuration of condition a seed 1 (it differs in ")
    assert "tournaments_per_generation, task" in message
    assert "populationK-sees is the design before (docs/evolution.md)" in message
