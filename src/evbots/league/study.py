"""A league over a study: every condition's best at every evaluated generation and seed.

A study directory (``evbots study run``) holds ``design.toml`` and one ordinary run
directory per condition and seed, ``DIR/runs/<condition>/seed_<k>/``; the chapter-6 best of
each evaluated generation is ``DIR/runs/<condition>/seed_<k>/best/best_<GGGG>.evb`` (the
path ``evbots best`` writes). :func:`league_for_study` enters every such file as
``<condition>/seed_<k>@<G>`` (networks are frozen into the league), plus the hand-coded
opponents ``kb`` and ``kb-table`` where this evbots has them, plays, and draws each
condition's rating (OpenSkill ``mu``) against generation: the across-seed mean as a line,
the band from the lowest to the highest seed, every seed as a thin line, the hand-coded
opponents as horizontal lines. That is Fig 6.3 made continuous: every evaluated generation,
every seed, on one scale with the opponents instead of a win count against one of them.

**Task.** The league plays the study's task (``design.toml``'s ``task``, docs/tasks.md);
for a task other than ``ctf`` the task's baseline (``sound-homer`` for ``sound``) joins the
hand-coded opponents. A league made for another task is refused.

Running it again on the same league continues it: entrants already there are kept (files
of new generations or seeds are added) and more games are played.
"""

from __future__ import annotations

import json
import re
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from evbots.controllers.registry import CONTROLLERS
from evbots.evaluation.tournament import DEFAULT_WORLDS
from evbots.league.db import LeagueError, is_league, open_league
from evbots.league.entrants import add_entrant, league_task
from evbots.league.play import check_play_args, play_league
from evbots.league.table import league_table
from evbots.tasks import DEFAULT_TASK, TaskError, get_task
from evbots.worlds import load_world

__all__ = ["HAND_CODED", "study_bests", "league_for_study", "rating_curves"]

#: The hand-coded opponents entered when this evbots has them.
HAND_CODED = ("kb", "kb-table")

_BEST = re.compile(r"best_(\d+)\.evb")
_SEED = re.compile(r"seed_(\d+)")


def study_bests(study_dir: str | Path) -> list[tuple[str, int, int, Path]]:
    """``(condition, seed, generation, file)`` of every best file of a study, sorted.

    Raises:
        LeagueError: not a study directory (no ``design.toml``), or no best files.
    """
    study_dir = Path(study_dir)
    if not (study_dir / "design.toml").is_file():
        raise LeagueError(f"{study_dir}: not a study directory (no design.toml)")
    found = []
    for path in (study_dir / "runs").glob("*/seed_*/best/best_*.evb"):
        seed_m, best_m = _SEED.fullmatch(path.parent.parent.name), _BEST.fullmatch(path.name)
        if seed_m and best_m:
            found.append((path.parent.parent.parent.name, int(seed_m.group(1)),
                          int(best_m.group(1)), path))
    if not found:
        raise LeagueError(f"{study_dir}: no runs/<condition>/seed_<k>/best/best_<GGGG>.evb "
                          "files ('evbots best' writes them)")
    return sorted(found)


def entrant_name(condition: str, seed: int, generation: int) -> str:
    """The league name of a study best."""
    return f"{condition}/seed_{seed}@{generation}"


def rating_curves(table: dict[str, Any], bests: Sequence[tuple[str, int, int, Path]],
                  opponents: Sequence[str] = HAND_CODED) -> dict[str, Any]:
    """Per condition: generations, the across-seed mean, low and high ``mu``, and every
    seed's curve; and the hand-coded opponents' ``mu``."""
    mu = {r["name"]: r["mu"] for r in table["entrants"]}
    out: dict[str, Any] = {}
    for condition in sorted({b[0] for b in bests}):
        mine = [b for b in bests if b[0] == condition]
        gens = sorted({b[2] for b in mine})
        seeds = sorted({b[1] for b in mine})
        per_seed = {f"seed_{s}": [mu.get(entrant_name(condition, s, g)) for g in gens]
                    for s in seeds}
        stats: dict[str, list[float]] = {"mean": [], "low": [], "high": []}
        for k in range(len(gens)):
            vals = np.array([v[k] for v in per_seed.values() if v[k] is not None])
            stats["mean"].append(float(vals.mean()))
            stats["low"].append(float(vals.min()))
            stats["high"].append(float(vals.max()))
        out[condition] = {"generations": gens, "seeds": len(seeds), **stats,
                          "per_seed": per_seed}
    return {"conditions": out, "opponents": {n: mu[n] for n in opponents if n in mu}}


