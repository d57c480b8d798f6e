"""``evbots reproduce``: chapters 5 and 6 of the dissertation, as a multi-seed study.

A front end on ``evbots study run nelson2003`` (see ``docs/studies.md``).
"""

from __future__ import annotations

import json
from pathlib import Path

import typer

from evbots.cli.errors import fail, user_errors
from evbots.limits import MAX_WORKERS


def reproduce(
    out: Path = typer.Option(..., "--out", help="Study directory (new, or a previous "
                             "reproduction with the same seeds to continue)."),
    seeds: int | None = typer.Option(None, "--seeds", min=1, max=1000,
                                     help="Seeds per condition (default 10; --quick: 2)."),
    quick: bool = typer.Option(False, "--quick", help="The small 'quick' design (for "
                               "tests; its numbers mean nothing)."),
    executor: str = typer.Option("local", "--executor", help="local, ray or serial."),
    workers: int | None = typer.Option(None, "--workers", min=1, max=MAX_WORKERS,
                                       help="Units at once (default: cores)."),
    address: str | None = typer.Option(None, "--address", help="Ray cluster to join."),
    json_out: bool = typer.Option(False, "--json", help="Print the statistics as JSON."),
) -> None:
    """Evolve the four populations of Table 5.3 from many seeds (the nelson2003 study
    design), evaluate their bests against kb and kb-table (Fig 6.2-6.3), play each run's
    final best against its earlier bests in test3 (Fig 6.4), and write STUDY.md with
    across-seed statistics and the dissertation's claims answered."""
    from evbots.studies.executors import make_executor
    from evbots.studies.reproduce import reproduce as run

    if out.exists() and not out.is_dir():
        raise fail(f"--out {out}: exists and is not a directory")
    with user_errors():
        with make_executor(executor, workers, address) as ex:
            stats = run(out, seeds=seeds, quick=quick, executor=ex, progress=not json_out,
                        log=None if json_out else typer.echo)
    if json_out:
        typer.echo(json.dumps(stats))
