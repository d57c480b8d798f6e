"""Progress of long commands (issue 12): reported by the work itself, the same results.

The Python API's long functions call ``progress(done, total)`` as batches of games or
tournaments finish; cutting the games into batches changes no outcome. The command line
draws one rich bar with elapsed time and ETA on a terminal only.
"""

from __future__ import annotations

import json

import numpy as np
from typer.testing import CliRunner

from evbots.cli.main import app
from evbots.cli.progress import progress_bar

runner = CliRunner()


def _population(n: int):
    from evbots.networks import initial_network

    return [initial_network(np.random.default_rng(i)) for i in range(n)]


def test_evaluate_reports_games_as_batches_finish_and_keeps_every_outcome():
    from evbots.evaluation.tournament import evaluate

    calls = []
    args = dict(against="random", worlds=("test1", "test2"), pairs=40, max_steps=30)
    with_bar = evaluate("kb", progress=lambda d, n: calls.append((d, n)), **args)
    plain = evaluate("kb", **args)
    assert with_bar == plain
    # 80 games a world in batches of at least 60 games: 60 and 20, twice
    assert calls == [(60, 160), (80, 160), (140, 160), (160, 160)]


def test_best_selection_reports_tournaments_and_picks_the_same_winner():
    from evbots.evaluation.best import select_best

    pop = _population(4)
    calls = []
    a = select_best(pop, tournaments=10, max_steps=25,
                    progress=lambda d, n: calls.append((d, n)))
    b = select_best(pop, tournaments=10, max_steps=25)
    np.testing.assert_array_equal(a.wins, b.wins)
    assert a.index == b.index
    # 8 games a tournament: 8 tournaments (64 games, at least 60) a batch, then 2
    assert calls == [(8, 10), (10, 10)]


def test_sweep_counts_every_game_it_plays(tmp_path, tiny, fake_engine):
    from evbots.evaluation.sweep import sweep_run

    run = tmp_path / "run"
    assert runner.invoke(app, ["evolve", "--config", str(tiny), "--out", str(run), "--quiet",
                               "--generations", "2"]).exit_code == 0
    calls = []
    sweep_run(run, worlds=("test1",), pairs=2, max_steps=10, best_tournaments=2,
              progress=lambda d, n: calls.append((d, n)))
    done = [d for d, _ in calls]
    # one generation swept (the last): 2 tournaments x 12 games, then 4 games against kb
    assert {n for _, n in calls} == {2 * 12 + 4}
    assert done == sorted(done) and done[-1] == 28


def test_imitation_training_reports_every_epoch():
    from evbots.experiments.imitation import ImitationConfig, train_perceptron

    config = ImitationConfig(seed=0, epochs=3)
    rng = np.random.default_rng
    X, Y = rng(0).random((5, 8)), rng(1).random((5, 2))
    calls = []
    train_perceptron(X, Y, config, rng(2), rng(3), progress=lambda d, n: calls.append((d, n)))
    assert calls == [(1, 3), (2, 3), (3, 3)]


def test_the_bar_shows_count_unit_elapsed_and_eta_on_a_terminal(capsys):
    with progress_bar("evaluate", "games", force=True) as report:
        report(3, 12)
        report(12, 12)
    err = capsys.readouterr().err
    assert "12/12" in err and "games" in err and "elapsed" in err and "ETA" in err


def test_no_bar_off_a_terminal_or_with_json(capsys):
    with progress_bar("evaluate", "games") as report:  # stderr is captured: no terminal
        report(1, 2)
    with progress_bar("evaluate", "games", enabled=False, force=True) as report:
        report(1, 2)
    assert capsys.readouterr().err == ""


def test_best_command_output_is_clean_when_not_on_a_terminal(tmp_path, tiny, fake_engine):
    run = tmp_path / "run"
    assert runner.invoke(app, ["evolve", "--config", str(tiny), "--out", str(run), "--quiet",
                               "--generations", "2"]).exit_code == 0
    res = runner.invoke(app, ["best", str(run), "--tournaments", "2", "--json"])
    assert res.exit_code == 0, res.output
    assert json.loads(res.stdout)["games"] == 4
