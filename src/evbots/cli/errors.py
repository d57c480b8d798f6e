"""Turning user-facing errors into one line on stderr and exit status 2."""

from __future__ import annotations

import contextlib
import errno
import functools
from collections.abc import Callable, Iterator
from typing import Any

import click
import typer

#: Exceptions whose message is meant for the user (bad input: files, fields, values).
USER_ERRORS: tuple[type[BaseException], ...] = ()


def register_user_error(*types: type[BaseException]) -> None:
    """Declare exception types whose message is a complete one-line user message."""
    global USER_ERRORS
    USER_ERRORS = USER_ERRORS + tuple(t for t in types if t not in USER_ERRORS)


def fail(message: str) -> typer.Exit:
    """Print ``error: message`` on stderr and return the exit to raise (status 2)."""
    typer.echo(f"error: {message}", err=True)
    return typer.Exit(2)


def refuse_existing(out: Any, force: bool, flag: str = "--out") -> None:
    """Refuse to overwrite an existing ``out`` file unless ``force`` (exit 2, one line)."""
    from pathlib import Path

    if out is not None and Path(out).exists() and not force:
        raise fail(f"{flag} {out}: already exists; refusing to overwrite it (add --force)")


@contextlib.contextmanager
def user_errors() -> Iterator[None]:
    """Context that maps registered user errors to one stderr line and exit 2."""
    try:
        yield
    except USER_ERRORS as exc:  # type: ignore[misc]
        raise fail(str(exc)) from None


def _one_line(exc: BaseException) -> str | None:
    """The user-facing line for an exception that is the user's or the machine's fault
    (bad input, missing or read-only folders, a full disk, a corrupt database), or None
    for a bug (which keeps its traceback)."""
    import sqlite3

    if isinstance(exc, USER_ERRORS):
        return str(exc).splitlines()[0] if str(exc) else type(exc).__name__
    if isinstance(exc, OSError):
        where = exc.filename if exc.filename is not None else ""
        what = exc.strerror or str(exc)
        if exc.errno == errno.ENOSPC:
            what += " (free some space and run again; nothing was half-written)"
        return f"{where}: {what}" if where else what
    if isinstance(exc, sqlite3.Error):
        return f"run database: {exc} (corrupt or not an evbots run.sqlite)"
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


def guard(fn: Callable[..., Any]) -> Callable[..., Any]:
    """Wrap a command so that bad input and machine faults are one line and exit 2, and
    Ctrl-C is one line and exit 130 (never a traceback)."""

    @functools.wraps(fn)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return fn(*args, **kwargs)
        except (typer.Exit, typer.Abort, click.exceptions.ClickException):
            raise
        except KeyboardInterrupt:
            typer.echo("interrupted", err=True)
            raise typer.Exit(130) from None
        except Exception as exc:  # noqa: BLE001 - mapped to one line, or re-raised
            line = _one_line(exc)
            if line is None:
                raise
            raise fail(line) from None

    return wrapper


def guard_app(app: typer.Typer) -> typer.Typer:
    """:func:`guard` every command of ``app`` and of its sub-apps (call once, at the end
    of building the command line)."""
    for info in app.registered_commands:
        if info.callback is not None and not getattr(info.callback, "_guarded", False):
            info.callback = guard(info.callback)
            info.callback._guarded = True  # type: ignore[attr-defined]
    for group in app.registered_groups:
        if group.typer_instance is not None:
            guard_app(group.typer_instance)
    return app
