"""Evaluation tournaments (docs/evaluation.md): seeded positions, colour swap, CTRL's side,
determinism, and the ``evbots evaluate`` command."""

from __future__ import annotations

import json

import numpy as np
import pytest
import typer
from typer.testing import CliRunner

from evbots.controllers import CONTROLLERS
from evbots.evaluation.tournament import (
    evaluate,
    evaluation_games,
    evaluation_placements,
    evaluation_seeds,
    play_focal,
)
from evbots.worlds import load_world


def test_placements_come_from_the_seed_sequence_and_are_shared_by_colour_pairs() -> None:
    w = load_world("test1")
    r1, g1 = evaluation_placements(w, 5, 1)
    r2, g2 = evaluation_placements(w, 7, 1)
    np.testing.assert_array_equal(r1, r2[:5])  # the first 5 of the seed-1 sequence
    np.testing.assert_array_equal(g1, g2[:5])
    r3, _ = evaluation_placements(w, 5, 2)
    assert not np.array_equal(r1, r3)


def test_game_seeds_depend_on_seed_world_and_game_only() -> None:
    a = evaluation_seeds("test1", 6, 1)
    np.testing.assert_array_equal(a, evaluation_seeds("test1", 10, 1)[:6])
    assert len(set(a.tolist())) == 6
    assert not np.array_equal(a, evaluation_seeds("test3", 6, 1))


def test_kb_beats_idle_and_never_loses_to_it() -> None:
    rep = evaluate("kb", "idle", worlds=("test1",), pairs=4, max_steps=150)
    r = rep["worlds"]["test1"]
    assert r["games"] == 8 and r["losses"] == 0 and r["wins"] >= 7
    assert r["wins"] + r["losses"] + r["draws"] == 8


def test_records_are_from_ctrls_side_with_colours_swapped() -> None:
    """Wanderer and idle draw no random numbers, so swapping who is CTRL swaps wins and
    losses exactly."""
    a = evaluate("wanderer", "idle", worlds=("test2",), pairs=4, max_steps=120)["worlds"]
    b = evaluate("idle", "wanderer", worlds=("test2",), pairs=4, max_steps=120)["worlds"]
    assert a["test2"]["wins"] == b["test2"]["losses"]
    assert a["test2"]["losses"] == b["test2"]["wins"] == 0
    assert a["test2"]["draws"] == b["test2"]["draws"]


def test_a_games_outcome_does_not_depend_on_the_other_focal_controllers() -> None:
    from evbots.networks import initial_network

    nets = [initial_network(np.random.default_rng(i)) for i in range(2)]
    w = load_world("test1")
    both = play_focal(nets, CONTROLLERS["kb"], w, "test1", pairs=3, max_steps=60)
    alone = play_focal(nets[1:], CONTROLLERS["kb"], w, "test1", pairs=3, max_steps=60)
    np.testing.assert_array_equal(both[1], alone[0])
    again = play_focal(nets[1:], CONTROLLERS["kb"], w, "test1", pairs=3, max_steps=60)
    np.testing.assert_array_equal(alone, again)


@pytest.mark.parametrize("kwargs", [{"pairs": 0}, {"max_steps": 0}, {"worlds": ()}])
def test_evaluate_rejects_bad_budgets(kwargs: dict) -> None:
    with pytest.raises(ValueError):
        evaluate("kb", "idle", **kwargs)


def _app() -> typer.Typer:
    from evbots.cli.evaluate_cmd import evaluate as command

    app = typer.Typer()
    app.command()(command)
    return app


def test_cli_evaluate_prints_the_json_record() -> None:
    res = CliRunner().invoke(_app(), ["kb", "--against", "idle", "--worlds", "test1,test2",
                                      "--pairs", "2", "--max-steps", "40", "--json"])
    assert res.exit_code == 0, res.output
    out = json.loads(res.stdout)
    assert set(out) == {"worlds"} and set(out["worlds"]) == {"test1", "test2"}
    rec = out["worlds"]["test1"]
    assert rec["games"] == 4 and rec["losses"] == 0
    assert len(rec["wins_ci95"]) == 2


def test_cli_evaluate_table() -> None:
    res = CliRunner().invoke(_app(), ["idle", "--against", "idle", "--worlds", "test1",
                                      "--pairs", "1", "--max-steps", "5"])
    assert res.exit_code == 0 and "test1" in res.stdout


@pytest.mark.parametrize("args, message", [
    (["nonsense"], "unknown controller 'nonsense'"),
    (["kb", "--worlds", "nowhere"], "nowhere"),
    (["kb", "--pairs", "0"], "--pairs must be >= 1"),
    (["python:missing.py:A"], "missing.py: no such file"),
])
def test_cli_evaluate_errors_are_one_line_and_exit_2(args: list[str], message: str) -> None:
    res = CliRunner().invoke(_app(), args)
    assert res.exit_code == 2
    err = res.stderr.strip()
    assert message in err and len(err.splitlines()) == 1


def test_evaluation_games_play_each_position_twice_with_the_focal_side_red_then_green():
    w = load_world("test3")
    robots, goals, seeds, focal_team = evaluation_games(w, "test3", 3, 7)
    p_robots, p_goals = evaluation_placements(w, 3, 7)
    assert robots.shape == (6, 4, 3) and goals.shape == (6, 2, 2)
    for i in range(3):
        assert (robots[2 * i] == p_robots[i]).all() and (robots[2 * i + 1] == p_robots[i]).all()
        assert (goals[2 * i] == p_goals[i]).all() and (goals[2 * i + 1] == p_goals[i]).all()
    assert focal_team.tolist() == [0, 1, 0, 1, 0, 1]
    assert seeds.tolist() == evaluation_seeds("test3", 6, 7).tolist()
