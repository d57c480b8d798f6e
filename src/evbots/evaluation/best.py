"""The best individual of a population (dissertation 6.1) and a run's populations.

The rules are in docs/evaluation.md.

Every individual of the population plays ``tournaments`` (30) intra-population tournaments
in ``test3``; the one with most wins is the best (ties: the lower index, i.e. the
earlier-ranked). Tournament ``t`` uses the ``t``-th initial placement drawn in sequence
from ``default_rng(seed)`` (seed 31415) and the random-opponent form of dissertation 5.3.2 (each
individual plays its reciprocal pair against an opponent drawn for every game, other than
itself) from the same generator; game ``j`` of tournament ``t`` has the seed
``SeedSequence([seed, BEST_PURPOSE, t, j])``. All the games of all tournaments are played
in one call of the batched engine, with the evaluation time limit (400 steps); given a
``progress`` callback, in a few consecutive batches of whole tournaments, reported as they
finish (the same games, so the same winner).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from evbots.evaluation.tournament import Progress, progress_batches
from evbots.evolution.checkpoint import read_checkpoint, snapshot_path
from evbots.evolution.generation import genome_ops_for
from evbots.evolution.run_dir import RunError, load_run_config
from evbots.evolution.run_readers import load_snapshot
from evbots.evolution.tournament import build_tournament
from evbots.game.engine import play_matches
from evbots.game.types import GameOptions
from evbots.tasks import DEFAULT_TASK
from evbots.worlds import load_world, random_placement

BEST_SEED = 31415
BEST_TOURNAMENTS = 30
BEST_WORLD = "test3"
BEST_PURPOSE = 11


@dataclass(frozen=True)
class BestSelection:
    """The result of :func:`select_best`: the winner and everybody's wins."""

    index: int
    wins: np.ndarray
    games_per_individual: int


def _game_seeds(seed: int, t: int, n: int) -> np.ndarray:
    return np.array([np.random.SeedSequence([seed, BEST_PURPOSE, t, j])
                     .generate_state(1, np.uint64)[0] for j in range(n)], dtype=np.uint64)


def select_best(population: list[Any], tournaments: int = BEST_TOURNAMENTS,
                seed: int = BEST_SEED, world: str = BEST_WORLD,
                max_steps: int = 400, progress: Progress | None = None,
                options: Any = None) -> BestSelection:
    """Pick the best individual by intra-population tournaments (6.1); ``options``: the
    games' :class:`~evbots.game.types.GameOptions` (the precision of a fast study).

    ``progress(tournaments_done, tournaments)`` is called as batches of tournaments
    finish (module docstring).
    """
    p = len(population)
    if p < 2:
        raise ValueError("best selection needs at least 2 individuals")
    w = load_world(world)
    rng = np.random.default_rng(seed)
    robots, goals, red, green, seeds, focal, team = [], [], [], [], [], [], []
    for t in range(tournaments):
        placement = random_placement(w, rng)
        tour = build_tournament(p, "random", rng)
        n = tour.n_games
        robots.append(np.broadcast_to(placement.robots, (n, 4, 3)))
        goals.append(np.broadcast_to(placement.goals, (n, 2, 2)))
        red.append(tour.red_net)
        green.append(tour.green_net)
        seeds.append(_game_seeds(seed, t, n))
        focal.append(tour.focal)
        team.append(tour.focal_team)
    batches = [slice(0, tournaments)] if progress is None else \
        progress_batches(tournaments, per_item=2 * p)
    winners = []
    for b in batches:
        out = play_matches(w, np.concatenate(robots[b]), np.concatenate(goals[b]), population,
                           np.concatenate(red[b]), np.concatenate(green[b]), max_steps,
                           np.concatenate(seeds[b]), options=options)
        winners.append(out.results.winner)
        if progress is not None:
            progress(b.stop, tournaments)
    focal_all = np.concatenate(focal)
    won = np.concatenate(winners) == np.concatenate(team).astype(np.int8)
    wins = np.bincount(focal_all[won], minlength=p)
    return BestSelection(index=int(np.argmax(wins)), wins=wins,
                         games_per_individual=2 * tournaments)


def population_at(run_dir: str | Path, generation: int | None = None) -> tuple[int, list[Any]]:
    """(generation, population) of a run: a snapshot (every 50 generations), or the current
    population of the checkpoint (``generation`` None or equal to the checkpoint's).

    Raises:
        evbots.evolution.run_dir.RunError: no such population in the run.
    """
    run_dir = Path(run_dir)
    config = load_run_config(run_dir)
    ops = genome_ops_for(config)
    if generation is not None and snapshot_path(run_dir, generation).is_file():
        return generation, load_snapshot(run_dir, generation, ops)
    state = read_checkpoint(run_dir, ops)
    if state is None:
        raise RunError(f"{run_dir}: no checkpoint yet")
    if generation is None or generation == state.generation:
        return state.generation, list(state.population.genomes)
    have = sorted(int(p.stem.split("_")[1]) for p in (run_dir / "populations").glob("gen_*.bin"))
    raise RunError(f"{run_dir}: no population of generation {generation} (snapshots: "
                   f"{', '.join(map(str, have)) or 'none'}; current: {state.generation})")


def run_generations(run_dir: str | Path) -> list[int]:
    """Generations with a whole population in a run: every snapshot and the current one."""
    run_dir = Path(run_dir)
    gens = {int(p.stem.split("_")[1]) for p in (run_dir / "populations").glob("gen_*.bin")}
    state = read_checkpoint(run_dir, genome_ops_for(load_run_config(run_dir)))
    if state is not None:
        gens.add(state.generation)
    return sorted(gens)


def best_of_run(run_dir: str | Path, generation: int | None = None,
                **kwargs: Any) -> tuple[int, Any, BestSelection]:
    """(generation, genome, selection) of the best individual of a run's population; the
    tournaments play the run's task (docs/tasks.md: its networks have that task's inputs),
    with the ``options`` given (:func:`select_best`) or the defaults."""
    gen, population = population_at(run_dir, generation)
    task = load_run_config(Path(run_dir)).task
    options = kwargs.pop("options", None)
    if task != DEFAULT_TASK:  # a ctf run's games are what they were before tasks
        options = dataclasses.replace(options or GameOptions(), task=task)
    sel = select_best(population, options=options, **kwargs)
    return gen, population[sel.index], sel
