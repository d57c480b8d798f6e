"""Turning user-facing errors into one line on stderr and exit status 2.

Which errors are the user's is :mod:`evbots.user_errors` (by the dotted name of their
class, so that building the command line imports none of the modules that define them).
Usage errors of the command line itself (an unknown
option, ``--seeds 0``, ``--games abc``) are one line too (:func:`usage_error_line`).
"""

from __future__ import annotations

import contextlib
import errno
import functools
from collections.abc import Callable, Iterator, Sequence
from typing import Any

import typer
from typer._click.exceptions import ClickException  # typer 0.29 vendors click
from typer.core import TyperGroup

from evbots.user_errors import is_user_error


def fail(message: str) -> typer.Exit:
    """Print ``error: message`` on stderr and return the exit to raise (status 2)."""
    typer.echo(f"error: {message}", err=True)
    return typer.Exit(2)


def note(message: str) -> None:
    """Print one informative line on stderr (e.g. which network a run directory stood
    for), leaving stdout to the result (``--json``)."""
    typer.echo(message, err=True)


def refuse_existing(out: Any, force: bool, flag: str = "--out") -> None:
    """Refuse to overwrite an existing ``out`` file unless ``force`` (exit 2, one line)."""
    from pathlib import Path

    if out is not None and Path(out).exists() and not force:
        raise fail(f"{flag} {out}: already exists; refusing to overwrite it (add --force)")


def _can_write(folder: Any) -> bool:
    """Whether this process can create a file in ``folder`` (tried: a read-only file
    system, or permissions, or root's exemption from them, are all seen as they are)."""
    import tempfile

    try:
        with tempfile.TemporaryFile(dir=folder):
            return True
    except OSError:
        return False


def check_writable(path: Any, flag: str = "--out") -> None:
    """Refuse, before any work, an output ``path`` whose folder (the nearest existing one,
    as the command creates the rest) cannot be written (exit 2, one line)."""
    from pathlib import Path

    folder = Path(path).absolute().parent
    while not folder.exists() and folder != folder.parent:
        folder = folder.parent
    if not folder.is_dir():
        raise fail(f"{flag} {path}: {folder} is not a folder")
    if not _can_write(folder):
        raise fail(f"{flag} {path}: cannot write into {folder} (read-only or no "
                   "permission); nothing was done")


@contextlib.contextmanager
def user_errors() -> Iterator[None]:
    """Context that maps registered user errors to one stderr line and exit 2."""
    try:
        yield
    except Exception as exc:
        if not is_user_error(exc):
            raise
        raise fail(str(exc)) from None


#: The errors of a full disk (or a full quota).
_FULL = (errno.ENOSPC, getattr(errno, "EDQUOT", errno.ENOSPC))


def disk_fault(exc: BaseException) -> str | None:
    """What a full or failing disk's error says (``no space left on device``, ``disk I/O
    error``, with SQLite's words in brackets; a write refused before it started for want
    of room, :class:`evbots.fileio.NotEnoughSpace`, names the folder and the bytes needed
    and free), or None for another error."""
    import sqlite3

    from evbots.fileio import NotEnoughSpace

    if isinstance(exc, NotEnoughSpace):
        return exc.strerror
    if isinstance(exc, OSError):
        return "no space left on device" if exc.errno in _FULL else None
    if isinstance(exc, sqlite3.Error):
        name = getattr(exc, "sqlite_errorname", None) or ""
        text = str(exc)
        if name.startswith("SQLITE_FULL") or text == "database or disk is full":
            return f"no space left on device ({text})"
        if name.startswith("SQLITE_IOERR") or text == "disk I/O error":
            return "disk I/O error"
    return None


def _one_line(exc: BaseException) -> str | None:
    """The user-facing line for an exception that is the user's or the machine's fault
    (bad input, missing or read-only folders, a full disk, a corrupt database), or None
    for a bug (which keeps its traceback)."""
    import sqlite3

    if is_user_error(exc):
        return str(exc).splitlines()[0] if str(exc) else type(exc).__name__
    if isinstance(exc, OSError):
        where = exc.filename if exc.filename is not None else ""
        what = exc.strerror or str(exc)
        if exc.errno in _FULL:
            what += (" (free some space and run the command again; nothing was "
                     "half-written)")
        return f"{where}: {what}" if where else what
    if isinstance(exc, sqlite3.Error):
        if disk_fault(exc):
            return (f"{disk_fault(exc)}: the disk is full or failing; no file was damaged "
                    "(free some space and run the command again)")
        return f"SQLite: {exc}"
    if isinstance(exc, RecursionError):
        return "input nested too deeply"
    if isinstance(exc, MemoryError):
        return "out of memory (the input asks for more than this machine has)"
    # Pillow's image-bomb guard and evbots.figures.game's missing extra, matched by name so
    # that the command line does not import Pillow and matplotlib to start
    if type(exc).__name__ in ("DecompressionBombError", "MissingExtraError"):
        return (f"image refused: {exc}" if type(exc).__name__ == "DecompressionBombError"
                else str(exc))
    return None


