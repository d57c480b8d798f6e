"""The one builder of rich progress bars: every live bar of evbots is made here.

Three displays use it: the long commands' bar (:func:`evbots.cli.progress.progress_bar`:
done/total in a unit, on stderr, gone when the work ends), a run's bar
(:class:`evbots.evolution.reporters.ProgressReporter`: generation, world, wins,
seconds/generation) and a study's display (``evbots.studies.run``: generations,
evaluations, Fig 6.4 games). They share the layout: the task's description, the bar,
done/total, what the caller adds, elapsed time, the time remaining.

``rich`` is imported only when a bar is built, so that importing this module (and the
modules above it) costs nothing when no bar is drawn.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

__all__ = ["rich_progress"]


def rich_progress(fields: Sequence[str] = (), *, bold: bool = False,
                  elapsed_label: bool = True, console: Any = None,
                  transient: bool = False, refresh_per_second: float = 10) -> Any:
    """A (not yet started) ``rich.progress.Progress`` with the columns of evbots' bars.

    Columns, left to right: the task's description (bold with ``bold``), the bar,
    done/total, one text column per entry of ``fields`` (rich templates such as
    ``"{task.fields[world]}"``), the label ``elapsed`` (unless ``elapsed_label`` is
    False), the elapsed time, the label ``ETA`` and the time remaining.

    Args:
        fields: the caller's own text columns, between done/total and the times.
        bold: draw the description in bold.
        elapsed_label: write ``elapsed`` before the elapsed time.
        console: the rich console to draw on (None: rich's default, stdout).
        transient: clear the bar when it stops.
        refresh_per_second: redraws per second (rich's default is 10).
    """
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    description = "[bold]{task.description}" if bold else "{task.description}"
    columns: list[Any] = [TextColumn(description), BarColumn(), MofNCompleteColumn()]
    columns += [TextColumn(f) for f in fields]
    columns += [TextColumn("elapsed")] if elapsed_label else []
    columns += [TimeElapsedColumn(), TextColumn("ETA"), TimeRemainingColumn()]
    return Progress(*columns, console=console, transient=transient,
                    refresh_per_second=refresh_per_second)
