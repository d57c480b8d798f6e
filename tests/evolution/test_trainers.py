"""``trainers``: hand-coded training opponents, in the tournament layout, the ask/tell loop
(who plays whom, what F counts), the compiled engine (the named controller really plays)
and a resumed run; with no trainers nothing of a run changes, config.json included."""

from __future__ import annotations

import json

import numpy as np
import pytest
from evo_fakes import FakeOps, even_beat_guests, fake_play, small_config

from evbots.controllers.registry import get_controller
from evbots.evolution import evolve, resume
from evbots.evolution.checkpoint import CHECKPOINT_NAME, config_identity
from evbots.evolution.config import ConfigError, config_from_dict
from evbots.evolution.run import Evolution, genome_ops_for
from evbots.evolution.rundb import RunDB
from evbots.evolution.tournament import build_hall_tournament
from evbots.game.engine import play_games
from evbots.game.types import GameResults, play_batches

OPS = FakeOps()


def test_guests_can_start_after_the_hall_and_are_drawn_among_their_own_number():
    tour = build_hall_tournament(5, 2, np.random.default_rng(0), first=8)
    opp = tour.opponent
    assert set(opp.tolist()) <= {8, 9} and np.all(opp[0::2] == opp[1::2])
    assert tour.focal.tolist() == [0, 0, 1, 1, 2, 2, 3, 3, 4, 4]
    with pytest.raises(ValueError, match="inside the population"):
        build_hall_tournament(5, 2, np.random.default_rng(0), first=4)


def test_the_trainers_follow_the_population_and_the_hall_among_the_networks():
    cfg = small_config(trainers={"names": ["kb-table", "wanderer"], "tournaments": 2},
                       hall_of_fame={"size": 2, "interval": 1, "tournaments": 1})
    evo = Evolution(cfg, OPS, Evolution.initial_state(cfg, OPS))
    p = cfg.population_size
    asked = evo.ask()  # no hall member yet: the population's tournament and two trainers'
    assert len(asked) == 3
    nets = evo.networks()
    assert nets[p:] == (get_controller("kb-table"), get_controller("wanderer"))
    for tour in asked.tournaments[1:]:
        assert set(tour.opponent.tolist()) == {p, p + 1}  # both trainers met among 12
    assert np.all(asked.tournaments[0].opponent < p)


def test_once_the_hall_has_a_member_the_trainers_are_the_networks_after_it():
    cfg = small_config(trainers={"names": ["idle"]},
                       hall_of_fame={"size": 2, "interval": 1, "tournaments": 1})
    evo = Evolution(cfg, OPS, Evolution.initial_state(cfg, OPS))
    results = [_lost_by_all(b) for b in evo.ask()]
    evo.tell(evo.ask(), results)
    p = cfg.population_size
    asked = evo.ask()
    assert len(asked) == 3 and len(evo.networks()) == p + 2
    assert np.all(asked.tournaments[1].opponent == p)       # the hall member
    assert np.all(asked.tournaments[2].opponent == p + 1)   # the trainer
    assert evo.networks()[p + 1] is get_controller("idle")


def _lost_by_all(batch):
    g = batch.n_games
    return GameResults(winner=np.full(g, -1, np.int8), steps=np.full(g, batch.max_steps),
                       displacement=np.zeros((g, 2)), immobilised=np.zeros((g, 2), bool),
                       out_of_range=np.zeros((g, 2)))


def test_fitness_counts_the_trainer_games_and_the_schedule_counts_the_population_games():
    """Individual i wins its games against the trainer iff i is even and loses all others:
    F of the even ones is the mean of a win-win F₂ (3) and two lose-lose F₁ of a team that
    did not move (-1 each): 1/3; the odd ones lose everywhere (-1); no win is within the
    population, so the world schedule sees none."""
    cfg = small_config(trainers={"names": ["kb-table"]}, tournaments_per_generation=2)
    evo = Evolution(cfg, OPS, Evolution.initial_state(cfg, OPS))
    p = cfg.population_size
    asked = evo.ask()
    results = even_beat_guests(asked, p, cfg.max_steps)
    record = evo.tell(asked, results)
    even = np.arange(p) % 2 == 0
    np.testing.assert_allclose(record.fitness[even], 1 / 3)
    np.testing.assert_allclose(record.fitness[~even], -1.0)
    assert record.wins_total == 0 and record.individual_wins.sum() == 0


