"""``evbots reproduce``: the dissertation's chapters 5 and 6, end to end.

1. Evolve the four populations of Table 5.3 from one identical initial population
   (450 generations; population 4 to 650 for the sweeps of chapter 6), two at a time in
   separate processes (one Numba thread each; results do not depend on it).
2. Pick each population's best individual at generation 450 (30 intra-population
   tournaments in ``test3``, 6.1).
3. Fig 6.2: each best against the knowledge-based controller, 240 games in each of the
   three test worlds.
4. Fig 6.3 and 6.4 for population 4: the bests of generations 50, 150, … 650 against
   ``kb``, and the final best against the earlier ones in ``test3``.
5. Figures of every run and of the comparison, and ``REPORT.md`` setting each result beside
   the dissertation's.

``--quick`` scales every part down (a handful of generations, few positions) so that tests
can run the whole pipeline; its numbers mean nothing.
"""

from __future__ import annotations

import json
import multiprocessing
import time
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

PRESETS = ("population1", "population2", "population3", "population4")
WORLD_LABELS = {"test1": "empty", "test2": "simple", "test3": "hard"}

#: What the dissertation reports (6.2, 6.3, 5.4), for the report.
DISSERTATION = {
    "fig6_3_gen50_test3": {"wins": 14, "losses": 139},
    "fig6_3_gen450_test3": {"wins": 103, "losses": 89, "draws": 48},
    "fig6_2": "only populations 1 and 4 won more games than kb in test3; population 2 lost "
              "in all three worlds; all four won games in every world",
    "chapter5": "population 4 left train1 by generation 25; all four populations won about "
                "20 games per tournament in the hardest world by generation 450",
    "seconds_per_generation": 4700.0,
}


@dataclass(frozen=True)
class StudyPlan:
    """The sizes of a reproduction (the full one, or ``quick``)."""

    generations: int = 450
    population4_generations: int = 650
    pairs: int = 120
    best_tournaments: int = 30
    max_steps: int = 400
    sweep_start: int = 50
    sweep_step: int = 100
    snapshot_interval: int = 50
    workers: int = 2

    @classmethod
    def quick(cls) -> StudyPlan:
        return cls(generations=4, population4_generations=6, pairs=3, best_tournaments=2,
                   max_steps=60, sweep_start=0, sweep_step=2, snapshot_interval=1, workers=2)


def _evolve_one(args: tuple[str, str, int, int]) -> dict[str, Any]:
    """Worker: evolve one preset to ``generations`` (resuming if the run exists)."""
    import numba

    name, out, generations, snapshot = args
    numba.set_num_threads(1)
    from evbots.evolution.config import preset
    from evbots.evolution.run import evolve, resume
    from evbots.game.engine import play_games

    run_dir = Path(out)
    t0 = time.perf_counter()
    if (run_dir / "checkpoint.bin").exists():
        resume(run_dir, play_games, generations=generations, quiet=True)
    else:
        cfg = preset(name).model_copy(update={"generations": generations,
                                              "snapshot_interval": snapshot})
        evolve(cfg, run_dir, play_games, quiet=True)
    return {"preset": name, "seconds": time.perf_counter() - t0, "generations": generations}


def _training_summary(run_dir: Path) -> dict[str, Any]:
    """First win, worlds reached and late wins per tournament from a run's database."""
    import sqlite3

    con = sqlite3.connect(run_dir / "run.sqlite")
    rows = con.execute("SELECT generation, world, wins FROM generations ORDER BY generation"
                       ).fetchall()
    con.close()
    first_win = next((g for g, _, w in rows if w > 0), None)
    left_train1 = (next((g for g, world, _ in rows if world != "train1"), None)
                   if rows and rows[0][1] == "train1" else None)
    worlds = sorted({w for _, w, _ in rows})
    last = rows[-50:] if len(rows) >= 50 else rows
    hardest = [w for _, world, w in rows[-100:] if world == "train7"]
    return {"generations": len(rows), "first_win": first_win, "left_train1": left_train1,
            "worlds_reached": worlds,
            "wins_last_50_mean": sum(w for *_, w in last) / max(len(last), 1),
            "wins_train7_last_100_mean": (sum(hardest) / len(hardest)) if hardest else None}


