"""Weight files pinned by the controller file that reads them.

A ``python:`` controller exported by a training example (examples/train_cma.py,
examples/ppo_selfplay.py) is a small ``policy.py`` that reads its weights from
``policy.npz`` beside it. The code is the same template for every run; only the weights
differ. So that ``policy.py`` names one set of weights, and not whatever lies beside it
today, the exporter writes the weight file's sha256 into ``policy.py`` and the controller
loads its weights with :func:`load_pinned_npz`, which refuses a weight file with another
digest (one line naming both files). The league's record of a ``python:`` entrant (the
sha256 of its ``.py`` file) therefore covers its weights too (docs/league.md, "Entrants";
docs/rl.md).
"""

from __future__ import annotations

import hashlib
import io
from pathlib import Path
from typing import Any

import numpy as np

from evbots.controllers.errors import ControllerError

__all__ = ["sha256_of", "load_pinned_npz"]


def sha256_of(path: str | Path) -> str:
    """The hex sha256 of a file's bytes."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def load_pinned_npz(controller_file: str | Path, name: str, sha256: str) -> Any:
    """The arrays of the ``.npz`` file ``name`` beside ``controller_file``, if its sha256 is
    ``sha256`` (the digest recorded when the two were exported together).

    Raises:
        ControllerError: the weight file is missing or its bytes differ; one line naming the
            weight file, the controller file and both digests.
    """
    here = Path(controller_file)
    weights = here.with_name(name)
    if not weights.is_file():
        raise ControllerError(f"{weights}: missing; {here} was exported with it "
                              f"(sha256 {sha256[:12]}...)")
    data = weights.read_bytes()  # hashed and loaded from the same bytes
    found = hashlib.sha256(data).hexdigest()
    if found != sha256:
        raise ControllerError(f"{weights}: sha256 {found[:12]}... is not the {sha256[:12]}... "
                              f"that {here} was exported with; the weights were replaced "
                              "(re-export both files, or restore the weights)")
    with np.load(io.BytesIO(data)) as arrays:
        return {key: arrays[key] for key in arrays.files}
