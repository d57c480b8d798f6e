"""Fig 3.4 over many seeds, with 95 % confidence intervals (docs/chapter3.md).

    PYTHONPATH=src python examples/imitation_seeds.py --seeds 20 [--first 0]
        [--acceptance example|set] [--json OUT.json]
    PYTHONPATH=src python examples/imitation_seeds.py --from-json A.json B.json ...

Each seed is one whole `evbots imitate` run (record, training, 3 simulations x 10 robots
per world); seeds are independent, so runs over seed ranges can be pooled with
``--from-json``. The unit of the intervals is the seed: for every world and controller
the mean distance of the seed's 30 robots, then the mean over seeds ± the Student-t 95 %
half-width. "At least 90 % of the rule-based distance" is tested on the paired per-seed
values ``trained - 0.9 * rule`` (two-sided interval and one-sided 95 % lower bound); the
ratio of the means gets a paired percentile bootstrap interval. The ordering lists the
controllers from the longest mean distance to the shortest.
"""

from __future__ import annotations

import argparse
import json
from dataclasses import replace

import numpy as np
from scipy import stats

from evbots.experiments.imitation import CONTROLLERS, ImitationConfig, run_imitation


def t_interval(values: np.ndarray) -> tuple[float, float]:
    """Mean and Student-t 95 % half-width of ``values`` (one per seed)."""
    v = np.asarray(values, dtype=np.float64)
    half = stats.t.ppf(0.975, v.size - 1) * v.std(ddof=1) / np.sqrt(v.size)
    return float(v.mean()), float(half)


def one_sided_lower(values: np.ndarray) -> float:
    """The one-sided Student-t 95 % lower bound of the mean of ``values``."""
    v = np.asarray(values, dtype=np.float64)
    return float(v.mean() - stats.t.ppf(0.95, v.size - 1) * v.std(ddof=1) / np.sqrt(v.size))


def bootstrap_ratio(num: np.ndarray, den: np.ndarray, draws: int = 10_000) -> list[float]:
    """95 % percentile bootstrap interval of ``mean(num) / mean(den)``, seeds resampled in
    pairs (generator seeded 0)."""
    rng = np.random.default_rng(0)
    idx = rng.integers(0, num.size, (draws, num.size))
    ratios = num[idx].mean(axis=1) / den[idx].mean(axis=1)
    return np.quantile(ratios, [0.025, 0.975]).tolist()


def per_seed_means(summaries: list[dict]) -> dict[str, dict[str, np.ndarray]]:
    """``[controller][world]`` -> the seeds' mean distances."""
    worlds = list(summaries[0]["distance"]["rule_based"])
    return {
        c: {w: np.array([s["distance"][c][w]["mean"] for s in summaries]) for w in worlds}
        for c in CONTROLLERS
    }


def report(summaries: list[dict]) -> dict:
    """The table of means, intervals, ratios and orderings (docs/chapter3.md)."""
    m = per_seed_means(summaries)
    out: dict = {"seeds": len(summaries), "worlds": {}}
    for w in m["rule_based"]:
        row = {c: t_interval(m[c][w]) for c in CONTROLLERS}
        ratio = float(m["trained"][w].mean() / m["rule_based"][w].mean())
        margin = t_interval(m["trained"][w] - 0.9 * m["rule_based"][w])
        over_random = t_interval(m["trained"][w] - m["random"][w])
        lower = one_sided_lower(m["trained"][w] - 0.9 * m["rule_based"][w])
        boot = bootstrap_ratio(m["trained"][w], m["rule_based"][w])
        order = sorted(CONTROLLERS, key=lambda c: -m[c][w].mean())
        stuck = {
            c: float(np.mean([s["immobilised_fraction"][c][w] for s in summaries]))
            for c in CONTROLLERS
        }
        out["worlds"][w] = {
            "distance": row,
            "trained_over_rule": ratio,
            "trained_minus_0.9_rule": margin,
            "trained_minus_0.9_rule_lower_95": lower,
            "trained_over_rule_bootstrap_95": boot,
            "trained_minus_random": over_random,
            "order": order,
            "immobilised": stuck,
        }
    errs = np.array([s["training_error"][-1] for s in summaries])
    out["final_training_error"] = t_interval(errs)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--first", type=int, default=0)
    ap.add_argument("--acceptance", choices=("set", "example"), default="example")
    ap.add_argument("--json", default=None, help="write the summaries and the report here")
    ap.add_argument(
        "--from-json",
        nargs="+",
        default=None,
        help="report on the summaries of earlier --json files instead of running",
    )
    a = ap.parse_args()
    base = ImitationConfig(acceptance=a.acceptance)
    summaries = []
    if a.from_json:
        for path in a.from_json:
            with open(path, encoding="utf-8") as f:
                summaries.extend(json.load(f)["summaries"])
    for seed in range(a.first, a.first + a.seeds) if not a.from_json else ():
        summaries.append(run_imitation(replace(base, seed=seed)))
        d = summaries[-1]["distance"]
        print(
            f"seed {seed}: "
            + "  ".join(
                f"{w} " + "/".join(f"{d[c][w]['mean']:.0f}" for c in CONTROLLERS)
                for w in d["rule_based"]
            ),
            flush=True,
        )
    rep = report(summaries)
    print(
        f"{rep['seeds']} seeds, acceptance={a.acceptance}; mean over seeds ± 95 % t "
        "half-width (in); controllers rule_based / random / trained"
    )
    for w, r in rep["worlds"].items():
        cells = "  ".join(
            f"{c} {r['distance'][c][0]:.0f} ± {r['distance'][c][1]:.0f}" for c in CONTROLLERS
        )
        print(
            f"  {w:<9} {cells}  | trained/rule {r['trained_over_rule']:.2f}; trained - 0.9 "
            f"rule {r['trained_minus_0.9_rule'][0]:.0f} ± "
            f"{r['trained_minus_0.9_rule'][1]:.0f} (one-sided lower "
            f"{r['trained_minus_0.9_rule_lower_95']:.0f}); bootstrap trained/rule "
            f"{r['trained_over_rule_bootstrap_95'][0]:.2f}-"
            f"{r['trained_over_rule_bootstrap_95'][1]:.2f}; trained - random "
            f"{r['trained_minus_random'][0]:.0f} ± {r['trained_minus_random'][1]:.0f}; "
            f"order {' > '.join(r['order'])}; immobilised "
            + "/".join(f"{r['immobilised'][c]:.0%}" for c in CONTROLLERS)
        )
    e = rep["final_training_error"]
    print(f"  final training error {e[0]:.4f} ± {e[1]:.4f}")
    if a.json:
        with open(a.json, "w", encoding="utf-8") as f:
            json.dump({"report": rep, "summaries": summaries}, f, indent=1)


if __name__ == "__main__":
    main()
