"""Smoke tests of ``evbots net`` (new, info, draw, convert) and its error handling."""

from __future__ import annotations

import json

import numpy as np
from typer.testing import CliRunner

from evbots.cli.net_cmd import app
from evbots.networks.files import load_networks, save_population
from evbots.networks.initial import initial_network

runner = CliRunner()


def test_new_writes_a_table_5_2_network_reproducibly(tmp_path):
    a, b = tmp_path / "a.evnet", tmp_path / "b.evnet"
    assert runner.invoke(app, ["new", "--out", str(a), "--seed", "4"]).exit_code == 0
    assert runner.invoke(app, ["new", "--out", str(b), "--seed", "4"]).exit_code == 0
    (na,), (nb,) = load_networks(a), load_networks(b)
    assert na.equals(nb) and na.equals(initial_network(np.random.default_rng(4)))


def test_info_json_prints_the_counts(tmp_path):
    path = tmp_path / "n.json"
    assert runner.invoke(app, ["new", "--out", str(path), "--seed", "1"]).exit_code == 0
    res = runner.invoke(app, ["info", str(path), "--json"])
    assert res.exit_code == 0
    info = json.loads(res.output)
    (net,) = load_networks(path)
    assert (info["inputs"], info["internal"], info["outputs"]) == (150, 60, 2)
    assert info["connections"] == net.n_connections
    assert info["feedforward"] + info["feedback"] == info["connections"]
    assert info["types"] == {"input": 150, "sigmoid": 60, "linear": 2, "step": 0, "radial": 0,
                             "bounded": 0, "nearness": 0}
    assert runner.invoke(app, ["info", str(path)]).exit_code == 0


def test_draw_writes_a_png(tmp_path):
    path, png = tmp_path / "n.evnet", tmp_path / "n.png"
    runner.invoke(app, ["new", "--out", str(path), "--inputs", "20", "--internal", "8"])
    res = runner.invoke(app, ["draw", str(path), "--png", str(png)])
    assert res.exit_code == 0, res.output
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000


def test_convert_picks_one_network_of_a_population(tmp_path):
    rng = np.random.default_rng(2)
    nets = [initial_network(rng, n_inputs=5, n_internal=2) for _ in range(3)]
    pop, out = tmp_path / "pop.evnet", tmp_path / "one.json"
    save_population(pop, nets)
    res = runner.invoke(app, ["convert", str(pop), "--out", str(out), "--index", "2"])
    assert res.exit_code == 0
    assert load_networks(out)[0].equals(nets[2])


def test_bad_files_exit_2_with_one_line_and_no_traceback(tmp_path):
    bad = tmp_path / "bad.evnet"
    bad.write_bytes(b"PK\x03\x04 truncated")
    for args in (
        ["info", str(bad)],
        ["draw", str(bad), "--png", str(tmp_path / "x.png")],
        ["info", str(tmp_path / "missing.evnet")],
    ):
        res = runner.invoke(app, args)
        assert res.exit_code == 2
        assert res.exception is None or isinstance(res.exception, SystemExit)
        lines = res.output.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("error: ") and "Traceback" not in res.output
    assert not (tmp_path / "x.png").exists()
    good = tmp_path / "good.evnet"
    runner.invoke(app, ["new", "--out", str(good)])
    res = runner.invoke(app, ["info", str(good), "--index", "5"])
    assert res.exit_code == 2 and "no network 5" in res.output
