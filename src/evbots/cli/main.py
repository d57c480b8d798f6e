"""The ``evbots`` command (a thin layer over the Python API)."""

from __future__ import annotations

import sys

import typer

from evbots.cli import bench_cmd, net_cmd, play_cmd, world_cmd
from evbots.cli.errors import register_user_error
from evbots.controllers.errors import ControllerError
from evbots.worlds import PlacementError, WorldError

register_user_error(WorldError, PlacementError, ControllerError)

app = typer.Typer(help="evbots: evolve robot teams that play Capture the Flag (Nelson 2003).",
                  no_args_is_help=True, pretty_exceptions_enable=False, add_completion=False)
app.command("worlds")(world_cmd.worlds)
app.add_typer(world_cmd.app, name="world")
app.add_typer(net_cmd.app, name="net")
app.command("bench")(bench_cmd.bench)
app.command("play")(play_cmd.play)


def main() -> None:
    """Console-script entry point."""
    app(prog_name="evbots")


if __name__ == "__main__":
    main()
    sys.exit(0)
