"""The search criteria: does a condition's final best search as well as ``kb``?

Chapter 6's claims ask whether evolved bests beat the hand-coded controllers; these six
criteria ask whether they do it the way a robot that searches does, measured on the
study's own evaluation games of its final generation in ``test3`` (docs/studies.md,
"Search criteria"; docs/results/evolution-that-sees.md):

==============================  ===========================================================
criterion                       passes when
==============================  ===========================================================
``wins_vs_kb``                  mean wins against ``kb`` over seeds >= 103 of 240 (the
                                dissertation's population 4 at generation 450, Fig 6.3),
                                scaled to the design's games
``beats_kb_table``              more wins than losses against ``kb-table`` (the competent
                                reading of Table 6.1), summed over seeds
``homing``                      median ``homing_steps`` <= 2 x ``kb``'s in the same games
``coverage``                    median ``coverage_100`` >= 0.9 x ``kb``'s in the same games
``blocked``                     median blocked share < 0.06
``sensor_dependence``           median sensor dependence >= 0.3
==============================  ===========================================================

A criterion the design cannot measure (no ``test3``, no such opponent, no diagnostics) is
``None``: not measured, neither passed nor failed. All values come from
:func:`evbots.studies.report.study_statistics`; nothing is played here.
"""

from __future__ import annotations

from typing import Any

__all__ = ["WORLD", "BOUNDS", "condition_criteria", "search_criteria", "criteria_markdown"]

#: The world the criteria are measured in (the dissertation's hardest, Fig 6.2).
WORLD = "test3"
#: The bounds of the criteria (module docstring).
BOUNDS = {"wins_vs_kb": 103 / 240, "homing_ratio": 2.0, "coverage_ratio": 0.9,
          "blocked": 0.06, "sensor_dependence": 0.3}


def _row(name: str, text: str, value: str, passed: bool | None) -> dict[str, Any]:
    return {"criterion": name, "bound": text, "value": value, "passed": passed}


def _final_point(stats: dict[str, Any], condition: str, opponent: str
                 ) -> dict[str, Any] | None:
    points = (stats.get("diagnostics") or {}).get(condition, {}).get(WORLD, {}).get(opponent)
    final = stats["final_generation"]
    return next((p for p in points or [] if p["generation"] == final and p["n"]), None)


def _wins(stats: dict[str, Any], condition: str, opponent: str) -> list[dict[str, Any]]:
    world = stats["conditions"][condition]["worlds"].get(WORLD, {})
    return world.get(opponent, {}).get("per_seed", [])


def _ratio_row(name: str, point: dict[str, Any] | None, key: str, bound: float,
               at_most: bool) -> dict[str, Any]:
    text = f"{'<=' if at_most else '>='} {bound:g} x kb's"
    mine = None if point is None else point[f"{key}_median"]
    theirs = None if point is None else point[f"opponent_{key}_median"]
    if mine is None or not theirs:
        return _row(name, text, "-", None)
    ratio = mine / theirs
    return _row(name, text, f"{mine:.1f} / kb {theirs:.1f} = {ratio:.2f} x",
                ratio <= bound if at_most else ratio >= bound)


def condition_criteria(stats: dict[str, Any], condition: str) -> list[dict[str, Any]]:
    """The six criteria of one condition (module docstring), in order."""
    rows = []
    kb = _wins(stats, condition, "kb")
    if kb:
        mean = sum(p["wins"] for p in kb) / len(kb)
        games = kb[0]["games"]
        need = BOUNDS["wins_vs_kb"] * games
        rows.append(_row("wins_vs_kb", f">= {need:.0f} of {games}",
                         f"{mean:.1f} (per seed {', '.join(str(p['wins']) for p in kb)})",
                         mean >= need))
    else:
        rows.append(_row("wins_vs_kb", f">= {BOUNDS['wins_vs_kb'] * 240:.0f} of 240", "-",
                         None))
    table = _wins(stats, condition, "kb-table")
    if table:
        w, lo = sum(p["wins"] for p in table), sum(p["losses"] for p in table)
        rows.append(_row("beats_kb_table", "wins > losses", f"{w} W / {lo} L", w > lo))
    else:
        rows.append(_row("beats_kb_table", "wins > losses", "-", None))
    point = _final_point(stats, condition, "kb")
    rows.append(_ratio_row("homing", point, "homing_steps", BOUNDS["homing_ratio"], True))
    rows.append(_ratio_row("coverage", point, "coverage_100", BOUNDS["coverage_ratio"],
                           False))
    for name, key, below in (("blocked", "blocked_share", True),
                             ("sensor_dependence", "sensor_dependence", False)):
        v = None if point is None else point[f"{key}_median"]
        ok = None if v is None else (v < BOUNDS[name]) == below
        text = f"{'<' if below else '>='} {BOUNDS[name]:g}"
        rows.append(_row(name, text, "-" if v is None else f"{v:.3f}", ok))
    return rows


def search_criteria(stats: dict[str, Any]) -> dict[str, Any]:
    """Every condition's criteria and whether it meets all six (False if one fails, None if
    none fails but one is not measured)."""
    out = {}
    for name in stats["conditions"]:
        rows = condition_criteria(stats, name)
        verdicts = [r["passed"] for r in rows]
        out[name] = {"criteria": rows, "all_passed": False if False in verdicts
                     else None if None in verdicts else True}
    return out


def criteria_markdown(stats: dict[str, Any]) -> list[str]:
    """The "Search criteria" section of ``STUDY.md``: none for a study without conditions,
    nor for one that measures none of the six (no `kb` among its opponents and no
    diagnostics, as in a study of a task without goals, docs/tasks.md)."""
    crit = stats.get("criteria") or {}
    if not any(r["value"] != "-" for c in crit.values() for r in c["criteria"]):
        return []
    names = [r["criterion"] for r in next(iter(crit.values()))["criteria"]]
    mark = {True: "**yes**", False: "no", None: "-"}
    lines = ["## Search criteria (final generation, test3)", "",
             f"Does each condition's generation-{stats['final_generation']} best search as "
             "well as kb? Wins: mean over seeds; homing, coverage, blocked share and "
             "sensor dependence: medians over seeds, in the evaluation games against kb "
             "(docs/studies.md, \"Search criteria\"). `-`: not measured by this design.", "",
             "| condition | " + " | ".join(names) + " | all six |",
             "| --- |" + " --- |" * (len(names) + 1)]
    for name, c in crit.items():
        cells = [f"{r['value']} ({r['bound']}): {mark[r['passed']]}" for r in c["criteria"]]
        lines.append(f"| {name} | " + " | ".join(cells) + f" | {mark[c['all_passed']]} |")
    return lines + [""]
