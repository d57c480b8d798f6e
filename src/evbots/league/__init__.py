"""A rating league: every controller on one scale (dissertation 6.3 and 7.3.1, extended).

Chapter 6 compares controllers pair by pair in 240-game tournaments; a league places any
number of them (generations, seeds, conditions, hand-coded and user controllers) on one
OpenSkill rating scale from reciprocal games played through the batched engine.

Modules: :mod:`~.db` (the SQLite store of entrants and games), :mod:`~.entrants` (adding
and loading entrants), :mod:`~.ratings` (OpenSkill Plackett-Luce ratings recomputed from
the recorded games), :mod:`~.schedule` (which pairs play next), :mod:`~.play` (playing
rounds through the engine), :mod:`~.bradley_terry` (the check beside the ratings),
:mod:`~.table` (the league table), :mod:`~.study` (a league over a study's bests).
See docs/league.md.
"""

from evbots.league.db import LeagueError, create_league, open_league
from evbots.league.entrants import add_entrant, retire_entrant
from evbots.league.play import play_league
from evbots.league.table import league_table

__all__ = ["LeagueError", "create_league", "open_league", "add_entrant", "retire_entrant",
           "play_league", "league_table"]
