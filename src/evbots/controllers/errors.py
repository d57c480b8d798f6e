"""The error of everything that turns a controller spec into a controller."""

from __future__ import annotations

__all__ = ["ControllerError"]


class ControllerError(ValueError):
    """A controller spec, file or class is unusable; the message is one line for the user."""
