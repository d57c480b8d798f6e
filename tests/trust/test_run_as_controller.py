"""One meaning of "best" (issue 12): a run directory used as a controller.

``RUN`` is the chapter-6 best (``RUN/best/best_GGGG.evb``, the highest GGGG, written by
``evbots best``; dissertation 6.1) once one has been selected, else the training-fittest
of the last generation; ``RUN@GEN`` the same for one generation; ``:fittest`` always the
training-fittest. Every command says in one line which network it used.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from evbots.cli.main import app
from evbots.controllers.errors import ControllerError
from evbots.evaluation.controller_spec import parse_controller, resolve_run_network
from evbots.evolution.run import best_genome
from evbots.networks.files import load_networks, save_networks

runner = CliRunner()


@pytest.fixture
def run(tmp_path, tiny, fake_engine):
    out = tmp_path / "run"
    res = runner.invoke(app, ["evolve", "--config", str(tiny), "--out", str(out), "--quiet",
                              "--generations", "3"])
    assert res.exit_code == 0, res.output
    return out


def _save_best(run, generation, net):
    path = run / "best" / f"best_{generation:04d}.evb"
    path.parent.mkdir(exist_ok=True)
    save_networks(path, [net])
    return path


def _other_network():
    from evbots.networks import initial_network

    return initial_network(np.random.default_rng(12345))


def test_without_a_selected_best_a_run_is_its_training_fittest(run):
    net, used = resolve_run_network(run)
    gen, fittest = best_genome(run)
    assert used.selection == "fittest" and used.generation == gen == 2
    assert net.equals(fittest)
    assert used.line() == (f"{run}: the training-fittest of generation 2, from "
                           f"{run / 'run.sqlite'} (no chapter-6 best selected: evbots best "
                           f"{run})")


def test_a_selected_best_is_used_and_the_highest_generation_wins(run):
    res = runner.invoke(app, ["best", str(run), "--tournaments", "2", "--json"])
    assert res.exit_code == 0, res.output
    chosen = json.loads(res.stdout)
    written = load_networks(chosen["genome"])[0]
    net, used = resolve_run_network(run)
    assert used.selection == "best" and used.generation == chosen["generation"]
    assert str(used.file) == chosen["genome"] and net.equals(written)
    later = _save_best(run, 99, _other_network())
    net, used = resolve_run_network(run)
    assert used.generation == 99 and used.file == later
    assert net.equals(_other_network())


def test_fittest_suffix_and_run_at_gen(run):
    _save_best(run, 1, _other_network())
    best1, used = resolve_run_network(run, 1)
    assert used.selection == "best" and best1.equals(_other_network())
    spec = parse_controller(f"{run}@1:fittest")
    assert spec.kind == "run" and spec.generation == 1 and spec.fittest
    assert spec.resolve().equals(best_genome(run, 1)[1])
    assert parse_controller(f"{run}:fittest").resolve().equals(best_genome(run)[1])
    # generation 2 has no selected best: its training-fittest
    net2, used2 = resolve_run_network(run, 2)
    assert used2.selection == "fittest" and net2.equals(best_genome(run, 2)[1])


def test_fittest_suffix_needs_a_run_directory():
    with pytest.raises(ControllerError, match="follows a run directory"):
        parse_controller("kb:fittest")


def test_a_best_file_with_the_wrong_inputs_is_refused_naming_the_spec(run):
    from evbots.networks import initial_network

    _save_best(run, 2, initial_network(np.random.default_rng(0), n_inputs=10))
    with pytest.raises(ControllerError, match="10 inputs"):
        parse_controller(str(run)).resolve()


def test_commands_say_which_network_they_used(run, tmp_path, monkeypatch):
    _save_best(run, 3, _other_network())
    res = runner.invoke(app, ["evaluate", str(run), "--against", f"{run}:fittest",
                              "--worlds", "test1", "--pairs", "1", "--max-steps", "3",
                              "--json"])
    assert res.exit_code == 0, res.output
    assert json.loads(res.stdout)["worlds"]["test1"]["games"] == 2
    lines = res.stderr.splitlines()
    assert lines == [
        f"{run}: the chapter-6 best of generation 3, {run / 'best' / 'best_0003.evb'} "
        "(intra-population tournaments in test3, dissertation 6.1)",
        f"against {run}:fittest: the training-fittest of generation 2, from "
        f"{run / 'run.sqlite'}"]

    drawn = []
    import evbots.figures.game as game_fig

    monkeypatch.setattr(game_fig, "draw_game",
                        lambda game, path, title=None, teams=None, **kw: drawn.append(teams))
    res = runner.invoke(app, ["play", "--world", "test1", "--red", str(run), "--green",
                              "idle", "--max-steps", "3", "--png", str(tmp_path / "g.png")])
    assert res.exit_code == 0, res.output
    assert res.stderr.splitlines() == [
        f"red: {run}: the chapter-6 best of generation 3, {run / 'best' / 'best_0003.evb'} "
        "(intra-population tournaments in test3, dissertation 6.1)"]
    # the drawing's legend names the same network
    assert drawn[0][0].controller == (f"{run}: chapter-6 best of generation 3 "
                                      f"({run / 'best' / 'best_0003.evb'})")


def test_the_line_notes_a_run_that_went_on_after_its_best(run, tiny, fake_engine):
    _save_best(run, 1, _other_network())
    _, used = resolve_run_network(run)
    assert used.generation == 1 and used.latest == 2
    assert used.line().endswith(f"the run has reached generation 2: evbots best {run} "
                                "selects a newer one")


@pytest.mark.parametrize("command", [
    ["evaluate", "{run}", "--against", "idle", "--worlds", "test1", "--pairs", "1",
     "--max-steps", "3", "--json", "--fittest"],
    ["play", "--world", "test1", "--red", "{run}", "--green", "idle", "--max-steps", "3",
     "--json", "--fittest"],
    ["diagnose", "{run}", "--against", "idle", "--world", "test1", "--games", "2",
     "--max-steps", "3", "--json", "--fittest"],
])
def test_the_fittest_flag_makes_a_run_its_training_fittest_though_a_best_exists(run, command):
    _save_best(run, 3, _other_network())
    res = runner.invoke(app, [a.format(run=run) for a in command])
    assert res.exit_code == 0, res.output
    line = res.stderr.splitlines()[0]
    assert line.endswith(f"{run}: the training-fittest of generation 2, from "
                         f"{run / 'run.sqlite'}"), line
    # without the flag the same command uses the chapter-6 best
    res = runner.invoke(app, [a.format(run=run) for a in command if a != "--fittest"])
    assert res.exit_code == 0, res.output
    assert "the chapter-6 best of generation 3" in res.stderr.splitlines()[0]
    # the flag leaves other controllers alone
    assert parse_controller("kb", fittest=True).kind == "named"
