"""How strong are the knowledge-based controllers? (issues 5, 16)

See docs/controllers.md and docs/evaluation.md.

:func:`kb_strength` plays a hand-coded controller (``kb`` or ``kb-table``) against every
network of an unevolved population (the ``population4`` preset's generation 0: 40
networks from the initial-population seed), each network's 240-game evaluation tournament
in each test world, and against itself. It is a measurement, not a test (about a minute
per controller on 2 cores)::

    python -c "from evbots.evaluation.strength import kb_strength as s; print(s())"
    python -c "from evbots.evaluation.strength import kb_strength as s; print(s('kb-table'))"
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from evbots.evaluation.tournament import DEFAULT_WORLDS, evaluate, play_focal

__all__ = ["kb_strength"]


def kb_strength(controller: str = "kb", worlds: Sequence[str] = DEFAULT_WORLDS,
                pairs: int = 120, seed: int = 1, max_steps: int = 400,
                preset_name: str = "population4") -> dict[str, Any]:
    """``controller`` against an unevolved population and against itself, per world.

    Returns:
        ``{"against_population": {world: {"games", "kb_wins", "kb_losses", "draws",
        "worst_tournament_wins", "worst_tournament_losses"}}, "against_itself":
        {world: record}}`` (the record of :func:`~evbots.evaluation.stats.outcome_record`,
        from the first copy's side); ``kb_*`` counts are ``controller``'s.
    """
    from evbots.controllers.registry import CONTROLLERS
    from evbots.evolution.config import preset
    from evbots.evolution.run import Evolution, genome_ops_for
    from evbots.worlds import load_world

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
