"""``evbots best`` and ``evbots sweep`` (docs/evaluation.md; dissertation 6.1, 6.3)."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from evbots.cli.errors import check_writable, fail, refuse_existing, user_errors
from evbots.cli.progress import progress_bar
from evbots.limits import MAX_PAIRS, MAX_STEPS, MAX_TOURNAMENTS


def best(
    run_dir: Path = typer.Argument(..., help="A run directory."),
    generation: int | None = typer.Option(None, "--generation",
                                          help="A snapshot generation (default: current)."),
    out: Path | None = typer.Option(None, "--out", help="Genome file to write (default "
                                    "RUN/best/best_GEN.evb)."),
    tournaments: int = typer.Option(30, "--tournaments", min=1, max=MAX_TOURNAMENTS,
                                    help="Intra-population tournaments in test3."),
    json_out: bool = typer.Option(False, "--json", help="Print the selection as JSON."),
    force: bool = typer.Option(False, "--force", help="Overwrite an existing --out file."),
    quiet: bool = typer.Option(False, "--quiet", help="No progress bar."),
) -> None:
    """Pick the best individual by 30 intra-population tournaments in test3 (seed 31415)."""
    from evbots.evaluation.best import best_of_run
    from evbots.evaluation.controller_spec import best_file
    from evbots.networks.files import save_networks

    if not (run_dir / "config.json").is_file():
        raise fail(f"{run_dir}: not a run directory (no config.json)")
    refuse_existing(out, force)
    # the file is written after minutes of games: a folder it cannot go into fails first
    check_writable(out or run_dir / "best" / "best.evb", "--out" if out else "RUN/best")
    with user_errors(), progress_bar("best: intra-population tournaments in test3",
                                     "tournaments", enabled=not (json_out or quiet)) as report:
        gen, genome, sel = best_of_run(run_dir, generation, tournaments=tournaments,
                                       progress=report)
    path = out or best_file(run_dir, gen)
    path.parent.mkdir(parents=True, exist_ok=True)
    save_networks(path, [genome])
    summary = {"run": str(run_dir), "generation": gen, "index": sel.index,
               "wins": int(sel.wins[sel.index]), "games": sel.games_per_individual,
               "wins_all": sel.wins.tolist(), "genome": str(path)}
    if json_out:
        typer.echo(json.dumps(summary))
    else:
        typer.echo(f"generation {gen}: individual {sel.index} won {summary['wins']} of "
                   f"{sel.games_per_individual} games; written to {path}")


def sweep(
    run_dir: Path = typer.Argument(..., help="A run directory."),
    against: str = typer.Option("kb", "--against", help="Opponent of Fig 6.3."),
    pairs: int = typer.Option(120, "--pairs", min=1, max=MAX_PAIRS,
                              help="Positions per world (x2 games)."),
    max_steps: int = typer.Option(400, "--max-steps", min=1, max=MAX_STEPS),
    tournaments: int = typer.Option(30, "--tournaments", min=1, max=MAX_TOURNAMENTS,
                                    help="Best-selection tournaments per generation."),
    json_out: bool = typer.Option(False, "--json", help="Print the sweep as JSON."),
    quiet: bool = typer.Option(False, "--quiet", help="No progress bar."),
) -> None:
    """Fig 6.3 (best of generations 50, 150, ... against kb in the test worlds) and Fig 6.4
    (final best against earlier bests in test3); writes RUN/sweep/*.json."""
    from evbots.evaluation.sweep import sweep_run

    if not (run_dir / "config.json").is_file():
        raise fail(f"{run_dir}: not a run directory (no config.json)")
    with user_errors(), progress_bar("sweep: best selections, then Fig 6.3-6.4 games",
                                     "games", enabled=not (json_out or quiet)) as report:
        result = sweep_run(run_dir, against=against, pairs=pairs, max_steps=max_steps,
                           best_tournaments=tournaments,
                           log=None if json_out else typer.echo, progress=report)
    if json_out:
        typer.echo(json.dumps(result))
