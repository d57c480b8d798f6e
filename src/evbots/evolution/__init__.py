"""Competitive evolution (dissertation chapter 5; docs/evolution.md).

Rooms: :mod:`~evbots.evolution.tournament` (tournaments, 5.3.2),
:mod:`~evbots.evolution.fitness` (the bimodal fitness, eq 5.1-5.3, Table 5.1),
:mod:`~evbots.evolution.ga` (selection and replacement, 4.5.3),
:mod:`~evbots.evolution.incremental` (environmental-incremental evolution, 5.3.1),
:mod:`~evbots.evolution.config` (Table 5.2 and the presets of Table 5.3),
:mod:`~evbots.evolution.generation` (the ask/tell loop),
:mod:`~evbots.evolution.run` (``evolve``/``resume``, 5.3-5.4;
:mod:`~evbots.evolution.run_readers`, a run's best genomes and snapshots;
:mod:`~evbots.evolution.asked`, the state between ask and tell;
:mod:`~evbots.evolution.lockstep`, several runs' generations in one engine call),
:mod:`~evbots.evolution.rundb`, :mod:`~evbots.evolution.checkpoint` and
:mod:`~evbots.evolution.reporters` (the run directory, docs/limits.md). The game engine
is injected as a :data:`evbots.game.types.PlayFn`. Higher fitness is better.
"""

from evbots.evolution.asked import Asked, AskTellError
from evbots.evolution.config import (
    PRESETS,
    ConfigError,
    EvolutionConfig,
    config_from_dict,
    load_config,
    preset,
)
from evbots.evolution.fitness import FitnessConstants, bimodal_fitness
from evbots.evolution.record import GenerationRecord
from evbots.evolution.run import Evolution, best_genome, evolve, load_snapshot, resume
from evbots.evolution.run_dir import RunError, load_run_config

__all__ = [
    "PRESETS", "ConfigError", "EvolutionConfig", "config_from_dict", "load_config", "preset",
    "FitnessConstants", "bimodal_fitness", "Asked", "AskTellError", "Evolution",
    "GenerationRecord", "RunError", "best_genome", "evolve", "load_run_config",
    "load_snapshot", "resume",
]
