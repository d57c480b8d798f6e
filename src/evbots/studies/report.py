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
     "dissertation": {...single-seed values}}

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
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from evbots.studies.criteria import criteria_markdown, search_criteria
from evbots.studies.design import StudyDesign, load_design
from evbots.studies.layout import DESIGN_NAME, StudyError, run_dir_of
from evbots.studies.stats import adjust, mean_ci, paired_test, quartiles, rise_test, trend
from evbots.studies.studydb import STUDY_DB, StudyDB

__all__ = ["study_statistics", "write_report", "DISSERTATION", "EFFECTS"]

#: What the dissertation reports for its single seed per condition (6.2, 6.3, 5.4).
DISSERTATION: dict[str, Any] = {
    "fig6_3_gen50_test3": {"wins": 14, "losses": 139, "games": 240},
    "fig6_3_gen450_test3": {"wins": 103, "losses": 89, "draws": 48, "games": 240},
    "fig6_2": "only populations 1 and 4 won more games than kb in test3; population 2 lost "
              "in all three worlds; all four won games in every world",
    "chapter5": "population 4 left train1 by generation 25; all four populations won about "
                "20 games per tournament in the hardest world by generation 450",
    "seconds_per_generation": 4700.0,
    # 6.3: the text gives the set-up of Fig 6.4 but no win counts (those are only in the
    # figure's bars), so only these are drawn beside ours
    "fig6_4": {"condition": "population4", "world": "test3", "final_generation": 650,
               "generations": [50, 150, 250, 350, 450, 550], "games": 240, "pairs": 120,
               "wins": None,
               "text": "the wins of the evolving generations against the final (650) best "
                       "increase up to generation 450; generation 550 is slightly less "
                       "competent than 450 and 450 slightly more than 650, within the 95 % "
                       "confidence intervals (progressive evolution, then a plateau)"},
}
#: The generation near which the dissertation's populations level off (6.3, Fig 6.3-6.4).
PLATEAU_GENERATION = 450
#: The factors of Table 5.3 and their interaction, as paired contrasts of the four cells
#: (world form, opponent form): +1/2 and -1/2 weights, so each effect is a mean
#: difference in win share.
EFFECTS: dict[str, dict[tuple[str, str], float]] = {
    "incremental_vs_single_world": {("incremental", "constant"): 0.5,
                                    ("incremental", "random"): 0.5,
                                    ("single", "constant"): -0.5, ("single", "random"): -0.5},
    "random_vs_constant_opponent": {("incremental", "random"): 0.5,
                                    ("single", "random"): 0.5,
                                    ("incremental", "constant"): -0.5,
                                    ("single", "constant"): -0.5},
    "interaction": {("incremental", "random"): 1.0, ("single", "constant"): 1.0,
                    ("incremental", "constant"): -1.0, ("single", "random"): -1.0},
}
TEST_NAME = "paired sign-flip permutation test (scipy.stats.permutation_test), BH-adjusted"


def _factors(design: StudyDesign, name: str) -> dict[str, str]:
    cfg = design.condition_config(name)
    form = cfg.opponents if cfg.opponents in ("constant", "random") else str(cfg.opponents)
    return {"worlds": "incremental" if cfg.incremental and len(cfg.worlds) > 1 else "single",
            "opponents": form}


def _rows(out: Path) -> list[dict[str, Any]]:
    if not (out / STUDY_DB).is_file():
        return []
    with StudyDB(out / STUDY_DB, read_only=True) as db:
        return db.rows()


def _training(design: StudyDesign, out: Path, name: str) -> dict[str, Any]:
    from evbots.evolution.rundb import DB_NAME, RunDB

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


def _share(r: dict[str, Any]) -> float:
    return r["wins"] / r["games"]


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
                             "win_share": _share(seeds[s])} for s in sorted(seeds)]
                mean, ci = mean_ci([p["win_share"] for p in per_seed])
                worlds[w][opp] = {"win_share_mean": mean, "ci95": ci, "per_seed": per_seed}
                points = []
                for g in design.eval_generations:
                    at = by.get((name, g, w, opp), {})
                    shares = [_share(at[s]) for s in sorted(at)]
                    m, c = mean_ci(shares)
                    points.append({"generation": g, "win_share_mean": m, "ci95": c,
                                   "n": len(shares), "per_seed": shares})
                sweep[w][opp] = points
        conditions[name] = {"seeds": len({r["seed"] for r in rows if r["condition"] == name
                                          and r["generation"] == final}),
                            "factors": _factors(design, name), "worlds": worlds,
                            "sweep": sweep, "training": _training(design, out, name)}
    tests = _factor_tests(design, by)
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
    stats["claims"] = _claims(design, stats, by)
    stats["criteria"] = search_criteria(stats)
    return stats