class Terminated(KeyboardInterrupt):
    """``SIGTERM`` (``kill PID``, a batch system's stop): raised in the main thread where
    Ctrl-C raises :class:`KeyboardInterrupt`, so that every command stops the same way."""


def _terminated(signum: int, frame: object) -> None:
    raise Terminated()


def stops_not_lost(previous: Callable[[Any], Any]) -> Callable[[Any], Any]:
    """A :data:`sys.unraisablehook` for the ``evbots`` process (``cli.main.main`` installs
    it; nothing does on import): Python swallows an exception raised where it cannot
    propagate (a weakref callback of the import system, when Ctrl-C lands inside one),
    prints "Exception ignored in ..." with a traceback, and the command would run on. A
    :class:`KeyboardInterrupt` there (:class:`Terminated` too) is delivered again to the
    main thread a moment later (from a timer thread: delivered at once, the handler would
    run inside this hook, where it is swallowed again), so the command stops as on every
    other Ctrl-C or ``SIGTERM``; the
    start-up handlers' ``SystemExit`` (their line already written) ends the process with
    its status; every other exception goes to ``previous``."""
    import _thread
    import os
    import signal
    import sys
    import threading

    def hook(unraisable: Any) -> None:
        exc = unraisable.exc_value
        if isinstance(exc, KeyboardInterrupt):
            signum = signal.SIGTERM if isinstance(exc, Terminated) else signal.SIGINT
            threading.Timer(0.05, _thread.interrupt_main, (signum,)).start()
            return
        if isinstance(exc, SystemExit):
            sys.stderr.flush()
            os._exit(exc.code if isinstance(exc.code, int) else 1)
        previous(unraisable)

    return hook


def stop_behind(exc: BaseException) -> KeyboardInterrupt | None:
    """The Ctrl-C (or :class:`Terminated`) behind ``exc``, or None: a stop that lands in
    C code which calls back into Python (Numba loading a cached kernel,
    ``_numba_unpickle``) comes out as another exception, e.g. ``SystemError: ... returned
    a result with an exception set``, whose ``__cause__`` or ``__context__`` is the
    :class:`KeyboardInterrupt`; the command stops as on every other Ctrl-C."""
    seen: set[int] = set()
    todo: list[BaseException | None] = [exc]
    while todo:
        e = todo.pop()
        if e is None or id(e) in seen:
            continue
        seen.add(id(e))
        if isinstance(e, KeyboardInterrupt):
            return e
        todo += [e.__cause__, e.__context__]
    return None


def interrupted(exc: BaseException, detail: str = "") -> typer.Exit:
    """The line and the exit for Ctrl-C (``interrupted``, 130) or ``SIGTERM``
    (``terminated``, 143: 128 + the signal, as a shell reports it), with ``detail`` (what
    is saved, how to continue) after a semicolon."""
    word, code = ("terminated", 143) if isinstance(exc, Terminated) else ("interrupted", 130)
    typer.echo(word + (f"; {detail}" if detail else ""), err=True)
    return typer.Exit(code)


def _handle_sigterm() -> bool:
    """Until :func:`_unhandle_sigterm`, ``SIGTERM`` raises :class:`Terminated` in the main
    thread; whether the handler was installed (not where another one was in place)."""
    import signal
    import threading

    if threading.current_thread() is threading.main_thread() and \
            signal.getsignal(signal.SIGTERM) in (signal.SIG_DFL, None):
        signal.signal(signal.SIGTERM, _terminated)
        return True
    return False


def _unhandle_sigterm() -> None:
    """``SIGTERM`` back to its default when the command ends, so that a command run
    inside another program (a notebook, a test runner, ``CliRunner``) leaves that
    program's processes, and those it forks later, as they were."""
    import signal

    if signal.getsignal(signal.SIGTERM) is _terminated:
        signal.signal(signal.SIGTERM, signal.SIG_DFL)


def _interrupted_while_parsing(signum: int, frame: object) -> None:
    import sys

    sys.stderr.write("interrupted\n")
    sys.exit(130)


#: The SIGINT handler in place before :class:`OneLineErrorsGroup` parsed the command line
#: (None when it installed none).
_SAVED_SIGINT: list[Any] = []


def _restore_sigint() -> None:
    import signal

    if _SAVED_SIGINT and signal.getsignal(signal.SIGINT) is _interrupted_while_parsing:
        signal.signal(signal.SIGINT, _SAVED_SIGINT.pop())


def guard(fn: Callable[..., Any]) -> Callable[..., Any]:
    """Wrap a command so that bad input and machine faults are one line and exit 2, and
    Ctrl-C is one line and exit 130, ``SIGTERM`` one line and exit 143 (never a
    traceback)."""

    @functools.wraps(fn)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        _restore_sigint()  # the command's own Ctrl-C handling (KeyboardInterrupt) from here
        installed = _handle_sigterm()  # and SIGTERM's, the same way
        try:
            return fn(*args, **kwargs)
        except (typer.Exit, typer.Abort, ClickException):
            raise
        except KeyboardInterrupt as exc:
            raise interrupted(exc) from None
        except Exception as exc:  # noqa: BLE001 - mapped to one line, or re-raised
            stop = stop_behind(exc)
            if stop is not None:
                raise interrupted(stop) from None
            line = _one_line(exc)
            if line is None:
                raise
            raise fail(line) from None
        finally:
            if installed:
                _unhandle_sigterm()

    return wrapper


