"""Networks whose input count is not the robot's 150 are refused when they are resolved
(issue 12: the compiled kernel would read past the input array)."""

from __future__ import annotations

import numpy as np
import pytest
from typer.testing import CliRunner

from evbots.cli.main import app
from evbots.controllers.errors import ControllerError
from evbots.evaluation.controller_spec import ROBOT_INPUTS, parse_controller
from evbots.game.single import play_one
from evbots.networks.files import save_networks
from evbots.networks.initial import initial_network
from evbots.worlds import load_world

runner = CliRunner()


@pytest.mark.parametrize("n_inputs", [149, 151, 3])
def test_network_file_with_wrong_input_count_is_refused_naming_the_file(tmp_path, n_inputs):
    path = tmp_path / f"net{n_inputs}.evb"
    save_networks(path, [initial_network(np.random.default_rng(0), n_inputs=n_inputs,
                                         n_internal=2)])
    with pytest.raises(ControllerError, match=f"{path}.*{n_inputs} inputs.*150"):
        parse_controller(str(path)).resolve()
    for cmd in (["play", "--red", str(path), "--green", "kb", "--max-steps", "5"],
                ["evaluate", str(path), "--against", "kb", "--pairs", "1", "--max-steps", "3"]):
        res = runner.invoke(app, cmd)
        assert res.exit_code == 2, res.output
        lines = res.output.strip().splitlines()
        assert len(lines) == 1 and str(path) in lines[0] and "Traceback" not in res.output


def test_network_with_150_inputs_resolves(tmp_path) -> None:
    path = tmp_path / "ok.evb"
    save_networks(path, [initial_network(np.random.default_rng(0), n_internal=2)])
    assert parse_controller(str(path)).resolve().n_inputs == ROBOT_INPUTS == 150


def test_engine_refuses_a_network_with_the_wrong_input_count_passed_directly() -> None:
    net = initial_network(np.random.default_rng(1), n_inputs=149, n_internal=2)
    with pytest.raises(ValueError, match="149 inputs"):
        play_one(load_world("test1"), net, initial_network(np.random.default_rng(2)),
                 seed=0, max_steps=3)