def _cells(design: StudyDesign) -> dict[tuple[str, str], str] | None:
    cells: dict[tuple[str, str], list[str]] = {}
    for name in design.conditions:
        f = _factors(design, name)
        cells.setdefault((f["worlds"], f["opponents"]), []).append(name)
    need = {(a, b) for a in ("incremental", "single") for b in ("constant", "random")}
    if not need <= set(cells) or any(len(cells[k]) != 1 for k in need):
        return None
    return {k: cells[k][0] for k in need}


def _factor_tests(design: StudyDesign, by: dict) -> list[dict[str, Any]]:
    cells = _cells(design)
    if cells is None:
        return []
    final = design.generations
    tests = []
    for w in design.worlds:
        for opp in design.opponents:
            per = {k: by.get((c, final, w, opp), {}) for k, c in cells.items()}
            common = sorted(set.intersection(*(set(v) for v in per.values())))
            for effect, weights in EFFECTS.items():
                d = [sum(wt * _share(per[k][s]) for k, wt in weights.items()) for s in common]
                t = paired_test(d)
                tests.append({"effect": effect, "world": w, "opponent": opp, **t,
                              "test": TEST_NAME})
    for t, a in zip(tests, adjust([t["p"] for t in tests]), strict=True):
        t["p_adjusted"] = a
    return tests


def _verdict(ci: list[float] | None, positive: bool) -> str:
    if ci is None:
        return "not resolved (one seed)"
    lo, hi = ci
    if (lo > 0) if positive else (hi < 0):
        return "supported"
    if (hi < 0) if positive else (lo > 0):
        return "contradicted"
    return "not resolved (the 95 % interval includes 0)"


def _net(by: dict, name: str, g: int, w: str, opp: str) -> tuple[float | None, list | None,
                                                                  int]:
    at = by.get((name, g, w, opp), {})
    m, ci = mean_ci([(r["wins"] - r["losses"]) / r["games"] for r in at.values()])
    return m, ci, len(at)


def _fmt_net(m: float | None, ci: list | None, n: int) -> str:
    if m is None:
        return "no data"
    iv = f" [{ci[0]:+.3f}, {ci[1]:+.3f}]" if ci else ""
    return f"mean (wins - losses) / games {m:+.3f}{iv} over {n} seeds"


#: The hand-coded opponents the dissertation's claims are answered against, when a study
#: plays them: kb (chapter 6's knowledge-based controller as evbots builds it) and
#: kb-table (Table 6.1 and nothing more; docs/controllers.md).
CLAIM_OPPONENTS = ("kb", "kb-table")


def _claims(design: StudyDesign, stats: dict[str, Any], by: dict) -> list[dict[str, Any]]:
    """Each of the dissertation's single-seed claims, answered from the seeds: the claims
    about the knowledge-based controller once for each of :data:`CLAIM_OPPONENTS` in the
    design (``"opponent"`` names it), then Fig 6.4 and 5.4."""
    claims: list[dict[str, Any]] = []
    have = set(design.conditions)
    opponents = [o for o in CLAIM_OPPONENTS if o in design.opponents]
    if not opponents:
        claims.append({"claim": "claims about the knowledge-based controller",
                       "source": "6.2-6.3", "answer": "neither kb nor kb-table is among "
                       "this study's opponents", "verdict": "not tested"})
    for opp in opponents:
        claims += _opponent_claims(design, stats, by, opp)
    if "population4" in have:
        claims.append(fig64_claim(stats["fig64"]["population4"]))
    if not opponents:
        return claims
    final = design.generations
    if "population4" in have and final <= 25:
        claims.append({"claim": "population4 left the first training world by generation 25",
                       "source": "5.4, Fig 5.5", "answer": f"runs of {final} generations",
                       "verdict": "not testable"})
    elif "population4" in have:
        left = stats["conditions"]["population4"]["training"]["left_first_world"]
        known = [g for g in left if g is not None]
        claims.append({
            "claim": "population4 left the first training world by generation 25",
            "source": "5.4, Fig 5.5",
            "answer": (f"{sum(g <= 25 for g in known)} of {len(left)} seeds left it by "
                       f"generation 25 (median {np.median(known):.0f})" if known else
                       f"none of {len(left)} seeds left it"),
            "verdict": ("supported" if left and all(g is not None and g <= 25 for g in left)
                        else "partly" if known else "contradicted" if left else "no data")})
    return claims


