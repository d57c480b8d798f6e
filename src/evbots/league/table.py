"""The league table: OpenSkill ratings recomputed from the games, and the Bradley-Terry check.

Rows are sorted by ordinal (``mu - 3 sigma``), best first (ties: by name). Beside each
rating sit the entrant's Bradley-Terry strength and rank (:mod:`~.bradley_terry`); the two
orderings are compared by Kendall's tau (``scipy.stats.kendalltau``, tau-b) over the
entrants that have played.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from scipy.stats import kendalltau, rankdata

from evbots.league.bradley_terry import RIDGE, fit_bradley_terry, win_matrix
from evbots.league.db import DEFAULT_TASK, open_league
from evbots.league.ratings import MODEL_NAME, compute_ratings

__all__ = ["league_table"]


def league_table(league_dir: str | Path, read_only: bool = False) -> dict[str, Any]:
    """The table of a league (``read_only``: opened SQLite ``mode=ro``).

    Returns:
        ``{"league", "games", "model", "entrants": [{"rank", "name", "spec", "retired",
        "mu", "sigma", "ordinal", "games", "wins", "losses", "draws", "bt_strength",
        "bt_rank"}], "bradley_terry": {"rule", "converged", "kendall_tau", "p_value",
        "compared"}}``; ``kendall_tau`` and ``p_value`` are None with fewer than two
        entrants that have played (or no variation to compare); and ``"task"`` after
        ``"league"`` when the league plays a task other than ``ctf`` (docs/tasks.md).

    Raises:
        LeagueError: not a league.
    """
    with open_league(league_dir, read_only=read_only) as league:
        entrants = league.entrants()
        games = league.games()
        task = league.task
    state = compute_ratings(games)
    ids = [e.id for e in entrants]
    rated = state.table(ids)
    wins = dict.fromkeys(ids, 0)
    losses = dict.fromkeys(ids, 0)
    draws = dict.fromkeys(ids, 0)
    for g in games:
        if g.winner < 0:
            draws[g.red] += 1
            draws[g.green] += 1
        else:
            win, lose = (g.red, g.green) if g.winner == 0 else (g.green, g.red)
            wins[win] += 1
            losses[lose] += 1
    theta, converged = fit_bradley_terry(win_matrix(games, ids))
    strength = dict(zip(ids, theta.tolist(), strict=True))
    played = [e for e in ids if rated[e][3] > 0]
    bt_rank = dict(zip(played, rankdata([-strength[e] for e in played], method="min")
                       .astype(int).tolist(), strict=True))
    rows = []
    for e in entrants:
        mu, sigma, ordinal, n = rated[e.id]
        rows.append({"name": e.name, "spec": e.spec, "retired": e.retired, "mu": mu,
                     "sigma": sigma, "ordinal": ordinal, "games": n, "wins": wins[e.id],
                     "losses": losses[e.id], "draws": draws[e.id],
                     "bt_strength": strength[e.id], "bt_rank": bt_rank.get(e.id)})
    rows.sort(key=lambda r: (-r["ordinal"], r["name"]))
    for k, r in enumerate(rows, start=1):
        r["rank"] = k
    tau = p = None
    if len(played) >= 2:
        ordinals = [rated[e][2] for e in played]
        bts = [strength[e] for e in played]
        if np.ptp(ordinals) > 0 and np.ptp(bts) > 0:
            res = kendalltau(ordinals, bts)
            tau, p = float(res.statistic), float(res.pvalue)
    head = {} if task == DEFAULT_TASK else {"task": task}  # a ctf table is what it was
    return {"league": str(league_dir), **head, "games": len(games), "model": MODEL_NAME,
            "entrants": rows,
            "bradley_terry": {"rule": f"draws count half a win to each side; ridge {RIDGE}",
                              "converged": converged, "kendall_tau": tau, "p_value": p,
                              "compared": len(played)}}
