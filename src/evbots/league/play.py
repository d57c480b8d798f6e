"""Playing league rounds through the batched engine.

``play_league(DIR, games=N, worlds=..., seed=S)`` plays ``N / 2`` reciprocal pairs in
rounds of ``round_pairs`` (128) pairs. Each round is scheduled by
:func:`evbots.league.schedule.schedule_round` from the current ratings; its games are
played in one :func:`evbots.game.engine.play_matches` call per world (the 400-step
evaluation limit by default), recorded, and rated in order of game id, all in one
transaction.

**Games, starts and seeds.** Games take consecutive ids across the league's life; a
reciprocal pair is games ``g`` (``i`` red, ``j`` green) and ``g + 1`` (``j`` red, ``i``
green) from the same start. Pair ``k = (g - 1) / 2`` of the league plays in world
``worlds[k mod len(worlds)]``; its start is drawn by
:func:`evbots.worlds.random_placement` from ``default_rng(SeedSequence([S, 12, 0, g]))``,
and game ``h`` takes the engine seed ``SeedSequence([S, 12, 1, h])`` (purpose key 12; the
evaluation tournaments use 10, best selection 11). A game's result therefore depends only
on the session seed, its id, its two controllers and its world: the same seed and the same
entrants added in the same order give the same games and the same table, and playing more
or adding entrants continues the league from where it stands.

**Task.** Every game plays the league's task (docs/tasks.md; ``ctf`` unless the league
was created for another, :mod:`evbots.league.entrants`); a Capture the Flag league's games
are played exactly as before tasks existed (no game options are passed).
"""

from __future__ import annotations

import fcntl
import time
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from evbots.evaluation.tournament import DEFAULT_WORLDS
from evbots.game.types import GameOptions
from evbots.league.db import Game, LeagueError, open_league
from evbots.league.entrants import league_task, load_controllers
from evbots.league.ratings import RatingState, compute_ratings
from evbots.league.schedule import schedule_round
from evbots.limits import MAX_SEED, MAX_STEPS
from evbots.tasks import DEFAULT_TASK
from evbots.worlds import load_world, random_placement

__all__ = ["LEAGUE_PURPOSE", "ROUND_PAIRS", "MAX_GAMES", "MAX_ROUND_PAIRS", "MAX_ACTIVE",
           "game_seed", "pair_start", "check_play_args", "play_league"]

LEAGUE_PURPOSE = 12
#: Reciprocal pairs per round (ratings are updated between rounds).
ROUND_PAIRS = 128
#: Most games one ``play`` call may ask for.
MAX_GAMES = 10_000_000
#: Most reciprocal pairs per round (bounds the memory of one round's engine calls).
MAX_ROUND_PAIRS = 4096
#: Most active entrants (a round scores every pair of them).
MAX_ACTIVE = 1000


def game_seed(seed: int, game_id: int) -> int:
    """The engine seed of league game ``game_id`` in a session with seed ``seed``."""
    seq = np.random.SeedSequence([int(seed), LEAGUE_PURPOSE, 1, int(game_id)])
    return int(seq.generate_state(1, np.uint64)[0])


def pair_start(world: Any, seed: int, first_game_id: int) -> Any:
    """The start (a :class:`~evbots.worlds.placement.Placement`) of the reciprocal pair
    whose first game is ``first_game_id``."""
    rng = np.random.default_rng(np.random.SeedSequence([int(seed), LEAGUE_PURPOSE, 0,
                                                        int(first_game_id)]))
    return random_placement(world, rng)


@contextmanager
def _play_lock(directory: Path) -> Iterator[None]:
    """Hold ``DIR/play.lock`` (an advisory ``flock``) while playing: game ids are taken in
    sequence, so two plays of one league at once would collide.

    Raises:
        LeagueError: another play holds the lock.
    """
    with open(directory / "play.lock", "a") as f:
        try:
            fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise LeagueError(f"{directory}: another 'evbots league play' is playing this "
                              "league; wait for it to finish") from None
        try:
            yield
        finally:
            fcntl.flock(f, fcntl.LOCK_UN)


def check_play_args(games: int, worlds: Sequence[str], seed: int, max_steps: int,
                    round_pairs: int) -> None:
    """Refuse bad ``play`` arguments (one-line :class:`LeagueError`)."""
    if games < 2 or games % 2 or games > MAX_GAMES:
        raise LeagueError(f"--games {games}: must be an even number (reciprocal pairs) from "
                          f"2 to {MAX_GAMES:,}")
    if not worlds:
        raise LeagueError("--worlds: no worlds given")
    if not 0 <= seed <= MAX_SEED:
        raise LeagueError(f"--seed {seed}: must be from 0 to {MAX_SEED}")
    if not 1 <= max_steps <= MAX_STEPS:
        raise LeagueError(f"--max-steps {max_steps}: must be from 1 to {MAX_STEPS}")
    if not 1 <= round_pairs <= MAX_ROUND_PAIRS:
        raise LeagueError(f"--round-pairs {round_pairs}: must be from 1 to {MAX_ROUND_PAIRS}")