def guard_app(app: typer.Typer) -> typer.Typer:
    """:func:`guard` every command of ``app`` and of its sub-apps (call once, at the end
    of building the command line)."""
    for info in app.registered_commands:
        if info.callback is not None and not getattr(info.callback, "_guarded", False):
            info.callback = guard(info.callback)
            # a function's own attribute (guarded once), which the checker does not follow
            info.callback._guarded = True  # type: ignore[attr-defined]
    for group in app.registered_groups:
        if group.typer_instance is not None:
            guard_app(group.typer_instance)
    return app


def _short_value(value: Any) -> str:
    """A value for a message, shortened past 40 characters (a 5 000-digit number)."""
    try:
        text = str(value)
    except ValueError:  # an int too long for str() (more than 4300 digits)
        return "an integer of more than 4300 digits"
    if len(text) <= 40:
        return text
    return f"{text[:10]}…{text[-10:]} ({len(text)} characters)"


def usage_error_line(exc: ClickException) -> str:
    """One line for a usage error of the command line: the option (or argument) and the
    value it was given, what is wrong, and where the help is.

    ``--seeds 0`` gives ``--seeds 0: input should be greater than or equal to 1 (evbots
    reproduce --help)``; an unknown option or command, a missing option and the like keep
    click's own message, on one line.
    """
    from typer._click.exceptions import BadParameter

    ctx = getattr(exc, "ctx", None)
    where = f" ({ctx.command_path} --help)" if ctx is not None else ""
    param = getattr(exc, "param", None)
    if isinstance(exc, BadParameter) and param is not None and type(exc) is BadParameter:
        name = next((o for o in param.opts if o.startswith("--")), None) or \
            (param.opts[0] if param.opts else param.name or "value")
        cause = exc.__cause__
        errors = cause.errors() if cause is not None and hasattr(cause, "errors") else None
        if errors:
            value, what = errors[0].get("input"), str(errors[0]["msg"])
            if what[:1].isupper():
                what = what[0].lower() + what[1:]
            shown = "" if value is None else f" {value!r}" if isinstance(value, str) and (
                not value or any(c.isspace() for c in value)) else f" {_short_value(value)}"
            return f"{name}{shown}: {what}{where}"
        return f"{name}: {exc.message}{where}"
    text = " ".join(line.strip() for line in exc.format_message().splitlines() if line.strip())
    return f"{text}{where}"


def _plain_flags(command: Any) -> None:
    """Boolean flags take no value: show them in help as ``--json``, not ``--json <bool>``
    (typer 0.29's rich help prints every option's type)."""
    for param in getattr(command, "params", ()):
        if getattr(param, "is_flag", False) and param.metavar is None:
            param.metavar = ""
    if not getattr(command, "_plain_help_flag", False):
        help_option = command.get_help_option

        def plain_help_option(ctx: Any) -> Any:
            opt = help_option(ctx)
            if opt is not None and opt.metavar is None:
                opt.metavar = ""
            return opt

        command.get_help_option = plain_help_option
        command._plain_help_flag = True
    for sub in getattr(command, "commands", {}).values():
        _plain_flags(sub)


class OneLineErrorsGroup(TyperGroup):
    """The root group of ``evbots``: usage errors (a bad or missing option or value, an
    unknown command) are one line on stderr and exit 2, like every other user error
    (:func:`usage_error_line`), not typer's boxed panel; flags show no ``<bool>``."""

    def main(self, args: Sequence[str] | None = None, prog_name: str | None = None,
             complete_var: str | None = None, standalone_mode: bool = True,
             windows_expand_args: bool = True, **extra: Any) -> Any:
        import signal
        import sys
        import threading

        _plain_flags(self)
        if not standalone_mode:
            return super().main(args, prog_name, complete_var, standalone_mode=False,
                                windows_expand_args=windows_expand_args, **extra)
        # Ctrl-C while typer parses (it imports pydantic to coerce values) is one line and
        # exit 130 too; guard() hands Ctrl-C back to the command when it starts
        current = signal.getsignal(signal.SIGINT)
        start_up = getattr(current, "evbots_start_up", False)  # cli.main's, until here
        if threading.current_thread() is threading.main_thread() and (
                current is signal.default_int_handler or start_up):
            signal.signal(signal.SIGINT, _interrupted_while_parsing)
            _SAVED_SIGINT.append(signal.default_int_handler if start_up else current)
        try:
            rv = super().main(args, prog_name, complete_var, standalone_mode=False,
                              windows_expand_args=windows_expand_args, **extra)
        except ClickException as exc:
            typer.echo(f"error: {usage_error_line(exc)}", err=True)
            sys.exit(exc.exit_code)
        except typer.Abort:
            typer.echo("aborted", err=True)
            sys.exit(1)
        finally:
            _restore_sigint()
        sys.exit(rv if isinstance(rv, int) else 0)
