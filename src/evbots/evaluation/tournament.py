"""Evaluation tournaments (docs/evaluation.md; dissertation 6.1): CTRL against a fixed opponent.

A tournament in one world: ``pairs`` initial positions (120) drawn in sequence from
``numpy.random.default_rng(seed)`` (seed 1; a fresh generator per world, so every world
has "the seed-1 positions"), each played twice with the colours swapped: in game ``2i``
CTRL plays red and the opponent green, in game ``2i + 1`` the opponent plays red from the
same positions. That is 240 games per world, reported from CTRL's side with Wilson 95 %
intervals (:mod:`evbots.evaluation.stats`).

Game ``j`` of a world gets its own seed from
``SeedSequence([seed, EVAL_PURPOSE, crc32(world name), j])`` (the knowledge-based
controller's random rotations, random controllers, noise), so a game's outcome depends
only on (seed, world, j), never on the other games or the worlds' order.

All games of a world are played in one call of the batched engine
(:func:`evbots.game.engine.play_matches`); :func:`play_focal` plays many focal controllers
against one opponent in one call (e.g. the 40 networks of a population against ``kb``).
Given a ``progress`` callback, the same games are played in a few consecutive batches
(:func:`progress_batches`) and each batch is reported as it finishes; a game's outcome
does not depend on the batch it is played in (the engine's results do not depend on the
batch size), so the outcomes are identical.
"""

from __future__ import annotations

import zlib
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from evbots import limits
from evbots.evaluation.stats import DRAW, LOSS, WIN, outcome_record
from evbots.game.types import GameOptions
from evbots.limits import check_max_steps
from evbots.tasks import get_task

__all__ = ["EVAL_PURPOSE", "DEFAULT_WORLDS", "evaluation_games", "evaluation_placements",
           "evaluation_seeds", "play_focal", "evaluate", "resolve", "progress_batches", "Progress"]

#: ``progress(done, total)``: ``done`` of ``total`` units of work (games, tournaments) done.
Progress = Callable[[int, int], None]
#: Batches a reported piece of work is cut into (the bar's steps), and the fewest games a
#: batch holds (smaller batches would waste the vectorised engine).
PROGRESS_BATCHES = 8
PROGRESS_MIN_GAMES = 60

#: Purpose key of evaluation-game seeds (distinct from the run's purposes, 1-6).
EVAL_PURPOSE = 10
#: The three testing worlds of Fig 6.1.
DEFAULT_WORLDS = ("test1", "test2", "test3")


def resolve(ctrl: Any, n_inputs: int = 150) -> tuple[Any, str]:
    """A controller object and its label from a spec string or an object (``n_inputs``:
    the robots' inputs in the task played, docs/tasks.md)."""
    if isinstance(ctrl, str):
        # local: it loads Numba (1 s), needed only here
        from evbots.evaluation.controller_spec import parse_controller

        spec = parse_controller(ctrl)
        return spec.resolve(n_inputs=n_inputs), spec.label
    return ctrl, str(getattr(ctrl, "name", "") or type(ctrl).__name__)


