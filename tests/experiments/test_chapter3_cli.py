"""``evbots imitate`` and ``evbots wander`` through a small typer app (docs/chapter3.md)."""

from __future__ import annotations

import json

import pytest
import typer
from typer.testing import CliRunner

from evbots.cli.chapter3_cmd import imitate, wander


@pytest.fixture(scope="module")
def app() -> typer.Typer:
    a = typer.Typer()
    a.command("imitate")(imitate)
    a.command("wander")(wander)
    return a


def test_wander_json_prints_fitness_per_generation_and_the_best_path(app, tmp_path):
    res = CliRunner().invoke(
        app,
        [
            "wander",
            "--generations",
            "4",
            "--population",
            "8",
            "--seed",
            "3",
            "--json",
            "--out",
            str(tmp_path),
        ],
    )
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert set(data) == {"fitness_best", "best"}
    assert len(data["fitness_best"]) == 4
    assert data["best"] == str(tmp_path / "best.json")
    assert (tmp_path / "best.json").is_file()


def test_imitate_json_prints_the_summary(app, tmp_path):
    res = CliRunner().invoke(app, ["imitate", "--epochs", "1", "--json", "--out", str(tmp_path)])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["distance"].keys() == {"rule_based", "random", "trained"}
    assert len(data["training_error"]) == 2
    assert data["acceptance"] == "example"
    assert data == json.loads((tmp_path / "summary.json").read_text())


def test_bad_values_give_one_line_and_exit_2(app, tmp_path):
    res = CliRunner().invoke(
        app, ["wander", "--population", "5", "--generations", "1", "--out", str(tmp_path / "w")]
    )
    assert res.exit_code == 0  # n = 5, m = 1 is the smallest valid population
    f = tmp_path / "file"
    f.write_text("x")
    res = CliRunner().invoke(app, ["wander", "--out", str(f)])
    assert res.exit_code == 2
    assert res.stderr.strip().splitlines() == [f"error: --out {f}: exists and is not a folder"]
    res = CliRunner().invoke(app, ["imitate", "--out", str(f)])
    assert res.exit_code == 2
    res = CliRunner().invoke(app, ["imitate", "--acceptance", "batch", "--out", str(f)])
    assert res.exit_code == 2
    assert res.stderr.strip().splitlines() == [
        "error: --acceptance batch: must be 'example' or 'set'"
    ]
