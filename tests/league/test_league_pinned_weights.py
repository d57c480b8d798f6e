"""An exported policy (policy.py + policy.npz of the RL examples) is one entrant: its
policy.py pins the sha256 of its weights, so the league's record of policy.py covers them,
and `league play` refuses replaced weights (docs/league.md, "Entrants")."""

from __future__ import annotations

import importlib.util
import shutil
from pathlib import Path

import numpy as np
import pytest
from league_helpers import FAST, digest
from typer.testing import CliRunner

from evbots.cli.main import app

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "train_cma.py"
runner = CliRunner()


def _train_cma():
    spec = importlib.util.spec_from_file_location("train_cma_for_league", EXAMPLE)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _export(mod, out: Path, seed: int) -> Path:
    mod.export(np.random.default_rng(seed).normal(0.0, 0.3, mod.N_PARAMS), out)
    return out


def _play(league_dir: Path):
    return runner.invoke(app, ["league", "play", "--games", "4", "--worlds",
                               ",".join(FAST["worlds"]), "--max-steps", str(FAST["max_steps"]),
                               "--league", str(league_dir)])


def test_two_exports_differ_in_policy_py_which_holds_their_weights_sha256(tmp_path):
    mod = _train_cma()
    a, b = _export(mod, tmp_path / "a", 1), _export(mod, tmp_path / "b", 2)
    assert digest(a / "policy.py") != digest(b / "policy.py")
    assert digest(a / "policy.npz") in (a / "policy.py").read_text()


def test_league_play_refuses_replaced_weights_in_one_line_and_plays_the_original(tmp_path):
    mod = _train_cma()
    run = _export(mod, tmp_path / "cma", 1)
    other = _export(mod, tmp_path / "retrained", 2)
    lg = tmp_path / "lg"
    for name, ctrl in (("kb", "kb"), ("cma", f"python:{run / 'policy.py'}:CMAPolicy")):
        res = runner.invoke(app, ["league", "add", name, ctrl, "--league", str(lg)])
        assert res.exit_code == 0, res.output
    kept = run / "kept.npz"
    shutil.copy(run / "policy.npz", kept)
    shutil.copy(other / "policy.npz", run / "policy.npz")  # retrained into the same folder
    before = digest(lg / "league.sqlite")

    res = _play(lg)

    assert res.exit_code == 2, res.output
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in res.output, res.output
    assert str(run / "policy.npz") in lines[0] and str(run / "policy.py") in lines[0]
    assert f"sha256 {digest(other / 'policy.npz')[:12]}" in lines[0]
    assert digest(lg / "league.sqlite") == before

    shutil.copy(kept, run / "policy.npz")
    res = _play(lg)
    assert res.exit_code == 0, res.output
    assert digest(lg / "league.sqlite") != before


def test_the_controller_refuses_replaced_or_missing_weights_wherever_it_is_loaded(tmp_path):
    from evbots.controllers.errors import ControllerError
    from evbots.evaluation.controller_spec import parse_controller

    mod = _train_cma()
    run = _export(mod, tmp_path / "cma", 1)
    spec = f"python:{run / 'policy.py'}:CMAPolicy"
    assert parse_controller(spec).resolve().name == "cma"
    shutil.copy(_export(mod, tmp_path / "other", 2) / "policy.npz", run / "policy.npz")
    with pytest.raises(ControllerError) as replaced:
        parse_controller(spec).resolve()
    assert str(replaced.value).startswith(f"{run / 'policy.npz'}: sha256 ")
    assert f"that {run / 'policy.py'} was exported with" in str(replaced.value)
    (run / "policy.npz").unlink()
    with pytest.raises(ControllerError) as missing:
        parse_controller(spec).resolve()
    assert str(missing.value).startswith(f"{run / 'policy.npz'}: missing; {run / 'policy.py'}")
