"""OpenSkill ratings of a league: a pure function of the recorded games.

The model is ``openskill``'s Plackett-Luce (Weng and Lin 2011) with its defaults: a new
entrant starts at ``mu = 25``, ``sigma = 25 / 3``; ``beta = 25 / 6``, ``tau = 25 / 300``
(the small sigma added before every game, so that ratings can still move after many games).
Every game is a match of two teams of one controller each (a team's controller drives both
its robots, 5.3.3): the winner ranks first, the loser second; a draw (nobody reached the
opponent goal within the time limit) ranks both first.

:func:`compute_ratings` takes the games one by one in recorded order (game id) from fresh
ratings. :func:`evbots.league.play.play_league` updates ratings round by round with the very
same function (:class:`RatingState`), so the ratings stored in the database always equal a
recomputation from the games (a test checks it). The ``ordinal`` is ``mu - 3 sigma``, the
conservative estimate the table is sorted by.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

from openskill.models import PlackettLuce

from evbots.league.db import Game

__all__ = ["MODEL_NAME", "new_model", "RatingState", "compute_ratings", "ranks_of"]

MODEL_NAME = "openskill PlackettLuce (defaults: mu 25, sigma 25/3, beta 25/6, tau 25/300)"


def new_model() -> PlackettLuce:
    """The league's rating model (module docstring)."""
    return PlackettLuce()


def ranks_of(winner: int) -> list[float]:
    """openskill ranks of ``[red, green]`` for a game's ``winner`` (0 red, 1 green, -1
    draw); lower is better, equal ranks are a draw."""
    if winner == 0:
        return [0, 1]
    if winner == 1:
        return [1, 0]
    if winner == -1:
        return [0, 0]
    raise ValueError(f"winner must be 0, 1 or -1, got {winner}")


@dataclass
class RatingState:
    """Ratings of every entrant seen so far, and their game counts."""

    model: PlackettLuce = field(default_factory=new_model)
    ratings: dict[int, Any] = field(default_factory=dict)
    games: dict[int, int] = field(default_factory=dict)

    def rating(self, entrant: int) -> Any:
        """The entrant's rating (a fresh one if it has not played)."""
        if entrant not in self.ratings:
            self.ratings[entrant] = self.model.rating(name=str(entrant))
        return self.ratings[entrant]

    def update(self, games: Iterable[Game]) -> None:
        """Rate ``games`` one by one, in the order given."""
        for g in games:
            if g.red == g.green:
                raise ValueError(f"game {g.id}: an entrant cannot play itself")
            red, green = self.rating(g.red), self.rating(g.green)
            (new_red,), (new_green,) = self.model.rate([[red], [green]],
                                                       ranks=ranks_of(g.winner))
            self.ratings[g.red], self.ratings[g.green] = new_red, new_green
            self.games[g.red] = self.games.get(g.red, 0) + 1
            self.games[g.green] = self.games.get(g.green, 0) + 1

    def table(self, entrants: Iterable[int]) -> dict[int, tuple[float, float, float, int]]:
        """``{entrant: (mu, sigma, ordinal, games)}`` for ``entrants``."""
        out = {}
        for e in entrants:
            r = self.rating(e)
            out[e] = (float(r.mu), float(r.sigma), float(r.ordinal()), self.games.get(e, 0))
        return out


def compute_ratings(games: Iterable[Game]) -> RatingState:
    """The ratings that ``games`` give, taken in the order given from fresh ratings."""
    state = RatingState()
    state.update(sorted(games, key=lambda g: g.id))
    return state