def reproduce(out: str | Path, plan: StudyPlan | None = None,
              log: Callable[[str], None] = print) -> dict[str, Any]:
    """Run the whole study into ``out`` and write ``REPORT.md``; return the summary."""
    from evbots.evaluation.best import best_of_run
    from evbots.evaluation.sweep import sweep_run
    from evbots.evaluation.tournament import evaluate
    from evbots.networks.files import save_networks

    plan = plan or StudyPlan()
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    t_start = time.perf_counter()
    jobs = [(name, str(out / name),
             plan.population4_generations if name == "population4" else plan.generations,
             plan.snapshot_interval)
            for name in PRESETS]
    log(f"evolving {len(jobs)} populations ({plan.generations} generations, population 4 "
        f"to {plan.population4_generations}), {plan.workers} at a time")
    # Population 4 is the longest: start it first.
    jobs.sort(key=lambda j: -j[2])
    # "spawn": forking a process that already ran OpenMP (Numba's parallel kernels) aborts.
    with ProcessPoolExecutor(max_workers=plan.workers,
                             mp_context=multiprocessing.get_context("spawn")) as pool:
        timings = {r["preset"]: r for r in pool.map(_evolve_one, jobs)}
    for name in PRESETS:
        log(f"{name}: {timings[name]['generations']} generations in "
            f"{timings[name]['seconds']:.0f} s")
    t_evolved = time.perf_counter()

    summary: dict[str, Any] = {"plan": asdict(plan), "populations": {}, "timings": timings}
    fig62: dict[str, Any] = {"against": "kb", "generation": plan.generations,
                             "populations": {}}
    for name in PRESETS:
        run_dir = out / name
        gen, genome, sel = best_of_run(run_dir, plan.generations,
                                       tournaments=plan.best_tournaments,
                                       max_steps=plan.max_steps)
        save_networks(out / f"{name}_best_{gen:04d}.evb", [genome])
        rep = evaluate(genome, against="kb", pairs=plan.pairs, max_steps=plan.max_steps)
        fig62["populations"][name] = rep["worlds"]
        summary["populations"][name] = {"training": _training_summary(run_dir),
                                        "best": {"generation": gen, "index": sel.index},
                                        "against_kb": rep["worlds"]}
        log(f"{name} best (generation {gen}) vs kb: " + ", ".join(
            f"{w} {r['wins']}-{r['losses']}-{r['draws']}" for w, r in rep["worlds"].items()))
    (out / "fig6_2.json").write_text(json.dumps(fig62, indent=1))
    sweep = sweep_run(out / "population4", pairs=plan.pairs, max_steps=plan.max_steps,
                      best_tournaments=plan.best_tournaments, start=plan.sweep_start,
                      step=plan.sweep_step, log=log)
    summary["sweep"] = sweep
    t_evaluated = time.perf_counter()
    figures = _figures(out, log)
    summary["figures"] = [str(p.relative_to(out)) for p in figures]
    summary["seconds"] = {"evolution": t_evolved - t_start,
                          "evaluation": t_evaluated - t_evolved,
                          "total": time.perf_counter() - t_start}
    (out / "summary.json").write_text(json.dumps(summary, indent=1, default=str))
    (out / "REPORT.md").write_text(report_markdown(summary, plan))
    log(f"report: {out / 'REPORT.md'} ({summary['seconds']['total']:.0f} s in all)")
    return summary


def _figures(out: Path, log: Callable[[str], None]) -> list[Path]:
    written: list[Path] = []
    try:
        from evbots.figures.bars import plot_populations
        from evbots.figures.run_figures import plot_run
    except ImportError as exc:  # pragma: no cover - figures are part of the package
        log(f"figures skipped: {exc}")
        return written
    for name in PRESETS:
        written += plot_run(out / name, out / "figures" / name)
    path = out / "figures" / "fig6_2.png"
    plot_populations(out / "fig6_2.json", path)
    written.append(path)
    return written


