"""A generation asked for: the explicit state between :meth:`Evolution.ask
<evbots.evolution.generation.Evolution.ask>` and :meth:`Evolution.tell
<evbots.evolution.generation.Evolution.tell>` (evosax style, docs/evolution.md).

``ask()`` returns an :class:`Asked`: the generation it is for, its tournaments and their
game batches (one per tournament, in order). It reads as the sequence of its batches
(``for batch in asked``, ``len(asked)``, ``asked[0]``), so a driver plays it as it would a
list, and hands it back with the results: ``tell(asked, results)``. ``tell`` refuses an
``Asked`` of another generation (asked before the last ``tell``) or of another
:class:`~evbots.evolution.generation.Evolution`, with :class:`AskTellError`.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from typing import overload

from evbots.evolution.tournament import Tournament
from evbots.game.types import GameBatch

__all__ = ["Asked", "AskTellError"]


class AskTellError(RuntimeError):
    """``tell`` was given what its own ``ask`` did not return for this generation."""


@dataclass(frozen=True, eq=False)
class Asked(Sequence[GameBatch]):
    """Generation ``generation``'s ``tournaments`` and their ``batches`` (same order)."""

    generation: int
    tournaments: tuple[Tournament, ...]
    batches: tuple[GameBatch, ...]
    owner: object = field(repr=False)
    """The Evolution that asked (compared by identity in ``tell``)."""

    def __post_init__(self) -> None:
        if len(self.tournaments) != len(self.batches):
            raise ValueError(f"{len(self.tournaments)} tournaments for "
                             f"{len(self.batches)} batches")

    def __len__(self) -> int:
        return len(self.batches)

    def __iter__(self) -> Iterator[GameBatch]:
        return iter(self.batches)

    @overload
    def __getitem__(self, i: int) -> GameBatch: ...

    @overload
    def __getitem__(self, i: slice) -> Sequence[GameBatch]: ...

    def __getitem__(self, i: int | slice) -> GameBatch | Sequence[GameBatch]:
        return self.batches[i]


def check_asked(asked: object, owner: object, generation: int) -> Asked:
    """``asked``, when it is what ``owner`` asked for at ``generation``; else AskTellError
    naming what is wrong."""
    if not isinstance(asked, Asked):
        raise AskTellError("tell() without a matching ask(): tell(asked, results) takes "
                           f"what ask() returned, not {type(asked).__name__}")
    if asked.owner is not owner:
        raise AskTellError("tell() without a matching ask(): this was asked of another "
                           "Evolution")
    if asked.generation != generation:
        raise AskTellError(f"tell() without a matching ask(): asked for generation "
                           f"{asked.generation}, the run is at generation {generation}")
    return asked
