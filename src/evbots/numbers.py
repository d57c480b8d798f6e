"""Integers read from files are bounded by their digits where they are read (docs/limits.md).

Python reads an integer of any length: a 400-digit weight in a network file, or a scene
coordinate, then fails deep inside with ``OverflowError`` when it becomes a float, and one of
more than 4 300 digits fails with a message about ``sys.set_int_max_str_digits``. Every JSON
and TOML file evbots reads passes through here first:

* :func:`loads_json` parses JSON without converting long integers (a 5 000-digit one costs
  nothing) and refuses any integer of more than :data:`MAX_INT_DIGITS` digits;
* :func:`check_integers` does the same for data already parsed (TOML).

The refusal is one line naming the file, the field and the value (shortened), for example
``run.json: mutation.weight_range: integer 100…000 (401 digits) is out of range (at most
19 digits; docs/limits.md)``. Each field's own range (seeds, sizes, coordinates) is then
checked by the reader of that field, with numbers that are now small enough to compare.
"""

from __future__ import annotations

import json
import math
from typing import Any

__all__ = ["MAX_INT_DIGITS", "NumberOutOfRange", "loads_json", "check_integers"]

#: Most digits of an integer in a file: 2^63 - 1 (the largest seed) has 19.
MAX_INT_DIGITS = 19


class NumberOutOfRange(ValueError):
    """An integer of too many digits in a file (the message is one line; ``detail`` is
    the message without the file's name, for readers that add it themselves)."""

    def __init__(self, source: str, detail: str) -> None:
        super().__init__(f"{source}: {detail}")
        self.detail = detail


class _LongInteger(str):
    """The text of a JSON integer too long to convert (kept as text, refused later)."""


def _parse_int(text: str) -> int | _LongInteger:
    if len(text.lstrip("-")) > MAX_INT_DIGITS:
        return _LongInteger(text)
    return int(text)


def _digits(value: int | _LongInteger) -> int:
    if isinstance(value, str):
        return len(value.lstrip("-"))
    return max(1, math.floor(abs(value).bit_length() * math.log10(2)) + 1)


def _shown(value: int | _LongInteger, digits: int) -> str:
    sign = "-" if (value.startswith("-") if isinstance(value, str) else value < 0) else ""
    if isinstance(value, str):
        body = value.lstrip("-")
        return sign + body[:3] + "…" + body[-3:]
    return f"{sign}about 1e{digits - 1}"


def _field(path: list[str | int]) -> str:
    out = ""
    for part in path:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out or "the document"


def _first_long(data: Any, path: list[str | int]) -> tuple[list[str | int], Any] | None:
    """The path and value of the first integer of more than MAX_INT_DIGITS digits."""
    stack: list[tuple[Any, list[str | int]]] = [(data, path)]
    while stack:
        value, where = stack.pop()
        if isinstance(value, _LongInteger):
            return where, value
        if (
            isinstance(value, int)
            and not isinstance(value, bool)
            and abs(value) >= 10**MAX_INT_DIGITS
        ):
            return where, value
        if isinstance(value, dict):
            stack.extend((v, [*where, str(k)]) for k, v in reversed(value.items()))
        elif isinstance(value, list):
            stack.extend((v, [*where, i]) for i, v in reversed(list(enumerate(value))))
    return None


def check_integers(data: Any, source: str) -> Any:
    """``data`` unchanged, or :class:`NumberOutOfRange` naming ``source``, the field and
    the value of its first integer of more than :data:`MAX_INT_DIGITS` digits."""
    found = _first_long(data, [])
    if found is None:
        return data
    where, value = found
    digits = _digits(value)
    raise NumberOutOfRange(
        source,
        f"{_field(where)}: integer {_shown(value, digits)} "
        f"({digits} digits) is out of range (at most "
        f"{MAX_INT_DIGITS} digits; docs/limits.md)",
    )


def loads_json(text: str, source: str) -> Any:
    """``json.loads(text)`` with every integer bounded (:func:`check_integers`).

    Raises:
        NumberOutOfRange: an integer of more than :data:`MAX_INT_DIGITS` digits.
        json.JSONDecodeError, RecursionError: as :func:`json.loads`.
    """
    return check_integers(json.loads(text, parse_int=_parse_int), source)
