"""Does a controller see? ``diagnose``: the instruments of docs/diagnostics.md for one
controller (dissertation 7.3.1, 5.2, 6.1).

CTRL plays ``games`` games against an opponent (default ``kb-table``) in one world, from
the chapter-6 evaluation positions and game seeds (:mod:`evbots.evaluation.tournament`:
position ``i`` is played twice, CTRL red in game ``2i`` and green in ``2i + 1``), twice
over: once **sighted** (normally) and once **blind** (CTRL's inputs replaced by "nothing
seen", 1.0, from step ``blind_from`` on; the opponent sees normally). From the sighted
games it measures, over CTRL's robot-steps:

``out_of_range_share``  share with a raw wheel command out of range (|command| > 1, 5.2)
``max_abs_command``     the largest |raw wheel command|
``blocked_share``       share in which the robot's move was blocked (collisions, 4.3)
``sensor_dependence``   share whose clipped commands change when the inputs are replaced
                        by the blind stream from step 0 (:mod:`evbots.game.replay`)
``homing_steps``        median steps from first sight of the opponent goal to its
                        capture, over CTRL's won games (:mod:`evbots.evaluation.search`)
``coverage_100``        median distinct 6-inch cells CTRL's two robots visit in the first
                        100 steps (:mod:`evbots.evaluation.search`)

and the same search measures of the opponent in the same games (``"opponent"``:
``blocked_share``, ``homing_steps``, ``coverage_100``, ``homing_games``, ``wins_unseen``),

what blocked both teams (``"blocked_by": {"controller": {...}, "opponent": {...}}``: the
shares of the team's robot-steps blocked against a wall, a teammate, an opponent or a goal
(or unexplained: motor noise), and while searching or homing, each group summing to its
``blocked_share``, and ``streak_median``, the median run of consecutive blocked steps;
:func:`evbots.evaluation.search.blocked_by`),

and reports both sets of outcomes (``wins, losses, draws`` with Wilson 95 % intervals,
from CTRL's side). With ``games = 240`` and the default seed the sighted outcomes are
exactly those of ``evaluate(CTRL, against, worlds=(world,))``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from evbots.evaluation.search import MoveRule, SearchAccumulator, recorded_chunks
from evbots.evaluation.stats import DRAW, LOSS, WIN, outcome_record
from evbots.evaluation.tournament import evaluation_games, resolve
from evbots.game.types import GameOptions, team_of_robot
from evbots.limits import check_max_steps
from evbots.tasks import get_task

__all__ = ["diagnose", "MAX_GAMES"]

#: Largest number of games one call accepts (bounds memory and time).
MAX_GAMES = 100_000


def diagnose(ctrl: Any, against: Any = "kb-table", world: str = "test3", games: int = 240,
             seed: int = 1, max_steps: int = 400, blind_from: int = 0,
             options: GameOptions | None = None, backend: str = "fast") -> dict[str, Any]:
    """The diagnostics of one controller (module docstring).

    Args:
        ctrl, against: controller specs (``kb-table``, a network file, a run directory,
            ``python:...``) or controller objects.
        world: a world name or file.
        games: games per condition (sighted, blind), 1 to :data:`MAX_GAMES`; positions
            are shared by colour-swapped pairs (an odd last game is played as red only).
        seed: the seed of the positions and game seeds (1: the chapter-6 positions).
        max_steps: the time limit (400 in evaluation).
        blind_from: first step (0-based) of the blind games at which CTRL sees nothing.

    Returns:
        ``{"controller", "against", "world", "games", "seed", "max_steps", "blind_from",
        "out_of_range_share", "max_abs_command", "blocked_share", "sensor_dependence",
        "homing_steps", "homing_games", "wins_unseen", "coverage_100",
        "opponent": {"blocked_share", "homing_steps", "homing_games", "wins_unseen",
        "coverage_100"}, "blocked_by": {"controller", "opponent"}, "sighted": record,
        "blind": record}`` (records of
        :func:`~evbots.evaluation.stats.outcome_record`; search measures as
        :func:`evbots.evaluation.search.summarise`).

    Raises:
        ValueError: a value out of range; ControllerError / WorldError from the specs.
    """
    # local: it loads Numba (1 s), needed only here
    from evbots.game.engine import play_matches
    from evbots.game.replay import changed_robot_steps, replay_commands
    from evbots.worlds import load_world

    if not 1 <= games <= MAX_GAMES:
        raise ValueError(f"games must be between 1 and {MAX_GAMES}, got {games}")
    max_steps = check_max_steps(max_steps)
    if seed < 0:
        raise ValueError(f"seed must be >= 0, got {seed}")
    if blind_from < 0:
        raise ValueError(f"blind_from must be >= 0, got {blind_from}")
    task = (options or GameOptions()).task  # its robots' inputs (docs/tasks.md)
    n_in = get_task(task).n_inputs()
    focal, label = resolve(ctrl, n_in)
    opponent, opp_label = resolve(against, n_in)
    w = load_world(world)
    pairs = math.ceil(games / 2)
    # CTRL red in even games, green in odd ones (an odd count plays the last position once)
    robots, goals, seeds, focal_team = (a[:games] for a in evaluation_games(w, world, pairs,
                                                                           seed))
    controllers = [focal, opponent]
    red = np.where(focal_team == 0, 0, 1)
    green = 1 - red
    # (games, robots): 4 robots, or the task's
    focal_robots = team_of_robot(get_task(task).n_robots)[None, :] == focal_team[:, None]

    sighted = np.empty(games, dtype=np.int64)
    oor = blocked = robot_steps = changed = 0
    max_abs = 0.0
    search = SearchAccumulator(games, MoveRule.of(w, (options or GameOptions()).motion_model))
    for a, b, out in recorded_chunks(w, robots, goals, seeds, focal_team, controllers,
                                     max_steps, options, backend=backend):
        rec, res = out.record, out.results
        assert rec is not None
        sighted[a:b] = _outcomes(res.winner, focal_team[a:b])
        search.add(a, rec, res, focal_team[a:b])
        alive = np.arange(max_steps)[None, :] < res.steps[:, None]
        mask = alive[:, :, None] & focal_robots[a:b, None, :]  # (g, T, 4)
        robot_steps += int(mask.sum())
        # as in the engine, a NaN command counts as the worst out-of-range command
        magnitude = np.where(np.isnan(rec.commands), np.inf, np.abs(rec.commands))
        oor += int(((magnitude > 1.0).any(axis=3) & mask).sum())
        blocked += int((rec.blocked & mask).sum())
        if mask.any():
            max_abs = max(max_abs, float(magnitude[mask].max()))
        blind_cmd = replay_commands(controllers, red[a:b], green[a:b], seeds[a:b],
                                    res.steps, max_steps, None, backend=backend,
                                    task=task)
        changed += changed_robot_steps(rec.commands, blind_cmd, res.steps,
                                       focal_robots[a:b])[0]
    blind_mask = np.stack([focal_team == 0, focal_team == 1], axis=1)
    blind_res = play_matches(w, robots, goals, controllers, red, green, max_steps, seeds,
                             options=options, blind=blind_mask, blind_from=blind_from,
                             backend=backend).results
    rs = max(robot_steps, 1)
    mine, theirs = search.summary()
    mine_by, theirs_by = search.blocked_by_summary()
    return {
        "controller": label, "against": opp_label, "world": world, "games": games,
        "seed": seed, "max_steps": max_steps, "blind_from": blind_from,
        "out_of_range_share": oor / rs, "max_abs_command": max_abs,
        "blocked_share": blocked / rs, "sensor_dependence": changed / rs,
        **{k: mine[k] for k in ("homing_steps", "homing_games", "wins_unseen",
                                "coverage_100")},
        "opponent": theirs,
        "blocked_by": {"controller": mine_by, "opponent": theirs_by},
        "sighted": outcome_record(sighted),
        "blind": outcome_record(_outcomes(blind_res.winner, focal_team)),
    }


def _outcomes(winner: np.ndarray, focal_team: np.ndarray) -> np.ndarray:
    w = np.asarray(winner, dtype=np.int64)
    return np.where(w < 0, DRAW, np.where(w == focal_team, WIN, LOSS))