def test_on_the_compiled_engine_the_trainer_games_are_played_by_the_named_controller():
    """``idle`` never moves: in the trainer tournament the trainer's team covers no ground
    while the networks' teams move; in the population's own games both teams move."""
    cfg = config_from_dict({"preset": "population4-sees", "population_size": 4, "max_steps": 40,
                            "trainers": {"names": ["idle"]}}, "test config")
    ops = genome_ops_for(cfg)
    evo = Evolution(cfg, ops, Evolution.initial_state(cfg, ops))
    asked = evo.ask()
    own, trained = play_batches(play_games, evo.networks(), list(asked))
    tour = asked.tournaments[1]
    team = tour.focal_team.astype(np.int64)
    g = np.arange(tour.n_games)
    assert np.all(trained.displacement[g, 1 - team] == 0.0)
    assert trained.displacement[g, team].max() > 10.0
    assert own.displacement[:, 0].max() > 10.0 and own.displacement[:, 1].max() > 10.0


def rows(run_dir):
    with RunDB(run_dir / "run.sqlite") as db:
        return db.generations(include_timing=False), db.individuals()


def test_a_run_with_trainers_resumed_midway_equals_an_uninterrupted_one(tmp_path):
    cfg = config_from_dict({"preset": "population4-sees", "population_size": 4, "max_steps": 30,
                            "snapshot_interval": 2, "trainers": {"names": ["kb-table"]}},
                           "test config")
    evolve(cfg, tmp_path / "full", play_games, 5, quiet=True)
    evolve(cfg, tmp_path / "split", play_games, 2, quiet=True)
    resume(tmp_path / "split", play_games, 5, quiet=True)
    assert rows(tmp_path / "full") == rows(tmp_path / "split")
    assert (tmp_path / "full" / CHECKPOINT_NAME).read_bytes() == \
        (tmp_path / "split" / CHECKPOINT_NAME).read_bytes()
    saved = json.loads((tmp_path / "full" / "config.json").read_text())
    assert saved["trainers"] == {"names": ["kb-table"], "tournaments": 1}


def test_no_trainers_changes_nothing_and_config_json_has_no_trainers_key(tmp_path):
    evolve(small_config(), tmp_path / "plain", fake_play, 6, quiet=True, genome_ops=OPS)
    evolve(small_config(trainers={"names": [], "tournaments": 3}), tmp_path / "none",
           fake_play, 6, quiet=True, genome_ops=OPS)
    assert rows(tmp_path / "plain") == rows(tmp_path / "none")
    assert (tmp_path / "plain" / CHECKPOINT_NAME).read_bytes() == \
        (tmp_path / "none" / CHECKPOINT_NAME).read_bytes()
    assert "trainers" not in json.loads((tmp_path / "plain" / "config.json").read_text())
    named = small_config(trainers={"names": ["wanderer"]})
    assert config_identity(named) != config_identity(small_config())


@pytest.mark.parametrize("bad, says", [({"names": ["nope"]}, "unknown controller 'nope'"),
                                       ({"names": "kb-table"}, "trainers.names"),
                                       ({"tournaments": 0}, "trainers.tournaments"),
                                       ({"who": ["kb"]}, "trainers.who")])
def test_bad_trainer_settings_are_refused_naming_the_field(bad, says):
    with pytest.raises(ConfigError, match="trainers") as err:
        config_from_dict({"preset": "population4-sees", "trainers": bad}, "cfg.toml")
    assert says in str(err.value)
