"""``evbots study run`` and ``evbots study report`` (dissertation 6.2, 7.3.1).

A typer sub-app mounted in ``cli/main.py`` as ``study``; further subcommands (e.g. a
league) are added to :data:`app` here.
"""

from __future__ import annotations

import json
from pathlib import Path

import typer

from evbots.cli import league_cmd
from evbots.cli.errors import disk_fault, fail, interrupted, user_errors
from evbots.cli.streams import stdout_to_stderr
from evbots.limits import MAX_RUNS_PER_CALL, MAX_WORKERS

__all__ = ["app", "run", "report"]

app = typer.Typer(help="Multi-seed studies: many runs per condition, statistics across "
                       "seeds.", no_args_is_help=True)


@app.command("run")
def run(
    design: str = typer.Argument(..., help="A design file (.toml) or a built-in design "
                                 "(nelson2003, quick)."),
    out: Path = typer.Option(..., "--out", help="Study directory (new, or one holding the "
                             "same design, to continue it)."),
    executor: str = typer.Option("local", "--executor", help="local (process pool), ray, "
                                 "or serial (this process)."),
    workers: int | None = typer.Option(None, "--workers", min=1, max=MAX_WORKERS,
                                       help="Units at once (default: cores / cluster CPUs)."),
    address: str | None = typer.Option(None, "--address", help="Ray cluster to join "
                                       "(default: start a local Ray)."),
    quiet: bool = typer.Option(False, "--quiet", help="No progress display."),
    json_out: bool = typer.Option(False, "--json", help="Print the final status as JSON."),
    precision: str | None = typer.Option(
        None, "--precision", help="exact or fast: the design's precision field for every "
        "run and evaluation (default: the design's, exact unless it says fast; "
        "docs/speed.md, \"Fast precision\")."),
    runs_per_call: int = typer.Option(
        1, "--runs-per-call", min=1, max=MAX_RUNS_PER_CALL, help="Runs a run unit "
        "advances together, each generation of all of them in one engine call where their "
        "games are compatible; the files are the same bytes whatever it is (docs/studies.md,"
        " \"Several runs per call\")."),
) -> None:
    """Run (or continue) every run, evaluation and Fig 6.4 tournament (each run's final
    best against its earlier bests in the last world) of a study; write STUDY.md at the
    end. A study directory of an older evbots is continued by its missing units alone."""
    from evbots.studies.design import resolve_design
    from evbots.studies.executors import make_executor
    from evbots.studies.run import run_study

    with user_errors():
        d = resolve_design(design)
        if precision is not None:
            if precision not in ("exact", "fast"):
                raise fail(f"--precision must be exact or fast, got {precision!r}")
            d = d.model_copy(update={"precision": precision})
        if out.exists() and not out.is_dir():
            raise fail(f"--out {out}: exists and is not a directory")
        try:
            with stdout_to_stderr(json_out), make_executor(executor, workers, address) as ex:
                status = run_study(d, out, ex, progress=not (quiet or json_out),
                                   log=None if json_out else typer.echo,
                                   runs_per_call=runs_per_call)
        except KeyboardInterrupt as exc:  # Ctrl-C or SIGTERM: the workers are stopped
            if (out / "design.toml").is_file():
                raise interrupted(exc, "every finished unit is saved. Continue with: "
                                       f"evbots study run {design} --out {out}") from None
            raise interrupted(exc, "the study had not started; nothing was written") \
                from None
        except Exception as exc:  # noqa: BLE001 - a full disk says how to go on
            from evbots.fileio import NotEnoughSpace

            what = disk_fault(exc)
            if what is None:
                raise
            if isinstance(exc, OSError) and exc.filename and \
                    not isinstance(exc, NotEnoughSpace):
                what += f" (writing {exc.filename})"
            raise fail(f"{out}: {what}; every finished unit is saved. Free some space, "
                       f"then continue with: evbots study run {design} --out {out}") \
                from None
    summary = {"out": str(out), "runs": status.runs, "runs_done": status.runs_done,
               "evaluations": status.evaluations,
               "evaluations_done": status.evaluations_done, "fig64": status.fig64,
               "fig64_done": status.fig64_done, "units": status.units,
               "generations_played": status.generations_played,
               "seconds": status.seconds, "complete": status.complete}
    if json_out:
        typer.echo(json.dumps(summary))
    else:
        typer.echo(f"{out}: {status.runs_done}/{status.runs} runs, "
                   f"{status.evaluations_done}/{status.evaluations} evaluations, "
                   f"{status.fig64_done}/{status.fig64} Fig 6.4 tournaments done in "
                   f"{status.seconds:.0f} s" + (f"; report {out / 'STUDY.md'}"
                                                 if status.complete else ""))


@app.command("report")
def report(
    directory: Path = typer.Argument(..., help="A study directory."),
    json_out: bool = typer.Option(False, "--json", help="Print the statistics as JSON."),
) -> None:
    """Statistics across seeds (bootstrap CIs, factor tests, Fig 6.2-6.4, the
    dissertation's claims answered); writes STUDY.md and figures."""
    from evbots.studies.report import write_report

    with user_errors():
        stats = write_report(directory, log=None if json_out else typer.echo)
    if json_out:
        typer.echo(json.dumps(stats))


# ``evbots study league DIR``: the study's bests on one rating scale (docs/league.md)
app.command("league")(league_cmd.study)
