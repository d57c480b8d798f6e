"""Where things lie in a study directory (the layout is drawn in :mod:`.run`): the names
that the driver (:mod:`.run`), which writes the directory, and the report
(:mod:`.report`), which reads it, share, and the error both raise about it; whether a
directory holds a study, and a run's checkpoint generation read from its header."""

from __future__ import annotations

import json
import struct
from pathlib import Path

from evbots.evolution.lock import LOCK_NAME
from evbots.fileio import atomic_write
from evbots.studies.design import DesignError, StudyDesign, design_toml, load_design

__all__ = ["DESIGN_NAME", "StudyError", "check_study_dir", "checkpoint_generation",
           "prepare_study_dir", "run_dir_of"]

DESIGN_NAME = "design.toml"


class StudyError(RuntimeError):
    """A study directory cannot be used (holds another design, a foreign run); one line."""


def run_dir_of(out: Path, condition: str, seed: int) -> Path:
    """``DIR/runs/<condition>/seed_<k>``."""
    return Path(out) / "runs" / condition / f"seed_{seed}"


def checkpoint_generation(run_dir: Path) -> int:
    """The generation a run's checkpoint is at (0 without one), from its header alone."""
    path = Path(run_dir) / "checkpoint.bin"
    if not path.is_file():
        return 0
    with open(path, "rb") as f:
        head = f.read(24)
        if len(head) < 24 or not head.startswith(b"EVBOTS-CKPT\x00"):
            raise StudyError(f"{path}: not an evbots checkpoint")
        _, n_json = struct.unpack_from("<IQ", head, 12)
        if n_json > 1 << 24:
            raise StudyError(f"{path}: corrupt checkpoint header")
        return int(json.loads(f.read(n_json))["generation"])


def _holds_files(out: Path) -> bool:
    """Whether ``out`` holds anything but the lock file and killed writes' temporaries."""
    return any(p.name != LOCK_NAME and not (p.name.startswith(".") and ".tmp-" in p.name)
               for p in out.iterdir())


def check_study_dir(design: StudyDesign, out: Path) -> bool:
    """Whether ``out`` holds this study (True) or is new or empty (False); writes nothing.

    Raises:
        StudyError: ``out`` holds another design or is a non-empty foreign directory.
    """
    path = out / DESIGN_NAME
    if path.is_file():
        try:
            held = load_design(path)
        except DesignError as exc:
            raise StudyError(f"{out}: holds an unreadable study design ({exc})") from None
        if held != design:
            raise StudyError(f"{out}: holds a different study design ({path}); use another "
                             "--out or the same design")
        return True
    if out.exists() and (not out.is_dir() or _holds_files(out)):
        raise StudyError(f"{out}: exists, is not empty and holds no {DESIGN_NAME}; refusing "
                         "to write a study into it")
    return False


def prepare_study_dir(design: StudyDesign, out: Path) -> None:
    """Write ``DIR/design.toml`` for a new study, or check that ``DIR`` holds this one.

    Raises:
        StudyError: ``DIR`` holds another design or is a non-empty foreign directory
            (nothing is written then).
    """
    out = Path(out)
    if check_study_dir(design, out):
        return

    out.mkdir(parents=True, exist_ok=True)
    atomic_write(out / DESIGN_NAME, design_toml(design).encode())