def _opponent_claims(design: StudyDesign, stats: dict[str, Any], by: dict, opp: str
                     ) -> list[dict[str, Any]]:
    """Fig 6.2 and 6.3's claims, against the hand-coded opponent ``opp``."""
    claims: list[dict[str, Any]] = []
    final = design.generations
    have = set(design.conditions)
    for pop in ("population1", "population4"):
        if pop in have and "test3" in design.worlds:
            m, ci, n = _net(by, pop, final, "test3", opp)
            claims.append({"claim": f"{pop}'s best wins more games than {opp} in test3 "
                                    "(hard)", "source": "Fig 6.2", "opponent": opp,
                           "answer": _fmt_net(m, ci, n), "verdict": _verdict(ci, True)})
    if "population2" in have:
        parts, verdicts = [], []
        for w in design.worlds:
            m, ci, n = _net(by, "population2", final, w, opp)
            parts.append(f"{w}: {_fmt_net(m, ci, n)}")
            verdicts.append(_verdict(ci, False))
        verdict = ("supported" if all(v == "supported" for v in verdicts) else
                   "contradicted" if any(v == "contradicted" for v in verdicts) else
                   "not resolved")
        claims.append({"claim": f"population2's best loses to {opp} in every test world",
                       "source": "Fig 6.2", "opponent": opp, "answer": "; ".join(parts),
                       "verdict": verdict})
    if "population4" in have and "test3" in design.worlds and len(design.eval_generations) > 2:
        pts = stats["conditions"]["population4"]["sweep"]["test3"][opp]
        xs = [p["generation"] for p in pts for _ in p["per_seed"]]
        ys = [v for p in pts for v in p["per_seed"]]
        tr = trend(xs, ys)
        first, a, b = (design.eval_generations[0], design.eval_generations[-2],
                       design.eval_generations[-1])
        at_first, at_a, at_b = (by.get(("population4", g, "test3", opp), {})
                                for g in (first, a, b))
        common = sorted(set(at_a) & set(at_b))
        late = paired_test([_share(at_b[s]) - _share(at_a[s]) for s in common])
        both = sorted(set(at_first) & set(at_b))
        rise = rise_test([at_b[s]["wins"] - at_first[s]["wins"] for s in both])
        rising = tr["rho"] is not None and tr["rho"] > 0 and tr["p"] < 0.05
        plateau = late["p"] is not None and late["p"] >= 0.05
        rho = "-" if tr["rho"] is None else f"{tr['rho']:+.2f} (p = {tr['p']:.3g})"
        lp = "-" if late["p"] is None else f"{late['difference']:+.3f} (p = {late['p']:.3g})"
        wins = ("-" if not both else
                f"{np.mean([at_first[s]['wins'] for s in both]):.1f} -> "
                f"{np.mean([at_b[s]['wins'] for s in both]):.1f}, {rise['rising']} of "
                f"{rise['n']} seeds rise, one-sided Wilcoxon p = "
                + ("-" if rise["p"] is None else f"{rise['p']:.3g}"))
        claims.append({
            "claim": f"population4's win share against {opp} in test3 rises over "
                     f"evolution, then levels off by generation {b}",
            "source": "Fig 6.3", "opponent": opp,
            "answer": f"Spearman rho of win share on generation {rho}; change from "
                      f"generation {a} to {b}: {lp}; mean wins from generation {first} to "
                      f"{b}: {wins}",
            "rise_p": rise["p"],
            "verdict": ("supported" if rising and plateau else
                        "rise supported, no plateau" if rising else
                        "not resolved" if tr["rho"] is None else
                        f"no trend, but a rise from generation {first} to {b}"
                        if rise["p"] is not None and rise["p"] < 0.05 else "rise not shown")})
    return claims


