"""``evbots serve``: the local browser app (runs, replays, human play; 7.3.2)."""

from __future__ import annotations

from pathlib import Path

import typer

from evbots.cli.controller_help import CTRL_HELP
from evbots.cli.errors import fail

__all__ = ["serve"]


def serve(
    folders: list[Path] = typer.Argument(None, help="Run folders (config.json and run.sqlite) "
                                         "or study folders (design.toml) to show."),
    host: str = typer.Option("127.0.0.1", "--host", help="Address to bind (loopback unless "
                             "you say otherwise)."),
    port: int = typer.Option(8765, "--port", min=1, max=65535, help="Port."),
    demos: Path = typer.Option(Path("demos"), "--demos", help="Folder for human games' "
                               "demonstrations and results (never inside a run)."),
    controller: list[str] = typer.Option(None, "--controller", help="Extra controller spec "
                                         "to offer, repeatable: " + CTRL_HELP),
) -> None:
    """Serve the browser app: training curves updating live, replays of any game, and
    games against evolved controllers driven from the keyboard, recorded as
    demonstrations for `evbots imitate --demos`."""
    from evbots.cli.errors import user_errors
    from evbots.controllers.spec import parse_controller

    folders = list(folders or [])
    for f in folders:
        if not f.is_dir():
            raise fail(f"{f}: no such folder")
    if demos.exists() and not demos.is_dir():
        raise fail(f"--demos {demos}: exists and is not a folder")
    specs = list(controller or [])
    with user_errors():
        for s in specs:
            parse_controller(s)
    import uvicorn

    from evbots.web.app import create_app

    try:
        app = create_app(folders, demos, specs)
    except ValueError as exc:
        raise fail(str(exc)) from None
    typer.echo(f"evbots serve: http://{host}:{port}/ ({len(folders)} folder(s); "
               f"demonstrations in {demos})", err=True)
    uvicorn.run(app, host=host, port=port, log_level="warning")
