"""``evbots evolve``, ``evbots resume`` and ``evbots runs show`` (Table 5.3, docs/evolution.md).

Thin wrappers over :mod:`evbots.evolution` with the real game engine
(:func:`evbots.game.engine.play_games`, imported lazily). Register them in ``cli/main.py``::

    app.command("evolve")(evolve_cmd.evolve)
    app.command("resume")(evolve_cmd.resume)
    app.add_typer(evolve_cmd.runs_app, name="runs")

Every user error (bad preset, config file, seed, run directory, world) prints one line on
stderr and exits with status 2; nothing existing is ever overwritten.
"""

from __future__ import annotations

import contextlib
import json
from collections.abc import Iterator
from pathlib import Path

import typer

from evbots.cli.errors import disk_fault, fail, interrupted, user_errors
from evbots.cli.tasks_cmd import TASK_HELP, check_task

__all__ = ["evolve", "resume", "runs_show", "runs_export", "runs_app", "SHOW_COLUMNS"]

runs_app = typer.Typer(help="Inspect evolution runs.", no_args_is_help=True)

#: Columns of the ``runs show`` table (``--json`` prints every column).
SHOW_COLUMNS = ("generation", "world", "fitness_best", "fitness_mean", "fitness_worst", "wins",
                "wins_rolling", "mode2_share", "oor_share", "blocked_share",
                "sensor_dependence", "neurons_mean", "connections_mean",
                "distinct_lineages", "seconds")


def _engine():
    from evbots.game.engine import play_games

    return play_games


def evolve(
    preset: str | None = typer.Option(
        None, "--preset", help="Condition of Table 5.3: population1 … population4 (the "
        "default design, docs/evolution.md: the stall input of task ctf-stall, three "
        "tournaments a generation), populationK-sees (the design before it: task ctf, one "
        "tournament), populationK-bounded (an earlier choice: s "
        "counts immobilised robots, uniform starts) or populationK-nelson2003 (Table 5.2 "
        "read literally: linear output units as well); default population4, or the preset "
        "named in --config."),
    generations: int | None = typer.Option(
        None, "--generations", min=1, help="Stop after this many generations in total "
        "(default: the config's generations, 450); written into the run's config.json."),
    seed: int | None = typer.Option(None, "--seed", help="Run seed (overrides the config; "
                                    "0 .. 2^63 - 1, checked with the config)."),
    out: Path = typer.Option(..., "--out", help="New (or empty) run directory."),
    config: Path | None = typer.Option(
        None, "--config", help="JSON or TOML config file; its keys override the preset."),
    quiet: bool = typer.Option(False, "--quiet", help="No progress bar."),
    precision: str | None = typer.Option(
        None, "--precision", help="exact (float64, bit for bit the reference's numbers; "
        "the default) or fast (float32 networks and fast-math kernels: deterministic on "
        "one machine, not across processors; docs/speed.md, \"Fast precision\"); "
        "overrides the config's simulation.precision and is written into config.json."),
    task: str | None = typer.Option(
        None, "--task", help=TASK_HELP + " Overrides the config's task; config.json "
        "records a task other than ctf."),
) -> None:
    """Evolve a population (docs/evolution.md): writes config.json, run.sqlite, checkpoints."""
    from evbots.evolution.config import config_from_dict, load_config
    from evbots.evolution.config import preset as _preset
    from evbots.evolution.run import evolve as run_evolve

    with _run_faults(out):
        if config is not None:
            cfg = load_config(config, base=preset)
        else:
            cfg = _preset(preset or "population4")
        if seed is not None:
            cfg = config_from_dict({**cfg.to_json(), "seed": seed}, source="--seed")
        if precision is not None:
            data = cfg.to_json()
            data["simulation"] = {**data["simulation"], "precision": precision}
            cfg = config_from_dict(data, source="--precision")
        if task is not None:
            cfg = config_from_dict({**cfg.to_json(), "task": check_task(task)},
                                   source="--task")
        with user_errors():
            run_evolve(cfg, out, _engine(), generations, quiet=quiet)


def resume(
    run_dir: Path = typer.Argument(..., help="A run directory written by evbots evolve."),
    generations: int | None = typer.Option(
        None, "--generations", min=1, help="Continue to this many generations in total "
        "(default: the run's configured generations)."),
    quiet: bool = typer.Option(False, "--quiet", help="No progress bar."),
    discard_later: bool = typer.Option(
        False, "--discard-later", help="If run.sqlite holds generations after the "
        "checkpoint's, delete them and replay them (refused without this flag)."),
) -> None:
    """Continue a run from its last checkpoint, exactly as if it had never stopped."""
    from evbots.evolution.run import resume as run_resume

    with _run_faults(run_dir):
        with user_errors():
            run_resume(run_dir, _engine(), generations, quiet=quiet,
                       discard_later=discard_later)


@contextlib.contextmanager
def _run_faults(run_dir: Path) -> Iterator[None]:
    """What ``evolve`` and ``resume`` say when a run stops: a bad config or run in one
    line, Ctrl-C or SIGTERM with how to continue, a full disk with where and how to go on
    (other errors pass)."""
    from evbots.evolution.config import ConfigError
    from evbots.evolution.run_dir import RunError

    try:
        yield
    except (ConfigError, RunError) as exc:
        raise fail(str(exc)) from None
    except KeyboardInterrupt as exc:
        raise _interrupted(run_dir, exc) from None
    except Exception as exc:  # noqa: BLE001 - a full disk says how to go on; others pass
        full = _disk_full(run_dir, exc)
        if full is None:
            raise
        raise full from None