def _final_minus_earlier(point: dict[str, Any]) -> list[float]:
    """Per seed: (final best's wins - earlier best's wins) / games."""
    return [(p["final_wins"] - p["earlier_wins"]) / p["games"] for p in point["per_seed"]]


def _fmt_fig64(g: str, point: dict[str, Any]) -> str:
    m, ci = mean_ci(_final_minus_earlier(point))
    if m is None:
        return f"generation {g}: no data"
    iv = f" [{ci[0]:+.3f}, {ci[1]:+.3f}]" if ci else ""
    return f"generation {g}: {m:+.3f}{iv}"


def fig64_claim(fig64: dict[str, Any]) -> dict[str, Any]:
    """The claim of Fig 6.4 (6.3), answered from one condition's ``fig64`` statistics.

    The dissertation: the earlier bests win more against the final best the later their
    generation, up to about generation 450 (progressive evolution), and from 450 on they
    are on a par with it (a plateau). Here, per seed, d = (final best's wins - earlier
    best's wins) / games. *Rise*: the final best beats the earliest best (the 95 %
    interval of d above 0) and, where two or more earlier generations up to 450 were
    played, Spearman's rho of the earlier best's margin (-d) on generation over every
    seed's point is positive with p < 0.05. *Plateau*: every earlier generation from 450
    on has an interval of d that includes 0; with none (the study ends at or before 450)
    the plateau is not testable here.
    """
    final = fig64["final_generation"]
    gens = {int(g): v for g, v in fig64["generations"].items() if v["n"]}
    base = {"claim": "the final best beats the earlier bests less the later their "
                     f"generation, up to about generation {PLATEAU_GENERATION}, then they "
                     "are on a par (progressive evolution, then a plateau)",
            "source": "Fig 6.4"}
    if not gens:
        return {**base, "answer": "no Fig 6.4 tournaments", "verdict": "no data"}
    first = min(gens)
    _, ci0 = mean_ci(_final_minus_earlier(gens[first]))
    rise_gens = [g for g in gens if g <= PLATEAU_GENERATION]
    xs = [g for g in rise_gens for _ in gens[g]["per_seed"]]
    ys = [-d for g in rise_gens for d in _final_minus_earlier(gens[g])]
    tr = trend(xs, ys)
    parts = [f"(final - earlier wins) / games in {fig64['world']}, final generation "
             f"{final}: " + "; ".join(_fmt_fig64(str(g), gens[g]) for g in sorted(gens))]
    if tr["rho"] is not None:
        parts.append(f"Spearman rho of the earlier best's margin on generation (up to "
                     f"{PLATEAU_GENERATION}) {tr['rho']:+.2f} (p = {tr['p']:.3g})")
    if ci0 is None:
        rise = "not resolved (one seed)"
    elif ci0[1] < 0 or (tr["rho"] is not None and tr["rho"] < 0 and tr["p"] < 0.05):
        rise = "contradicted"
    elif ci0[0] > 0 and (tr["rho"] is None or (tr["rho"] > 0 and tr["p"] < 0.05)):
        rise = "supported"
    else:
        rise = "not resolved"
    late = [g for g in gens if g >= PLATEAU_GENERATION]
    if not late:
        plateau = "not testable"
        parts.append(f"the study ends at generation {final}, so no earlier generation from "
                     f"{PLATEAU_GENERATION} on was played (a plateau needs longer runs, "
                     "e.g. generations = 650 as in the dissertation)")
    else:
        cis = [mean_ci(_final_minus_earlier(gens[g]))[1] for g in late]
        if any(c is None for c in cis):
            plateau = "not resolved (one seed)"
        elif all(c[0] <= 0 <= c[1] for c in cis):
            plateau = "supported"
        else:
            plateau = "contradicted"
    verdict = (rise if rise == plateau else
               f"rise supported, plateau {plateau}" if rise == "supported" else
               f"rise {rise}, plateau {plateau}")
    return {**base, "answer": "; ".join(parts), "verdict": verdict,
            "rise": rise, "plateau": plateau}


def _ci(c: list[float] | None) -> str:
    return "-" if c is None else f"[{c[0]:.3f}, {c[1]:.3f}]"


