"""Human-readable tables printed by ``evbots bench`` and ``evbots demo``."""

from __future__ import annotations

from typing import Any

from rich.console import Console
from rich.table import Table


def _option_rows(table: Table, o: dict[str, Any]) -> None:
    """The ``options`` section: each case's generation beside the default's."""
    for name, c in o["cases"].items():
        table.add_row(f"one generation, {name} (s)", "", f"{c['seconds']:.3f}",
                      f"{c['ratio']:.2f}x default" if name != "default" else "",
                      f"1 thread: {c['cpu_seconds_1_thread']:.3f} CPU s"
                      + (f", {c['ratio_1_thread']:.2f}x default; target at most "
                         f"{o['target_ratio']:.1f}x" if name != "default" else
                         f"; generation 0, {o['repeats']} alternate rounds"))


def print_bench(report: dict[str, Any], console: Console | None = None) -> None:
    """Print a benchmark report as a table."""
    console = console or Console()
    table = Table(title=f"evbots bench ({report.get('threads', '?')} threads)")
    for col in ("section", "reference", "compiled", "speed-up", "notes"):
        table.add_column(col)
    if "sim" in report:
        s = report["sim"]
        table.add_row("sensing + motion (robot-steps/s)",
                      f"{s['reference']['robot_steps_per_s']:,.0f}",
                      f"{s['fast']['robot_steps_per_s']:,.0f}", f"{s['speedup']:,.0f}x",
                      f"sensing {100 * s['fast']['sensing_share']:.0f} %, motion "
                      f"{100 * s['fast']['motion_share']:.0f} %; target 300,000")
    if "network" in report:
        n = report["network"]
        table.add_row("network update (robot-steps/s)",
                      f"{n['reference']['robot_steps_per_s']:,.0f}",
                      f"{n['fast']['robot_steps_per_s']:,.0f}", f"{n['speedup']:,.0f}x",
                      "320 robots, initial networks; target 300,000")
    if "generation" in report:
        g = report["generation"]
        table.add_row("one generation (s)", "4,700 (dissertation)", f"{g['seconds']:.3f}",
                      f"{g['speedup_vs_dissertation']:,.0f}x",
                      f"population 40, train7, 220 steps, {g.get('threads', '?')} threads; "
                      "target 0.10 s on 2 idle cores")
        if "cpu_seconds_1_thread" in g:
            parts = ", ".join(f"{k} {1000 * v:.0f}" for k, v in g["breakdown"].items()
                              if k != "writes_wall")
            table.add_row("one generation, 1 thread (CPU s)", "",
                          f"{g['cpu_seconds_1_thread']:.3f}", "",
                          f"target 0.18 s; ms: {parts}")
        if "between_generations_share" in g:
            table.add_row("between generations (share)", "",
                          f"{100 * g['between_generations_share']:.1f} %", "",
                          f"GA + packing + the run thread's writes, "
                          f"{1000 * g['between_generations']:.1f} ms; target at most 10 %")
    if "options" in report:
        _option_rows(table, report["options"])
    if "precision" in report:
        pr = report["precision"]
        ex, fa = (pr["cases"][k]["cpu_seconds_1_thread"] for k in ("exact", "fast"))
        table.add_row("one generation, 1 thread, exact / fast (CPU s)", f"{ex['median']:.3f}",
                      f"{fa['median']:.3f}", f"{pr['speedup_1_thread']:.2f}x",
                      f"minima {ex['min']:.3f} / {fa['min']:.3f}; target fast at most "
                      f"{pr['target_seconds']} s and {pr['target_speedup']:.0f}x")
    if "evaluation" in report:
        e = report["evaluation"]
        table.add_row("240-game evaluation (s)", "", f"{e['seconds_per_240_games']:.2f}", "",
                      "unevolved network vs kb in test3; target 0.5 s")
    if "study" in report:
        st = report["study"]
        table.add_row("study runs per hour", f"{st['runs_per_hour_1_worker']:,.0f} (1 worker)",
                      f"{st['runs_per_hour_all_workers']:,.0f} ({st['workers']} workers)",
                      f"{st['scaling']:.2f}x",
                      f"{st['generations']}-generation runs, population 40; target 1.7x "
                      "on 2 workers")
    if "league" in report:
        lg = report["league"]
        table.add_row("league play (games/min)", "", f"{lg['games_per_minute']:,.0f}", "",
                      f"{lg['games']} games, {lg['entrants']} entrants, 3 test worlds, "
                      f"{lg['max_steps']} steps")
    if "envs" in report:
        v = report["envs"]
        table.add_row("vector env step, 80 games (ms)", "", f"{v['vector_step_ms']:.2f}",
                      f"{v['vector_over_engine']:.2f}x engine",
                      f"engine step {v['engine_step_ms']:.2f} ms + kb "
                      f"{v['opponent_think_ms']:.2f} ms; target <= 2x")
        for threads, t in (v.get("beside_torch") or {}).items():
            table.add_row(f"  torch imported first, {threads.replace('_', ' ')} (ms)", "",
                          f"{t['torch_first_step_ms']:.2f}",
                          f"{t['speed_share']:.2f} of plain",
                          f"plain {t['plain_step_ms']:.2f} ms; target >= 0.90")
    console.print(table)
    console.print(f"compile/cache-load {report.get('compile_s', 0.0):.1f} s, peak memory "
                  f"{report.get('peak_rss_mib', 0.0):,.0f} MiB")
    for warning in report.get("warnings", ()):
        console.print(f"[bold yellow]warning:[/] {warning}")
