"""The ``evbots`` command (a thin layer over the Python API).

Every command module lives beside this one; this file only mounts them. User errors
(bad files, fields or values) print one line on stderr and exit with status 2.
"""

from __future__ import annotations

import typer

from evbots.cli import (
    bench_cmd,
    best_cmd,
    chapter3_cmd,
    demo_cmd,
    drive_cmd,
    evaluate_cmd,
    evolve_cmd,
    league_cmd,
    net_cmd,
    play_cmd,
    plot_cmd,
    reproduce_cmd,
    sense_cmd,
    vision_cmd,
    world_cmd,
)
from evbots.cli.errors import register_user_error
from evbots.controllers.errors import ControllerError
from evbots.evolution.config import ConfigError
from evbots.evolution.run import RunError
from evbots.networks.genome import NetworkError
from evbots.simulation.scene import SceneError
from evbots.worlds import PlacementError, WorldError

register_user_error(WorldError, PlacementError, ControllerError, RunError, ConfigError,
                    NetworkError, SceneError)

app = typer.Typer(help="evbots: evolve robot teams that play Capture the Flag (Nelson 2003).",
                  no_args_is_help=True, pretty_exceptions_enable=False, add_completion=False)
app.command("worlds")(world_cmd.worlds)
app.add_typer(world_cmd.app, name="world")
app.command("sense")(sense_cmd.sense)
app.add_typer(net_cmd.app, name="net")
app.command("evolve")(evolve_cmd.evolve)
app.command("resume")(evolve_cmd.resume)
app.add_typer(evolve_cmd.runs_app, name="runs")
app.command("play")(play_cmd.play)
app.command("evaluate")(evaluate_cmd.evaluate)
app.command("best")(best_cmd.best)
app.command("plot")(plot_cmd.plot)
app.command("sweep")(best_cmd.sweep)
app.command("imitate")(chapter3_cmd.imitate)
app.command("wander")(chapter3_cmd.wander)
app.add_typer(vision_cmd.app, name="vision")
app.command("drive")(drive_cmd.drive)
app.command("reproduce")(reproduce_cmd.reproduce)
app.command("demo")(demo_cmd.demo)
app.command("bench")(bench_cmd.bench)
app.add_typer(league_cmd.app, name="league")


def main() -> None:
    """Console-script entry point."""
    app(prog_name="evbots")


if __name__ == "__main__":
    main()