def _num(v: float | None, fmt: str = ".3f") -> str:
    return "-" if v is None else format(v, fmt)


def study_markdown(stats: dict[str, Any], figures: list[str]) -> str:
    """``STUDY.md``: every number of :func:`study_statistics`, with the figures."""
    g = stats["final_generation"]
    lines = [f"# Study `{stats['design']}`", "",
             f"{len(stats['conditions'])} conditions x {len(stats['seeds'])} seeds, "
             f"{g} generations each" + ("" if stats["complete"] else
                                        " (**incomplete**: some units are not done yet)")
             + ". Win share: wins / games of the best individual (selected by "
             f"{stats['best_tournaments']} intra-population tournaments, 6.1) against the "
             "opponent; mean over seeds with a 95 % bootstrap interval; "
             "every seed's value follows.", ""]
    lines += [f"## Final generation {g}: win share by condition (Fig 6.2)", "",
              "| condition | world | opponent | seeds | mean | 95 % CI | per seed |",
              "| --- | --- | --- | --- | --- | --- | --- |"]
    for name, c in stats["conditions"].items():
        for w, by_opp in c["worlds"].items():
            for opp, r in by_opp.items():
                seeds = ", ".join(f"{p['win_share']:.2f}" for p in r["per_seed"])
                lines.append(f"| {name} | {w} | {opp} | {len(r['per_seed'])} | "
                             f"{_num(r['win_share_mean'])} | {_ci(r['ci95'])} | {seeds} |")
    d450 = DISSERTATION["fig6_3_gen450_test3"]
    d50 = DISSERTATION["fig6_3_gen50_test3"]
    lines += ["", f"Dissertation (one seed): {DISSERTATION['fig6_2']}; population 4's best "
              f"of generation 450 won {d450['wins']} of 240 games against kb in test3 "
              f"(share {d450['wins'] / 240:.3f}).", ""]
    lines += [f"![{f}](figures/{f})" for f in figures if f.startswith("fig6_2")] + [""]
    lines += ["## Over the course of evolution (Fig 6.3)", "",
              "| condition | world | opponent | " + " | ".join(
                  f"gen {p}" for p in _sweep_gens(stats)) + " |",
              "| --- | --- | --- |" + " --- |" * len(_sweep_gens(stats))]
    for name, c in stats["conditions"].items():
        for w, by_opp in c["sweep"].items():
            for opp, pts in by_opp.items():
                lines.append(f"| {name} | {w} | {opp} | " + " | ".join(
                    f"{_num(p['win_share_mean'])} {_ci(p['ci95'])}" for p in pts) + " |")
    lines += ["", f"Dissertation, population 4 in test3 against kb: generation 50 won "
              f"{d50['wins']} to kb's {d50['losses']}, generation 450 won {d450['wins']} to "
              f"{d450['losses']} (drawn as black crosses in the figure).", ""]
    lines += [f"![{f}](figures/{f})" for f in figures if f.startswith("fig6_3")] + [""]
    lines += _fig64_markdown(stats, figures)
    lines += _diagnostics_markdown(stats)
    lines += criteria_markdown(stats)
    lines += ["## Training (Fig 5.2-5.5)", "",
              "Wins per tournament in the current training world over generations: median "
              "and quartiles over seeds.", "",
              "| condition | seeds | left the first world (per seed) | worlds reached |",
              "| --- | --- | --- | --- |"]
    for name, c in stats["conditions"].items():
        t = c["training"]
        left = ", ".join("-" if x is None else str(x) for x in t["left_first_world"])
        lines.append(f"| {name} | {t['seeds']} | {left} | "
                     f"{', '.join(map(str, t['worlds_reached']))} |")
    lines += ["", f"Dissertation: {DISSERTATION['chapter5']}.", ""]
    lines += [f"![{f}](figures/{f})" for f in figures if f.startswith("training")] + [""]
    lines += ["## The factors of Table 5.3", ""]
    if stats["tests"]:
        lines += ["Paired by seed (the runs of one seed share their initial population). "
                  "Difference: mean difference in win share (incremental minus single world; "
                  "random minus constant opponent; interaction: the opponent effect in "
                  "incremental minus in single-world evolution). Effect size: Cohen's d_z. "
                  "p: two-sided sign-flip permutation test; adjusted: Benjamini-Hochberg "
                  "over all the tests below.", "",
                  "| effect | world | opponent | seeds | difference | d_z | p | adjusted p |",
                  "| --- | --- | --- | --- | --- | --- | --- | --- |"]
        for t in stats["tests"]:
            lines.append(f"| {t['effect']} | {t['world']} | {t['opponent']} | {t['n']} | "
                         f"{_num(t['difference'], '+.3f')} | {_num(t['effect_size'], '+.2f')}"
                         f" | {_num(t['p'], '.3g')} | {_num(t['p_adjusted'], '.3g')} |")
    else:
        lines.append("Not tested: the design does not hold the four cells of Table 5.3 (one "
                     "condition each of single/incremental worlds x constant/random "
                     "opponents).")
    lines += ["", "## The dissertation's claims, answered", ""]
    for c in stats["claims"]:
        lines.append(f"- **{c['claim']}** ({c['source']}): {c['verdict']}. {c['answer']}.")
    lines += ["", "Numbers from `evbots study report DIR --json`.", ""]
    return "\n".join(lines)


