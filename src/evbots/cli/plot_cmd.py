"""``evbots plot DIR --out FIGDIR``: every figure of a run (docs/figures.md, Fig 5.1-5.5, 6.1-6.4).

Prints the files written, one per line, on stdout; figures the run has no data for are
listed as ``skipped: FILE: reason`` on stderr. A directory that is not a run, or an output
folder that cannot be made, gives one line on stderr and exit status 2.
"""

from __future__ import annotations

from pathlib import Path

import typer

__all__ = ["plot"]


def plot(
    run_dir: Path = typer.Argument(..., help="Run directory (config.json, run.sqlite)."),
    out: Path = typer.Option(..., "--out", "-o", help="Folder to write the PNG files into."),
    proportions: bool = typer.Option(
        False, "--proportions", help="Bar figures as shares of the games, not counts."),
    only: str = typer.Option(
        "", "--only", help="Comma-separated figures to draw (default all): training, "
        "network_size, diagnostics, best_network, training_worlds, worlds, test_worlds, "
        "populations, sweep, final."),
) -> None:
    """Draw a run's figures: training curves (Fig 5.2-5.5), per-generation diagnostics
    (7.3.1), world thumbnails (Fig 5.1, 6.1),
    its best network, and the bars of Fig 6.2-6.4 when sweep/*.json exist."""
    from evbots.evolution.run_dir import RunError
    from evbots.figures.run_figures import FIGURE_FILES, plot_run

    keys = [k.strip() for k in only.split(",") if k.strip()] or None
    unknown = sorted(set(keys or ()) - set(FIGURE_FILES))
    if unknown:
        typer.echo(f"error: --only: unknown figure(s) {', '.join(unknown)}; known: "
                   f"{', '.join(FIGURE_FILES)}", err=True)
        raise typer.Exit(2)
    skipped: list[str] = []
    try:
        written = plot_run(run_dir, out, proportions=proportions, only=keys, skipped=skipped)
    except RunError as exc:
        typer.echo(f"error: {exc}", err=True)
        raise typer.Exit(2) from None
    except OSError as exc:
        typer.echo(f"error: {out}: cannot write figures ({exc.strerror or exc})", err=True)
        raise typer.Exit(2) from None
    for path in written:
        typer.echo(str(path))
    for note in skipped:
        typer.echo(f"skipped: {note}", err=True)
