"""The world text format (docs/worlds.md): ASCII art under a small header.

Example::

    # evbots world: lines starting with '#' before the '---' line are comments
    name: train1
    cell_size: 1.0
    scale: 4
    ---
    ##################
    #................#
    ...
    ##################

Header fields (``key: value``, one per line, all optional):

``name``
    the world's name (default: the file's stem);
``cell_size``
    edge of one grid cell in inches (default 1.0);
``scale``
    each character of the art stands for a ``scale × scale`` block of cells (default 1).

After the ``---`` line comes the art: one line per row, the **top row first**, ``#`` for
wall and ``.`` for free space. Rows must all have the same length and the outermost
ring of characters must be wall (the world is enclosed). Blank lines after the art are
ignored. Every error names the file, the line and the fault (:class:`WorldError`).
A UTF-8 byte-order mark and CRLF line endings are accepted.

**Limits** (checked before anything is allocated, docs/limits.md): a world file is at
most :data:`MAX_WORLD_BYTES` bytes and a world at most :data:`MAX_WORLD_CELLS` grid cells
after scaling (the largest built-in world, ``huge``, has 432 x 432).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from evbots.fileio import FileRefused, read_bounded
from evbots.limits import MAX_CELL_SIZE
from evbots.worlds.world import World

WALL_CHAR = "#"
FREE_CHAR = "."
HEADER_KEYS = ("name", "cell_size", "scale")
#: Largest world file read (bytes): far above any hand-drawn map.
MAX_WORLD_BYTES = 4 * 1024 * 1024
#: Largest world (grid cells, after ``scale``): 2048 x 2048.
MAX_WORLD_CELLS = 2048 * 2048


class WorldError(ValueError):
    """A world file or name that cannot be used; the message is one line for the user."""


def _fault(path: str, line: int | None, message: str) -> WorldError:
    where = f"{path}:{line}" if line is not None else path
    return WorldError(f"{where}: {message}")


def parse_world(text: str, path: str = "<world>", default_name: str = "world") -> World:
    """Parse the text of a world file into a :class:`World`.

    Raises:
        WorldError: naming ``path``, the line and the fault.
    """
    text = text.removeprefix("\ufeff")
    if not text.strip():
        raise _fault(path, None, "empty world file")
    lines = text.splitlines()
    try:
        sep = next(k for k, line in enumerate(lines) if line.strip() == "---")
    except StopIteration:
        raise _fault(path, None, "no '---' line separating the header from the map") from None
    header: dict[str, str] = {}
    for k in range(sep):
        raw = lines[k].strip()
        if not raw or raw.startswith("#"):
            continue
        if ":" not in raw:
            raise _fault(path, k + 1, f"header line is not 'key: value': {raw[:40]!r}")
        key, value = (s.strip() for s in raw.split(":", 1))
        if key not in HEADER_KEYS:
            raise _fault(path, k + 1, f"unknown header field {key!r} (known: "
                         + ", ".join(HEADER_KEYS) + ")")
        header[key] = value
    name = header.get("name", default_name) or default_name
    cell_size = _number(header.get("cell_size", "1.0"), float, path, lines, "cell_size")
    scale = _number(header.get("scale", "1"), int, path, lines, "scale")
    if not (0 < cell_size <= MAX_CELL_SIZE):  # NaN and infinity fail too
        raise _fault(path, _line_of(lines, "cell_size"), "cell_size must be a positive "
                     f"number of at most {MAX_CELL_SIZE:g}, got "
                     f"{_short(header.get('cell_size', ''))}")
    if not 1 <= scale <= MAX_WORLD_CELLS:  # then the cell count below cannot be huge
        raise _fault(path, _line_of(lines, "scale"), "scale must be a positive integer of "
                     f"at most {MAX_WORLD_CELLS}, got {_short(header['scale'])}")

    art: list[tuple[int, str]] = []
    for k in range(sep + 1, len(lines)):
        row = lines[k].rstrip("\r\n").rstrip()
        if row:
            art.append((k + 1, row))
    if not art:
        raise _fault(path, sep + 1, "no map rows after '---'")
    # Blank lines inside the map are an error (only trailing blank lines are allowed).
    first, last = art[0][0], art[-1][0]
    if last - first + 1 != len(art):
        gap = next(n for n in range(first, last + 1) if n not in {a for a, _ in art})
        raise _fault(path, gap, "blank line inside the map")
    width = len(art[0][1])
    for line_no, row in art:
        bad = next((c for c in row if c not in (WALL_CHAR, FREE_CHAR)), None)
        if bad is not None:
            col = row.index(bad) + 1
            raise _fault(path, line_no, f"unknown character {bad!r} at column {col} "
                         f"(use '{WALL_CHAR}' for wall, '{FREE_CHAR}' for free)")
        if len(row) != width:
            raise _fault(path, line_no, f"ragged row: {len(row)} characters, expected {width}")
    if width < 3 or len(art) < 3:
        raise _fault(path, first, "map smaller than 3 x 3 characters")
    if width * len(art) * scale * scale > MAX_WORLD_CELLS:
        raise _fault(path, _line_of(lines, "scale"),
                     f"world of {len(art) * scale} x {width * scale} cells is larger than "
                     f"the limit of {MAX_WORLD_CELLS} cells (docs/limits.md)")
    chars = np.array([[c == WALL_CHAR for c in row] for _, row in art], dtype=bool)
    ring_ok = chars[0].all() and chars[-1].all() and chars[:, 0].all() and chars[:, -1].all()
    if not ring_ok:
        bad_row = next(r for r in range(len(art))
                       if not (chars[r, 0] and chars[r, -1])
                       or (r in (0, len(art) - 1) and not chars[r].all()))
        raise _fault(path, art[bad_row][0], "no enclosing border: the outermost ring must be "
                     "all wall ('#')")
    walls_top_first = np.kron(chars, np.ones((scale, scale), dtype=bool)).astype(bool)
    return World(name=name, cell_size=float(cell_size), walls=walls_top_first[::-1].copy())


def _line_of(lines: list[str], key: str) -> int | None:
    for k, line in enumerate(lines):
        if line.strip().startswith(key):
            return k + 1
    return None


def _short(value: str) -> str:
    """``value`` for a message: at most 24 characters (a 5 000-digit number is shortened)."""
    return value if len(value) <= 24 else f"{value[:10]}…{value[-10:]} ({len(value)} characters)"


def _number(value: str, kind: type, path: str, lines: list[str], key: str):
    try:
        return kind(value)
    except ValueError:
        raise _fault(path, _line_of(lines, key),
                     f"{key} must be {'an integer' if kind is int else 'a number'}, "
                     f"got {_short(value)!r}") from None


def read_world_file(path: str | Path) -> World:
    """Read and parse a world file, with every fault reported as a :class:`WorldError`."""
    p = Path(path)
    if not p.exists():
        raise WorldError(f"{p}: no such world file (and no built-in world of that name)")
    if p.is_dir():
        raise WorldError(f"{p}: is a directory, not a world file")
    try:  # bounded: /dev/zero or a huge file is refused
        data = read_bounded(p, MAX_WORLD_BYTES, "world file")
    except OSError as exc:
        raise WorldError(f"{p}: cannot read ({exc.strerror or exc})") from None
    except FileRefused as exc:  # too large; a FIFO, a device, a socket
        raise WorldError(str(exc)) from None
    if b"\x00" in data:
        raise WorldError(f"{p}: binary file, not a world text file")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        raise WorldError(f"{p}:{line}: not UTF-8 text") from None
    return parse_world(text, path=str(p), default_name=p.stem)


def format_world(world: World, scale: int = 1) -> str:
    """Write ``world`` in the text format (inverse of :func:`parse_world`)."""
    walls = world.walls[::-1]
    if scale > 1:
        walls = walls[::scale, ::scale]
    rows = ["".join(WALL_CHAR if w else FREE_CHAR for w in row) for row in walls]
    header = [f"name: {world.name}", f"cell_size: {world.cell_size}", f"scale: {scale}", "---"]
    return "\n".join(header + rows) + "\n"
