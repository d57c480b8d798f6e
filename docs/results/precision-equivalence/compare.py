"""The precision-equivalence pair read by its two criteria (docs/speed.md, "Equivalence
where it matters"), fixed before the runs:

1. every claim of ``evbots study report DIR --json`` has the same verdict in both studies;
2. for every condition, world, opponent and evaluated generation, the fast study's 95 %
   bootstrap interval of the win share overlaps the exact study's.

Also printed, not criteria: the Table 5.3 factor tests of both reports side by side and
every win share's difference (fast - exact).

    evbots study report EXACT_DIR --json > exact.json
    evbots study report FAST_DIR --json > fast.json
    python docs/results/precision-equivalence/compare.py exact.json fast.json [--json OUT]
"""

from __future__ import annotations

import json
import sys


def sweep_rows(report: dict) -> dict[tuple[str, str, str, int], dict]:
    """(condition, world, opponent, generation) -> the sweep entry (mean, ci95, n)."""
    rows = {}
    for cond, c in report["conditions"].items():
        for world, by_opp in c["sweep"].items():
            for opp, entries in by_opp.items():
                for e in entries:
                    rows[(cond, world, opp, int(e["generation"]))] = e
    return rows


def compare(exact: dict, fast: dict) -> dict:
    claims = []
    for a, b in zip(exact["claims"], fast["claims"], strict=True):
        if a["claim"] != b["claim"]:
            raise SystemExit(f"the reports' claims differ in order: {a['claim']!r} / "
                             f"{b['claim']!r}")
        claims.append({"claim": a["claim"], "opponent": a.get("opponent"),
                       "exact": a["verdict"], "fast": b["verdict"],
                       "exact_answer": a["answer"], "fast_answer": b["answer"],
                       "same": a["verdict"] == b["verdict"]})
    ex, fa = sweep_rows(exact), sweep_rows(fast)
    if set(ex) != set(fa):
        raise SystemExit("the reports evaluate different conditions, worlds, opponents or "
                         "generations")
    shares = []
    for key in sorted(ex):
        (lo_e, hi_e), (lo_f, hi_f) = ex[key]["ci95"], fa[key]["ci95"]
        shares.append({"condition": key[0], "world": key[1], "opponent": key[2],
                       "generation": key[3], "exact": ex[key]["win_share_mean"],
                       "exact_ci95": [lo_e, hi_e], "fast": fa[key]["win_share_mean"],
                       "fast_ci95": [lo_f, hi_f],
                       "overlap": lo_f <= hi_e and lo_e <= hi_f})
    tests = []
    for a, b in zip(exact["tests"], fast["tests"], strict=True):
        tests.append({"effect": a["effect"], "world": a["world"], "opponent": a["opponent"],
                      "exact_p_adjusted": a["p_adjusted"], "fast_p_adjusted": b["p_adjusted"],
                      "exact_difference": a["difference"], "fast_difference": b["difference"]})
    return {"claims_same": sum(c["same"] for c in claims), "claims": len(claims),
            "intervals_overlap": sum(s["overlap"] for s in shares), "intervals": len(shares),
            "criterion_1": all(c["same"] for c in claims),
            "criterion_2": all(s["overlap"] for s in shares),
            "claim_rows": claims, "share_rows": shares, "test_rows": tests}


def main(argv: list[str]) -> int:
    if len(argv) not in (2, 4) or (len(argv) == 4 and argv[2] != "--json"):
        print(__doc__.strip().splitlines()[-1].strip(), file=sys.stderr)
        return 2
    with open(argv[0]) as f:
        exact = json.load(f)
    with open(argv[1]) as f:
        fast = json.load(f)
    out = compare(exact, fast)
    for c in out["claim_rows"]:
        mark = "same" if c["same"] else "DIFFERENT"
        print(f"{mark:9s} | {c['claim']} ({c['opponent']}) | exact: {c['exact']} | "
              f"fast: {c['fast']}")
        print(f"          |   exact {c['exact_answer']}")
        print(f"          |   fast  {c['fast_answer']}")
    print()
    for s in out["share_rows"]:
        mark = "overlap" if s["overlap"] else "DISJOINT"
        print(f"{mark:8s} {s['condition']} {s['world']} {s['opponent']:8s} gen "
              f"{s['generation']:3d}: exact {s['exact']:.3f} [{s['exact_ci95'][0]:.3f}, "
              f"{s['exact_ci95'][1]:.3f}]  fast {s['fast']:.3f} [{s['fast_ci95'][0]:.3f}, "
              f"{s['fast_ci95'][1]:.3f}]  fast - exact {s['fast'] - s['exact']:+.3f}")
    print()
    for t in out["test_rows"]:
        print(f"{t['effect']:32s} {t['world']} {t['opponent']:8s} p_adj exact "
              f"{t['exact_p_adjusted']:.3f} fast {t['fast_p_adjusted']:.3f}")
    print()
    print(f"criterion 1 (same verdicts): {out['claims_same']} of {out['claims']} claims -> "
          f"{'met' if out['criterion_1'] else 'NOT met'}")
    print(f"criterion 2 (intervals overlap): {out['intervals_overlap']} of "
          f"{out['intervals']} win shares -> {'met' if out['criterion_2'] else 'NOT met'}")
    if len(argv) == 4:
        with open(argv[3], "w") as f:
            json.dump(out, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
