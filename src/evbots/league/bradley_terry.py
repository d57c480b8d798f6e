"""A Bradley-Terry fit of all recorded results: the check beside the OpenSkill ratings.

OpenSkill updates ratings game by game, so its table depends on the order of the games; a
Bradley-Terry model (Bradley and Terry 1952) fits every result at once. Entrant ``i`` has
strength ``theta_i`` (natural log-odds) and beats ``j`` with probability
``sigmoid(theta_i - theta_j)``.

**Rules.** A draw counts half a win to each side (``W[i, j]`` = wins of ``i`` over ``j`` +
draws / 2). The fit maximises the log-likelihood ``sum W[i, j] log sigmoid(theta_i -
theta_j)`` minus a ridge ``RIDGE / 2 * sum theta_i^2`` (a N(0, 10^2) prior): the ridge
makes the maximum unique (it fixes the level at mean 0) and finite when an entrant won or
lost every game, which a plain fit sends to infinity. SciPy's L-BFGS-B does the
maximisation with the analytic gradient. Entrants without games get strength 0 and no rank.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
from scipy.optimize import minimize
from scipy.special import expit, log_expit

from evbots.league.db import Game

__all__ = ["RIDGE", "win_matrix", "fit_bradley_terry"]

RIDGE = 0.01


def win_matrix(games: Iterable[Game], ids: list[int]) -> np.ndarray:
    """``W[a, b]``: wins of ``ids[a]`` over ``ids[b]`` plus half their draws."""
    pos = {e: k for k, e in enumerate(ids)}
    w = np.zeros((len(ids), len(ids)))
    for g in games:
        r, gr = pos[g.red], pos[g.green]
        if g.winner == 0:
            w[r, gr] += 1.0
        elif g.winner == 1:
            w[gr, r] += 1.0
        else:
            w[r, gr] += 0.5
            w[gr, r] += 0.5
    return w


def fit_bradley_terry(w: np.ndarray, ridge: float = RIDGE) -> tuple[np.ndarray, bool]:
    """Strengths ``theta`` maximising the penalised likelihood (module docstring).

    Returns:
        ``(theta, converged)``.
    """
    n = w.shape[0]
    if n == 0:
        return np.zeros(0), True

    def objective(theta: np.ndarray) -> tuple[float, np.ndarray]:
        d = theta[:, None] - theta[None, :]
        loglik = float(np.sum(w * log_expit(d)))
        p = expit(d)
        grad = (w * (1.0 - p)).sum(axis=1) - (w.T * p).sum(axis=1)
        return (-loglik + 0.5 * ridge * float(theta @ theta), -grad + ridge * theta)

    res = minimize(objective, np.zeros(n), jac=True, method="L-BFGS-B",
                   options={"maxiter": 10_000, "gtol": 1e-9})
    return np.asarray(res.x), bool(res.success)
