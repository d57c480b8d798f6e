"""Where the precision is chosen and recorded (docs/speed.md, "Fast precision"): the run
configuration (config.json names it only for fast runs, a file without it reads as exact),
``--precision`` on the command lines (a bad value: one line, exit 2), a study design's
``precision`` field (its runs, design.toml, study.sqlite)."""

from __future__ import annotations

import json

from typer.testing import CliRunner

from evbots.cli.main import app
from evbots.evolution.config import config_from_dict, preset
from evbots.evolution.run import Evolution, genome_ops_for
from evbots.studies.design import builtin_design, design_toml
from evbots.studies.studydb import StudyDB

runner = CliRunner()


def test_an_exact_config_json_is_what_it_was_and_a_fast_one_names_its_precision():
    exact = preset("population4")
    assert exact.simulation.precision == "exact"
    assert "precision" not in exact.to_json()["simulation"]  # the identity of every run
    old = {k: v for k, v in exact.to_json().items()}
    assert config_from_dict(old).simulation.precision == "exact"
    fast = config_from_dict({"preset": "population4", "simulation": {"precision": "fast"}})
    assert fast.to_json()["simulation"]["precision"] == "fast"
    assert config_from_dict(fast.to_json()) == fast


def test_a_fast_run_hands_its_precision_to_the_engine():
    cfg = config_from_dict({"preset": "population1", "population_size": 4,
                            "simulation": {"precision": "fast"}})
    ops = genome_ops_for(cfg)
    assert Evolution(cfg, ops, Evolution.initial_state(cfg, ops)).options.precision == "fast"


def test_a_bad_precision_is_one_line_and_exit_2(tmp_path):
    for args in (["evolve", "--precision", "half", "--out", str(tmp_path / "run")],
                 ["evaluate", "kb", "--precision", "half"],
                 ["bench", "--precision", "half", "--only", "sim"],
                 ["study", "run", "quick", "--precision", "half", "--out",
                  str(tmp_path / "study")]):
        r = runner.invoke(app, args)
        assert r.exit_code == 2, (args, r.output)
        assert "precision" in r.output and "Traceback" not in r.output
    assert not (tmp_path / "run").exists() and not (tmp_path / "study").exists()


def test_a_fast_evaluation_records_its_precision_and_an_exact_one_is_unchanged():
    args = ["evaluate", "kb", "--against", "random", "--worlds", "test1", "--pairs", "3",
            "--max-steps", "30", "--json"]
    exact = json.loads(runner.invoke(app, args).output)
    fast = json.loads(runner.invoke(app, [*args, "--precision", "fast"]).output)
    assert "precision" not in exact and fast["precision"] == "fast"
    assert set(fast["worlds"]) == set(exact["worlds"]) == {"test1"}


def test_a_fast_study_design_runs_fast_and_says_so_in_its_files(tmp_path):
    exact = builtin_design("quick")
    fast = exact.model_copy(update={"precision": "fast"})
    name = next(iter(exact.conditions))
    assert exact.run_config(name, 1).simulation.precision == "exact"
    assert fast.run_config(name, 1).simulation.precision == "fast"
    assert "precision" not in design_toml(exact)
    assert 'precision = "fast"' in design_toml(fast)
    with StudyDB(tmp_path / "study.sqlite", create=True) as db:
        assert db.precision() == "exact"
        db.record_precision("fast")
        assert db.precision() == "fast"
