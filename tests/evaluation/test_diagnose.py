"""``diagnose`` and ``evbots diagnose``: the sighted games are the evaluation tournament's,
the blind ones differ only in what CTRL sees, the shares are right on controllers whose
answers are known, and bad input exits 2 with one line."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from evbots.cli.main import app
from evbots.evaluation.diagnose import diagnose
from evbots.evaluation.tournament import evaluate

KEYS = {"out_of_range_share", "max_abs_command", "blocked_share", "sensor_dependence",
        "homing_steps", "homing_games", "wins_unseen", "coverage_100", "opponent",
        "sighted", "blind"}


def test_sighted_games_are_the_evaluation_tournaments_games() -> None:
    d = diagnose("kb-table", "kb", world="test1", games=6, max_steps=120)
    e = evaluate("kb-table", "kb", worlds=("test1",), pairs=3, max_steps=120)["worlds"]["test1"]
    assert KEYS <= set(d) and d["sighted"] == e
    assert d["blind"]["games"] == 6


def test_a_controller_that_ignores_its_sensors_plays_the_same_games_blind() -> None:
    d = diagnose("random", "kb-table", world="test2", games=4, max_steps=80)
    assert d["sensor_dependence"] == 0.0
    assert d["sighted"] == d["blind"]
    assert 0.0 <= d["out_of_range_share"] <= 1.0 and d["max_abs_command"] <= 1.0


def test_kb_table_depends_on_its_sensors_and_stays_in_range() -> None:
    d = diagnose("kb-table", "idle", world="test3", games=4, max_steps=100)
    assert d["out_of_range_share"] == 0.0 and d["max_abs_command"] <= 1.0
    assert d["sensor_dependence"] > 0.2
    assert 0.0 <= d["blocked_share"] < 0.5


def test_an_odd_number_of_games_plays_the_last_position_once() -> None:
    d = diagnose("kb-table", "idle", world="test1", games=3, max_steps=60)
    assert d["sighted"]["games"] == d["blind"]["games"] == 3


def test_diagnose_refuses_bad_values() -> None:
    with pytest.raises(ValueError, match="games"):
        diagnose("kb", games=0)
    with pytest.raises(ValueError, match="blind_from"):
        diagnose("kb", games=2, blind_from=-1)


def test_command_prints_json_with_the_issue_keys() -> None:
    r = CliRunner().invoke(app, ["diagnose", "kb-table", "--world", "test1", "--games", "2",
                                 "--max-steps", "50", "--json"])
    assert r.exit_code == 0, r.output
    d = json.loads(r.output)
    assert KEYS <= set(d) and set(d["blind"]) >= {"wins", "losses", "draws"}
    assert d["against"] == "kb-table" and d["world"] == "test1"
    assert set(d["opponent"]) == {"blocked_share", "homing_steps", "homing_games",
                                  "wins_unseen", "coverage_100"}


def test_pairs_stands_for_twice_as_many_games() -> None:
    r = CliRunner().invoke(app, ["diagnose", "kb", "--world", "test1", "--pairs", "1",
                                 "--max-steps", "50", "--json"])
    assert r.exit_code == 0, r.output
    assert json.loads(r.output)["games"] == 2


@pytest.mark.parametrize("args, word", [(["nope"], "unknown controller"),
                                        (["kb", "--world", "nowhere"], "nowhere"),
                                        (["kb", "--games", "-1"], "--games"),
                                        (["kb", "--pairs", "-3"], "--pairs"),
                                        (["kb", "--against", "nope"], "unknown controller")])
def test_command_bad_input_is_one_line_and_exit_2(args: list[str], word: str) -> None:
    small = [] if "--games" in args or "--pairs" in args else ["--games", "2"]
    r = CliRunner().invoke(app, ["diagnose", *args, *small])
    assert r.exit_code == 2
    lines = r.output.strip().splitlines()
    assert len(lines) == 1 and word in lines[0] and "Traceback" not in r.output


def test_shares_agree_with_the_engines_own_per_team_measures() -> None:
    """diagnose counts from the record what the engine reports per game and team."""
    import numpy as np

    from evbots.controllers import CONTROLLERS
    from evbots.evaluation.tournament import evaluation_placements, evaluation_seeds
    from evbots.game.engine import play_matches
    from evbots.networks.initial import initial_network
    from evbots.worlds import load_world

    net = initial_network(np.random.default_rng(4))  # out of range, bumps into walls
    d = diagnose(net, "kb-table", world="test2", games=4, max_steps=60)
    w = load_world("test2")
    robots, goals = evaluation_placements(w, 2, 1)
    idx = np.repeat(np.arange(2), 2)
    res = play_matches(w, robots[idx], goals[idx], [net, CONTROLLERS["kb-table"]],
                       np.array([0, 1, 0, 1]), np.array([1, 0, 1, 0]), 60,
                       evaluation_seeds("test2", 4, 1)).results
    team = np.arange(4) % 2
    weight = res.steps.astype(float)
    mine = np.arange(4), team
    assert d["out_of_range_share"] == pytest.approx(
        np.average(res.out_of_range[mine], weights=weight))
    assert d["blocked_share"] == pytest.approx(np.average(res.blocked_share[mine],
                                                          weights=weight))
    assert d["max_abs_command"] == res.max_abs_command[mine].max()
    assert d["out_of_range_share"] > 0.5  # an unevolved network's commands are mostly out


def test_a_network_with_nan_commands_is_diagnosed_as_always_out_of_range():
    from evbots.evaluation.diagnose import diagnose
    from nan_network import nan_network

    d = diagnose(nan_network(), against="idle", world="train1", games=2, max_steps=8)
    assert d["max_abs_command"] == float("inf")
    assert d["out_of_range_share"] == 1.0