def evaluation_games(world: Any, world_name: str, pairs: int, seed: int
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The ``2 * pairs`` evaluation games of one controller against another (chapter 6):
    position ``i`` of :func:`evaluation_placements` played twice, the focal controller red
    in game ``2i`` and green in game ``2i + 1``, each game with its
    :func:`evaluation_seeds` seed. Returns ``robots (2P, R, 3)``, ``goals (2P, 2, 2)``,
    ``seeds (2P,)`` and ``focal_team (2P,)`` (0 red, 1 green)."""
    robots, goals = evaluation_placements(world, pairs, seed)
    idx = np.repeat(np.arange(pairs), 2)
    games = 2 * pairs
    return (robots[idx], goals[idx], evaluation_seeds(world_name, games, seed),
            np.arange(games) % 2)


def evaluation_placements(world: Any, pairs: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """The ``pairs`` initial positions of a world: robots ``(pairs, 4, 3)``, goals
    ``(pairs, 2, 2)``, drawn in sequence from ``default_rng(seed)``."""
    # local: it loads Numba (1 s), needed only here
    from evbots.worlds import random_placement

    rng = np.random.default_rng(seed)
    placements = [random_placement(world, rng) for _ in range(pairs)]
    return (np.stack([p.robots for p in placements]), np.stack([p.goals for p in placements]))


def evaluation_seeds(world_name: str, n_games: int, seed: int) -> np.ndarray:
    """``(n_games,)`` uint64 game seeds of a world's tournament (module docstring)."""
    key = zlib.crc32(world_name.encode())
    return np.array([np.random.SeedSequence([int(seed), EVAL_PURPOSE, key, j])
                     .generate_state(1, np.uint64)[0] for j in range(n_games)],
                    dtype=np.uint64)


def progress_batches(n: int, per_item: int = 1) -> list[slice]:
    """Consecutive slices of ``range(n)`` items of ``per_item`` games each: about
    :data:`PROGRESS_BATCHES` of them, none under :data:`PROGRESS_MIN_GAMES` games
    (but the last)."""
    size = max(-(-n // PROGRESS_BATCHES), -(-PROGRESS_MIN_GAMES // max(per_item, 1)), 1)
    return [slice(a, min(a + size, n)) for a in range(0, n, size)]


def play_focal(focal: Sequence[Any], opponent: Any, world: Any, world_name: str,
               pairs: int = 120, seed: int = 1, max_steps: int = 400,
               options: GameOptions | None = None,
               progress: Progress | None = None) -> np.ndarray:
    """Every focal controller's tournament against ``opponent`` in one world.

    ``progress(games_done, games)`` is called as batches of games finish (module
    docstring); without it all games are played in one batch. ``max_steps`` is checked
    once, by :func:`~evbots.game.engine.play_matches`.

    Returns:
        int8 ``(len(focal), 2 * pairs)``: outcome of each game from the focal side,
        ``WIN`` (1), ``LOSS`` (-1) or ``DRAW`` (0); games ``2i`` focal red, ``2i + 1``
        focal green, both from position ``i``. Game seeds are the same for every focal
        controller (each faces the same games).
    """
    # local: it loads Numba (1 s), needed only here
    from evbots.game.engine import play_matches

    if not 1 <= pairs <= limits.MAX_PAIRS:
        raise ValueError(f"pairs must be 1..{limits.MAX_PAIRS}, got {pairs}")
    if not 0 <= seed <= limits.MAX_SEED:
        raise ValueError(f"seed must be 0..{limits.MAX_SEED}, got {seed}")
    f = len(focal)
    robots, goals = evaluation_placements(world, pairs, seed)
    game_seeds = evaluation_seeds(world_name, 2 * pairs, seed)
    controllers = [opponent, *focal]
    n = 2 * pairs
    idx = np.repeat(np.arange(pairs), 2)  # position of each game
    focal_red = (np.arange(n) % 2 == 0)
    red = np.empty((f, n), dtype=np.int64)
    green = np.empty((f, n), dtype=np.int64)
    for k in range(f):
        red[k] = np.where(focal_red, k + 1, 0)
        green[k] = np.where(focal_red, 0, k + 1)
    all_robots, all_goals = np.tile(robots[idx], (f, 1, 1)), np.tile(goals[idx], (f, 1, 1))
    all_red, all_green, all_seeds = red.reshape(-1), green.reshape(-1), np.tile(game_seeds, f)
    batches = [slice(0, f * n)] if progress is None else progress_batches(f * n)
    winners = []
    for b in batches:
        out = play_matches(world, all_robots[b], all_goals[b], controllers, all_red[b],
                           all_green[b], max_steps, all_seeds[b], options=options)
        winners.append(out.results.winner)
        if progress is not None:
            progress(b.stop, f * n)
    winner = np.concatenate(winners).reshape(f, n).astype(np.int64)
    focal_team = np.where(focal_red, 0, 1)[None, :]
    result = np.where(winner < 0, DRAW, np.where(winner == focal_team, WIN, LOSS))
    return result.astype(np.int8)


def evaluate(ctrl: Any, against: Any = "kb", worlds: Sequence[str] = DEFAULT_WORLDS,
             pairs: int = 120, seed: int = 1, max_steps: int = 400,
             options: GameOptions | None = None,
             progress: Progress | None = None) -> dict[str, Any]:
    """The evaluation tournament of docs/evaluation.md: CTRL against ``against`` in each world.

    Args:
        ctrl, against: controller specs (``kb``, a network file, ``python:...``; see
            :mod:`evbots.evaluation.controller_spec`) or controller objects.
        worlds: world names (built-in or files).
        pairs: initial positions per world; each is played twice, colours swapped.
        seed: the seed of the positions (and of the game seeds).
        max_steps: the time limit (400 in evaluation, Fig 5.8).
        progress: ``progress(games_done, games)`` over all worlds, as batches of games
            finish (the outcomes are the same with or without it).

    Returns:
        ``{"worlds": {name: record}}`` with the per-world record of
        :func:`evbots.evaluation.stats.outcome_record`, from CTRL's side.

    Raises:
        ValueError: ``pairs`` below 1, ``max_steps`` not a whole number from 1 to
            ``limits.MAX_STEPS`` (:func:`evbots.limits.check_max_steps`), or no worlds.
        evbots.controllers.ControllerError: a controller spec cannot be resolved.
        evbots.worlds.WorldError: a world cannot be loaded.
    """
    # local: it loads Numba (1 s), needed only here
    from evbots.worlds import load_world

    if pairs < 1:
        raise ValueError(f"pairs must be >= 1, got {pairs}")
    max_steps = check_max_steps(max_steps)
    if not worlds:
        raise ValueError("no worlds to evaluate in")
    n_in = get_task((options or GameOptions()).task).n_inputs()
    focal, _ = resolve(ctrl, n_in)
    opponent, _ = resolve(against, n_in)
    loaded = {name: load_world(name) for name in worlds}
    records: dict[str, Any] = {}
    total = 2 * pairs * len(loaded)
    for k, (name, world) in enumerate(loaded.items()):
        report = None if progress is None else (
            lambda done, _n, base=2 * pairs * k: progress(base + done, total))
        outcomes = play_focal([focal], opponent, world, name, pairs, seed, max_steps, options,
                              progress=report)
        records[name] = outcome_record(outcomes[0])
    return {"worlds": records}
