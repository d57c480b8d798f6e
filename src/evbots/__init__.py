"""evbots: an evolutionary-robotics test-bed for robot Capture the Flag.

Rebuilds the research platform of A. L. Nelson, *Competitive Relative Performance and
Fitness Selection for Evolutionary Robotics* (2003). Rooms follow the dissertation:
``worlds`` (3, 5.1, 6.1), ``simulation`` (4.3: motion, collisions, sensors),
``networks`` (4.5), ``controllers`` (Table 6.1, 3.1.2), ``game`` (5.1),
``evolution`` (5.2-5.3), ``evaluation`` (6), ``vision`` (4.2, 4.4), ``figures``,
``cli``.

The Python API (README, "Python API"): the functions behind the ``evbots`` commands,
each the same object as in its home module, imported only when first used (PEP 562), so
``import evbots`` stays as light as the command line needs (docs/architecture.md).

==========================  =========================================================
name                        what (home module)
==========================  =========================================================
``preset``                  a condition of Table 5.3 (``evolution.config``)
``config_from_dict``        a checked ``EvolutionConfig`` from a dict (``evolution.config``)
``load_config``             an ``EvolutionConfig`` from a JSON or TOML file
``EvolutionConfig``         everything that decides a run (``evolution.config``)
``play_games``              the game engine an evolution is given (``game.engine``)
``GameOptions``             a game's task, precision and motion model (``game.types``)
``evolve``                  start and evolve a run directory (``evolution.run``, 5.2-5.3)
``resume``                  continue a run from its checkpoint (``evolution.run``)
``best_genome``             a generation's training-fittest genome (``evolution.run_readers``)
``best_of_run``             the best individual by 30 tournaments in test3 (6.1,
                            ``evaluation.best``)
``evaluate``                240-game tournaments against ``kb`` (6.1-6.2,
                            ``evaluation.tournament``)
``diagnose``                what a controller senses and does (``evaluation.diagnose``)
``load_controller``         a controller from a spec (``kb``, ``FILE#K``, ``RUN@GEN``)
``load_world``              a built-in world or a world file (``worlds.registry``)
``play_one``                one game, recorded (``game.single``)
``load_networks``           the networks of a genome or population file (``networks.files``)
``save_networks``           write networks to a genome file (``networks.files``)
``resolve_design``          a study design, built-in or TOML (``studies.design``)
``run_study``               run or continue a multi-seed study (6.2, ``studies.run``)
``write_report``            a study's statistics and ``STUDY.md`` (``studies.report``)
``create_league``           a new rating league (``league.db``)
``add_entrant``             enter a controller in a league (``league.entrants``)
``play_league``             play league rounds (``league.play``)
``league_table``            a league's ratings (``league.table``)
``league_for_study``        a league over a study's bests (``league.study``)
``parallel_env``            the PettingZoo environment (``envs.parallel``, docs/rl.md)
``CaptureTheFlagEnv``       the Gymnasium environment of one team (``envs.gym_env``)
==========================  =========================================================
"""

import os as _os

# Numba's OpenMP threads spin-wait between parallel regions by default. The game engine
# opens a few regions per simulated step, and when the cores are shared (a laptop doing
# other work, two pytest workers) spinning threads make every region wait for a
# descheduled peer: a generation took 3.0 s instead of 0.47 s at load 4.5 on 2 cores.
# Passive waiting costs little on a quiet machine. Set before Numba is first imported;
# a value the user exported wins.
_os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

__version__ = "0.1.0"

#: name -> the module it is defined in. Names, not imports: the root lies in the lowest
#: layer (every ``import evbots.x`` runs this file first), so it imports nothing above at
#: module level; a name's module is imported when the name is first used
#: (tools/import_graph.py reads this table, docs/architecture.md "The Python API").
_LAZY: dict[str, str] = {
    "preset": "evbots.evolution.config",
    "config_from_dict": "evbots.evolution.config",
    "load_config": "evbots.evolution.config",
    "EvolutionConfig": "evbots.evolution.config",
    "play_games": "evbots.game.engine",
    "GameOptions": "evbots.game.types",
    "evolve": "evbots.evolution.run",
    "resume": "evbots.evolution.run",
    "best_genome": "evbots.evolution.run_readers",
    "best_of_run": "evbots.evaluation.best",
    "evaluate": "evbots.evaluation.tournament",
    "diagnose": "evbots.evaluation.diagnose",
    "load_controller": "evbots.evaluation.controller_spec",
    "load_world": "evbots.worlds.registry",
    "play_one": "evbots.game.single",
    "load_networks": "evbots.networks.files",
    "save_networks": "evbots.networks.files",
    "resolve_design": "evbots.studies.design",
    "run_study": "evbots.studies.run",
    "write_report": "evbots.studies.report",
    "create_league": "evbots.league.db",
    "add_entrant": "evbots.league.entrants",
    "play_league": "evbots.league.play",
    "league_table": "evbots.league.table",
    "league_for_study": "evbots.league.study",
    "parallel_env": "evbots.envs.parallel",
    "CaptureTheFlagEnv": "evbots.envs.gym_env",
}

__all__ = ["__version__", *_LAZY]


def __getattr__(name: str) -> object:
    """A name of the Python API, imported from its home module on first use (PEP 562)."""
    home = _LAZY.get(name)
    if home is None:
        raise AttributeError(f"module 'evbots' has no attribute {name!r}")
    import importlib

    value = getattr(importlib.import_module(home), name)
    globals()[name] = value  # later uses skip this function
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *_LAZY})
