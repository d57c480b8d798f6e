"""The fitness constants have one definition (evolution/config.py, ``FitnessConfig``):
the fitness functions' ``FitnessConstants`` is that class, so a field, its default and its
bounds cannot differ between the two; the callers that meant the immobilised flag say so."""

import dataclasses

import pytest
from evo_fakes import FakeOps, small_config

from evbots.envs.core import Match
from evbots.evolution.config import EvolutionConfig, FitnessConfig, preset
from evbots.evolution.fitness import FitnessConstants
from evbots.evolution.run import Evolution
from evbots.worlds import load_world


def test_fitness_constants_are_the_config_class_with_its_fields_and_defaults():
    assert FitnessConstants is FitnessConfig
    defaults = {name: f.get_default(call_default_factory=True)
                for name, f in FitnessConstants.model_fields.items()}
    assert defaults == FitnessConfig().model_dump()
    assert defaults["stuck"] == "blocked_share" and not dataclasses.is_dataclass(FitnessConfig)
    assert EvolutionConfig().fitness == FitnessConstants()


def test_the_bounds_of_the_config_hold_for_the_constants():
    for bad in ({"win_lose": 0.0}, {"s": -1.0}, {"win_blocked": 1.0}, {"stuck": "stuck"},
                {"m": 1e300}):
        with pytest.raises(ValueError, match=next(iter(bad))):
            FitnessConstants(**bad)


@pytest.mark.parametrize("name", ["population1", "population1-bounded"])
def test_a_run_scores_with_its_configs_own_constants(name):
    cfg = small_config(name, fitness={"s": 0.5, "stuck": preset(name).fitness.stuck})
    ops = FakeOps()
    evo = Evolution(cfg, ops, Evolution.initial_state(cfg, ops))
    assert evo.constants is cfg.fitness
    assert evo.constants.s == 0.5 and evo.constants.stuck == preset(name).fitness.stuck


def test_the_env_reward_keeps_the_literal_constants():
    match = Match(load_world("test3"), n_games=1, max_steps=10)
    assert match.constants == FitnessConstants(stuck="immobilised")
    assert (match.constants.alpha, match.constants.s, match.constants.m) == (None, 1.0, 1.0)