def _play_round(pairs: list[tuple[int, int]], first_id: int, seed: int,
                worlds: Sequence[str], loaded: dict[str, Any], controllers: list[Any],
                slot: dict[int, int], max_steps: int, options: Any = None) -> list[Game]:
    """Play a round's reciprocal pairs, one engine call per world; games by id (session
    and round 0, filled in by the caller); ``options``: the game options (the task)."""
    # local: read when called, so that a test can replace it on its module
    from evbots.game.engine import play_matches

    by_world: dict[str, list[tuple[int, int, int, Any]]] = {}
    for k, (i, j) in enumerate(pairs):
        gid = first_id + 2 * k
        world = worlds[((gid - 1) // 2) % len(worlds)]
        start = pair_start(loaded[world], seed, gid)
        by_world.setdefault(world, []).extend([(gid, i, j, start), (gid + 1, j, i, start)])
    games: list[Game] = []
    for world, rows in by_world.items():
        robots = np.stack([r[3].robots for r in rows])
        goals = np.stack([r[3].goals for r in rows])
        red = np.array([slot[r[1]] for r in rows], dtype=np.int64)
        green = np.array([slot[r[2]] for r in rows], dtype=np.int64)
        seeds = np.array([game_seed(seed, r[0]) for r in rows], dtype=np.uint64)
        res = play_matches(loaded[world], robots, goals, controllers, red, green, max_steps,
                           seeds, options).results
        games += [Game(r[0], 0, 0, r[1], r[2], world, seed, int(w), int(s))
                  for r, w, s in zip(rows, res.winner, res.steps, strict=True)]
    return sorted(games, key=lambda g: g.id)


def play_league(league_dir: Any, games: int = 240, worlds: Sequence[str] = DEFAULT_WORLDS,
                seed: int = 1, max_steps: int = 400, round_pairs: int = ROUND_PAIRS,
                log: Callable[[str], None] | None = None,
                task: str | None = None) -> dict[str, Any]:
    """Play ``games`` more games between the league's active entrants (module docstring).

    ``task``: None, or the task the caller expects the league to play (refused when it is
    not the league's).

    Returns:
        ``{"session", "games", "rounds", "seconds", "games_per_minute"}``, and ``"task"``
        when it is not ``ctf``.

    Raises:
        LeagueError: bad arguments, not a league, fewer than two active entrants, or an
            entrant that cannot be loaded (checked before any game is played).
        evbots.worlds.WorldError: a world cannot be loaded.
    """
    check_play_args(games, worlds, seed, max_steps, round_pairs)
    loaded = {w: load_world(w) for w in worlds}
    t0 = time.perf_counter()
    with open_league(league_dir) as league, _play_lock(league.directory):
        active = [e for e in league.entrants() if not e.retired]
        if len(active) < 2:
            raise LeagueError(f"{league.directory}: {len(active)} active entrant(s); a game "
                              "needs 2 ('evbots league add NAME CTRL')")
        if len(active) > MAX_ACTIVE:
            raise LeagueError(f"{league.directory}: {len(active)} active entrants, at most "
                              f"{MAX_ACTIVE} can play ('evbots league retire NAME')")
        options = _task_options(league, task)
        controllers = load_controllers(league, active)
        slot = {e.id: k for k, e in enumerate(active)}
        ids = [e.id for e in active]
        state: RatingState = compute_ratings(league.games())
        session: int | None = None
        left, round_no, played = games // 2, 0, 0
        while left:
            n = min(round_pairs, left)
            first_id = league.next_game_id()
            rng = np.random.default_rng(np.random.SeedSequence([seed, LEAGUE_PURPOSE, 2,
                                                                first_id]))
            pairs = schedule_round(state, ids, n, rng)
            results = _play_round(pairs, first_id, seed, worlds, loaded, controllers, slot,
                                  max_steps, options)
            with league.transaction() as con:
                if session is None:
                    session = league.new_session(con, seed, worlds, max_steps, games,
                                                 round_pairs)
                played_round = [replace(g, session=session, round=round_no) for g in results]
                league.insert_games(con, played_round)
                state.update(played_round)
                league.write_ratings(con, state.table(e.id for e in league.entrants()))
            left -= n
            played += len(played_round)
            round_no += 1
            if log:
                log(f"round {round_no}: {played} of {games} games")
        playing = league.task
    seconds = time.perf_counter() - t0
    out: dict[str, Any] = {"session": session, "games": played, "rounds": round_no,
                           "seconds": seconds,
                           "games_per_minute": 60.0 * played / seconds if seconds > 0 else 0.0}
    if playing != DEFAULT_TASK:
        out["task"] = playing
    return out


def _task_options(league: Any, task: str | None) -> Any:
    """The game options of the league's task (None for ``ctf``: the games of before)."""
    league_task(league, league.directory, task)  # refuses another task than the league's
    return None if league.task == DEFAULT_TASK else GameOptions(task=league.task)
