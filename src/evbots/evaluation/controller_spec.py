"""Controller specs: the strings that name a controller on the command line.

See docs/controllers.md and docs/evaluation.md.

=================================  ========================================================
spec                               controller
=================================  ========================================================
``kb``, ``kb-table``, ``random``,  a named controller (:data:`evbots.controllers.CONTROLLERS`)
``wanderer``, ``idle``
``python:PATH.py:ClassName``       a user controller class (:mod:`evbots.controllers.user`)
``FILE.json``                      the network of a JSON controller file
``FILE`` (binary population)       the first network of an evbots population file
``FILE#K``                         network K (0-based) of a population file
``DIR``                            a run directory: its best network (below)
``DIR@GEN``                        a run directory: the best network of generation GEN
``DIR:fittest``                    the training-fittest network of the last generation
``DIR@GEN:fittest``                the training-fittest network of generation GEN
=================================  ========================================================

**Which network a run directory stands for** (docs/controllers.md, "Run directories").
``DIR`` is the chapter-6 best individual -- the winner of the intra-population
tournaments in ``test3`` (dissertation 6.1), which ``evbots best`` and ``evbots study
run`` write to ``DIR/best/best_GGGG.evb`` -- of the latest generation that has one (the
highest GGGG); when none has been selected, it is the training-fittest individual (the
highest fitness of eq 5.1-5.2) of the last generation played, from ``run.sqlite``.
``DIR@GEN`` is ``DIR/best/best_GEN.evb`` when it exists, else the training-fittest of
generation GEN. The suffix ``:fittest`` always takes the training-fittest. Which one was
used is a :class:`RunNetwork`; :meth:`ControllerSpec.resolve` tells its ``announce``
callback in one line (every command prints it on stderr).

**A ``python:`` spec runs code.** Resolving ``python:FILE.py:Class`` imports FILE.py
with your permissions (any code at its top level runs), so trust the file as you would a
script you run (docs/controllers.md).

:func:`parse_controller` checks the spec's form and that the files it names exist;
:meth:`ControllerSpec.resolve` loads the controller (what the game engine takes: a
:class:`~evbots.controllers.registry.NamedController`, a user
:class:`~evbots.controllers.user.Controller` or a :class:`~evbots.networks.Network`). Every
failure is a :class:`~evbots.controllers.errors.ControllerError` with a one-line message.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Literal

from evbots import tasks
from evbots.controllers.errors import ControllerError
from evbots.controllers.registry import CONTROLLERS
from evbots.controllers.user import load_user_controller, parse_python_spec
from evbots.networks.files import load_networks
from evbots.networks.genome import Network, NetworkError

__all__ = ["ControllerSpec", "SpecKind", "parse_controller", "resolve_run_controller",
           "resolve_run_network", "RunNetwork", "BEST_DIR", "best_file", "latest_best_file",
           "load_controller",
           "check_inputs", "ROBOT_INPUTS", "FITTEST_SUFFIX"]

#: Suffix of a run spec that asks for the training-fittest network (``RUN:fittest``).
FITTEST_SUFFIX = ":fittest"

#: Inputs a robot's controller receives (5 readings x 30 sensor groups, 4.3, docs/sensors.md).
ROBOT_INPUTS = 150

SpecKind = Literal["named", "python", "genome", "run"]


@dataclass(frozen=True)
class ControllerSpec:
    """A parsed controller spec.

    Attributes:
        text: the spec as given.
        kind: ``named``, ``python``, ``genome`` (a network file) or ``run`` (a run directory).
        name: the named controller (``named``) or the class name (``python``).
        path: the file or directory (``python``, ``genome``, ``run``).
        index: the network's index in a population file (``genome``; 0 by default).
        generation: the generation (``run``; None = the latest, module docstring).
        fittest: ``run`` only: the training-fittest network, not the chapter-6 best.
    """

    text: str
    kind: SpecKind
    name: str = ""
    path: Path | None = None
    index: int = 0
    generation: int | None = None
    fittest: bool = False

    @property
    def label(self) -> str:
        """A short name for tables and reports."""
        if self.kind == "named":
            return self.name
        if self.kind == "python":
            return f"{self.path.stem if self.path else ''}:{self.name}"
        return self.text

    def resolve(self, announce: Callable[[RunNetwork], None] | None = None,
                n_inputs: int = ROBOT_INPUTS) -> Any:
        """Load the controller the spec names (see the module docstring).

        ``announce`` is called with the :class:`RunNetwork` a run directory stood for
        (``.line()`` is the one line commands print); not called for other specs.
        ``n_inputs``: the robots' inputs in the task played (150 for ``ctf``, 154 for
        ``sound``: :meth:`evbots.tasks.Task.n_inputs`, docs/tasks.md).
        """
        controller, used = self.resolve_with_source(n_inputs)
        if announce is not None and used is not None:
            announce(used)
        return controller

    def resolve_with_source(self, n_inputs: int = ROBOT_INPUTS
                            ) -> tuple[Any, RunNetwork | None]:
        """(controller, which network of the run it is), the second None for specs that
        do not name a run directory: the one place a run's network and its provenance are
        worked out (:func:`resolve_run_network`); ``n_inputs`` as for :meth:`resolve`."""
        if self.kind == "named":
            return check_inputs(CONTROLLERS[self.name], self.text, n_inputs), None
        if self.kind == "python":
            return load_user_controller(self.text), None
        assert self.path is not None
        if self.kind == "genome":
            return check_inputs(_load_genome(self.path, self.index), self.text,
                                n_inputs), None
        genome, used = resolve_run_network(self.path, self.generation, fittest=self.fittest)
        check_inputs(genome, self.text, n_inputs)
        return genome, replace(used, spec=self.text)


def check_inputs(controller: Any, source: str, n_inputs: int = ROBOT_INPUTS) -> Any:
    """``controller`` if it takes the robot's ``n_inputs`` inputs; else
    ControllerError from :func:`evbots.tasks.check_inputs`, the one check of every layer.

    A network with more or fewer input neurons than the robot has sensor readings would
    make the compiled kernel read past the input array (4.3: 150 inputs; the sound task's
    154, docs/tasks.md), so every network is checked here, when it is resolved for the
    engine, with one line naming ``source``; so is a named controller that reads more
    inputs than the robots have (``sound-homer`` plays only the sound task).
    """
    if isinstance(controller, Network):
        tasks.check_inputs(n_inputs, controller.n_inputs, source)
    else:
        tasks.check_inputs(n_inputs, getattr(controller, "min_inputs", 0), source, named=True)
    return controller


def _int_suffix(spec: str, sep: str) -> tuple[str, int] | None:
    head, found, tail = spec.rpartition(sep)
    if not found or not head:
        return None
    try:
        value = int(tail)
    except ValueError:
        raise ControllerError(f"controller {spec!r}: {tail!r} after {sep!r} is not an "
                              "integer") from None
    if value < 0:
        raise ControllerError(f"controller {spec!r}: {sep}{tail} must be >= 0")
    return head, value


def parse_controller(spec: str, fittest: bool = False) -> ControllerSpec:
    """Parse a controller spec (module docstring) and check the files it names exist.

    ``fittest=True`` (the commands' ``--fittest``) makes a run directory stand for its
    training-fittest network, as the suffix ``:fittest`` does; other specs are unchanged.

    Raises:
        ControllerError: unknown name, malformed spec, or a missing file or directory.
    """
    parsed = _parse(spec.strip())
    return replace(parsed, fittest=True) if fittest and parsed.kind == "run" else parsed


def _parse(spec: str) -> ControllerSpec:
    if not spec:
        raise ControllerError("empty controller spec")
    if spec in CONTROLLERS:
        return ControllerSpec(spec, "named", name=spec)
    if spec.startswith("python:"):
        path, cls = parse_python_spec(spec)
        if not path.is_file():
            raise ControllerError(f"{path}: no such file")
        return ControllerSpec(spec, "python", name=cls, path=path)
    plain = Path(spec)
    if plain.is_dir():
        return ControllerSpec(spec, "run", path=plain)
    if plain.is_file():
        return ControllerSpec(spec, "genome", path=plain)
    if spec.endswith(FITTEST_SUFFIX) and len(spec) > len(FITTEST_SUFFIX):
        head = _parse(spec[: -len(FITTEST_SUFFIX)])
        if head.kind != "run":
            raise ControllerError(f"controller {spec!r}: {FITTEST_SUFFIX} follows a run "
                                  "directory (RUN:fittest or RUN@GEN:fittest)")
        return ControllerSpec(spec, "run", path=head.path, generation=head.generation,
                              fittest=True)
    if "#" in spec:
        split = _int_suffix(spec, "#")
        if split is not None:
            path = Path(split[0])
            if not path.is_file():
                raise ControllerError(f"{path}: no such network file")
            return ControllerSpec(spec, "genome", path=path, index=split[1])
    if "@" in spec:
        split = _int_suffix(spec, "@")
        if split is not None:
            path = Path(split[0])
            if not path.is_dir():
                raise ControllerError(f"{path}: no such run directory")
            return ControllerSpec(spec, "run", path=path, generation=split[1])
    looks_like_path = "/" in spec or "." in spec
    if looks_like_path:
        raise ControllerError(f"{spec}: no such file or run directory")
    raise ControllerError(f"unknown controller {spec!r}: expected one of "
                          f"{', '.join(CONTROLLERS)}, python:PATH.py:ClassName, a network "
                          "file (FILE.json, FILE, FILE#K) or a run directory (DIR, DIR@GEN, "
                          "DIR:fittest)")


def _load_genome(path: Path, index: int) -> Any:
    try:
        nets = load_networks(path)
    except NetworkError as exc:
        raise ControllerError(str(exc)) from None
    if index >= len(nets):
        raise ControllerError(f"{path}: has {len(nets)} network(s), no #{index}")
    return nets[index]


@dataclass(frozen=True)
class RunNetwork:
    """Which network a run directory stood for (module docstring).

    Attributes:
        run: the run directory.
        generation: the generation of the network.
        selection: ``"best"`` (the chapter-6 best, 6.1) or ``"fittest"`` (by training
            fitness).
        file: ``RUN/best/best_GGGG.evb`` (``best``) or ``RUN/run.sqlite`` (``fittest``).
        latest: the last generation the run has played, when it is later than
            ``generation`` and a chapter-6 best was used (the run went on since).
        forced: the training-fittest was asked for (``:fittest``).
        spec: the controller spec that named the run (for messages).
    """

    run: Path
    generation: int
    selection: Literal["best", "fittest"]
    file: Path
    latest: int | None = None
    forced: bool = False
    spec: str = ""

    @property
    def kind(self) -> Literal["chapter-6 best", "training-fittest"]:
        """The selection as figures name it."""
        return "chapter-6 best" if self.selection == "best" else "training-fittest"

    def short(self) -> str:
        """Which network, in a few words (legends and titles): ``chapter-6 best of
        generation 450 (RUN/best/best_0450.evb)`` or ``training-fittest of generation 449
        (RUN/run.sqlite)``."""
        return f"{self.kind} of generation {self.generation} ({self.file})"

    def line(self) -> str:
        """The one line every command prints: the spec, the file and the generation."""
        head = f"{self.spec or self.run}: "
        if self.selection == "best":
            text = (f"{head}the chapter-6 best of generation {self.generation}, {self.file} "
                    "(intra-population tournaments in test3, dissertation 6.1)")
            if self.latest is not None:
                text += (f"; the run has reached generation {self.latest}: evbots best "
                         f"{self.run} selects a newer one")
            return text
        return (f"{head}the training-fittest of generation {self.generation}, from "
                f"{self.file}" + ("" if self.forced else
                                  f" (no chapter-6 best selected: evbots best {self.run})"))


#: Folder of a run where ``evbots best`` writes the chapter-6 bests.
BEST_DIR = "best"


def best_file(run_dir: str | Path, generation: int) -> Path:
    """Where ``evbots best RUN --generation G`` writes generation G's chapter-6 best."""
    return Path(run_dir) / BEST_DIR / f"best_{generation:04d}.evb"


def latest_best_file(directory: Path) -> tuple[int, Path] | None:
    """(GGGG, path) of the ``best/best_GGGG.evb`` with the highest GGGG, or None."""
    found = []
    for path in (Path(directory) / BEST_DIR).glob("best_*.evb"):
        digits = path.stem[len("best_"):]
        if digits.isdigit() and path.is_file():
            found.append((int(digits), path))
    return max(found) if found else None


def resolve_run_network(directory: Path, generation: int | None = None,
                        fittest: bool = False) -> tuple[Any, RunNetwork]:
    """(network, which) a run directory stands for (module docstring).

    Raises:
        ControllerError: not a readable run, no such generation, an unreadable file.
    """
    # evolution's modules (pydantic among them) only when a run directory is resolved: a
    # spec naming a controller or a genome file spares them (about 0.5 s of CPU at start)
    from evbots.evolution.run_dir import RunError
    from evbots.evolution.run_readers import best_genome
    from evbots.evolution.rundb import DB_NAME

    directory = Path(directory)
    if not fittest:
        if generation is None:
            chosen = latest_best_file(directory)
        else:
            path = best_file(directory, generation)
            chosen = (generation, path) if path.is_file() else None
        if chosen is not None:
            gen, path = chosen
            net = _load_genome(path, 0)
            latest = _last_generation(directory) if generation is None else None
            return net, RunNetwork(directory, gen, "best", path,
                                   latest if latest is not None and latest > gen else None)
    try:
        gen, genome = best_genome(directory, generation)
    except RunError as exc:
        last = _last_generation(directory) if generation is not None else None
        have = "" if last is None else f" (generations 0 .. {last} are recorded)"
        raise ControllerError(f"{exc}{have}") from None
    except Exception as exc:  # noqa: BLE001 - config or database faults are user-facing
        raise ControllerError(f"{directory}: not a readable run directory "
                              f"({type(exc).__name__}: {exc})") from None
    return genome, RunNetwork(directory, gen, "fittest", directory / DB_NAME, forced=fittest)


def _last_generation(directory: Path) -> int | None:
    """The last generation a run's database records (None if it cannot be read)."""
    # local: it loads evolution.config's models (0.8 s), needed only here
    from evbots.evolution.rundb import DB_NAME, RunDB

    try:
        with RunDB.open_read_only(directory / DB_NAME) as db:
            return db.last_generation()
    except Exception:  # noqa: BLE001 - only a remark in the line; the network is chosen
        return None


def resolve_run_controller(directory: Path, generation: int | None = None,
                           fittest: bool = False) -> Any:
    """The network a run directory stands for (module docstring; see
    :func:`resolve_run_network` for which one was used)."""
    return resolve_run_network(directory, generation, fittest)[0]


def load_controller(spec: str) -> Any:
    """``parse_controller(spec).resolve()``."""
    return parse_controller(spec).resolve()
