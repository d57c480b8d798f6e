"""The ``evbots`` command (a thin layer over the Python API).

Every command module lives beside this one; this file only mounts them. User errors
(bad files, fields or values) print one line on stderr and exit with status 2.
"""

from __future__ import annotations

import signal
import sys
import threading


def _interrupted_at_start(signum: int, frame: object) -> None:
    sys.stderr.write("interrupted (during start-up)\n")
    sys.exit(130)


# a function's own attribute (read by cli.errors), which the checker does not follow
_interrupted_at_start.evbots_start_up = True  # type: ignore[attr-defined]


# Ctrl-C while the modules below load is one line, not a traceback; the previous handler
# is restored once they are loaded. (They are light: the commands import NumPy, Numba and
# the rest when they run, inside cli.errors.guard, which makes Ctrl-C one line there.)
_MAIN_THREAD = threading.current_thread() is threading.main_thread()
_previous_sigint = signal.signal(signal.SIGINT, _interrupted_at_start) if _MAIN_THREAD else None

import typer  # noqa: E402

from evbots.cli import (  # noqa: E402
    bench_cmd,
    best_cmd,
    chapter3_cmd,
    demo_cmd,
    diagnose_cmd,
    drive_cmd,
    evaluate_cmd,
    evolve_cmd,
    league_cmd,
    net_cmd,
    play_cmd,
    plot_cmd,
    reproduce_cmd,
    sense_cmd,
    serve_cmd,
    study_cmd,
    tasks_cmd,
    vision_cmd,
    world_cmd,
)
from evbots.cli.errors import OneLineErrorsGroup, guard_app, stops_not_lost  # noqa: E402

app = typer.Typer(help="evbots: evolve robot teams that play Capture the Flag (Nelson 2003).",
                  no_args_is_help=True, pretty_exceptions_enable=False, add_completion=False,
                  cls=OneLineErrorsGroup)
app.command("worlds")(world_cmd.worlds)
app.command("tasks")(tasks_cmd.tasks)
app.add_typer(world_cmd.app, name="world")
app.command("sense")(sense_cmd.sense)
app.add_typer(net_cmd.app, name="net")
app.command("evolve")(evolve_cmd.evolve)
app.command("resume")(evolve_cmd.resume)
app.add_typer(evolve_cmd.runs_app, name="runs")
app.command("play")(play_cmd.play)
app.command("evaluate")(evaluate_cmd.evaluate)
app.command("best")(best_cmd.best)
app.command("diagnose")(diagnose_cmd.diagnose)
app.command("plot")(plot_cmd.plot)
app.command("sweep")(best_cmd.sweep)
app.command("imitate")(chapter3_cmd.imitate)
app.command("wander")(chapter3_cmd.wander)
app.add_typer(vision_cmd.app, name="vision")
app.command("drive")(drive_cmd.drive)
app.add_typer(study_cmd.app, name="study")
app.command("reproduce")(reproduce_cmd.reproduce)
app.command("demo")(demo_cmd.demo)
app.command("bench")(bench_cmd.bench)
app.add_typer(league_cmd.app, name="league")
app.command("serve")(serve_cmd.serve)


def _version(value: bool) -> None:
    if value:
        from evbots import __version__

        typer.echo(f"evbots {__version__}")
        raise typer.Exit()


@app.callback()
def _root(version: bool = typer.Option(False, "--version", callback=_version, is_eager=True,
                                       help="Print the version and exit.")) -> None:
    """evbots: evolve robot teams that play Capture the Flag (Nelson 2003)."""


guard_app(app)
if _MAIN_THREAD:
    signal.signal(signal.SIGINT, _previous_sigint)


def main() -> None:
    """Console-script entry point."""
    if _MAIN_THREAD:  # Ctrl-C is one line until the command starts (cli.errors.guard)
        signal.signal(signal.SIGINT, _interrupted_at_start)
        sys.unraisablehook = stops_not_lost(sys.unraisablehook)  # nor lost in a callback
    app(prog_name="evbots")


if __name__ == "__main__":
    main()