def _interrupted(run_dir: Path, exc: KeyboardInterrupt) -> typer.Exit:
    """Ctrl-C (exit 130) or SIGTERM (exit 143): every finished generation is saved; say
    how to continue."""
    from evbots.evolution.checkpoint import CHECKPOINT_NAME

    if (run_dir / CHECKPOINT_NAME).is_file() or (run_dir / "config.json").is_file():
        return interrupted(exc, "every finished generation is saved. Continue with: "
                                f"evbots resume {run_dir}")
    return interrupted(exc, "the run had not started; nothing was written")


def _disk_full(run_dir: Path, exc: Exception) -> typer.Exit | None:
    """A full or failing disk while a run writes, or too little room for its next
    checkpoint (checked at the start and before every checkpoint): one line naming the
    run and how to go on (the writes are atomic, so every finished generation is intact);
    None for any other exception (the command's guard deals with it)."""
    from evbots.fileio import NotEnoughSpace

    what = disk_fault(exc)
    if what is None:
        return None
    if isinstance(exc, OSError) and exc.filename and not isinstance(exc, NotEnoughSpace):
        what += f" (writing {exc.filename})"
    if (run_dir / "config.json").is_file():
        return fail(f"{run_dir}: {what}; every finished generation is saved. Free some "
                    f"space, then continue with: evbots resume {run_dir}")
    return fail(f"{run_dir}: {what}; the run had not started. Free some space and run the "
                "command again")


def _generation_records(run_dir: Path) -> list[dict]:
    from evbots.evolution.run_dir import RunError, load_run_config
    from evbots.evolution.rundb import DB_NAME, RunDB

    load_run_config(run_dir)
    if not (run_dir / DB_NAME).is_file():
        raise RunError(f"{run_dir}: no {DB_NAME} (the run has not played a generation)")
    with RunDB(run_dir / DB_NAME) as db:
        return db.generations()


@runs_app.command("show")
def runs_show(
    run_dir: Path = typer.Argument(..., help="A run directory."),
    json_out: bool = typer.Option(False, "--json", help="Print one JSON record per generation "
                                  "(a JSON list, every column)."),
    last: int | None = typer.Option(None, "--last", min=1,
                                    help="Only the last N generations."),
) -> None:
    """Show a run's per-generation records (docs/evolution.md, "Runs")."""
    with user_errors():
        records = _generation_records(run_dir)
    if last is not None:
        records = records[-last:]
    if json_out:
        typer.echo(json.dumps(records))
        return
    from rich.console import Console
    from rich.table import Table

    table = Table(title=str(run_dir))
    for col in SHOW_COLUMNS:
        table.add_column(col, justify="left" if col == "world" else "right")
    for rec in records:
        table.add_row(*(f"{rec[c]:.3g}" if isinstance(rec[c], float)
                        else "-" if rec[c] is None else str(rec[c]) for c in SHOW_COLUMNS))
    Console(width=240).print(table)


@runs_app.command("export")
def runs_export(
    run_dir: Path = typer.Argument(..., help="A run directory."),
    csv_out: Path | None = typer.Option(None, "--csv", help="Write the per-generation "
                                        "records to this CSV file (every column)."),
    parquet_out: Path | None = typer.Option(None, "--parquet", help="Write them as Parquet "
                                            "(needs the parquet extra: pip install "
                                            "'evbots[parquet]')."),
    force: bool = typer.Option(False, "--force", help="Overwrite an existing output file."),
) -> None:
    """Export a run's per-generation records for pandas, R or a spreadsheet."""
    import csv
    import io

    from evbots.cli.errors import refuse_existing
    from evbots.fileio import atomic_write

    if csv_out is None and parquet_out is None:
        raise fail("give --csv FILE (or --parquet FILE)")
    refuse_existing(csv_out, force, "--csv")
    refuse_existing(parquet_out, force, "--parquet")
    if parquet_out is not None:  # before anything is read or written
        try:
            import pyarrow as pa
            import pyarrow.parquet as pq
        except ImportError:
            raise fail("--parquet needs the parquet extra (pip install 'evbots[parquet]', "
                       "i.e. pyarrow); --csv needs nothing") from None
    with user_errors():
        records = _generation_records(run_dir)
    for rec in records:
        rec["mutations"] = json.dumps(rec["mutations"], sort_keys=True)
    columns = list(records[0]) if records else list(SHOW_COLUMNS)
    if parquet_out is not None:
        sink = pa.BufferOutputStream()
        pq.write_table(pa.Table.from_pylist(records), sink)
        atomic_write(parquet_out, sink.getvalue().to_pybytes())
        typer.echo(f"wrote {parquet_out}: {len(records)} generations")
    if csv_out is not None:
        buf = io.StringIO()
        writer = csv.DictWriter(buf, fieldnames=columns, lineterminator="\n")
        writer.writeheader()
        writer.writerows(records)
        atomic_write(csv_out, buf.getvalue().encode())
        typer.echo(f"wrote {csv_out}: {len(records)} generations, {len(columns)} columns")