def _dash(value: Any, fmt: str = "") -> str:
    return "-" if value is None else format(value, fmt)


def _rec(r: dict[str, Any]) -> str:
    return f"{r['wins']} / {r['losses']} / {r['draws']}"


def report_markdown(summary: dict[str, Any], plan: StudyPlan) -> str:
    """The Markdown report: every result beside the dissertation's."""
    lines = ["# evbots reproduction of Nelson (2003), chapters 5 and 6", ""]
    sec = summary["seconds"]
    lines += [f"Plan: {plan.generations} generations (population 4: "
              f"{plan.population4_generations}), {2 * plan.pairs} evaluation games per world, "
              f"best of {plan.best_tournaments} tournaments. Wall time: evolution "
              f"{sec['evolution'] / 60:.1f} min, evaluation {sec['evaluation'] / 60:.1f} min, "
              f"total {sec['total'] / 60:.1f} min (the dissertation: 3-4 weeks per "
              "evolution).", ""]
    lines += ["## Chapter 5: evolution", "",
              f"Dissertation: {DISSERTATION['chapter5']}.", "",
              "| population | generations | first win | left train1 | worlds reached | "
              "wins/tournament, last 50 gens | wins in train7, last 100 gens |",
              "| --- | --- | --- | --- | --- | --- | --- |"]
    for name, pop in summary["populations"].items():
        t = pop["training"]
        hard = t["wins_train7_last_100_mean"]
        lines.append(f"| {name} | {t['generations']} | {_dash(t['first_win'])} | "
                     f"{_dash(t['left_train1'])} | {', '.join(t['worlds_reached'])} | "
                     f"{t['wins_last_50_mean']:.1f} | {_dash(hard, '.1f')} |")
    lines += ["", "![population 4 training](figures/population4/training.png)", ""]
    lines += ["## Fig 6.2: the four bests against the knowledge-based controller", "",
              f"Dissertation: {DISSERTATION['fig6_2']}.", "",
              "Evolved wins / kb wins / draws out of "
              f"{2 * plan.pairs} games per world:", "",
              "| population | " + " | ".join(f"{w} ({WORLD_LABELS[w]})" for w in WORLD_LABELS)
              + " |", "| --- | --- | --- | --- |"]
    for name, pop in summary["populations"].items():
        lines.append(f"| {name} | " + " | ".join(_rec(pop["against_kb"][w])
                                                 for w in WORLD_LABELS) + " |")
    lines += ["", "![Fig 6.2](figures/fig6_2.png)", ""]
    s63 = summary["sweep"]["fig6_3"]
    d450, d50 = DISSERTATION["fig6_3_gen450_test3"], DISSERTATION["fig6_3_gen50_test3"]
    lines += ["## Fig 6.3: population 4 over the course of evolution, against kb", "",
              f"Dissertation (test3): generation 50 won {d50['wins']} to kb's {d50['losses']};"
              f" generation 450 won {d450['wins']} to {d450['losses']} ({d450['draws']} "
              "draws).", "",
              "| generation | " + " | ".join(s63["worlds"]) + " |",
              "| --- |" + " --- |" * len(s63["worlds"])]
    for k, g in enumerate(s63["generations"]):
        lines.append(f"| {g} | " + " | ".join(_rec(s63["worlds"][w][k]) for w in s63["worlds"])
                     + " |")
    s64 = summary["sweep"]["fig6_4"]
    lines += ["", f"## Fig 6.4: the final best (generation {s64['final_generation']}) "
              "against earlier bests in test3", "",
              "| earlier generation | final best's wins / earlier's wins / draws |",
              "| --- | --- |"]
    for g, r in zip(s64["generations"], s64["records"], strict=True):
        lines.append(f"| {g} | {_rec(r)} |")
    lines += ["", "## Figures", ""] + [f"- `{p}`" for p in summary.get("figures", [])]
    lines += ["", "Numbers from `summary.json`, produced by `evbots reproduce`.", ""]
    return "\n".join(lines)
