"""Imitation from human demonstrations (7.3.2, 3.1.3): ``evbots imitate --demos`` trains a
network that is an ordinary controller; bad demonstrations and ``serve`` arguments give
one line and exit 2."""

from __future__ import annotations

import json

import numpy as np
from typer.testing import CliRunner

from evbots.cli.main import app
from evbots.experiments.demonstrations import FORMAT, read_demo

runner = CliRunner()


def _demo(folder, steps=30, seed=0):
    """A demonstration as the server writes it, with commands that depend on the inputs
    (turn towards the side where the wall is farther), so there is something to learn."""
    rng = np.random.default_rng(seed)
    folder.mkdir(parents=True, exist_ok=True)
    lines = [{"type": "header", "format": FORMAT, "world": "test3", "seed": seed,
              "max_steps": steps, "robot": 0, "team": "red", "teammate": "kb",
              "opponent": "kb", "started": "2026-01-01T00:00:00Z"}]
    for t in range(steps):
        x = rng.uniform(0.05, 1.0, 150)
        turn = float(np.clip(4 * (x[:15].mean() - x[15:30].mean()), -1, 1))
        lines.append({"type": "step", "t": t, "inputs": x.tolist(),
                      "command": [1.0 - max(turn, 0), 1.0 + min(turn, 0)]})
    lines.append({"type": "outcome", "winner": None, "steps": steps, "result": "draw"})
    path = folder / f"demo-{seed}.jsonl"
    path.write_text("".join(json.dumps(x) + "\n" for x in lines))
    return path


def test_imitate_demos_trains_a_controller_that_loads_and_plays(tmp_path):
    from evbots.evaluation.controller_spec import load_controller
    from evbots.game.single import play_one
    from evbots.networks.genome import Network
    from evbots.worlds import load_world

    demos = tmp_path / "demos"
    _demo(demos, seed=0)
    _demo(demos, seed=1)
    out = tmp_path / "out"
    r = runner.invoke(app, ["imitate", "--demos", str(demos), "--out", str(out),
                            "--epochs", "3", "--json"])
    assert r.exit_code == 0, r.output
    summary = json.loads(r.stdout)
    assert summary["examples"] == 60 and summary["demos"] == ["demo-0.jsonl", "demo-1.jsonl"]
    errors = summary["training_error"]
    assert len(errors) == 4 and errors[-1] < errors[0]
    net = load_controller(str(out / "trained.json"))
    assert isinstance(net, Network) and net.n_inputs == 150 and len(net.outputs) == 2
    game = play_one(load_world("test1"), net, load_controller("kb"), seed=1,
                    max_steps=30)
    assert 1 <= game.steps <= 30


def test_imitate_refuses_bad_demonstrations_in_one_line(tmp_path):
    demos = tmp_path / "demos"
    path = _demo(demos, steps=3)
    text = path.read_text().splitlines()
    step = json.loads(text[1])
    step["inputs"] = step["inputs"][:10]
    path.write_text("\n".join([text[0], json.dumps(step)] + text[2:]) + "\n")
    r = runner.invoke(app, ["imitate", "--demos", str(demos), "--out", str(tmp_path / "o")])
    assert r.exit_code == 2
    assert r.stderr.strip().count("\n") == 0 and "150 inputs" in r.stderr
    assert "demo-0.jsonl:2" in r.stderr
    r = runner.invoke(app, ["imitate", "--demos", str(tmp_path / "none"), "--out",
                            str(tmp_path / "o2")])
    assert r.exit_code == 2 and "no such folder" in r.stderr
    assert not (tmp_path / "o2").exists()


def test_read_demo_keeps_an_unfinished_game(tmp_path):
    path = _demo(tmp_path, steps=4)
    lines = path.read_text().splitlines()[:-1]
    path.write_text("\n".join(lines) + "\n")
    demo = read_demo(path)
    assert demo.outcome is None and demo.inputs.shape == (4, 150)


def test_serve_refuses_missing_folders_and_bad_controllers(tmp_path):
    r = runner.invoke(app, ["serve", str(tmp_path / "nope")])
    assert r.exit_code == 2 and "no such folder" in r.stderr
    r = runner.invoke(app, ["serve", str(tmp_path)])
    assert r.exit_code == 2 and "neither a run" in r.stderr
    r = runner.invoke(app, ["serve", "--controller", "zzz"])
    assert r.exit_code == 2 and "unknown controller" in r.stderr


def test_serve_binds_loopback_by_default():
    import inspect

    from evbots.cli.serve_cmd import serve

    assert inspect.signature(serve).parameters["host"].default.default == "127.0.0.1"
