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
``DIR``                            a run directory: its current best network
``DIR@GEN``                        a run directory: the best network of generation GEN
=================================  ========================================================

:func:`parse_controller` checks the spec's form and that the files it names exist;
:meth:`ControllerSpec.resolve` loads the controller (what the game engine takes: a
:class:`~evbots.controllers.registry.NamedController`, a user
:class:`~evbots.controllers.user.Controller` or a :class:`~evbots.networks.Network`). Every
failure is a :class:`~evbots.controllers.errors.ControllerError` with a one-line message.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from evbots.controllers.errors import ControllerError
from evbots.controllers.registry import CONTROLLERS
from evbots.controllers.user import load_user_controller, parse_python_spec

__all__ = ["ControllerSpec", "SpecKind", "parse_controller", "resolve_run_controller",
           "load_controller", "check_inputs", "ROBOT_INPUTS"]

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
        generation: the generation (``run``; None = the current best).
    """

    text: str
    kind: SpecKind
    name: str = ""
    path: Path | None = None
    index: int = 0
    generation: int | None = None

    @property
    def label(self) -> str:
        """A short name for tables and reports."""
        if self.kind == "named":
            return self.name
        if self.kind == "python":
            return f"{self.path.stem if self.path else ''}:{self.name}"
        return self.text

    def resolve(self) -> Any:
        """Load the controller the spec names (see the module docstring)."""
        if self.kind == "named":
            return CONTROLLERS[self.name]
        if self.kind == "python":
            return load_user_controller(self.text)
        assert self.path is not None
        if self.kind == "genome":
            return check_inputs(_load_genome(self.path, self.index), self.text)
        return check_inputs(resolve_run_controller(self.path, self.generation), self.text)


def check_inputs(controller: Any, source: str, n_inputs: int = ROBOT_INPUTS) -> Any:
    """``controller`` if it takes the robot's ``n_inputs`` inputs; else ControllerError.

    A network with more or fewer input neurons than the robot has sensor readings would
    make the compiled kernel read past the input array (4.3: 150 inputs), so every network
    is checked here, when it is resolved for the engine, with one line naming ``source``.
    """
    from evbots.networks.genome import Network

    if isinstance(controller, Network) and controller.n_inputs != n_inputs:
        raise ControllerError(f"{source}: the network has {controller.n_inputs} inputs but "
                              f"a robot has {n_inputs} sensor inputs (4.3)")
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


def parse_controller(spec: str) -> ControllerSpec:
    """Parse a controller spec (module docstring) and check the files it names exist.

    Raises:
        ControllerError: unknown name, malformed spec, or a missing file or directory.
    """
    spec = spec.strip()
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
                          "file (FILE.json, FILE, FILE#K) or a run directory (DIR, DIR@GEN)")


def _load_genome(path: Path, index: int) -> Any:
    from evbots.networks.files import load_networks
    from evbots.networks.genome import NetworkError

    try:
        nets = load_networks(path)
    except NetworkError as exc:
        raise ControllerError(str(exc)) from None
    if index >= len(nets):
        raise ControllerError(f"{path}: has {len(nets)} network(s), no #{index}")
    return nets[index]


def resolve_run_controller(directory: Path, generation: int | None = None) -> Any:
    """The network a run directory stands for: its current best, or generation ``GEN``'s.

    **Hook for the lead.** The chapter-6 "best individual" is the winner of 30
    intra-population tournaments in ``test3`` (docs/evaluation.md, ``evbots best``); until that
    selection is wired in here, this returns the fittest individual by training fitness
    recorded in the run's database (:func:`evbots.evolution.run.best_genome`).
    """
    try:
        from evbots.evolution.run import RunError, best_genome
    except ImportError as exc:  # pragma: no cover - the evolution package is optional here
        raise ControllerError(f"{directory}: run directories are not supported yet "
                              f"({exc})") from None
    try:
        _, genome = best_genome(directory, generation)
    except RunError as exc:
        raise ControllerError(str(exc)) from None
    except Exception as exc:  # noqa: BLE001 - config or database faults are user-facing
        raise ControllerError(f"{directory}: not a readable run directory "
                              f"({type(exc).__name__}: {exc})") from None
    return genome


def load_controller(spec: str) -> Any:
    """``parse_controller(spec).resolve()``."""
    return parse_controller(spec).resolve()
