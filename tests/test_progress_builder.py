"""The one progress-bar builder (evbots.progress, issue 28) draws each of evbots' three
bars exactly as they were drawn when each caller wrote its own columns."""

from __future__ import annotations

import io

from rich.console import Console
from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    TextColumn,
    TimeElapsedColumn,
    TimeRemainingColumn,
)

from evbots.progress import rich_progress


def _drawn(progress: Progress, **fields) -> str:
    """The bar's text with one task 3 of 12 done (no clock: frozen at time 0)."""
    progress.get_time = lambda: 0.0
    task = progress.add_task("evolve", total=12, completed=3, **fields)
    progress.update(task, completed=3)
    console = Console(file=io.StringIO(), width=120, color_system=None)
    console.print(progress.make_tasks_table(progress.tasks))
    return console.file.getvalue()


def _times() -> list:
    return [TimeElapsedColumn(), TextColumn("ETA"), TimeRemainingColumn()]


def test_the_command_bar_has_its_unit_and_the_elapsed_label():
    old = Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                   TextColumn("games"), TextColumn("elapsed"), *_times())
    new = rich_progress(["games"], transient=True, refresh_per_second=4)
    assert _drawn(new) == _drawn(old)
    assert "3/12" in _drawn(new) and "games elapsed" in _drawn(new)
    assert new.live.transient and new.live.refresh_per_second == 4


def test_the_run_bar_shows_world_wins_and_speed_in_bold():
    fields = dict(world="test3", wins="5 (avg 4.2)", speed="0.40 s/gen")
    old = Progress(TextColumn("[bold]{task.description}"), BarColumn(),
                   MofNCompleteColumn(), TextColumn("{task.fields[world]}"),
                   TextColumn("wins {task.fields[wins]}"), TextColumn("{task.fields[speed]}"),
                   TextColumn("elapsed"), *_times())
    new = rich_progress(["{task.fields[world]}", "wins {task.fields[wins]}",
                         "{task.fields[speed]}"], bold=True)
    assert _drawn(new, **fields) == _drawn(old, **fields)
    assert "wins 5 (avg 4.2)" in _drawn(new, **fields)
    assert not new.live.transient and new.live.refresh_per_second == 10


def test_the_study_display_has_no_elapsed_label():
    old = Progress(TextColumn("[bold]{task.description}"), BarColumn(),
                   MofNCompleteColumn(), TextColumn("{task.fields[info]}"), *_times())
    new = rich_progress(["{task.fields[info]}"], bold=True, elapsed_label=False)
    assert _drawn(new, info="runs 1/4") == _drawn(old, info="runs 1/4")
    assert "elapsed" not in _drawn(new, info="runs 1/4")
