"""Game drawings (Fig 5.6-5.8) show the game that was played and say who played it: the
trails are the recorded poses, starts are circles, the legend names the teams' controllers
(which is evolved), the goals and the trails; the Fig 5.8 strip is one game per generation
from one start, each panel naming the network it shows."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from matplotlib.patches import Circle
from typer.testing import CliRunner

from evbots.cli.main import app
from evbots.controllers.registry import CONTROLLERS
from evbots.evaluation.controller_spec import best_file, parse_controller
from evbots.evaluation.provenance import describe_controller, generation_network
from evbots.evolution.run import best_genome
from evbots.figures.game import Team, make_game_figure, make_strip_figure
from evbots.game.single import play_one
from evbots.networks.files import save_networks
from evbots.networks.initial import initial_network
from evbots.worlds import load_world

runner = CliRunner()


@pytest.fixture(scope="module")
def kb_game():
    """kb (red) against a robot that never moves, in the empty world: red wins."""
    return play_one(load_world("test1"), CONTROLLERS["kb"], CONTROLLERS["idle"], seed=2,
                    max_steps=300)


def _trails(ax):
    return {ln.get_label(): ln for ln in ax.lines if ln.get_label()[:3] in ("red", "gre")}


def _legend(fig):
    return [t.get_text() for t in fig.legends[0].get_texts()]


def test_game_figure_draws_the_recorded_trails_starts_and_winner(kb_game):
    fig = make_game_figure(kb_game, teams=(Team("kb (knowledge-based, Table 6.1)"),
                                           Team("runs/p4: chapter-6 best of generation 450 "
                                                "(runs/p4/best/best_0450.evb)", True)))
    ax = fig.axes[0]
    poses = kb_game.record.poses[0]
    trails = _trails(ax)
    assert sorted(trails) == ["green0", "green1", "red0", "red1"]
    for r, name in enumerate(("red0", "green0", "red1", "green1")):
        np.testing.assert_array_equal(trails[name].get_xdata(), poses[:, r, 0])
        np.testing.assert_array_equal(trails[name].get_ydata(), poses[:, r, 1])
    # the winners' (red) trails bold, the losers' thin
    assert trails["red0"].get_linewidth() > 2 * trails["green0"].get_linewidth()
    starts = [tuple(map(float, p.center)) for p in ax.patches if isinstance(p, Circle)
              and p.get_facecolor()[3] == 0.0]
    want = sorted(tuple(map(float, xy)) for xy in poses[0, :, :2])
    np.testing.assert_allclose(sorted(starts), want)
    title = ax.get_title()
    assert title.startswith("test1, seed 2: red won in")
    assert "red: kb (knowledge-based, Table 6.1)" in title
    assert "green: runs/p4: chapter-6 best of generation 450" in title.replace("\n", " ")
    assert _legend(fig) == [
        "red team: kb (knowledge-based, Table 6.1)", "green team: evolved network",
        "the winners' trails (bold)", "start positions", "end positions (tick: heading)",
        "G: red goal (green wins by reaching it)", "G: green goal (red wins by reaching it)",
        "sensor rays at the end (coloured by what they meet)"]
    assert [t.get_text() for t in ax.texts] == ["G", "G"]


def test_game_figure_of_a_draw_has_no_winners_entry_and_no_fans_without_fans():
    game = play_one(load_world("train1"), CONTROLLERS["idle"], CONTROLLERS["idle"],
                    max_steps=5)
    fig = make_game_figure(game, fans=False)
    legend = _legend(fig)
    assert legend[:2] == ["red team: trail", "green team: trail"]
    assert "the winners' trails (bold)" not in legend
    assert not any(s.startswith("sensor rays") for s in legend)
    assert fig.axes[0].get_title() == "train1, seed 0: draw after 5 steps"


def test_strip_has_one_panel_per_game_lettered_with_its_outcome(kb_game):
    other = play_one(load_world("test1"), CONTROLLERS["idle"], CONTROLLERS["idle"], seed=2,
                     max_steps=7)
    fig = make_strip_figure([kb_game, other], ["generation 50: chapter-6 best\nbest_0050.evb",
                                               "generation 150: training-fittest"],
                            teams=(Team("x", True), Team("x", True)), title="run: strip")
    assert len(fig.axes) == 2
    assert fig.axes[0].get_title().split("\n") == [
        "(a) generation 50: chapter-6 best", "best_0050.evb", f"red won in {kb_game.steps} steps"]
    assert fig.axes[1].get_title().split("\n") == [
        "(b) generation 150: training-fittest", "draw after 7 steps"]
    assert _legend(fig)[:2] == ["red team: evolved network", "green team: evolved network"]
    with pytest.raises(ValueError, match="2 games for 1 panel titles"):
        make_strip_figure([kb_game, other], ["one"])


@pytest.fixture
def run_copy(tiny_run, tmp_path):
    """A copy of the tiny run, so chapter-6 best files written here stay here."""
    import shutil

    return Path(shutil.copytree(tiny_run, tmp_path / "run"))


def test_a_run_network_is_named_by_the_provenance_its_resolution_gave(run_copy):
    tiny_run = run_copy
    spec = parse_controller(str(tiny_run))
    gen, fittest = best_genome(tiny_run)
    net, used = spec.resolve_with_source()
    assert net.equals(fittest)
    label, evolved = describe_controller(spec, used)
    assert evolved and label.endswith(f"training-fittest of generation {gen} "
                                      f"({tiny_run / 'run.sqlite'})")
    assert describe_controller(spec) == (f"{tiny_run}: a network of the run", True)
    # a chapter-6 best file of the generation asked for is what the run stands for
    path = _best(tiny_run, 4)
    at4 = parse_controller(f"{tiny_run}@4")
    net4, used4 = at4.resolve_with_source()
    assert net4.equals(initial_network(np.random.default_rng(9)))
    assert describe_controller(at4, used4)[0] == (f"{tiny_run}@4: chapter-6 best of "
                                                  f"generation 4 ({path})")
    assert describe_controller(parse_controller("kb")) == \
        ("kb (knowledge-based, Table 6.1)", False)
    file_spec = parse_controller(str(path))
    assert describe_controller(file_spec)[0].endswith(
        "best_0004.evb: chapter-6 best of generation 4")


def _best(run, generation, seed=9):
    """A stand-in chapter-6 best file of ``generation`` (a network unlike the run's)."""
    path = best_file(run, generation)
    if not path.exists():
        path.parent.mkdir(exist_ok=True)
        save_networks(path, [initial_network(np.random.default_rng(seed))])
    return path


def test_generation_network_prefers_the_chapter6_best_file(run_copy):
    tiny_run = run_copy
    path = _best(tiny_run, 4)
    chosen = generation_network(tiny_run, 4)
    assert (chosen.kind, chosen.generation, chosen.path) == ("chapter-6 best", 4, path)
    assert chosen.network.equals(initial_network(np.random.default_rng(9)))
    fittest = generation_network(tiny_run, 2)
    assert (fittest.kind, fittest.path.name) == ("training-fittest", "run.sqlite")
    assert fittest.network.equals(best_genome(tiny_run, 2)[1])


def test_play_generations_draws_the_fig5_8_strip_from_one_start(run_copy, tmp_path):
    tiny_run = run_copy
    _best(tiny_run, 4)
    png = tmp_path / "strip.png"
    res = runner.invoke(app, ["play", str(tiny_run), "--generations", "2,4", "--world",
                              "test1", "--max-steps", "60", "--png", str(png), "--json"])
    assert res.exit_code == 0, res.output
    out = json.loads(res.stdout)
    assert [(g["generation"], g["network"]) for g in out["games"]] == \
        [(2, "training-fittest"), (4, "chapter-6 best")]
    assert out["placement"] == "out_of_sight" and png.read_bytes()[:4] == b"\x89PNG"
    # each panel is that generation's network against itself from the same start
    from evbots.simulation.sight import goal_unseen_placement

    world = load_world("test1")
    start = goal_unseen_placement(world, np.random.default_rng(0), turning=True)
    for g, row in zip((2, 4), out["games"], strict=True):
        net = generation_network(tiny_run, g).network
        game = play_one(world, net, net, seed=0, max_steps=60, placement=start)
        assert (row["steps"], row["winner"]) == (game.steps,
                                                 game.summary()["winner"])


@pytest.mark.parametrize(("args", "message"), [
    (["--generations", "2,x", "--png", "o.png"], "--generations: 'x' is not a generation"),
    (["--generations", "2"], "--generations draws a strip: give --png OUT.png"),
    (["--generations", ",".join(["1"] * 13), "--png", "o.png"], "1 to 12 generations, got 13"),
    (["--generations", "99", "--png", "o.png"], "no best genome for generation 99 "
                                                "(generations 0 .. 7 are recorded)"),
    (["--generations", "2", "--red", "kb", "--png", "o.png"], "--red: with --generations"),
    (["--placement", "near", "--generations", "2", "--png", "o.png"],
     "--placement: expected uniform, goal_unseen or out_of_sight"),
])
def test_play_strip_bad_input_is_one_line_and_status_2(tiny_run, tmp_path, args, message):
    args = [a.replace("o.png", str(tmp_path / "o.png")) for a in args]
    res = runner.invoke(app, ["play", str(tiny_run), *args])
    assert res.exit_code == 2, res.output
    assert message in res.stderr and len(res.stderr.splitlines()) == 1
    assert not (tmp_path / "o.png").exists()


def test_play_generations_without_a_run_is_refused():
    res = runner.invoke(app, ["play", "--generations", "2", "--png", "o.png"])
    assert res.exit_code == 2 and "a run directory and --generations go together" in res.stderr


def test_video_reports_each_frame_drawn_so_play_video_can_show_progress(tmp_path):
    from evbots.figures.game import game_video

    game = play_one(load_world("test1"), CONTROLLERS["kb"], CONTROLLERS["idle"], seed=2,
                    max_steps=9)
    calls = []
    game_video(game, tmp_path / "g.gif", every=2, progress=lambda d, n: calls.append((d, n)))
    n = len(range(0, game.record.poses.shape[1], 2))
    assert calls == [(k, n) for k in range(1, n + 1)]
    assert (tmp_path / "g.gif").stat().st_size > 0
