"""Every command's help names every registered controller, read from the registry
(docs/controllers.md), so a new registry entry cannot be missing from it."""

from __future__ import annotations

import re

import pytest
from typer.testing import CliRunner

from evbots.cli.controller_help import CTRL_HELP, registered_names
from evbots.cli.main import app
from evbots.controllers.registry import CONTROLLERS

runner = CliRunner()


def _help_text(args: list[str]) -> str:
    res = runner.invoke(app, [*args, "--help"], env={"COLUMNS": "200"})
    assert res.exit_code == 0, res.output
    return " ".join(re.sub(r"[│╭╮╰╯─]", " ", res.output).split())


def test_the_names_read_from_the_source_are_the_registrys_in_its_order():
    assert registered_names() == tuple(CONTROLLERS)
    assert CTRL_HELP.startswith(", ".join(CONTROLLERS) + "; a network file")


@pytest.mark.parametrize("args", [["evaluate"], ["play"], ["diagnose"], ["drive"],
                                  ["league", "add"], ["serve"]])
def test_every_commands_help_names_every_registered_controller(args):
    text = _help_text(args)
    assert ", ".join(CONTROLLERS) in text
    assert {"sound-homer", "forager", "flocker"} <= set(CONTROLLERS)


def test_a_new_registry_entry_is_in_the_list(tmp_path):
    source = tmp_path / "registry.py"
    source.write_text('CONTROLLERS: dict[str, int] = {"kb": 1, "idle": 4, "newbie": 11}\n')
    assert registered_names(source) == ("kb", "idle", "newbie")


def test_a_registry_without_the_dict_literal_is_a_clear_error(tmp_path):
    source = tmp_path / "registry.py"
    source.write_text("CONTROLLERS = dict(kb=1)\n")
    with pytest.raises(LookupError, match="no CONTROLLERS"):
        registered_names(source)
