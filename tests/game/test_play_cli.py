"""``evbots play`` (dissertation 5.1, issue 4/5): one game, JSON, drawings, bad input."""

from __future__ import annotations

import json

import numpy as np
from typer.testing import CliRunner

from evbots.cli.main import app
from evbots.networks.files import save_networks
from evbots.networks.initial import initial_network

runner = CliRunner()


def test_play_json_reports_winner_and_steps_and_is_deterministic():
    args = ["play", "--world", "test1", "--red", "kb", "--green", "idle", "--seed", "2",
            "--max-steps", "300", "--json"]
    a = runner.invoke(app, args)
    b = runner.invoke(app, args)
    assert a.exit_code == 0, a.output
    data = json.loads(a.stdout)
    assert data == json.loads(b.stdout)
    assert data["winner"] in ("red", "green", None) and 1 <= data["steps"] <= 300
    # kb against a robot that never moves, in the empty world: kb reaches the goal.
    assert data["winner"] == "red"
    assert data["teams"]["green"]["displacement"] == 0.0


def test_play_idle_against_idle_is_a_draw_at_the_limit():
    res = runner.invoke(app, ["play", "--world", "train1", "--red", "idle", "--green", "idle",
                              "--max-steps", "25", "--json"])
    assert res.exit_code == 0
    data = json.loads(res.stdout)
    assert data["winner"] is None and data["steps"] == 25


def test_play_a_genome_file_and_draw_png_and_gif(tmp_path):
    genome = tmp_path / "net.evb"
    save_networks(genome, [initial_network(np.random.default_rng(0))])
    png, gif = tmp_path / "game.png", tmp_path / "game.gif"
    res = runner.invoke(app, ["play", "--world", "train2", "--red", str(genome), "--green",
                              "random", "--max-steps", "15", "--png", str(png), "--video",
                              str(gif), "--json"])
    assert res.exit_code == 0, res.output
    assert png.read_bytes()[:4] == b"\x89PNG" and gif.read_bytes()[:3] == b"GIF"


def test_play_bad_controller_and_bad_world_exit_2_with_one_line(tmp_path):
    res = runner.invoke(app, ["play", "--red", "nosuch", "--green", "kb"])
    assert res.exit_code == 2 and "unknown controller 'nosuch'" in res.stderr
    assert res.stderr.strip().count("\n") == 0
    res = runner.invoke(app, ["play", "--world", "nowhere", "--red", "kb", "--green", "kb"])
    assert res.exit_code == 2 and "nowhere" in res.stderr
    res = runner.invoke(app, ["play", "--red", "kb", "--green", "kb", "--video",
                              str(tmp_path / "v.avi")])
    assert res.exit_code == 2 and ".gif or .mp4" in res.stderr
