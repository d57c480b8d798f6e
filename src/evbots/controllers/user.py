"""User controllers written in Python: pit your own code against evolved networks.

Write a class deriving from :class:`Controller` in a Python file and name it on the command
line as ``python:PATH.py:ClassName``, e.g.
``evbots evaluate python:examples/controllers/spinner.py:Spinner --against kb``.

**Trust**: loading the spec imports PATH.py, so its code runs with your permissions, as a
script would; name only files you trust (docs/controllers.md).

======================  =====================================================================
method                  contract
======================  =====================================================================
``__init__(self)``      no arguments (the class is instantiated once by the loader)
``reset(self, rng)``    called at the start of every game, once per robot, on a fresh copy of
                        the instance, with the game's ``numpy.random.Generator``: draw all
                        randomness from ``rng`` (never the global ``random`` or
                        ``np.random``) so that games replay exactly
``act(self, inputs)``   called every step with the robot's own copy of its 150 inputs
                        (float64, in (0, 1]: ``[wall(30), own robots(30), opponent
                        robots(30), own goal(30), opponent goal(30)]``, each left to right,
                        range / 60 in, 1.0 = nothing seen); returns ``(left, right)`` wheel
                        commands, meant to be in [-1, 1] (larger ones are clipped by the
                        motors and counted as out of range)
======================  =====================================================================

Each robot gets its own deep copy of the loaded instance, so instance attributes are a
robot's private memory. User controllers run in Python, robot by robot, so they are much
slower than the compiled ones; they exist for experiments, not for evolution.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from typing import Any

import numpy as np

from evbots.controllers.errors import ControllerError
from evbots.fileio import NotRegularFile, check_regular

__all__ = ["Controller", "load_user_controller", "parse_python_spec", "ControllerError",
           "USER_FAULTS", "user_code_failed"]

#: What a user controller's code may raise that stops the command as one
#: :class:`ControllerError` line (exit 2): any exception, and ``SystemExit`` (a
#: ``sys.exit()`` in the file is the file failing, not the command ending well). Ctrl-C and
#: ``SIGTERM`` (``KeyboardInterrupt``) are not the file's and stop the command as usual.
USER_FAULTS: tuple[type[BaseException], ...] = (Exception, SystemExit)


def _what(exc: BaseException) -> str:
    """``RuntimeError: boom``, or ``called sys.exit(0)`` for a SystemExit."""
    if isinstance(exc, SystemExit):
        return f"called sys.exit({exc.code!r})"
    text = str(exc).strip()
    return type(exc).__name__ + (f": {text}" if text else "")


def user_code_failed(ctrl: Any, where: str, exc: BaseException) -> ControllerError:
    """One line for a user controller whose code failed: the file, the class, the method
    and step (``where``, e.g. ``"act at step 12"``) and what it raised or called.

    ``ctrl`` is the controller instance (or class); its file is its module's."""
    cls = ctrl if isinstance(ctrl, type) else type(ctrl)
    file = getattr(sys.modules.get(cls.__module__), "__file__", None)
    what = _what(exc) if isinstance(exc, SystemExit) else f"raised {_what(exc)}"
    line = f"user controller {cls.__name__}: {where} {what}"
    return ControllerError((f"{file}: {line}" if file else line).splitlines()[0])


class Controller:
    """Base class of user controllers (module docstring). Subclass and override ``act``."""

    #: Name used in reports; defaults to the class name.
    name: str = ""

    def reset(self, rng: np.random.Generator) -> None:
        """Start a new game; keep ``rng`` if the controller needs random numbers."""

    def act(self, inputs: np.ndarray) -> tuple[float, float]:
        """Wheel commands ``(left, right)`` for this step's 150 inputs."""
        raise NotImplementedError


def parse_python_spec(spec: str) -> tuple[Path, str]:
    """Split ``python:PATH.py:ClassName`` into the path and the class name."""
    body = spec[len("python:"):] if spec.startswith("python:") else spec
    path, sep, cls = body.rpartition(":")
    if not sep or not path or not cls:
        raise ControllerError(f"controller {spec!r}: expected python:PATH.py:ClassName")
    if not path.endswith(".py"):
        raise ControllerError(f"controller {spec!r}: {path!r} is not a .py file")
    if not cls.isidentifier():
        raise ControllerError(f"controller {spec!r}: {cls!r} is not a class name")
    return Path(path), cls


def load_user_controller(spec: str) -> Controller:
    """Load, check and instantiate the class named by ``python:PATH.py:ClassName``.

    Raises:
        ControllerError: the file is missing or has a syntax (or other import) error, the
            class is missing, or it does not derive from :class:`Controller` and have
            callable ``reset`` and ``act``. The message is one line naming the file.
    """
    path, cls_name = parse_python_spec(spec)
    try:
        check_regular(path, "controller module")  # a FIFO would block the import
    except NotRegularFile as exc:
        raise ControllerError(str(exc)) from None
    if not path.is_file():
        raise ControllerError(f"{path}: no such file")
    module_name = f"evbots_user_controller_{abs(hash(str(path.resolve())))}"
    loader_spec = importlib.util.spec_from_file_location(module_name, path)
    if loader_spec is None or loader_spec.loader is None:  # pragma: no cover
        raise ControllerError(f"{path}: cannot be imported")
    module = importlib.util.module_from_spec(loader_spec)
    sys.modules[module_name] = module
    try:
        loader_spec.loader.exec_module(module)
    except SyntaxError as exc:
        sys.modules.pop(module_name, None)
        raise ControllerError(f"{path}:{exc.lineno}: syntax error: {exc.msg}") from None
    except ControllerError as exc:  # the file's own one-line refusal (a pinned weight file)
        sys.modules.pop(module_name, None)
        raise ControllerError(str(exc).splitlines()[0] if str(exc) else
                              f"{path}: import failed: ControllerError") from None
    except USER_FAULTS as exc:  # any import-time failure is the user's, sys.exit too
        sys.modules.pop(module_name, None)
        raise ControllerError(f"{path}: import failed: {_what(exc)}"
                              .splitlines()[0]) from None
    cls = getattr(module, cls_name, None)
    if cls is None:
        raise ControllerError(f"{path}: no class {cls_name!r}")
    if not isinstance(cls, type):
        raise ControllerError(f"{path}: {cls_name!r} is not a class")
    if not issubclass(cls, Controller):
        missing = [m for m in ("reset", "act") if not callable(getattr(cls, m, None))]
        hint = f" (missing {', '.join(missing)})" if missing else ""
        raise ControllerError(f"{path}: {cls_name} does not derive from "
                              f"evbots.controllers.user.Controller{hint}")
    if cls.act is Controller.act:
        raise ControllerError(f"{path}: {cls_name} does not define act(self, inputs)")
    try:
        inst = cls()
    except USER_FAULTS as exc:
        raise ControllerError(f"{path}: {cls_name}() failed: {_what(exc)}"
                              .splitlines()[0]) from None
    if not inst.name:
        inst.name = cls_name
    return inst
