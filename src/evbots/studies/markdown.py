"""``STUDY.md``: every number of a study's statistics as Markdown, with its figures.

:func:`study_markdown` writes the statistics of
:func:`evbots.studies.report.study_statistics` section by section: the final generation's
win shares (Fig 6.2), the sweep over evolution (Fig 6.3), the final best against earlier
bests (Fig 6.4), the diagnostics and search measures (7.3.1), the search criteria, training
(Fig 5.2-5.5), the factors of Table 5.3 and the dissertation's claims, answered.
"""

from __future__ import annotations

from typing import Any

from evbots.studies.claims import DISSERTATION
from evbots.studies.criteria import criteria_markdown

__all__ = ["study_markdown"]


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
    if "precision" in stats:  # an exact study's STUDY.md is what it was
        lines += [f"Precision: `{stats['precision']}` (docs/speed.md, \"Fast precision\"): "
                  "every game was played by the fast twins of the kernels; deterministic on "
                  "the machine that ran it, not reproducible on another. In the "
                  "precision-equivalence pair (docs/results/precision-equivalence) a fast "
                  "study gave another verdict than the exact one on 2 of 8 claims: a claim "
                  "rests on an exact study.", ""]
    if "task" in stats:  # a Capture the Flag study's STUDY.md is what it was
        lines += [f"Task: `{stats['task']}` (dissertation 7.3.3, docs/tasks.md): every run, "
                  "evaluation and Fig 6.4 tournament played it; the dissertation's numbers "
                  "quoted below are of Capture the Flag.", ""]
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
