"""The study report: statistics across seeds, ``STUDY.md`` and figures (6.2, 6.3, 5.4).

:func:`study_statistics` reads ``DIR/design.toml``, ``DIR/study.sqlite`` and the runs'
``run.sqlite`` and returns the JSON of ``evbots study report --json``::

    {"design": name, "final_generation": G, "complete": bool,
     "conditions": {NAME: {"seeds": n, "factors": {"worlds", "opponents"},
         "worlds": {W: {OPP: {"win_share_mean", "ci95", "per_seed": [{"seed", "wins",
             "losses", "draws", "games", "win_share"}]}}},
         "sweep": {W: {OPP: [{"generation", "win_share_mean", "ci95", "n"}]}},
         "training": {"generations", "wins_median", "wins_q25", "wins_q75",
             "left_first_world": [per seed], "worlds_reached": [per seed]}}},
     "fig64": {NAME: {"world", "final_generation", "generations": {"G": {
         "final_wins_mean", "earlier_wins_mean", "draws_mean", "games", "n",
         "ci95": {"final_wins": [lo, hi], "earlier_wins": [lo, hi]},
         "per_seed": [{"seed", "final_wins", "earlier_wins", "draws", "games"}]}}}},
     "tests": [{"effect", "world", "opponent", "n", "difference", "p", "p_adjusted",
         "effect_size", "test"}],
     "claims": [{"claim", "source", "opponent" (Fig 6.2-6.3: kb or kb-table), "answer",
         "verdict"}],
     "diagnostics": {NAME: {W: {OPP: [{"generation", "n", "games",
         "sensor_dependence_median", "out_of_range_share_median", "blocked_share_median",
         "homing_steps_median", "coverage_100_median", "opponent_blocked_share_median",
         "opponent_homing_steps_median", "opponent_coverage_100_median",
         "sighted_wins_mean", "blind_wins_mean", "per_seed": [{"seed",
         "sensor_dependence", "out_of_range_share", "max_abs_command", "blocked_share",
         "homing_steps", "coverage_100", "opponent_blocked_share", "opponent_homing_steps",
         "opponent_coverage_100", "sighted": {"wins", "losses", "draws"},
         "blind": {...}}]}]}}},
     "dissertation": {...single-seed values},
     "task": name (only for a task other than ctf, docs/tasks.md)}

Win share is wins / games of the best individual of the final generation (6.1) against
the opponent; seeds are the runs of a condition. The factor tests need the four cells of
Table 5.3 (single world or incremental, constant or random opponents), each held by one
condition; every test is a paired sign-flip permutation test over seeds
(:mod:`evbots.studies.stats`), its effect size Cohen's d_z, and the p-values are adjusted
together for the false discovery rate (Benjamini-Hochberg).

Fig 6.4 (6.3): per condition (population 4 first, as in the dissertation, then the
design's order), the best of the final generation against the best of each earlier
evaluated generation in the design's hardest world: the final best's wins and the earlier
best's wins, each the mean over seeds with a 95 % bootstrap interval, and every seed's
tournament. Generation keys are strings (as in the JSON).

Diagnostics (7.3.1; only in a study with ``diagnostics = true``, else ``{}``): per
condition, world, opponent and evaluated generation, the median over seeds of the best's
sensor dependence, out-of-range share and blocked share, of the search measures of both
teams (the best's and the opponent's homing steps and coverage in the first 100 steps,
the opponent's blocked share: :mod:`evbots.evaluation.search`; a median over the seeds
that have one, None where none has: homing needs a won game, and rows written before the
search measures existed have none), the mean of its sighted and its blind copy's wins
(the games of ``evbots diagnose``, which are the evaluation's games), and every seed's
values.

The factor tests and the claims, with the dissertation's single-seed results they are
compared with, are :mod:`evbots.studies.claims`; ``STUDY.md`` is written by
:mod:`evbots.studies.markdown`; the figures by :mod:`evbots.studies.figures`.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from evbots.evolution.rundb import DB_NAME, RunDB
from evbots.fileio import atomic_write
from evbots.studies.claims import (
    DISSERTATION,
    EFFECTS,
    answer_claims,
    condition_factors,
    factor_tests,
    win_share,
)
from evbots.studies.criteria import search_criteria
from evbots.studies.design import StudyDesign, load_design
from evbots.studies.figures import draw_figures
from evbots.studies.layout import DESIGN_NAME, StudyError, run_dir_of
from evbots.studies.markdown import study_markdown
from evbots.studies.stats import mean_ci, quartiles
from evbots.studies.studydb import STUDY_DB, StudyDB
from evbots.studies.task_claims import task_rise_claims
from evbots.tasks import DEFAULT_TASK, get_task

__all__ = ["study_statistics", "write_report", "EFFECTS"]


def _rows(out: Path) -> list[dict[str, Any]]:
    if not (out / STUDY_DB).is_file():
        return []
    with StudyDB(out / STUDY_DB, read_only=True) as db:
        return db.rows()


def _training(design: StudyDesign, out: Path, name: str) -> dict[str, Any]:
    curves, left, reached = [], [], []
    for s in design.seeds:
        path = run_dir_of(out, name, s) / DB_NAME
        if not path.is_file():
            continue
        with RunDB.open_read_only(path) as db:  # leaves no -wal / -shm beside it
            gens = db.generations(include_timing=False)
        if not gens:
            continue
        curves.append([g["wins"] for g in gens])
        first = gens[0]["world"]
        left.append(next((g["generation"] for g in gens if g["world"] != first), None))
        reached.append(len({g["world"] for g in gens}))
    out_: dict[str, Any] = {"seeds": len(curves), "left_first_world": left,
                            "worlds_reached": reached}
    if curves:
        n = min(len(c) for c in curves)
        q = quartiles(np.array([c[:n] for c in curves], dtype=float))
        out_.update(generations=n, wins_q25=q[0].tolist(), wins_median=q[1].tolist(),
                    wins_q75=q[2].tolist())
    return out_


def _fig64_rows(out: Path) -> list[dict[str, Any]]:
    if not (out / STUDY_DB).is_file():
        return []
    with StudyDB(out / STUDY_DB, read_only=True) as db:
        return db.fig64_rows()


def fig64_order(names: list[str]) -> list[str]:
    """Conditions in Fig 6.4's order: population 4 first (the dissertation's), then the
    rest as the design lists them."""
    return sorted(names, key=lambda n: n != "population4")


def _fig64(design: StudyDesign, out: Path) -> dict[str, Any]:
    """The ``fig64`` section of the statistics (module docstring)."""
    final, world = design.generations, design.fig64_world
    by: dict[tuple[str, int], dict[int, dict[str, Any]]] = {}
    for r in _fig64_rows(out):
        if r["final_generation"] == final and r["world"] == world:
            by.setdefault((r["condition"], r["generation"]), {})[r["seed"]] = r
    res: dict[str, Any] = {}
    for name in fig64_order(list(design.conditions)):
        gens: dict[str, Any] = {}
        for g in design.fig64_generations:
            at = by.get((name, g), {})
            per_seed = [{"seed": s, **{k: at[s][k] for k in
                                       ("final_wins", "earlier_wins", "draws", "games")}}
                        for s in sorted(at)]
            fm, fci = mean_ci([p["final_wins"] for p in per_seed])
            em, eci = mean_ci([p["earlier_wins"] for p in per_seed])
            dm, _ = mean_ci([p["draws"] for p in per_seed])
            gens[str(g)] = {"final_wins_mean": fm, "earlier_wins_mean": em, "draws_mean": dm,
                            "ci95": {"final_wins": fci, "earlier_wins": eci},
                            "games": 2 * design.pairs, "n": len(per_seed),
                            "per_seed": per_seed}
        res[name] = {"world": world, "final_generation": final, "generations": gens}
    return res


def _diagnostics_rows(out: Path) -> list[dict[str, Any]]:
    if not (out / STUDY_DB).is_file():
        return []
    with StudyDB(out / STUDY_DB, read_only=True) as db:
        return db.diagnostics_rows()


#: The diagnostics summarised by their median over seeds in the report.
DIAGNOSTIC_MEDIANS = ("sensor_dependence", "out_of_range_share", "blocked_share")


#: The search measures of both teams (median over the seeds that have one).
SEARCH_MEDIANS = ("homing_steps", "coverage_100", "opponent_blocked_share",
                  "opponent_homing_steps", "opponent_coverage_100")


def _diagnostics(design: StudyDesign, rows: list[dict[str, Any]]) -> dict[str, Any]:
    """The ``diagnostics`` section of the statistics (module docstring)."""
    by: dict[tuple[str, str, str, int], list[dict[str, Any]]] = {}
    for r in rows:
        by.setdefault((r["condition"], r["world"], r["opponent"], r["generation"]),
                      []).append(r)
    res: dict[str, Any] = {}
    if not rows:
        return res
    for name in design.conditions:
        res[name] = {}
        for w in design.worlds:
            res[name][w] = {}
            for opp in design.opponents:
                points = []
                for g in design.eval_generations:
                    at = sorted(by.get((name, w, opp, g), []), key=lambda r: r["seed"])
                    per_seed = [{"seed": r["seed"],
                                 **{k: r[k] for k in (*DIAGNOSTIC_MEDIANS, "max_abs_command",
                                                      *SEARCH_MEDIANS)},
                                 **{side: {k: r[f"{side}_{k}"]
                                           for k in ("wins", "losses", "draws")}
                                    for side in ("sighted", "blind")}} for r in at]
                    point: dict[str, Any] = {"generation": g, "n": len(at),
                                             "games": 2 * design.pairs}
                    for k in DIAGNOSTIC_MEDIANS:
                        point[f"{k}_median"] = (float(np.median([r[k] for r in at]))
                                                if at else None)
                    for k in SEARCH_MEDIANS:
                        have = [r[k] for r in at if r[k] is not None]
                        point[f"{k}_median"] = float(np.median(have)) if have else None
                    for side in ("sighted", "blind"):
                        point[f"{side}_wins_mean"] = (
                            float(np.mean([r[f"{side}_wins"] for r in at])) if at else None)
                    points.append({**point, "per_seed": per_seed})
                res[name][w][opp] = points
    return res


def study_statistics(out: str | Path) -> dict[str, Any]:
    """The statistics of the study in ``out`` (module docstring); partial studies give
    what is there."""
    out = Path(out)
    if not (out / DESIGN_NAME).is_file():
        raise StudyError(f"{out}: not a study directory (no {DESIGN_NAME})")
    design = load_design(out / DESIGN_NAME)
    final = design.generations
    rows = _rows(out)
    by: dict[tuple[str, int, str, str], dict[int, dict[str, Any]]] = {}
    for r in rows:
        by.setdefault((r["condition"], r["generation"], r["world"], r["opponent"]),
                      {})[r["seed"]] = r
    conditions: dict[str, Any] = {}
    for name in design.conditions:
        worlds: dict[str, Any] = {}
        sweep: dict[str, Any] = {}
        for w in design.worlds:
            worlds[w], sweep[w] = {}, {}
            for opp in design.opponents:
                seeds = by.get((name, final, w, opp), {})
                per_seed = [{"seed": s, **{k: seeds[s][k] for k in
                                           ("wins", "losses", "draws", "games")},
                             "win_share": win_share(seeds[s])} for s in sorted(seeds)]
                mean, ci = mean_ci([p["win_share"] for p in per_seed])
                worlds[w][opp] = {"win_share_mean": mean, "ci95": ci, "per_seed": per_seed}
                points = []
                for g in design.eval_generations:
                    at = by.get((name, g, w, opp), {})
                    shares = [win_share(at[s]) for s in sorted(at)]
                    m, c = mean_ci(shares)
                    points.append({"generation": g, "win_share_mean": m, "ci95": c,
                                   "n": len(shares), "per_seed": shares})
                sweep[w][opp] = points
        conditions[name] = {"seeds": len({r["seed"] for r in rows if r["condition"] == name
                                          and r["generation"] == final}),
                            "factors": condition_factors(design, name), "worlds": worlds,
                            "sweep": sweep, "training": _training(design, out, name)}
    tests = factor_tests(design, by)
    n_expected = len(design.runs()) * len(design.eval_generations) * len(design.worlds) \
        * len(design.opponents)
    fig64 = _fig64(design, out)
    n_fig64 = sum(v["n"] for c in fig64.values() for v in c["generations"].values())
    diag_rows = _diagnostics_rows(out)
    stats = {"design": design.name, "final_generation": final,
             "best_tournaments": design.best_tournaments,
             "seeds": list(design.seeds),
             "complete": len(rows) == n_expected
             and n_fig64 == len(design.runs()) * len(design.fig64_generations)
             and (not design.diagnostics or len(diag_rows) == n_expected),
             "conditions": conditions, "fig64": fig64, "tests": tests,
             "diagnostics": _diagnostics(design, diag_rows),
             "dissertation": DISSERTATION}
    if design.precision != "exact":  # an exact study's statistics are what they were
        stats["precision"] = design.precision
    if design.task != DEFAULT_TASK:  # so are a Capture the Flag study's
        stats["task"] = design.task
    claims = answer_claims(design, stats, by)
    if get_task(design.task).baseline != "kb":  # does the metric select on it (7.3.3)?
        claims += task_rise_claims(design, by)  # (a Capture the Flag task's: Fig 6.3's)
    stats["claims"] = claims
    stats["criteria"] = search_criteria(stats)
    return stats


def write_report(out: str | Path, log: Callable[[str], None] | None = None
                 ) -> dict[str, Any]:
    """Compute the statistics, draw the figures, write ``DIR/STUDY.md``; return the stats."""
    out = Path(out)
    stats = study_statistics(out)
    figures = draw_figures(stats, out / "figures")
    atomic_write(out / "STUDY.md", study_markdown(stats, figures).encode())
    if log:
        task = f"; task {stats['task']}" if "task" in stats else ""
        log(f"report: {out / 'STUDY.md'} ({len(figures)} figures in {out / 'figures'}"
            f"{task})")
    return stats
