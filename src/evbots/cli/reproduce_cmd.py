"""``evbots reproduce``: chapters 5 and 6 of the dissertation, end to end."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from evbots.cli.errors import fail, user_errors


def reproduce(
    out: Path = typer.Option(..., "--out", help="Output directory (new, or a previous "
                             "reproduction to continue)."),
    quick: bool = typer.Option(False, "--quick", help="A scaled-down version (for tests)."),
    workers: int = typer.Option(2, "--workers", min=1, help="Evolutions run at once."),
    json_out: bool = typer.Option(False, "--json", help="Print the summary as JSON."),
) -> None:
    """Evolve the four populations, pick bests, run Fig 6.2-6.4, write REPORT.md."""
    from dataclasses import replace

    from evbots.study import StudyPlan
    from evbots.study import reproduce as run

    if out.exists() and not out.is_dir():
        raise fail(f"--out {out}: exists and is not a directory")
    plan = StudyPlan.quick() if quick else StudyPlan()
    plan = replace(plan, workers=workers)
    with user_errors():
        summary = run(out, plan, log=(lambda s: None) if json_out else typer.echo)
    if json_out:
        typer.echo(json.dumps(summary, default=str))
