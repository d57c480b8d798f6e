"""How strong are the knowledge-based controllers? (docs/controllers.md, docs/evaluation.md)

:func:`kb_strength` plays a hand-coded controller (``kb``, ``kb-table`` or
``kb-table-literal``) against every network of an unevolved population (the
``population4-sees`` preset's generation 0, Capture the Flag: 40 networks from the
initial-population seed),
each network's 240-game evaluation tournament in each test world, and against itself. It
is a measurement, not a test (about a minute per controller on 2 cores)::

    python -c "from evbots.evaluation.strength import kb_strength as s; print(s())"
    python -c "from evbots.evaluation.strength import kb_strength as s; print(s('kb-table'))"

:func:`readings_strength` compares the readings of Table 6.1 (``kb-table``,
``kb-table-literal``) and ``kb``: self-play draws, the search measures of
:mod:`evbots.evaluation.search` (coverage_100, homing, blocked share), every pairing and
``random``, in ``test3`` and a maze none of them was tuned in; :func:`readings_markdown`
writes docs/controllers.md's "Strength of both" tables from it::

    python -c "from evbots.evaluation.strength import readings_strength as s, \
    readings_markdown as md; print(md(s()))"

:func:`measure_wanderer` gives the mean and spread of the wanderer's wheel commands, from
which the random controller draws its own (``RANDOM_MEAN``, ``RANDOM_SD`` of
:mod:`evbots.controllers.simple`, 3.1.4)::

    python -c "from evbots.evaluation.strength import measure_wanderer as m; print(m())"
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from evbots.controllers.registry import CONTROLLERS
from evbots.evaluation.search import search_diagnostics
from evbots.evaluation.tournament import DEFAULT_WORLDS, evaluate, play_focal
from evbots.game.engine import play_matches
from evbots.worlds import load_world, random_placement

__all__ = ["kb_strength", "READINGS", "READING_OPPONENTS", "readings_strength",
           "readings_markdown", "measure_wanderer"]

#: The hand-coded controllers compared by :func:`readings_strength`.
READINGS = ("kb-table", "kb-table-literal", "kb")
#: The opponents each of them meets there (self-play is measured apart).
READING_OPPONENTS = ("kb-table", "kb-table-literal", "kb", "random")


def kb_strength(controller: str = "kb", worlds: Sequence[str] = DEFAULT_WORLDS,
                pairs: int = 120, seed: int = 1, max_steps: int = 400,
                preset_name: str = "population4-sees") -> dict[str, Any]:
    """``controller`` against an unevolved population and against itself, per world.

    Returns:
        ``{"against_population": {world: {"games", "kb_wins", "kb_losses", "draws",
        "worst_tournament_wins", "worst_tournament_losses"}}, "against_itself":
        {world: record}}`` (the record of :func:`~evbots.evaluation.stats.outcome_record`,
        from the first copy's side); ``kb_*`` counts are ``controller``'s.
    """
    # local: it loads evolution.config's models (0.8 s), needed only here
    from evbots.evolution.config import preset
    from evbots.evolution.generation import Evolution, genome_ops_for

    cfg = preset(preset_name)
    nets = list(Evolution.initial_state(cfg, genome_ops_for(cfg)).population.genomes)
    kb = CONTROLLERS[controller]
    population: dict[str, Any] = {}
    for name in worlds:
        o = play_focal(nets, kb, load_world(name), name, pairs, seed, max_steps)
        kb_wins, kb_losses = (o == -1).sum(axis=1), (o == 1).sum(axis=1)
        population[name] = {"games": int(o.size), "kb_wins": int(kb_wins.sum()),
                            "kb_losses": int(kb_losses.sum()), "draws": int((o == 0).sum()),
                            "worst_tournament_wins": int(kb_wins.min()),
                            "worst_tournament_losses": int(kb_losses.max())}
    itself = evaluate(kb, kb, worlds=worlds, pairs=pairs, seed=seed,
                      max_steps=max_steps)["worlds"]
    return {"controller": controller, "networks": len(nets), "against_population": population,
            "against_itself": itself}


def readings_strength(worlds: Sequence[str] = ("test3", "test2"), pairs: int = 120,
                      seed: int = 1, max_steps: int = 400) -> dict[str, Any]:
    """Each of :data:`READINGS` in self-play and against each of :data:`READING_OPPONENTS`.

    Every pairing plays the evaluation games of :func:`~evbots.evaluation.search.
    search_diagnostics` (``pairs`` positions of ``seed``, colours swapped; seed 1: the
    chapter-6 games).

    Returns:
        ``{"pairs", "seed", "max_steps", "worlds": {world: {"self": {name: row},
        "against": {name: {opponent: row}}}}}``, each row ``{"games", "wins", "losses",
        "draws", "coverage_100", "homing_steps", "blocked_share"}`` from the first
        controller's side (its search measures).
    """
    def row(a: str, b: str, world: str) -> dict[str, Any]:
        r = search_diagnostics(a, b, world=world, pairs=pairs, seed=seed, max_steps=max_steps)
        c = r["controller_search"]
        return {"games": r["games"], "wins": r["wins"], "losses": r["losses"],
                "draws": r["draws"], "coverage_100": c["coverage_100"],
                "homing_steps": c["homing_steps"], "blocked_share": c["blocked_share"]}

    out: dict[str, Any] = {}
    for w in worlds:
        out[w] = {"self": {a: row(a, a, w) for a in READINGS},
                  "against": {a: {b: row(a, b, w) for b in READING_OPPONENTS if b != a}
                              for a in READINGS}}
    return {"pairs": pairs, "seed": seed, "max_steps": max_steps, "worlds": out}


def _num(v: float | None, fmt: str) -> str:
    return "-" if v is None else format(v, fmt)


def readings_markdown(result: dict[str, Any]) -> str:
    """Two Markdown tables per world from :func:`readings_strength`: self-play (draw share
    and the search measures) and head-to-head records (wins-losses-draws)."""
    lines: list[str] = []
    for w, r in result["worlds"].items():
        lines += [f"**`{w}`, self-play** ({result['pairs']} positions of seed {result['seed']},"
                  f" colours swapped, {result['max_steps']} steps)", "",
                  "| controller | draws | coverage_100 (cells) | homing (steps) "
                  "| blocked share |", "| --- | --- | --- | --- | --- |"]
        for a, x in r["self"].items():
            lines.append(f"| `{a}` | {x['draws']} of {x['games']} "
                         f"({100.0 * x['draws'] / x['games']:.0f} %) "
                         f"| {_num(x['coverage_100'], '.1f')} | {_num(x['homing_steps'], '.1f')} "
                         f"| {x['blocked_share']:.3f} |")
        opponents = list(READING_OPPONENTS)
        lines += ["", f"**`{w}`, head to head** (wins-losses-draws of the row's controller;"
                  " its coverage_100 in brackets)", "",
                  "| controller | " + " | ".join(f"vs `{b}`" for b in opponents) + " |",
                  "| --- |" + " --- |" * len(opponents)]
        for a, against in r["against"].items():
            cells = [f"{x['wins']}-{x['losses']}-{x['draws']} "
                     f"({_num(x['coverage_100'], '.1f')})" if (x := against.get(b)) else "-"
                     for b in opponents]
            lines.append(f"| `{a}` | " + " | ".join(cells) + " |")
        lines.append("")
    return "\n".join(lines)


def measure_wanderer(world: str = "maze", games: int = 40, steps: int = 400,
                     seed: int = 0) -> tuple[float, float]:
    """Mean and standard deviation of the wanderer's wheel commands (both wheels pooled)
    over ``games`` games of four wanderers in ``world`` (the basis of ``RANDOM_MEAN`` and
    ``RANDOM_SD``, 3.1.4). Needs the game engine; a few seconds."""
    w = load_world(world)
    rng = np.random.default_rng(seed)
    placements = [random_placement(w, rng) for _ in range(games)]
    robots = np.stack([p.robots for p in placements])
    goals = np.stack([p.goals for p in placements])
    zeros = np.zeros(games, dtype=np.int64)
    out = play_matches(w, robots, goals, [CONTROLLERS["wanderer"]], zeros, zeros, steps,
                       np.arange(games, dtype=np.uint64), record=True)
    rec = out.record
    assert rec is not None
    cmds = np.concatenate([rec.commands[g, :out.results.steps[g]].reshape(-1)
                           for g in range(games)])
    return float(cmds.mean()), float(cmds.std())
