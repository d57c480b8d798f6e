"""The chapter-6 entry points play their games with the evaluation time limit (issue 16,
part 4): 400 steps (Fig 5.8, 6.1) in best selection, evaluation tournaments, the sweeps of
Fig 6.3 and 6.4 and their commands, against 220 in training.

A spy stands in front of the real engine (:func:`evbots.game.engine.play_matches`): it
records the limit every call asks for and lets the real engine play it, so the test also
sees that draws really last 400 steps.
"""

from __future__ import annotations

import inspect
import json

import numpy as np
import pytest
from typer.testing import CliRunner

import evbots.evaluation.best as best_module
import evbots.game.engine as engine
from evbots.controllers import CONTROLLERS
from evbots.evaluation.best import select_best
from evbots.evaluation.sweep import sweep_run
from evbots.evaluation.tournament import evaluate, play_focal
from evbots.game.types import GameResults

EVALUATION_STEPS = 400


class Spy:
    """Records (max_steps, robots, results) of every real-engine call."""

    def __init__(self, monkeypatch):
        self.calls: list[dict] = []
        real = engine.play_matches
        signature = inspect.signature(real)

        def spy(*args, **kwargs):
            bound = signature.bind(*args, **kwargs)
            out = real(*args, **kwargs)
            self.calls.append({"max_steps": bound.arguments["max_steps"],
                               "robots": np.array(bound.arguments["robots"]),
                               "results": out.results})
            return out

        monkeypatch.setattr(engine, "play_matches", spy)
        monkeypatch.setattr(best_module, "play_matches", spy)

    def check_limit(self, limit=EVALUATION_STEPS):
        assert self.calls
        for call in self.calls:
            res = call["results"]
            assert call["max_steps"] == limit
            assert np.all(res.steps <= limit)
            assert np.all(res.steps[res.winner == -1] == limit)  # a draw lasts the limit


IDLE = CONTROLLERS["idle"]


def test_best_selection_plays_400_step_games_each_tournament_from_its_own_placement(
        monkeypatch):
    spy = Spy(monkeypatch)
    sel = select_best([IDLE, IDLE, IDLE], tournaments=3)
    spy.check_limit()
    (call,) = spy.calls
    assert call["results"].steps.tolist() == [400] * 18 and sel.wins.tolist() == [0, 0, 0]
    starts = call["robots"].reshape(3, 6, 4, 3)
    assert all(np.all(t == t[0]) for t in starts)
    assert not np.array_equal(starts[0, 0], starts[1, 0])
    assert not np.array_equal(starts[1, 0], starts[2, 0])


def test_evaluation_tournaments_play_400_step_games(monkeypatch):
    spy = Spy(monkeypatch)
    rec = evaluate(IDLE, IDLE, worlds=("test1", "test3"), pairs=1)["worlds"]
    spy.check_limit()
    assert [c["results"].steps.tolist() for c in spy.calls] == [[400, 400]] * 2
    assert rec["test3"]["draws"] == 2
    play_focal([IDLE], IDLE, engine_world("test2"), "test2", pairs=1)
    spy.check_limit()
    assert len(spy.calls) == 3


def engine_world(name):
    from evbots.worlds import load_world

    return load_world(name)


def all_draws(networks, world, placement, red_net, green_net, max_steps, seeds, *,
              options=None):
    g = len(red_net)
    return GameResults(winner=np.full(g, -1), steps=np.full(g, max_steps),
                       displacement=np.zeros((g, 2)), immobilised=np.zeros((g, 2), bool),
                       out_of_range=np.zeros((g, 2)))


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    """A real-network run of 4 individuals, populations at generations 0 and 1."""
    from evbots.evolution.config import preset
    from evbots.evolution.run import evolve

    run = tmp_path_factory.mktemp("runs") / "p4"
    cfg = preset("population4").model_copy(update={
        "generations": 1, "population_size": 4, "snapshot_interval": 1})
    evolve(cfg, run, all_draws, quiet=True)
    return run


def test_the_sweep_selects_and_evaluates_every_best_with_400_step_games(monkeypatch,
                                                                        tiny_run):
    spy = Spy(monkeypatch)
    out = sweep_run(tiny_run, worlds=("test1",), pairs=1, best_tournaments=1, start=0,
                    step=1)
    assert out["fig6_3"]["generations"] == [0, 1]
    # two best selections (8 games), two Fig 6.3 tournaments, one Fig 6.4 tournament
    assert [c["results"].n_games for c in spy.calls] == [8, 8, 2, 2, 2]
    spy.check_limit()


def test_the_reproduction_plan_evaluates_with_400_steps():
    from evbots.study import StudyPlan

    assert StudyPlan().max_steps == EVALUATION_STEPS


def _app(command):
    import typer

    app = typer.Typer()
    app.command()(command)
    app.command("unused")(lambda: None)  # two commands: the command's name is an argument
    return app


def test_cli_evaluate_defaults_to_400_steps(monkeypatch):
    from evbots.cli.evaluate_cmd import evaluate as command

    spy = Spy(monkeypatch)
    res = CliRunner().invoke(_app(command), ["evaluate", "idle", "--against", "idle",
                                             "--worlds", "test1", "--pairs", "1", "--json"])
    assert res.exit_code == 0, res.output
    assert json.loads(res.stdout)["worlds"]["test1"]["draws"] == 2
    spy.check_limit()


def test_cli_best_and_sweep_default_to_400_steps(monkeypatch, tiny_run, tmp_path):
    from evbots.cli.best_cmd import best, sweep

    spy = Spy(monkeypatch)
    res = CliRunner().invoke(_app(best), ["best", str(tiny_run), "--tournaments", "1",
                                          "--out", str(tmp_path / "b.evb"), "--json"])
    assert res.exit_code == 0, res.output
    spy.check_limit()
    assert len(spy.calls) == 1
    res = CliRunner().invoke(_app(sweep), ["sweep", str(tiny_run), "--pairs", "1",
                                           "--tournaments", "1", "--json"])
    assert res.exit_code == 0, res.output
    spy.check_limit()
    assert len(spy.calls) > 1
