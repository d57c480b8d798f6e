"""Absolute fitness over the course of evolution (6.3, Fig 6.3, 6.4; docs/evaluation.md).

* **Fig 6.3**: the best individual (:func:`~evbots.evaluation.best.select_best`) of
  generations 50, 150, 250, … (every snapshot at 50 + 100k, and the final population)
  plays the 240-game evaluation tournament against ``kb`` in the three test worlds.
* **Fig 6.4**: the final generation's best plays 240 games in ``test3`` against the best of
  each earlier snapshot.

Results go to ``RUN/sweep/fig6_3.json`` and ``RUN/sweep/fig6_4.json`` (forms in
:func:`sweep_run`), and the bests to ``RUN/sweep/best_GEN.evb``; the figures are drawn by
``evbots plot``.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from evbots.evaluation.best import best_of_run, run_generations
from evbots.evaluation.stats import outcome_record
from evbots.evaluation.tournament import DEFAULT_WORLDS, Progress, evaluate, play_focal
from evbots.evolution.run_dir import RunError, load_run_config
from evbots.game.types import GameOptions
from evbots.networks.files import save_networks
from evbots.tasks import DEFAULT_TASK
from evbots.worlds import load_world


def sweep_generations(available: list[int], start: int = 50, step: int = 100) -> list[int]:
    """Generations 50, 150, … among ``available``, and always the last one."""
    if not available:
        return []
    chosen = [g for g in available if g >= start and (g - start) % step == 0]
    if available[-1] not in chosen:
        chosen.append(available[-1])
    return chosen


def sweep_run(run_dir: str | Path, against: str = "kb", worlds: tuple[str, ...] = DEFAULT_WORLDS,
              pairs: int = 120, seed: int = 1, max_steps: int = 400,
              best_tournaments: int = 30, start: int = 50, step: int = 100,
              log: Any = None, progress: Progress | None = None) -> dict[str, Any]:
    """Run Fig 6.3 and Fig 6.4 for a run directory and write their JSON.

    ``progress(games_done, games)`` counts every game of the sweep as it is played: the
    best selections' tournament games, then the evaluation games of Fig 6.3 and 6.4.

    Returns:
        ``{"fig6_3": {"against", "generations", "worlds": {world: [record per gen]}},
        "fig6_4": {"world", "final_generation", "generations", "records"}}``
    """
    run_dir = Path(run_dir)
    out = run_dir / "sweep"
    out.mkdir(exist_ok=True)
    gens = sweep_generations(run_generations(run_dir), start, step)
    if not gens:
        raise RunError(f"{run_dir}: no population to sweep")

    # games: 2P per best-selection tournament (5.3.2), 2 x pairs per evaluation world
    per_tournament = 2 * load_run_config(run_dir).population_size
    total = len(gens) * (best_tournaments * per_tournament + 2 * pairs * len(worlds)) \
        + (len(gens) - 1) * 2 * pairs
    done = [0]

    def part(scale: int = 1) -> Progress | None:
        """A callback for one piece of the sweep, counted on from what is done."""
        if progress is None:
            return None
        base = done[0]

        def report(k: int, _n: int) -> None:
            done[0] = base + k * scale
            progress(done[0], total)
        return report

    task = load_run_config(run_dir).task  # the run's task plays every game (docs/tasks.md)
    options = None if task == DEFAULT_TASK else GameOptions(task=task)
    bests: dict[int, Any] = {}
    for g in gens:
        _, genome, sel = best_of_run(run_dir, g, tournaments=best_tournaments,
                                     max_steps=max_steps, progress=part(per_tournament))
        bests[g] = genome
        save_networks(out / f"best_{g:04d}.evb", [genome])
        if log:
            log(f"generation {g}: best is individual {sel.index} "
                f"({sel.wins[sel.index]} of {sel.games_per_individual} wins)")
    fig63: dict[str, Any] = {"against": against, "generations": gens,
                             "worlds": {w: [] for w in worlds}}
    for g in gens:
        rep = evaluate(bests[g], against=against, worlds=worlds, pairs=pairs, seed=seed,
                       max_steps=max_steps, options=options, progress=part())
        for w in worlds:
            fig63["worlds"][w].append(rep["worlds"][w])
        if log:
            log(f"generation {g} vs {against}: " + ", ".join(
                f"{w} {rep['worlds'][w]['wins']}-{rep['worlds'][w]['losses']}" for w in worlds))
    final = gens[-1]
    earlier = [g for g in gens if g != final]
    fig64: dict[str, Any] = {"world": "test3", "final_generation": final,
                             "generations": earlier, "records": []}
    world = load_world("test3")
    for g in earlier:
        outcomes = play_focal([bests[final]], bests[g], world, "test3", pairs, seed, max_steps,
                              options, progress=part())
        fig64["records"].append(outcome_record(outcomes[0]))
    (out / "fig6_3.json").write_text(json.dumps(fig63, indent=1))
    (out / "fig6_4.json").write_text(json.dumps(fig64, indent=1))
    return {"fig6_3": fig63, "fig6_4": fig64}
