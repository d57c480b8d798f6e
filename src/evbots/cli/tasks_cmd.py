"""``evbots tasks``: the tasks a game can be played for and their parameters
(dissertation 7.3.3; docs/tasks.md), and the ``--task`` option the commands share."""

from __future__ import annotations

import json
from typing import TYPE_CHECKING

import typer

from evbots.cli.errors import fail

if TYPE_CHECKING:
    from evbots.evaluation.controller_spec import ControllerSpec

__all__ = ["TASK_HELP", "check_task", "played_task", "tasks"]

#: Help of every command's ``--task`` option.
TASK_HELP = ("The task played (docs/tasks.md; `evbots tasks` lists them): ctf (Capture the "
             "Flag), sound (homing on sound, dissertation 7.3.3: networks "
             "with 154 inputs), forage (group foraging, 7.3.3: networks with 180 inputs), "
             "flock (flocking, 7.3.3), ctf-stall (Capture the Flag with a stall input, "
             "evbots' own, the default design's: networks with 151 inputs) or ctf-trail "
             "(ctf-stall with a trail memory, evbots' own: networks with 154 inputs).")


def check_task(name: str, flag: str = "--task") -> str:
    """``name`` if it names a task, else one line (exit 2) naming the known ones."""
    from evbots.tasks import TaskError, get_task

    try:
        return get_task(name).name
    except TaskError as exc:
        raise fail(f"{flag}: {exc}") from None


def played_task(task: str | None, *specs: ControllerSpec) -> str:
    """The task a command plays: ``--task`` when given; else that of the run directories
    among the controller specs (:class:`evbots.evaluation.controller_spec.ControllerSpec`;
    a run's networks play the task it evolved on, docs/tasks.md), which must agree; else
    ``ctf``. One line (exit 2) for an unknown task, an unreadable run or two runs of
    different tasks."""
    if task is not None:
        return check_task(task)
    from evbots.evolution.run_dir import RunError, load_run_config

    found: dict[str, str] = {}
    for spec in specs:
        if spec.kind == "run" and spec.path is not None:
            try:
                found[spec.text] = load_run_config(spec.path).task
            except RunError as exc:
                raise fail(str(exc)) from None
    if len(set(found.values())) > 1:
        raise fail("--task: the runs play different tasks ("
                   + ", ".join(f"{k}: {v}" for k, v in found.items()) + "); give --task")
    return next(iter(found.values()), "ctf")


def tasks(json_out: bool = typer.Option(False, "--json", help="Print the tasks as JSON.")
          ) -> None:
    """List the tasks and their parameters (docs/tasks.md)."""
    from evbots.tasks import TASKS

    if json_out:
        typer.echo(json.dumps({name: {"title": t.title, "cites": t.cites,
                                      "parameters": {p.name: p.value for p in t.parameters()}}
                               for name, t in TASKS.items()}))
        return
    from rich.console import Console
    from rich.table import Table

    table = Table(title="tasks (docs/tasks.md)")
    for col in ("task", "parameter", "value", "meaning"):
        table.add_column(col)
    for name, t in TASKS.items():
        table.add_row(name, "", "", f"{t.title} ({t.cites})")
        for p in t.parameters():
            table.add_row("", p.name, f"{p.value:g} {p.unit}".strip()
                          if isinstance(p.value, float) else str(p.value), p.doc)
    Console(width=120).print(table)
