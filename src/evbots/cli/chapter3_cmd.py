"""``evbots imitate`` and ``evbots wander``: the chapter-3 experiments (docs/chapter3.md).

Thin layers over :func:`evbots.experiments.imitation.run_imitation` and
:func:`evbots.experiments.tactile.run_tactile`; bad values give one line on stderr and
exit status 2.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Literal

import typer

from evbots.cli.errors import fail, user_errors
from evbots.cli.progress import progress_bar
from evbots.limits import MAX_EPOCHS, MAX_POPULATION, MAX_SEED

__all__ = ["imitate", "wander"]


def _check_out(out: Path) -> None:
    if out.exists() and not out.is_dir():
        raise fail(f"--out {out}: exists and is not a folder")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise fail(f"--out {out}: cannot create the folder ({e.strerror or e})") from None


def imitate(
    out: Path = typer.Option(..., "--out", help="Folder for the figures, network and summary."),
    seed: int = typer.Option(
        0, "--seed", min=0, max=MAX_SEED, help="Run seed (all randomness derives from it)."
    ),
    epochs: int = typer.Option(
        200,
        "--epochs",
        min=0,
        max=MAX_EPOCHS,
        help="Training epochs (one mutation per example each).",
    ),
    json_out: bool = typer.Option(False, "--json", help="Print summary.json on stdout."),
    demos: Path | None = typer.Option(
        None,
        "--demos",
        help="Train on the human "
        "demonstrations in this folder (evbots serve) instead "
        "of the wanderer's record; writes OUT/trained.json.",
    ),
    hidden: int = typer.Option(
        8, "--hidden", min=1, max=200, help="Hidden neurons of the perceptron (with --demos)."
    ),
    acceptance: str = typer.Option(
        "example",
        "--acceptance",
        help="Keep a mutant if it lowers the error of the example "
        "presented (example, 3.1.3) or of the whole set (set); "
        "docs/chapter3.md.",
    ),
    quiet: bool = typer.Option(False, "--quiet", help="No progress bar."),
) -> None:
    """Imitation learning with laser range finders (dissertation 3.1, Fig 3.4).

    Records the rule-based wanderer for 50 steps in `maze`, trains a single-hidden-layer
    perceptron by greedy mutation (eq 3.5-3.7), then compares the rule-based, random and
    trained controllers in `empty`, `maze` and `aggregate`. With --demos, trains the same
    way on people's games (their robot's 150 inputs and their commands, 7.3.2) and writes
    a controller for every command (OUT/trained.json).
    """
    from evbots.experiments.imitation import CONTROLLERS, ImitationConfig, run_imitation

    if demos is not None:
        from evbots.experiments.demonstrations import imitate_demos

        if not demos.is_dir():
            raise fail(f"--demos {demos}: no such folder")
        _check_out(out)
        with (
            user_errors(),
            progress_bar(
                "imitate: training on the demonstrations", "epochs", enabled=not (json_out or quiet)
            ) as bar,
        ):
            summary = imitate_demos(
                demos, out, seed=seed, epochs=epochs, n_hidden=hidden, progress=bar
            )
        if json_out:
            typer.echo(json.dumps(summary))
            return
        errors = summary["training_error"]
        typer.echo(
            f"{summary['examples']} examples from {len(summary['demos'])} "
            f"demonstration(s): training error {errors[0]:.4g} -> {errors[-1]:.4g} "
            f"({summary['iterations']} iterations, {summary['accepted']} kept)"
        )
        typer.echo(f"wrote {summary['controller']}")
        return

    try:
        readings: dict[str, Literal["example", "set"]] = {"example": "example", "set": "set"}
        if acceptance not in readings:
            raise ValueError(f"--acceptance {acceptance}: must be 'example' or 'set'")
        config = ImitationConfig(seed=seed, epochs=epochs, acceptance=readings[acceptance])
    except ValueError as e:
        raise fail(str(e)) from None
    _check_out(out)
    with user_errors(), progress_bar("imitate", "", enabled=not (json_out or quiet)) as bar:
        summary = run_imitation(config, out, progress=bar)
    if json_out:
        typer.echo(json.dumps(summary))
        return
    errors = summary["training_error"]
    typer.echo(
        f"training error {errors[0]:.4g} -> {errors[-1]:.4g} "
        f"({summary['iterations']} iterations, {summary['accepted']} kept)"
    )
    worlds = list(summary["distance"]["rule_based"])
    typer.echo("distance travelled, mean ± s.d. (in): " + ", ".join(worlds))
    for c in CONTROLLERS:
        d = summary["distance"][c]
        cells = [f"{d[w]['mean']:7.0f} ± {d[w]['std']:4.0f}" for w in worlds]
        typer.echo(f"  {c:<10} " + "   ".join(cells))
    typer.echo(f"wrote {out} ({summary['seconds']['total']:.1f} s)")


def wander(
    out: Path = typer.Option(..., "--out", help="Folder for the figures, networks and summary."),
    generations: int = typer.Option(350, "--generations", min=1, help="Generations (3.2.3: 350)."),
    population: int = typer.Option(
        40, "--population", min=5, max=MAX_POPULATION, help="Population size n (3.2.3: 20 to 100)."
    ),
    seed: int = typer.Option(
        0, "--seed", min=0, max=MAX_SEED, help="Run seed (all randomness derives from it)."
    ),
    json_out: bool = typer.Option(
        False, "--json", help='Print {"fitness_best": [...], "best": PATH}.'
    ),
) -> None:
    """Tactile maze wandering with time-delay networks (dissertation 3.2, Fig 3.8-3.10).

    Evolves layered time-delay networks for robots with five whiskers (eq 3.11, 3.13-3.16)
    and runs the best controller for long in `maze`.
    """
    from evbots.experiments.tactile import TactileConfig, run_tactile

    try:
        config = TactileConfig(seed=seed, generations=generations, population=population)
    except ValueError as e:
        raise fail(str(e)) from None
    _check_out(out)

    def progress(g: int, best: float) -> None:
        if not json_out and (g % 50 == 0 or g == generations - 1):
            typer.echo(f"generation {g:4d}: best fitness {best:7.2f}", err=True)

    with user_errors():
        summary = run_tactile(config, out, progress=progress)
    if json_out:
        typer.echo(json.dumps({"fitness_best": summary["fitness_best"], "best": summary["best"]}))
        return
    w = summary["wandering"]
    typer.echo(
        f"best controller: {summary['best']} (validation fitness "
        f"{summary['best_validation_fitness']:.2f})"
    )
    typer.echo(
        f"{w['robots']} robots × {w['steps']} steps in {config.world}: mean distance "
        f"{w['distance_mean']:.0f} in, blocked {100 * w['blocked_fraction']:.1f} % of "
        f"steps, immobilised {100 * w['immobilised_fraction']:.0f} %"
    )
    typer.echo(f"wrote {out} ({summary['seconds']['total']:.1f} s)")
