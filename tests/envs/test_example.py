"""examples/train_cma.py runs end to end on a tiny budget (CMA-ES on the vector env), and
the controller file it writes plays, through a ``python:`` spec, the games it trained on."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import numpy as np

from evbots.controllers import CONTROLLERS, Controller
from evbots.envs import CaptureTheFlagVectorEnv
from evbots.evaluation.controller_spec import parse_controller
from evbots.game.single import play_one
from evbots.worlds import load_world

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "train_cma.py"
TINY = ["--world", "train1", "--generations", "2", "--popsize", "4", "--episodes", "2",
        "--max-steps", "15", "--eval-games", "4", "--seed", "3", "--json"]


def _load():
    spec = importlib.util.spec_from_file_location("train_cma", EXAMPLE)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_train_cma_trains_exports_and_evaluates_a_linear_policy_reproducibly(tmp_path, capsys):
    mod = _load()
    out_dir = tmp_path / "cma"
    assert mod.main([*TINY, "--out", str(out_dir)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert [h["generation"] for h in out["history"]] == [0, 1]
    for h in out["history"]:
        # Returns: -1..+1 outcome plus shaped F1 gains in [0, 1] per game.
        assert -1.0 <= h["mean"] <= h["best"] <= 2.0
    assert sum(out["evaluation"].values()) == 4
    assert out["controller"] == f"python:{out_dir / 'policy.py'}:CMAPolicy"
    saved = np.load(out_dir / "policy.npz")
    assert saved["W"].shape == (2, 150) and saved["b"].shape == (2,)
    assert np.abs(saved["W"]).max() > 0, "CMA-ES moved the policy away from zero"
    training = json.loads((out_dir / "training.json").read_text())
    assert training["settings"]["generations"] == 2 and training["settings"]["popsize"] == 4
    assert training["games_played"] == 2 * 4 * 2 + 4
    assert training["cpu_s"] > 0 and training["wall_s"] > 0
    assert training["evaluation"] == out["evaluation"]
    assert training["history"] == out["history"]
    assert mod.main(TINY) == 0
    again = json.loads(capsys.readouterr().out)
    assert again["history"] == out["history"] and again["evaluation"] == out["evaluation"]


def _vector_games(mod, params: np.ndarray, seeds: list[int], max_steps: int):
    """Winner, steps and final poses of each game of the training's vector env (learner
    red in game 0, green in game 1) played by the linear policy ``params``."""
    env = CaptureTheFlagVectorEnv(num_envs=len(seeds), world="test3", opponent="kb",
                                  team="alternate", max_steps=max_steps)
    obs, _ = env.reset(options={"seeds": np.array(seeds)})
    ends: dict[int, tuple[int, int, np.ndarray]] = {}
    while len(ends) < len(seeds):
        obs, _, term, trunc, info = env.step(mod.policy_actions(params[None].repeat(2, 0), obs))
        for g in np.flatnonzero(term | trunc):
            ends.setdefault(int(g), (int(info["winner"][g]), int(info["steps"][g]),
                                     env._match.stepper.poses[g].copy()))
    return [ends[g] for g in range(len(seeds))]


def test_the_exported_controller_plays_the_training_envs_games_through_a_python_spec(tmp_path):
    mod = _load()
    params = np.random.default_rng(4).normal(0.0, 0.3, mod.N_PARAMS)
    mod.export(params, tmp_path / "p")
    ctrl = parse_controller(f"python:{tmp_path / 'p' / 'policy.py'}:CMAPolicy").resolve()
    assert isinstance(ctrl, Controller) and ctrl.name == "cma"
    x = np.random.default_rng(0).uniform(0.05, 1.0, (5, 150))
    want = mod.policy_actions(params[None].repeat(5, 0), x[:, None, :])[:, 0]
    assert np.array_equal([ctrl.act(row) for row in x], want)

    world, kb = load_world("test3"), CONTROLLERS["kb"]
    ends = _vector_games(mod, params, [11, 12], max_steps=120)
    games = [play_one(world, ctrl, kb, seed=11, max_steps=120),
             play_one(world, kb, ctrl, seed=12, max_steps=120)]
    for (winner, steps, poses), game in zip(ends, games, strict=True):
        assert (game.winner, game.steps) == (winner, steps)
        np.testing.assert_array_equal(game.record.poses[0][-1], poses)
    # kb (green) captures the flag in the first game; the second runs to the time limit.
    assert [(g.winner, g.steps) for g in games] == [(1, 35), (-1, 120)]


def test_train_cma_refuses_an_odd_number_of_episodes(capsys):
    assert _load().main(["--episodes", "3", "--generations", "1"]) == 2
    assert "--episodes must be even" in capsys.readouterr().err


def test_train_cma_refuses_an_out_that_is_a_file_or_holds_a_policy(tmp_path, capsys):
    mod = _load()
    (tmp_path / "file.npz").write_text("x")
    assert mod.main(["--out", str(tmp_path / "file.npz")]) == 2
    assert "is a file" in capsys.readouterr().err
    (tmp_path / "run").mkdir()
    (tmp_path / "run" / "policy.npz").write_text("keep")
    assert mod.main(["--out", str(tmp_path / "run")]) == 2
    assert "already holds policy.npz" in capsys.readouterr().err
    assert (tmp_path / "run" / "policy.npz").read_text() == "keep"
