"""Turning user-facing errors into one line on stderr and exit status 2."""

from __future__ import annotations

import contextlib
from collections.abc import Iterator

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


@contextlib.contextmanager
def user_errors() -> Iterator[None]:
    """Context that maps registered user errors to one stderr line and exit 2."""
    try:
        yield
    except USER_ERRORS as exc:  # type: ignore[misc]
        raise fail(str(exc)) from None