def _mean_ci_text(m: float | None, ci: list[float] | None) -> str:
    return "-" if m is None else f"{m:.1f}" + ("" if ci is None else
                                               f" [{ci[0]:.1f}, {ci[1]:.1f}]")


def _fig64_markdown(stats: dict[str, Any], figures: list[str]) -> list[str]:
    """The Fig 6.4 section of ``STUDY.md``."""
    d = DISSERTATION["fig6_4"]
    lines = ["## The final best against earlier bests (Fig 6.4)", ""]
    fig64 = stats.get("fig64", {})
    any_gen = next((c for c in fig64.values() if c["generations"]), None)
    if any_gen is None:
        lines += ["No earlier evaluated generation: the design evaluates only its last "
                  "generation.", ""]
        return lines
    lines += [f"The best of generation {any_gen['final_generation']} played the best of "
              f"each earlier evaluated generation of its own run in {any_gen['world']} (the "
              "design's hardest world): the evaluation tournament, its positions and game "
              "seeds, with the final best as the evaluated side. Wins per tournament: mean "
              "over seeds with a 95 % bootstrap interval; per seed: final best's wins - "
              "earlier best's wins (draws).", "",
              "| condition | earlier generation | seeds | games | final best's wins | "
              "earlier best's wins | draws | per seed |",
              "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for name, c in fig64.items():
        for g, v in c["generations"].items():
            seeds = ", ".join(f"{p['final_wins']}-{p['earlier_wins']} ({p['draws']})"
                              for p in v["per_seed"])
            lines.append(f"| {name} | {g} | {v['n']} | {v['games']} | "
                         f"{_mean_ci_text(v['final_wins_mean'], v['ci95']['final_wins'])} | "
                         f"{_mean_ci_text(v['earlier_wins_mean'], v['ci95']['earlier_wins'])}"
                         f" | {_num(v['draws_mean'], '.1f')} | {seeds} |")
    lines += ["", f"Dissertation (one seed, {d['condition']}): the best of generation "
              f"{d['final_generation']} played the bests of generations "
              f"{', '.join(map(str, d['generations']))}, {d['games']} games each from "
              f"{d['pairs']} positions in {d['world']}; its text gives no win counts (they "
              f"are only in the figure's bars), only the shape: {d['text']}.", ""]
    lines += [f"![{f}](figures/{f})" for f in figures if f.startswith("fig6_4")] + [""]
    claim = next((c for c in stats.get("claims", []) if c["source"] == "Fig 6.4"), None)
    if claim is not None:
        lines += [f"**The claim**: {claim['claim']}. Here: {claim['verdict']}. "
                  f"{claim['answer']}.", ""]
    return lines


def _diagnostics_markdown(stats: dict[str, Any]) -> list[str]:
    """The diagnostics section of ``STUDY.md`` (none without diagnostics)."""
    diag = stats.get("diagnostics") or {}
    if not diag:
        return []
    lines = ["## Diagnostics: does the best see, stay in range, avoid collisions? (7.3.1)",
             "", "What `evbots diagnose` measures (docs/diagnostics.md) for each evaluated "
             "best, in its evaluation games (the same positions, game seeds and colours): "
             "sensor dependence (share of its robot-steps whose clipped commands change "
             "when its inputs are replaced by \"nothing seen\"), out-of-range share (a raw "
             "wheel command beyond [-1, 1]), blocked share (collisions), and the wins of "
             "the best and of its blind copy. Shares: median over seeds; wins: mean over "
             "seeds.", "",
             "| condition | world | opponent | generation | seeds | games | sensor "
             "dependence | out of range | blocked | wins | blind wins |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    points = [(name, w, opp, p) for name, by_w in diag.items()
              for w, by_opp in by_w.items() for opp, pts in by_opp.items() for p in pts]
    for name, w, opp, p in points:
        lines.append(f"| {name} | {w} | {opp} | {p['generation']} | {p['n']} | "
                     f"{p['games']} | {_num(p['sensor_dependence_median'])} | "
                     f"{_num(p['out_of_range_share_median'])} | "
                     f"{_num(p['blocked_share_median'])} | "
                     f"{_num(p['sighted_wins_mean'], '.1f')} | "
                     f"{_num(p['blind_wins_mean'], '.1f')} |")
    lines += ["", "Every seed: sensor dependence, out-of-range share, blocked share, largest "
              "\\|command\\|, sighted wins-losses-draws, blind wins-losses-draws.", "",
              "| condition | world | opponent | generation | seed | sensor dependence | "
              "out of range | blocked | max \\|command\\| | sighted | blind |",
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for name, w, opp, p in points:
        for r in p["per_seed"]:
            lines.append(f"| {name} | {w} | {opp} | {p['generation']} | {r['seed']} | "
                         f"{r['sensor_dependence']:.3f} | {r['out_of_range_share']:.3f} | "
                         f"{r['blocked_share']:.3f} | {r['max_abs_command']:.3g} | "
                         f"{_wld(r['sighted'])} | {_wld(r['blind'])} |")
    return lines + [""] + _search_markdown(points)


def _search_markdown(points: list[tuple[str, str, str, dict[str, Any]]]) -> list[str]:
    """The search measures of both teams in the same games (docs/diagnostics.md#search)."""
    lines = ["### Search: homing and coverage of both teams", "",
             "Homing: steps from a team's first sight of the opponent goal to its capture, "
             "median over its won games; coverage: distinct 6-inch cells its two robots "
             "visit in the first 100 steps (their union), median over games; blocked: "
             "share of its robot-steps blocked. The best and its opponent in the same "
             "games; median over the seeds that have a value (`-`: none, e.g. rows "
             "recorded before these measures existed).", "",
             "| condition | world | opponent | generation | homing (best) | homing "
             "(opponent) | coverage (best) | coverage (opponent) | blocked (best) | "
             "blocked (opponent) |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for name, w, opp, p in points:
        lines.append(f"| {name} | {w} | {opp} | {p['generation']} | "
                     f"{_num(p['homing_steps_median'], '.1f')} | "
                     f"{_num(p['opponent_homing_steps_median'], '.1f')} | "
                     f"{_num(p['coverage_100_median'], '.1f')} | "
                     f"{_num(p['opponent_coverage_100_median'], '.1f')} | "
                     f"{_num(p['blocked_share_median'])} | "
                     f"{_num(p['opponent_blocked_share_median'])} |")
    return lines + [""]


def _wld(r: dict[str, int]) -> str:
    return f"{r['wins']}-{r['losses']}-{r['draws']}"


def _sweep_gens(stats: dict[str, Any]) -> list[int]:
    for c in stats["conditions"].values():
        for by_opp in c["sweep"].values():
            for pts in by_opp.values():
                return [p["generation"] for p in pts]
    return []


def write_report(out: str | Path, log: Callable[[str], None] | None = None
                 ) -> dict[str, Any]:
    """Compute the statistics, draw the figures, write ``DIR/STUDY.md``; return the stats."""
    from evbots.evolution.checkpoint import atomic_write
    from evbots.studies.figures import draw_figures

    out = Path(out)
    stats = study_statistics(out)
    figures = draw_figures(stats, out / "figures")
    atomic_write(out / "STUDY.md", study_markdown(stats, figures).encode())
    if log:
        log(f"report: {out / 'STUDY.md'} ({len(figures)} figures in {out / 'figures'})")
    return stats
