"""Which network a figure shows (docs/figures.md, "Game drawings").

A run holds two kinds of "best" of a generation: the **training-fittest**, the individual
with the highest bimodal fitness (eq 5.1-5.3) in that generation's tournament, recorded in
``run.sqlite``; and the **chapter-6 best**, the winner of 30 intra-population tournaments in
``test3`` (6.1), which ``evbots best RUN --generation G`` writes to
``RUN/best/best_GGGG.evb``. Which one a run directory stands for is worked out in one place,
:func:`evbots.evaluation.controller_spec.resolve_run_network`, which returns the network
with its provenance (a :class:`~evbots.evaluation.controller_spec.RunNetwork`); figures say
which they show from that:

* :func:`generation_network` picks the network of a generation for a figure (the Fig 5.8
  strip): the chapter-6 best when ``RUN/best/best_GGGG.evb`` exists, else the
  training-fittest;
* :func:`describe_controller` says what a controller spec resolved to, from the provenance
  its resolution gave (:meth:`ControllerSpec.resolve_with_source`).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from evbots.evaluation.controller_spec import BEST_DIR, RunNetwork, resolve_run_network

__all__ = ["NetworkSource", "generation_network",
           "describe_controller", "NAMED_LABELS"]

_BEST_NAME = re.compile(r"^best_(\d+)\.evb$")

#: How a named controller is called in legends and titles.
NAMED_LABELS = {"kb": "kb (knowledge-based, Table 6.1)", "kb-table": "kb-table (Table 6.1)",
                "kb-table-literal": "kb-table-literal (Table 6.1, literal reading)",
                "random": "random (3.1.4)", "wanderer": "wanderer (3.1.2)",
                "idle": "idle (never moves)"}

Kind = Literal["chapter-6 best", "training-fittest"]


@dataclass(frozen=True)
class NetworkSource:
    """A network of a run and where it came from.

    Attributes:
        network: the network.
        kind: ``"chapter-6 best"`` (30 tournaments in test3, 6.1) or ``"training-fittest"``.
        generation: its generation.
        path: the file it was read from (``RUN/best/best_GGGG.evb`` or ``RUN/run.sqlite``).
    """

    network: Any
    kind: Kind
    generation: int
    path: Path

    def describe(self) -> str:
        """For example ``chapter-6 best of generation 150 (runs/p4/best/best_0150.evb)``."""
        return f"{self.kind} of generation {self.generation} ({self.path})"


def generation_network(run_dir: str | Path, generation: int) -> NetworkSource:
    """The network a figure shows for ``generation`` of a run: the chapter-6 best if
    ``RUN/best/best_GGGG.evb`` exists, else the training-fittest of that generation
    (:func:`~evbots.evaluation.controller_spec.resolve_run_network`).

    Raises:
        evbots.controllers.ControllerError: not a run, no record of that generation, or a
            best file that cannot be read.
    """
    network, used = resolve_run_network(Path(run_dir), generation)
    return NetworkSource(network, used.kind, used.generation, used.file)


def describe_controller(spec: Any, used: RunNetwork | None = None) -> tuple[str, bool]:
    """(label, evolved) of a resolved controller spec, for legends and titles.

    ``spec`` is a :class:`evbots.evaluation.controller_spec.ControllerSpec` and ``used``
    the provenance its resolution gave for a run directory
    (:meth:`~evbots.evaluation.controller_spec.ControllerSpec.resolve_with_source`).
    ``evolved`` is True for networks (network files and run directories).
    """
    kind = spec.kind
    if kind == "named":
        return NAMED_LABELS.get(spec.name, spec.name), False
    if kind == "python":
        return f"user code {spec.label}", False
    path = Path(spec.path)
    if kind == "genome":
        text = f"{path}#{spec.index}" if spec.index else str(path)
        m = _BEST_NAME.match(path.name)
        if m and path.parent.name in (BEST_DIR, "sweep") and spec.index == 0:
            text += f": chapter-6 best of generation {int(m.group(1))}"
        return text, True
    if used is None:
        return f"{spec.text}: a network of the run", True
    return f"{spec.text}: {used.short()}", True
