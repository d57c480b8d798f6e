"""The question of 7.3.3 answered from a study of a task other than Capture the Flag.

Dissertation 7.3.3: the bimodal metric is general if, with only the task's success
condition changed, evolution still selects for the task. A study of such a task (its
design's ``task``, docs/tasks.md) answers, per condition, evaluation world and opponent
(the task's baseline, ``random``, ...): do the best's wins rise from the first evaluated
generation to the last? A one-sided Wilcoxon signed-rank test over seeds
(:func:`evbots.studies.stats.rise_test`; with 5 seeds its smallest p is 1/32, reached only
when every seed rises). :func:`evbots.studies.report.study_statistics` adds these to its
``"claims"`` for a task other than ``ctf`` only (a Capture the Flag study's are what they
were).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from evbots.studies.design import StudyDesign
from evbots.studies.stats import rise_test

__all__ = ["task_rise_claims"]


def _verdict(rise: dict[str, Any]) -> str:
    if rise["p"] is None:
        return "not resolved"
    return "supported" if rise["p"] < 0.05 else "rise not shown"


def task_rise_claims(design: StudyDesign, by: dict) -> list[dict[str, Any]]:
    """One claim per condition, world and opponent: the wins of the first evaluated
    generation's best against those of the last's (``by[(condition, generation, world,
    opponent)] = {seed: record}``); none when the design evaluates one generation only."""
    gens = design.eval_generations
    if len(gens) < 2:
        return []
    first, last = gens[0], gens[-1]
    claims = []
    for name in design.conditions:
        for w in design.worlds:
            for opp in design.opponents:
                a, b = by.get((name, first, w, opp), {}), by.get((name, last, w, opp), {})
                seeds = sorted(set(a) & set(b))
                rise = rise_test([b[s]["wins"] - a[s]["wins"] for s in seeds])
                wins = ("no seeds" if not seeds else
                        f"mean wins {np.mean([a[s]['wins'] for s in seeds]):.1f} -> "
                        f"{np.mean([b[s]['wins'] for s in seeds]):.1f} of "
                        f"{b[seeds[0]]['games']}, {rise['rising']} of {rise['n']} seeds rise, "
                        "one-sided Wilcoxon p = "
                        + ("-" if rise["p"] is None else f"{rise['p']:.3g}"))
                claims.append({
                    "claim": f"{name}'s wins against {opp} in {w} rise from generation "
                             f"{first} to {last} (task {design.task})",
                    "source": "7.3.3", "opponent": opp, "answer": wins,
                    "rise_p": rise["p"], "verdict": _verdict(rise)})
    return claims
