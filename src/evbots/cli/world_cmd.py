"""``evbots worlds`` and ``evbots world show`` (docs/worlds.md)."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from evbots.cli.errors import user_errors

app = typer.Typer(help="Inspect worlds.", no_args_is_help=True)


def worlds() -> None:
    """List the built-in worlds with their sizes."""
    from rich.console import Console
    from rich.table import Table

    from evbots.worlds import BUILTIN_WORLDS, builtin_description, load_world

    table = Table(title="built-in worlds (cell size 1 in)")
    for col in ("name", "width (in)", "height (in)", "free %", "description"):
        table.add_column(col)
    for name in BUILTIN_WORLDS:
        w = load_world(name)
        free = 100.0 * (~w.walls).mean()
        table.add_row(name, f"{w.width:g}", f"{w.height:g}", f"{free:.0f}",
                      builtin_description(name))
    Console(width=160).print(table)


@app.command("show")
def show(world: str = typer.Argument(..., help="A built-in world name or a world file."),
         png: Path | None = typer.Option(None, "--png", help="Draw the world to this PNG."),
         json_out: bool = typer.Option(False, "--json", help="Print the world as JSON.")) -> None:
    """Draw a world (--png) or print it as JSON (--json)."""
    from evbots.worlds import load_world

    with user_errors():
        w = load_world(world)
    if png is not None:
        from evbots.figures.style import world_figure

        world_figure(w, png)
    if json_out:
        typer.echo(json.dumps(w.to_json()))
    if png is None and not json_out:
        typer.echo("\n".join(w.rows()[:: max(1, w.height_cells // 36)]))
