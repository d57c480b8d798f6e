"""The progress bar of long commands: done/total, elapsed time and ETA, on stderr.

One helper for every long command (``best``, ``evaluate``, ``sweep``, ``imitate``,
``bench``, ...). The work reports itself: the Python API's functions take a
``progress(done, total)`` callback in their own unit (games played, tournaments played,
epochs trained, sections run), and the bar shows what the work reported, never a timer::

    with progress_bar("best: test3 tournaments", "tournaments", enabled=not json_out) as report:
        best_of_run(run, progress=report)        # calls report(done, total)

``report(done, total, phase)`` with a new ``phase`` starts the bar afresh under that
name (the ETA of a phase is its own); ``report(done, total, now="name")`` names what is
running without restarting the bar. The bar is drawn only on a terminal: with
``enabled=False`` (``--json``, ``--quiet``) or when stderr is not a terminal (a pipe, a
file, a test), nothing is printed at all.
"""

from __future__ import annotations

import contextlib
import sys
from collections.abc import Callable, Iterator

from evbots.progress import rich_progress

__all__ = ["Report", "progress_bar", "on_terminal"]

#: ``report(done, total, phase="", now="")``: ``done`` of ``total`` units of work finished.
Report = Callable[..., None]


def on_terminal() -> bool:
    """Whether stderr is an interactive terminal (where a live bar makes sense)."""
    try:
        return sys.stderr.isatty()
    except (AttributeError, ValueError):
        return False


def _silent(done: int, total: int | None = None, phase: str = "", now: str = "") -> None:
    return None


@contextlib.contextmanager
def progress_bar(description: str, unit: str = "", enabled: bool = True,
                 force: bool = False) -> Iterator[Report]:
    """A rich bar (done/total ``unit``, elapsed, ETA) on stderr while the block runs.

    Args:
        description: what is being done (the bar's label).
        unit: the unit of ``done`` and ``total`` (games, tournaments, epochs), shown
            after the count.
        enabled: False for ``--json`` or ``--quiet``: no bar.
        force: draw even when stderr is not a terminal (tests of the bar itself).

    Yields:
        ``report(done, total, phase="", now="")``; a no-op when the bar is not drawn.
    """
    if not enabled or not (force or on_terminal()):
        yield _silent
        return
    from rich.console import Console

    console = Console(stderr=True, force_terminal=True if force else None)
    with rich_progress([unit], console=console, transient=True,
                       refresh_per_second=4) as bar:
        task = bar.add_task(description, total=None)
        current = {"phase": ""}

        def report(done: int, total: int | None = None, phase: str = "",
                   now: str = "") -> None:
            label = f"{description}: {phase}" if phase else description
            if phase != current["phase"]:
                current["phase"] = phase
                bar.reset(task, total=total, completed=0, description=label)
            bar.update(task, completed=done, total=total,
                       description=f"{label} ({now})" if now else label)

        yield report
