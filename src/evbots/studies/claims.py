"""The dissertation's single-seed results, and their answers from a study's seeds.

:data:`DISSERTATION` holds what the dissertation reports for its one seed per condition
(6.2, 6.3, 5.4); :func:`factor_tests` tests the factors of Table 5.3 (:data:`EFFECTS`:
single world or incremental, constant or random opponents, and their interaction) as
paired sign-flip permutation tests over seeds, adjusted together for the false discovery
rate (Benjamini-Hochberg); :func:`answer_claims` answers each claim of Fig 6.2-6.4 and 5.4
from the seeds, with a verdict. Both work on the statistics of
:func:`evbots.studies.report.study_statistics`, which puts their results under ``"tests"``
and ``"claims"``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from evbots.studies.design import StudyDesign
from evbots.studies.stats import adjust, mean_ci, paired_test, rise_test, trend

__all__ = ["DISSERTATION", "EFFECTS", "PLATEAU_GENERATION", "CLAIM_OPPONENTS",
           "condition_factors", "win_share", "factor_tests", "answer_claims", "fig64_claim"]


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


def condition_factors(design: StudyDesign, name: str) -> dict[str, str]:
    """The condition's cell of Table 5.3: ``worlds`` (incremental or single) and
    ``opponents`` (constant, random, or the named opponent)."""
    cfg = design.condition_config(name)
    form = cfg.opponents if cfg.opponents in ("constant", "random") else str(cfg.opponents)
    return {"worlds": "incremental" if cfg.incremental and len(cfg.worlds) > 1 else "single",
            "opponents": form}


def win_share(r: dict[str, Any]) -> float:
    """Wins / games of one evaluation row."""
    return r["wins"] / r["games"]


def _cells(design: StudyDesign) -> dict[tuple[str, str], str] | None:
    cells: dict[tuple[str, str], list[str]] = {}
    for name in design.conditions:
        f = condition_factors(design, name)
        cells.setdefault((f["worlds"], f["opponents"]), []).append(name)
    need = {(a, b) for a in ("incremental", "single") for b in ("constant", "random")}
    if not need <= set(cells) or any(len(cells[k]) != 1 for k in need):
        return None
    return {k: cells[k][0] for k in need}


def factor_tests(design: StudyDesign, by: dict) -> list[dict[str, Any]]:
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
                d = [sum(wt * win_share(per[k][s]) for k, wt in weights.items()) for s in common]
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


def answer_claims(design: StudyDesign, stats: dict[str, Any], by: dict) -> list[dict[str, Any]]:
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
        late = paired_test([win_share(at_b[s]) - win_share(at_a[s]) for s in common])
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
        elif all(c[0] <= 0 <= c[1] for c in cis if c is not None):  # none is, here
            plateau = "supported"
        else:
            plateau = "contradicted"
    verdict = (rise if rise == plateau else
               f"rise supported, plateau {plateau}" if rise == "supported" else
               f"rise {rise}, plateau {plateau}")
    return {**base, "answer": "; ".join(parts), "verdict": verdict,
            "rise": rise, "plateau": plateau}
