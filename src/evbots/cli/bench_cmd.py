"""``evbots bench``: reference against compiled engine speed (docs/speed.md)."""

from __future__ import annotations

import json

import typer

from evbots.cli.errors import fail
from evbots.cli.progress import progress_bar


def bench(
    json_out: bool = typer.Option(False, "--json", help="Print the report as JSON."),
    quiet: bool = typer.Option(False, "--quiet", help="No progress bar."),
    only: str = typer.Option("", "--only",
                             help="Comma-separated sections (sim, network, generation, "
                                  "options, precision, evaluation, study, league, "
                                  "envs); default all (docs/speed.md)."),
    precision: str = typer.Option("exact", "--precision", help="The engine's precision in "
                                  "the generation and evaluation sections: exact (default) "
                                  "or fast; the precision section measures both, "
                                  "alternately (docs/speed.md, \"Fast precision\")."),
) -> None:
    """Benchmark sensing, motion, networks, a generation (and what noise and activity-based
    protection add to it), an evaluation tournament and the vector environment."""
    from evbots.bench import SECTIONS, run_bench

    sections = tuple(s for s in only.split(",") if s) or tuple(SECTIONS)
    unknown = [s for s in sections if s not in SECTIONS]
    if unknown:
        raise fail(f"--only: unknown section {unknown[0]!r} (known: {', '.join(SECTIONS)})")
    if precision not in ("exact", "fast"):
        raise fail(f"--precision must be exact or fast, got {precision!r}")
    with progress_bar("bench", "sections", enabled=not (json_out or quiet)) as bar:
        report = run_bench(sections, progress=lambda done, n, name: bar(done, n, now=name),
                           precision=precision)
    for warning in report["warnings"] if json_out else ():
        typer.echo(f"warning: {warning}", err=True)
    if json_out:
        typer.echo(json.dumps(report, indent=2))
        return
    from evbots.cli.summary import print_bench

    print_bench(report)
