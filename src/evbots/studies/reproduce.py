"""``evbots reproduce``: chapters 5 and 6 of the dissertation as a multi-seed study.

A thin front end on the built-in ``nelson2003`` design (:mod:`evbots.studies.design`):
the four populations of Table 5.3, each evolved from ``seeds`` seeds for 450 generations
(every condition of one seed starts from the same initial population, 5.3.3), the best
of generations 50, 150, ... 450 selected by 30 intra-population tournaments in ``test3``
(6.1) and played 240 games against ``kb`` and ``kb-table`` in each test world (Fig 6.2,
6.3), the best of generation 450 played 240 games in ``test3`` against each earlier best
of its run (Fig 6.4), then ``STUDY.md`` setting every across-seed result beside the
dissertation's single-seed one.
``quick=True`` uses the small ``quick`` design instead (its numbers mean nothing; for
tests and demos).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from evbots.studies.design import builtin_design
from evbots.studies.executors import Executor
from evbots.studies.report import write_report
from evbots.studies.run import run_study

__all__ = ["reproduce", "DEFAULT_SEEDS"]

DEFAULT_SEEDS = 10


def reproduce(out: str | Path, seeds: int | None = None, quick: bool = False,
              executor: Executor | None = None, workers: int | None = None,
              progress: bool = True, log: Callable[[str], None] | None = None
              ) -> dict[str, Any]:
    """Run (or continue) the reproduction study into ``out``; return its statistics
    (:func:`evbots.studies.report.study_statistics`)."""
    name = "quick" if quick else "nelson2003"
    design = builtin_design(name, **({} if seeds is None else {"seeds": seeds}))
    status = run_study(design, out, executor, workers=workers, progress=progress,
                       report=False, log=log)
    if log:
        log(f"{status.runs_done}/{status.runs} runs, {status.evaluations_done}/"
            f"{status.evaluations} evaluations, {status.fig64_done}/{status.fig64} Fig 6.4 "
            f"tournaments in {status.seconds:.0f} s")
    return write_report(out, log=log)
