"""Apply the pre-registered criteria (docs/results/evolution-that-sees.md) to eval.jsonl
files of rounds 1-2 and study directories of later rounds (their ``study.sqlite``
``diagnostics`` table, docs/studies.md):
``sees_experiment_analyse.py ROUND1/eval.jsonl ROUND2/eval.jsonl ROUND3_STUDY_DIR``."""
import json
import sqlite3
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np

from evbots.studies.stats import rise_test


def study_rows(directory: Path) -> list[dict]:
    """eval.jsonl-shaped rows from a study's diagnostics table (test3, kb-table)."""
    db = sqlite3.connect(f"file:{directory / 'study.sqlite'}?immutable=1", uri=True)
    out = []
    for (cond, seed, gen, oor, mac, bl, sd, sw, slo, sdr, bw, blo, bdr) in db.execute(
            "select condition, seed, generation, out_of_range_share, max_abs_command,"
            " blocked_share, sensor_dependence, sighted_wins, sighted_losses, sighted_draws,"
            " blind_wins, blind_losses, blind_draws from diagnostics"
            " where world = 'test3' and opponent = 'kb-table'"):
        out.append({"variant": cond, "seed": seed, "generation": gen,
                    "out_of_range_share": oor, "max_abs_command": mac, "blocked_share": bl,
                    "sensor_dependence": sd,
                    "sighted": {"wins": sw, "losses": slo, "draws": sdr},
                    "blind": {"wins": bw, "losses": blo, "draws": bdr}})
    return out


rows = []
for f in map(Path, sys.argv[1:]):
    rows += (study_rows(f) if f.is_dir()
             else [json.loads(x) for x in f.read_text().splitlines()])
by = defaultdict(dict)
for r in rows:
    by[r["variant"]][(r["seed"], r["generation"])] = r
order = ["nelson2003", "bounded", "bounded-sparse", "bounded-sparse-unseen", "graded-sparse",
         "bounded-blocked", "bounded-pernet", "bounded-blocked-ties", "bounded-protect",
         "bounded-integrate3", "bounded-blocked-w10", "bounded-blocked-unseen",
         "bounded-blocked-protect"]
order += [v for v in by if v not in order]  # e.g. chapter6_criteria.py's labels
summary = {}
for v in order:
    if v not in by:
        continue
    d = by[v]
    seeds = sorted({s for s, g in d if (s, 450) in d and (s, 50) in d})
    late = [d[(s, 450)] for s in seeds]
    early = [d[(s, 50)] for s in seeds]
    w450 = np.array([r["sighted"]["wins"] for r in late])
    w50 = np.array([r["sighted"]["wins"] for r in early])
    l450 = np.array([r["sighted"]["losses"] for r in late])
    blind450 = np.array([r["blind"]["wins"] for r in late])
    sd = np.array([r["sensor_dependence"] for r in late])
    oor = np.array([r["out_of_range_share"] for r in late])
    bl = np.array([r["blocked_share"] for r in late])
    diff = w450 - w50
    p = rise_test(diff)["p"]  # the study report's one-sided Wilcoxon (None under 2 seeds)
    crit = {"sensor_dependence>=0.3": bool(np.median(sd) >= 0.3),
            "out_of_range<0.2": bool(np.median(oor) < 0.2),
            "blocked<0.1": bool(np.median(bl) < 0.1),
            "wins_rise_p<0.05": p is not None and p < 0.05}
    summary[v] = {"seeds": seeds, "wins50": w50.tolist(), "wins450": w450.tolist(),
                  "losses450": l450.tolist(), "blind_wins450": blind450.tolist(),
                  "sensor_dependence": sd.round(3).tolist(), "out_of_range": oor.round(3).tolist(),
                  "blocked": bl.round(3).tolist(), "wilcoxon_p": p, "criteria": crit,
                  "passed": sum(crit.values()), "mean_win_share450": float(w450.mean() / 240)}
json.dump(summary, sys.stdout, indent=1)
print()
ranked = sorted(summary, key=lambda v: (summary[v]["passed"] == 4, summary[v]["passed"],
                                        summary[v]["mean_win_share450"]), reverse=True)
print("ranking:", ranked)
