"""Environmental-incremental evolution (dissertation 5.3.1, 5.4).

After each generation's tournament the wins of the focal individuals (at most 2P = 80 per
tournament; with several tournaments per generation, their mean) are appended to the
history **of the current world**. The rolling mean over the last ``window`` (5) generations
*spent in the current world* is compared with the ``threshold`` (18): when it reaches the
threshold and at least ``min_stay`` (5) generations were spent in this world, the next
generation plays in the next world of the sequence; after the last world (``train7``) the
sequence starts again at the first. The wins metric never enters selection.

With ``enabled = False`` (the all-in-one populations 1 and 2) the world never changes; the
rolling mean is still computed and recorded.

:class:`WorldState` is a small immutable value that goes into every checkpoint.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

__all__ = ["Schedule", "WorldState", "advance"]


@dataclass(frozen=True)
class Schedule:
    """The world sequence and the rule for moving on (dissertation 5.3.1)."""

    worlds: tuple[str, ...]
    enabled: bool = True
    threshold: float = 18.0
    window: int = 5
    min_stay: int = 5

    def __post_init__(self) -> None:
        object.__setattr__(self, "worlds", tuple(self.worlds))
        if not self.worlds:
            raise ValueError("the world sequence is empty")
        if self.window < 1 or self.min_stay < 1:
            raise ValueError("window and min_stay must be >= 1")


@dataclass(frozen=True)
class WorldState:
    """Where the population is in the world sequence.

    Attributes:
        index: index of the current world in ``Schedule.worlds``.
        generations_in_world: generations played so far in the current world.
        recent_wins: wins of the last ``window`` generations in the current world.
        cycles: completed passes through the whole sequence.
    """

    index: int = 0
    generations_in_world: int = 0
    recent_wins: tuple[float, ...] = ()
    cycles: int = 0

    def to_json(self) -> dict[str, Any]:
        return {"index": self.index, "generations_in_world": self.generations_in_world,
                "recent_wins": list(self.recent_wins), "cycles": self.cycles}

    @classmethod
    def from_json(cls, d: dict[str, Any]) -> WorldState:
        return cls(index=int(d["index"]), generations_in_world=int(d["generations_in_world"]),
                   recent_wins=tuple(float(w) for w in d["recent_wins"]),
                   cycles=int(d["cycles"]))


def advance(schedule: Schedule, state: WorldState, wins: float
            ) -> tuple[WorldState, float, bool]:
    """Record one generation's wins; return (next state, rolling mean, moved on).

    The rolling mean is the one of the generation just played (computed before any move).
    """
    recent = (state.recent_wins + (float(wins),))[-schedule.window:]
    rolling = sum(recent) / len(recent)
    stayed = state.generations_in_world + 1
    if schedule.enabled and rolling >= schedule.threshold and stayed >= schedule.min_stay:
        nxt = (state.index + 1) % len(schedule.worlds)
        cycles = state.cycles + (1 if nxt == 0 else 0)
        return WorldState(index=nxt, generations_in_world=0, recent_wins=(),
                          cycles=cycles), rolling, True
    return WorldState(index=state.index, generations_in_world=stayed, recent_wins=recent,
                      cycles=state.cycles), rolling, False
