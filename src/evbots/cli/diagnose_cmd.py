"""``evbots diagnose``: does a controller see, stay in range, avoid walls? (docs/diagnostics.md;
dissertation 7.3.1).

``evbots diagnose CTRL [--world test3] [--games 240 | --pairs 120] [--seed 1]
[--against kb-table] [--blind-from 0] [--max-steps 400] [--json]`` plays CTRL's games
sighted and blind (the same positions and seeds) and prints the record of
:func:`evbots.evaluation.diagnose.diagnose`. User errors (unknown controller or world, a
value out of range) print one line on stderr and exit with 2.
"""

from __future__ import annotations

import json

import typer
from rich.console import Console
from rich.table import Table

from evbots.cli.controller_help import CTRL_HELP, announce_network
from evbots.cli.errors import fail
from evbots.cli.tasks_cmd import TASK_HELP, check_task, played_task
from evbots.limits import MAX_SEED, MAX_STEPS


def diagnose(
    ctrl: str = typer.Argument(..., help="Controller: " + CTRL_HELP),
    world: str = typer.Option("test3", "--world", help="World name or file."),
    games: int = typer.Option(240, "--games", help="Games per condition (sighted, blind); "
                              "positions shared by colour-swapped pairs."),
    pairs: int = typer.Option(0, "--pairs", help="Positions, each played twice "
                              "with the colours swapped (games = 2 x pairs; instead of "
                              "--games)."),
    seed: int = typer.Option(1, "--seed", min=0, max=MAX_SEED,
                             help="Seed of the positions and game seeds."),
    against: str = typer.Option("kb-table", "--against", help="The opponent (same forms)."),
    blind_from: int = typer.Option(0, "--blind-from", min=0, max=MAX_STEPS,
                                   help="First step at which the blind games' CTRL sees "
                                   "nothing."),
    max_steps: int = typer.Option(400, "--max-steps", min=1, max=MAX_STEPS,
                                  help="Time limit of a game (steps)."),
    json_out: bool = typer.Option(False, "--json", help="Print the result as JSON."),
    fittest: bool = typer.Option(False, "--fittest", help="A run directory given as a "
                                 "controller stands for its training-fittest network (as "
                                 "RUN:fittest), not its chapter-6 best."),
    task: str | None = typer.Option(None, "--task", help=TASK_HELP + " Default: the task "
                                    "of the run directories among the controllers, else "
                                    "ctf."),
) -> None:
    """Out-of-range and blocked shares, sensor dependence, homing and coverage of both teams,
    and sighted against blind games."""
    from evbots.controllers.errors import ControllerError
    from evbots.evaluation.diagnose import MAX_GAMES
    from evbots.evaluation.diagnose import diagnose as run_diagnose
    from evbots.worlds import PlacementError, WorldError

    if pairs < 0:
        raise fail(f"--pairs must be >= 1, got {pairs}")
    if pairs:
        games = 2 * pairs
    if not 1 <= games <= MAX_GAMES:
        raise fail(f"--games must be between 1 and {MAX_GAMES} (--pairs half that), got "
                   f"{games}")
    if seed < 0:
        raise fail(f"--seed must be >= 0, got {seed}")
    if max_steps < 1:
        raise fail(f"--max-steps must be >= 1, got {max_steps}")
    if blind_from < 0:
        raise fail(f"--blind-from must be >= 0, got {blind_from}")
    if task is not None:
        check_task(task)
    try:
        from evbots.evaluation.controller_spec import parse_controller
        from evbots.game.types import GameOptions
        from evbots.tasks import get_task

        ctrl_spec, against_spec = (parse_controller(ctrl, fittest),
                                    parse_controller(against, fittest))
        task = played_task(task, ctrl_spec, against_spec)
        n_in = get_task(task).n_inputs()
        report = run_diagnose(ctrl_spec.resolve(announce=announce_network(), n_inputs=n_in),
                              against_spec.resolve(announce=announce_network("against "),
                                                   n_inputs=n_in),
                              world=world,
                              games=games, seed=seed, max_steps=max_steps,
                              blind_from=blind_from, options=GameOptions(task=task))
    except (ControllerError, WorldError, PlacementError, ValueError) as exc:
        raise fail(str(exc).splitlines()[0] if str(exc) else type(exc).__name__) from None
    report["controller"], report["against"] = ctrl_spec.label, against_spec.label
    if task != "ctf":  # a ctf report is what it was before the option
        report["task"] = task
    if json_out:
        typer.echo(json.dumps(report))
        return
    table = Table(title=f"{ctrl_spec.label} against {against_spec.label} in {world} "
                        f"({games} games each, seed {seed})")
    table.add_column("measure")
    table.add_column("value")
    for key in ("out_of_range_share", "max_abs_command", "blocked_share",
                "sensor_dependence"):
        table.add_row(key, f"{report[key]:.4g}")
    opp = report["opponent"]
    for key in ("blocked_share", "homing_steps", "coverage_100"):
        table.add_row(f"{key} (CTRL / opponent)",
                      f"{_fmt(report[key])} / {_fmt(opp[key])}")
    by = report["blocked_by"]
    table.add_row("blocked by wall / teammate / opponent / goal (CTRL; opponent)",
                  "; ".join(" / ".join(f"{by[side][k]:.3g}" for k in
                                       ("wall", "teammate", "opponent", "goal"))
                            for side in ("controller", "opponent")))
    for cond in ("sighted", "blind"):
        r = report[cond]
        table.add_row(f"{cond} wins / losses / draws", f"{r['wins']} / {r['losses']} / "
                      f"{r['draws']}")
    Console(width=120).print(table)


def _fmt(v: float | None) -> str:
    return "-" if v is None else f"{v:.4g}"
