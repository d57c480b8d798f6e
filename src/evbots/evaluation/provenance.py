"""Which network a figure shows (docs/figures.md, "Game drawings").

A run holds two kinds of "best" of a generation: the **training-fittest**, the individual
with the highest bimodal fitness (eq 5.1-5.3) in that generation's tournament, recorded in
``run.sqlite``; and the **chapter-6 best**, the winner of 30 intra-population tournaments in
``test3`` (6.1), which ``evbots best RUN --generation G`` writes to
``RUN/best/best_GGGG.evb``. Figures say which they show:

* :func:`generation_network` picks the network of a generation for a figure (the Fig 5.8
  strip): the chapter-6 best when ``RUN/best/best_GGGG.evb`` exists, else the
  training-fittest;
* :func:`describe_controller` says what a controller spec resolved to. For a run
  directory it does not assume how the spec was resolved: it compares the network with
  the run's candidates (the chapter-6 best files and the training-fittest of the
  generation) and names the one it equals.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from evbots.networks.files import load_networks
from evbots.networks.genome import NetworkError

__all__ = ["BEST_DIR", "NetworkSource", "best_file", "generation_network",
           "describe_controller", "NAMED_LABELS"]

#: Folder of a run where ``evbots best`` writes the chapter-6 bests.
BEST_DIR = "best"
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


def best_file(run_dir: str | Path, generation: int) -> Path:
    """Where ``evbots best RUN --generation G`` writes generation G's chapter-6 best."""
    return Path(run_dir) / BEST_DIR / f"best_{generation:04d}.evb"


def _first_network(path: Path) -> Any:
    # local: it loads Numba (1 s), needed only here
    from evbots.controllers.errors import ControllerError

    try:
        nets = load_networks(path)
    except NetworkError as exc:
        raise ControllerError(str(exc)) from None
    if not nets:
        raise ControllerError(f"{path}: holds no network")
    return nets[0]


def generation_network(run_dir: str | Path, generation: int) -> NetworkSource:
    """The network a figure shows for ``generation`` of a run: the chapter-6 best if
    ``RUN/best/best_GGGG.evb`` exists, else the training-fittest of that generation.

    Raises:
        evbots.evolution.run_dir.RunError: not a run, or no record of that generation.
        evbots.controllers.ControllerError: the best file cannot be read.
    """
    # local: it loads evolution.config's models (0.8 s), needed only here
    from evbots.evolution.run import best_genome
    from evbots.evolution.run_dir import RunError
    from evbots.evolution.rundb import DB_NAME, RunDB

    run_dir = Path(run_dir)
    path = best_file(run_dir, generation)
    if path.is_file():
        return NetworkSource(_first_network(path), "chapter-6 best", generation, path)
    try:
        gen, genome = best_genome(run_dir, generation)
    except RunError as exc:
        last = None
        if (run_dir / DB_NAME).is_file():
            with RunDB(run_dir / DB_NAME) as db:
                last = db.last_generation()
        have = "" if last is None else f" (generations 0 .. {last} are recorded)"
        raise RunError(f"{exc}{have}") from None
    return NetworkSource(genome, "training-fittest", gen, run_dir / DB_NAME)


def _same(a: Any, b: Any) -> bool:
    equals = getattr(a, "equals", None)
    return bool(equals(b)) if callable(equals) and type(a) is type(b) else a is b


def _run_source(run_dir: Path, generation: int | None, network: Any) -> NetworkSource | None:
    """The candidate of the run that ``network`` equals, or None."""
    # local: it loads evolution.config's models (0.8 s), needed only here
    from evbots.evolution.run import best_genome
    from evbots.evolution.run_dir import RunError
    from evbots.evolution.rundb import DB_NAME

    files = [best_file(run_dir, generation)] if generation is not None else sorted(
        (run_dir / BEST_DIR).glob("best_*.evb"), reverse=True)
    for path in files:
        m = _BEST_NAME.match(path.name)
        if m and path.is_file() and _same(network, _first_network(path)):
            return NetworkSource(network, "chapter-6 best", int(m.group(1)), path)
    try:
        gen, genome = best_genome(run_dir, generation)
    except RunError:
        return None
    if _same(network, genome):
        return NetworkSource(network, "training-fittest", gen, run_dir / DB_NAME)
    return None


def describe_controller(spec: Any, controller: Any) -> tuple[str, bool]:
    """(label, evolved) of a resolved controller spec, for legends and titles.

    ``spec`` is a :class:`evbots.evaluation.controller_spec.ControllerSpec` and ``controller`` what
    it resolved to. ``evolved`` is True for networks (network files and run directories).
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
    found = _run_source(path, spec.generation, controller)
    if found is None:
        return f"{spec.text}: a network of the run", True
    return f"{spec.text}: {found.describe()}", True
