"""A progress bar with elapsed time and ETA for long commands (on stderr).

    with progress_bar(3, "evaluating", enabled=True) as advance:
        for world in worlds:
            ...
            advance(world)   # one step done; the label names what just finished
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterator


@contextlib.contextmanager
def progress_bar(total: int, description: str, enabled: bool = True
                 ) -> Iterator[Callable[[str], None]]:
    """A rich bar (done/total, elapsed, remaining) on stderr; a no-op when not enabled."""
    if not enabled:
        yield lambda label="": None
        return
    from rich.console import Console
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    with Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                  TextColumn("elapsed"), TimeElapsedColumn(), TextColumn("ETA"),
                  TimeRemainingColumn(), console=Console(stderr=True),
                  transient=True) as bar:
        task = bar.add_task(description, total=total)

        def advance(label: str = "") -> None:
            bar.update(task, advance=1,
                       description=f"{description} ({label} done)" if label else description)

        yield advance