def study_task(study_dir: Path) -> str:
    """The task of a study: ``design.toml``'s ``task`` (``ctf`` when it names none; only
    that field is read, so a hand-made design of a few lines serves).

    Raises:
        LeagueError: ``design.toml`` is not TOML, or its ``task`` is not a task.
    """
    import tomllib

    path = study_dir / "design.toml"
    try:
        task = tomllib.loads(path.read_text(encoding="utf-8")).get("task", DEFAULT_TASK)
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
        raise LeagueError(f"{path}: cannot read the study's task ({exc})") from None
    try:
        return get_task(task).name
    except TaskError as exc:
        raise LeagueError(f"{path}: task: {exc}") from None


def study_opponents(task: str, opponents: Sequence[str]) -> list[str]:
    """``opponents``, and the task's baseline for a task other than ``ctf``."""
    baseline = get_task(task).baseline
    extra = [baseline] if task != DEFAULT_TASK and baseline not in opponents else []
    return [*opponents, *extra]


def league_for_study(study_dir: str | Path, league_dir: str | Path, games: int = 2000,
                     worlds: Sequence[str] = DEFAULT_WORLDS, seed: int = 1,
                     max_steps: int = 400, opponents: Sequence[str] = HAND_CODED,
                     log: Callable[[str], None] | None = None) -> dict[str, Any]:
    """Enter a study's bests and the hand-coded opponents, play ``games`` games, write
    ``LEAGUE/study_league.json`` and ``LEAGUE/figures/rating_by_generation.png``.

    Returns:
        ``{"entrants", "added", "play", "curves", "figure", "json"}``.

    Raises:
        LeagueError: not a study, no best files, a bad league directory or bad play
            arguments (checked before anything is added).
    """
    # local: it loads matplotlib (2 s), needed only here
    from evbots.figures.league_fig import plot_rating_by_generation

    check_play_args(games, worlds, seed, max_steps, 1)
    for w in worlds:
        load_world(w)  # a bad world is refused before anything is added
    bests = study_bests(study_dir)
    task = study_task(Path(study_dir))
    opponents = study_opponents(task, opponents)
    league_dir = Path(league_dir)
    have: set[str] = set()
    if is_league(league_dir):
        with open_league(league_dir) as league:
            league_task(league, league_dir, task)  # a league of another task: refused
            have = {e.name for e in league.entrants()}
    wanted = [(entrant_name(c, s, g), str(p)) for c, s, g, p in bests]
    wanted += [(n, n) for n in opponents if n in CONTROLLERS]
    added = 0
    for name, spec in wanted:
        if name not in have:
            add_entrant(league_dir, name, spec, task=task)
            added += 1
    if log:
        log(f"{league_dir}: {len(wanted)} entrants ({added} new)")
    summary = play_league(league_dir, games=games, worlds=worlds, seed=seed,
                          max_steps=max_steps, log=log)
    table = league_table(league_dir)
    curves = rating_curves(table, bests, opponents)
    json_path = league_dir / "study_league.json"
    head = {"study": str(study_dir)} | ({"task": task} if task != DEFAULT_TASK else {})
    json_path.write_text(json.dumps({**head, **curves}, indent=1))
    fig = plot_rating_by_generation(curves, league_dir / "figures" /
                                    "rating_by_generation.png")
    return {"entrants": len(wanted), "added": added, "play": summary, "curves": curves,
            "figure": str(fig), "json": str(json_path)}
