"""``evbots evaluate``: the chapter-6 evaluation tournament (docs/evaluation.md; dissertation 6.1).

``evbots evaluate CTRL [--against CTRL] [--worlds test1,test2,test3] [--pairs 120]
[--seed 1] [--max-steps 400] [--json]`` plays, in each world, ``pairs`` seeded initial
positions twice with the colours swapped, and reports CTRL's wins, losses and draws with
Wilson 95 % intervals. ``--json`` prints ``{"worlds": {"test1": {...}, ...}}`` (the record
of :func:`evbots.evaluation.stats.outcome_record`). User errors (bad controller specs,
missing files, unknown worlds, bad values) print one line on stderr and exit with 2.
"""

from __future__ import annotations

import json

import typer

from evbots.cli.controller_help import CTRL_HELP, announce_network
from evbots.cli.errors import fail
from evbots.cli.progress import progress_bar
from evbots.cli.tasks_cmd import TASK_HELP, check_task, played_task
from evbots.limits import MAX_PAIRS, MAX_SEED, MAX_STEPS


def evaluate(
    ctrl: str = typer.Argument(..., help="Controller: " + CTRL_HELP),
    against: str = typer.Option("kb", "--against", help="The opponent (same forms)."),
    worlds: str = typer.Option("test1,test2,test3", "--worlds",
                               help="Comma-separated world names or files."),
    pairs: int = typer.Option(120, "--pairs", help="Initial positions per world; each is "
                              f"played twice, colours swapped (1 .. {MAX_PAIRS})."),
    seed: int = typer.Option(1, "--seed", help="Seed of the initial positions."),
    max_steps: int = typer.Option(400, "--max-steps", help="Time limit of a game "
                                  f"(steps, 1 .. {MAX_STEPS})."),
    json_out: bool = typer.Option(False, "--json", help="Print the result as JSON."),
    fittest: bool = typer.Option(False, "--fittest", help="A run directory given as a "
                                 "controller stands for its training-fittest network (as "
                                 "RUN:fittest), not its chapter-6 best."),
    quiet: bool = typer.Option(False, "--quiet", help="No progress bar."),
    precision: str = typer.Option("exact", "--precision", help="exact (the default: "
                                  "bit for bit the reference's numbers) or fast (float32 "
                                  "networks, fast-math kernels; docs/speed.md, \"Fast "
                                  "precision\"); a fast result records it."),
    task: str | None = typer.Option(None, "--task", help=TASK_HELP + " Default: the task "
                                    "of the run directories among the controllers, else "
                                    "ctf; a result of another task than ctf records it."),
) -> None:
    """Play CTRL against another controller in the test worlds (240 games each)."""
    from evbots.controllers.errors import ControllerError
    from evbots.evaluation.tournament import evaluate as run_evaluation
    from evbots.game.types import GameOptions, is_precision
    from evbots.worlds import PlacementError, WorldError

    names = tuple(w.strip() for w in worlds.split(",") if w.strip())
    if not names:
        raise fail("--worlds: no world given")
    if pairs < 1:
        raise fail(f"--pairs must be >= 1, got {pairs}")
    if pairs > MAX_PAIRS:
        raise fail(f"--pairs must be <= {MAX_PAIRS} (docs/limits.md), got {pairs}")
    if max_steps < 1:
        raise fail(f"--max-steps must be >= 1, got {max_steps}")
    if max_steps > MAX_STEPS:
        raise fail(f"--max-steps must be <= {MAX_STEPS} (docs/limits.md), got {max_steps}")
    if not 0 <= seed <= MAX_SEED:
        raise fail(f"--seed must be 0 .. {MAX_SEED}, got {seed}")
    if not is_precision(precision):
        raise fail(f"--precision must be exact or fast, got {precision!r}")
    if task is not None:
        check_task(task)
    try:
        from evbots.evaluation.controller_spec import parse_controller
        from evbots.tasks import get_task

        ctrl_spec, against_spec = (parse_controller(ctrl, fittest),
                                    parse_controller(against, fittest))
        task = played_task(task, ctrl_spec, against_spec)
        n_in = get_task(task).n_inputs()
        ctrl_obj = ctrl_spec.resolve(announce=announce_network(), n_inputs=n_in)
        against_obj = against_spec.resolve(announce=announce_network("against "),
                                           n_inputs=n_in)
        with progress_bar(f"evaluate: {2 * pairs} games in each of {', '.join(names)}",
                          "games", enabled=not (quiet or json_out)) as bar:
            report = run_evaluation(ctrl_obj, against_obj, worlds=names, pairs=pairs,
                                    seed=seed, max_steps=max_steps, progress=bar,
                                    options=GameOptions(precision=precision, task=task))
        if precision != "exact":  # an exact report is what it was before the option
            report = {"precision": precision, **report}
        if task != "ctf":  # so is a ctf report
            report = {"task": task, **report}
    except (ControllerError, WorldError, PlacementError, ValueError) as exc:
        raise fail(str(exc).splitlines()[0] if str(exc) else type(exc).__name__) from None
    if json_out:
        typer.echo(json.dumps(report))
        return
    from rich.console import Console
    from rich.table import Table

    table = Table(title=f"{ctrl_spec.label} against {against_spec.label} "
                        f"({2 * pairs} games per world, seed {seed}"
                        + (f", task {task}" if task != "ctf" else "")
                        + (f", {precision} precision)" if precision != "exact" else ")"))
    for col in ("world", "games", "wins", "losses", "draws", "wins 95 % CI",
                "losses 95 % CI"):
        table.add_column(col)
    for name, r in report["worlds"].items():
        table.add_row(name, str(r["games"]), str(r["wins"]), str(r["losses"]), str(r["draws"]),
                      "{:.2f}-{:.2f}".format(*r["wins_ci95"]),
                      "{:.2f}-{:.2f}".format(*r["losses_ci95"]))
    Console(width=120).print(table)
