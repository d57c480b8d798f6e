"""Built-in worlds (docs/worlds.md) shipped as text files in ``evbots/worlds/builtin``."""

from __future__ import annotations

from functools import lru_cache
from importlib import resources
from pathlib import Path

from evbots.worlds.format import WorldError, parse_world, read_world_file
from evbots.worlds.placement import check_room
from evbots.worlds.world import World

#: Built-in world names in display order.
BUILTIN_WORLDS: tuple[str, ...] = (
    "train1", "train2", "train3", "train4", "train5", "train6", "train7",
    "test1", "test2", "test3", "huge", "maze", "aggregate", "empty",
)
#: The environmental-incremental sequence of Fig 5.1.
TRAINING_SEQUENCE: tuple[str, ...] = BUILTIN_WORLDS[:7]
#: The testing worlds of Fig 6.1.
TEST_WORLDS: tuple[str, ...] = ("test1", "test2", "test3")


def builtin_text(name: str) -> str:
    """The text of a built-in world file."""
    return resources.files("evbots.worlds").joinpath("builtin", f"{name}.txt").read_text()


def builtin_description(name: str) -> str:
    """The comment line at the top of a built-in world file."""
    first = builtin_text(name).splitlines()[0]
    return first.lstrip("# ").strip()


@lru_cache(maxsize=64)
def _load_builtin(name: str) -> World:
    return parse_world(builtin_text(name), path=f"<builtin {name}>", default_name=name)


def load_world(name_or_path: str | Path) -> World:
    """A built-in world by name, or a world file by path.

    Raises:
        WorldError: an unknown name, a missing file or a malformed file (one line).
    """
    s = str(name_or_path)
    if s in BUILTIN_WORLDS:
        return _load_builtin(s)
    p = Path(s)
    if p.suffix == "" and not p.exists() and "/" not in s:
        raise WorldError(f"{s}: no built-in world of that name (built-in: "
                         + ", ".join(BUILTIN_WORLDS) + ") and no such file")
    world = read_world_file(p)

    check_room(world, path=str(p))
    return world
