"""Which exceptions are the user's: bad input (a file, a field, a value) whose message is
one complete line (docs/limits.md). The command line prints such a message and exits 2
(:mod:`evbots.cli.errors`); the web app answers 400 with it (:mod:`evbots.web.app`).

Classes are named by ``module:QualName``, so that deciding imports none of the modules
that define them (NumPy, Numba, SciPy: ``evbots --help`` stays well under a second): an
exception is one of them exactly when its class, or a base class, has a listed name.
"""

from __future__ import annotations

__all__ = ["USER_ERROR_NAMES", "register_user_error", "is_user_error"]

#: Names (``module:QualName``) of the exception classes whose message is meant for the
#: user.
USER_ERROR_NAMES: set[str] = {
    "evbots.worlds.format:WorldError", "evbots.worlds.placement:PlacementError",
    "evbots.controllers.errors:ControllerError", "evbots.evolution.run_dir:RunError",
    "evbots.evolution.config:ConfigError", "evbots.networks.genome:NetworkError",
    "evbots.simulation.scene:SceneError", "evbots.evolution.lock:LockError",
    "evbots.evolution.rundb:RunDBError", "evbots.experiments.demonstrations:DemoError",
    "evbots.studies.design:DesignError", "evbots.studies.layout:StudyError",
    "evbots.studies.executors:ExecutorError", "evbots.league.db:LeagueError",
}


def _name(cls: type) -> str:
    return f"{cls.__module__}:{cls.__qualname__}"


def register_user_error(*types: type[BaseException] | str) -> None:
    """Declare more exception classes (or their ``module:QualName`` names, which imports
    nothing) whose message is a complete one-line user message."""
    USER_ERROR_NAMES.update(t if isinstance(t, str) else _name(t) for t in types)


def is_user_error(exc: BaseException) -> bool:
    """Whether ``exc`` is an instance of a user error (or of a subclass)."""
    return any(_name(cls) in USER_ERROR_NAMES for cls in type(exc).__mro__)
