"""Every command's help names every registered controller (docs/controllers.md): the
help's names are the registry's, so a new registry entry cannot be missing from it."""

from __future__ import annotations

import re

import pytest
from typer.testing import CliRunner

from evbots.cli.controller_help import CONTROLLER_NAMES, CTRL_HELP
from evbots.cli.main import app
from evbots.controllers.registry import CONTROLLERS

runner = CliRunner()


def _help_text(args: list[str]) -> str:
    res = runner.invoke(app, [*args, "--help"], env={"COLUMNS": "200"})
    assert res.exit_code == 0, res.output
    return " ".join(re.sub(r"[│╭╮╰╯─]", " ", res.output).split())


def test_the_helps_names_are_the_registrys_in_its_order():
    assert CONTROLLER_NAMES == tuple(CONTROLLERS)
    assert CTRL_HELP.startswith(", ".join(CONTROLLERS) + "; a network file")


@pytest.mark.parametrize("args", [["evaluate"], ["play"], ["diagnose"], ["drive"],
                                  ["league", "add"], ["serve"]])
def test_every_commands_help_names_every_registered_controller(args):
    text = _help_text(args)
    assert ", ".join(CONTROLLERS) in text
    assert {"sound-homer", "forager", "flocker"} <= set(CONTROLLERS)
