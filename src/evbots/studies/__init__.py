"""Multi-seed comparative studies (dissertation 6.2, 7.3.1): many seeds per condition, run
on local cores or a Ray cluster, with confidence intervals and significance tests.

* :mod:`.design` - the study design (TOML), built-ins ``nelson2003`` and ``quick``;
* :mod:`.units` - the pure units of work (a run chunk, an evaluated generation);
* :mod:`.executors` - local process pool and Ray;
* :mod:`.run` - the driver, which alone writes the study directory;
* :mod:`.report` - statistics across seeds, ``STUDY.md`` and figures;
* :mod:`.reproduce` - ``evbots reproduce``, a front end on the ``nelson2003`` design.
"""

from evbots.studies.design import (
    BUILTIN_DESIGNS,
    DesignError,
    StudyDesign,
    builtin_design,
    load_design,
    resolve_design,
)
from evbots.studies.layout import StudyError
from evbots.studies.run import StudyStatus, run_study

__all__ = ["BUILTIN_DESIGNS", "DesignError", "StudyDesign", "builtin_design", "load_design",
           "resolve_design", "StudyError", "StudyStatus", "run_study"]
