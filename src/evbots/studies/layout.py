"""Where things lie in a study directory (the layout is drawn in :mod:`.run`): the names
that the driver (:mod:`.run`), which writes the directory, and the report
(:mod:`.report`), which reads it, share, and the error both raise about it."""

from __future__ import annotations

from pathlib import Path

__all__ = ["DESIGN_NAME", "StudyError", "run_dir_of"]

DESIGN_NAME = "design.toml"


class StudyError(RuntimeError):
    """A study directory cannot be used (holds another design, a foreign run); one line."""


def run_dir_of(out: Path, condition: str, seed: int) -> Path:
    """``DIR/runs/<condition>/seed_<k>``."""
    return Path(out) / "runs" / condition / f"seed_{seed}"
