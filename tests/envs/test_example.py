"""examples/train_cma.py runs end to end on a tiny budget (CMA-ES on the vector env)."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import numpy as np

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "train_cma.py"


def _load():
    spec = importlib.util.spec_from_file_location("train_cma", EXAMPLE)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_train_cma_trains_saves_and_evaluates_a_linear_policy_reproducibly(tmp_path, capsys):
    mod = _load()
    args = ["--world", "train1", "--generations", "2", "--popsize", "4", "--episodes", "2",
            "--max-steps", "15", "--eval-games", "4", "--seed", "3", "--json"]
    assert mod.main([*args, "--out", str(tmp_path / "p.npz")]) == 0
    out = json.loads(capsys.readouterr().out)
    assert [h["generation"] for h in out["history"]] == [0, 1]
    for h in out["history"]:
        # Returns: -1..+1 outcome plus shaped F1 gains in [0, 1] per game.
        assert -1.0 <= h["mean"] <= h["best"] <= 2.0
    assert sum(out["evaluation"].values()) == 4
    saved = np.load(tmp_path / "p.npz")
    assert saved["W"].shape == (2, 150) and saved["b"].shape == (2,)
    assert np.abs(saved["W"]).max() > 0, "CMA-ES moved the policy away from zero"
    assert mod.main(args) == 0
    again = json.loads(capsys.readouterr().out)
    assert again["history"] == out["history"] and again["evaluation"] == out["evaluation"]


def test_train_cma_refuses_an_odd_number_of_episodes(capsys):
    assert _load().main(["--episodes", "3", "--generations", "1"]) == 2
    assert "--episodes must be even" in capsys.readouterr().err
