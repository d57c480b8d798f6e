"""``evbots demo`` (what ``make demo`` runs): evolve, evaluate, plot, summarise."""

from __future__ import annotations

import json
import time
from pathlib import Path

import typer
from rich.console import Console
from rich.table import Table

from evbots.cli.errors import user_errors
from evbots.limits import MAX_PAIRS, MAX_SEED


def demo(
    out: Path = typer.Option(Path("demo-output"), "--out", help="Output directory."),
    generations: int = typer.Option(100, "--generations", min=1,
                                    help="Generations of the population-4 run."),
    pairs: int = typer.Option(120, "--pairs", min=1, max=MAX_PAIRS,
                              help="Evaluation positions per world (x2 games)."),
    seed: int = typer.Option(1, "--seed", min=0, max=MAX_SEED, help="Run seed."),
) -> None:
    """Evolve a short population-4 run, pick its best, evaluate it against kb in the three
    test worlds, print the table and write the figures."""
    from evbots.evaluation.best import best_of_run
    from evbots.evaluation.example_game import evaluation_game
    from evbots.evaluation.provenance import NAMED_LABELS
    from evbots.evaluation.tournament import evaluate
    from evbots.evolution.config import preset
    from evbots.evolution.run import evolve, resume
    from evbots.evolution.run_dir import load_run_config
    from evbots.evolution.rundb import DB_NAME, RunDB
    from evbots.figures.game import Team, draw_game, outcome_text
    from evbots.figures.run_figures import plot_run
    from evbots.game.engine import play_games
    from evbots.game.types import GameOptions
    from evbots.networks.files import save_networks
    from evbots.worlds import load_world

    console = Console()
    run_dir = out / "population4"
    t0 = time.perf_counter()
    with user_errors():
        if (run_dir / "checkpoint.bin").exists():
            console.print(f"[bold]1/4[/] resuming the existing run {run_dir}")
            resume(run_dir, play_games, generations=generations)
        else:
            console.print(f"[bold]1/4[/] evolving population 4 for {generations} generations "
                          f"into {run_dir}")
            cfg = preset("population4").model_copy(update={"generations": generations,
                                                           "seed": seed})
            evolve(cfg, run_dir, play_games)
    t1 = time.perf_counter()
    console.print("[bold]2/4[/] picking the best individual (30 tournaments in test3)")
    gen, genome, sel = best_of_run(run_dir)
    best_path = out / f"best_{gen:04d}.evb"
    save_networks(best_path, [genome])
    console.print(f"[bold]3/4[/] evaluating it against kb: {2 * pairs} games in each test world")
    options = GameOptions(task=load_run_config(run_dir).task)  # the run's task
    report = evaluate(genome, against="kb", pairs=pairs, options=options)
    (out / "evaluation.json").write_text(json.dumps(report, indent=1))
    t2 = time.perf_counter()
    console.print("[bold]4/4[/] drawing the figures")
    figures = plot_run(run_dir, out / "figures")
    # a real game of the evaluation: the first position where no robot starts with the
    # opponent goal in sight, replayed as the tournament played it (docs/figures.md)
    example = evaluation_game(genome, _kb(), load_world("test3"), "test3", pairs=pairs,
                              options=options)
    teams = (Team(f"{best_path}: chapter-6 best of generation {gen} (individual "
                  f"{sel.index})", evolved=True), Team(NAMED_LABELS["kb"]))
    draw_game(example.game, out / "figures" / "best_vs_kb_test3.png", teams=teams,
              title=f"test3, {example.describe()}")
    figures.append(out / "figures" / "best_vs_kb_test3.png")

    table = Table(title=f"best of generation {gen} (individual {sel.index}) against the "
                        "knowledge-based controller")
    for col in ("world", "games", "evolved wins", "kb wins", "draws", "wins 95 % CI"):
        table.add_column(col)
    for name, r in report["worlds"].items():
        lo, hi = r["wins_ci95"]
        table.add_row(name, str(r["games"]), str(r["wins"]), str(r["losses"]), str(r["draws"]),
                      f"[{lo:.2f}, {hi:.2f}]")
    console.print(table)
    with RunDB(run_dir / DB_NAME) as db:
        rows = [(g["generation"], g["world"], g["wins"], g["seconds"])
                for g in db.generations()]
    worlds = list(dict.fromkeys(w for _, w, _, _ in rows))
    first_win = next((g for g, _, w, _ in rows if w > 0), None)
    mean_s = sum(s for *_, s in rows) / max(len(rows), 1)
    console.print(f"evolution: {len(rows)} generations, {mean_s:.2f} s each "
                  f"({4700 / mean_s:,.0f}x the dissertation's 4,700 s); first win in "
                  f"generation {first_win}; worlds reached: {', '.join(worlds)}")
    console.print(f"best genome: {best_path}; figures in {out / 'figures'}: "
                  + ", ".join(p.name for p in figures))
    console.print(f"game figure best_vs_kb_test3.png: {example.describe()}; "
                  f"{outcome_text(example.game)}")
    console.print(f"time: evolution {t1 - t0:.0f} s, selection and evaluation {t2 - t1:.0f} s, "
                  f"total {time.perf_counter() - t0:.0f} s")


def _kb():
    from evbots.controllers.registry import CONTROLLERS

    return CONTROLLERS["kb"]
