"""``hall_of_fame``: earlier bests among the training opponents, in the tournament layout,
the ask/tell loop (who plays whom, what F counts), the checkpoint and a resumed run; with
size 0 (the default) nothing of a run changes."""

from __future__ import annotations

import numpy as np
import pytest
from evo_fakes import FakeOps, even_beat_guests, fake_play, small_config

from evbots.evolution import evolve, resume
from evbots.evolution.checkpoint import (
    CHECKPOINT_NAME,
    decode_checkpoint,
    encode_checkpoint,
    read_checkpoint,
)
from evbots.evolution.run import Evolution
from evbots.evolution.rundb import RunDB
from evbots.evolution.tournament import build_hall_tournament

OPS = FakeOps()


def hall_config(**kw):
    return small_config(hall_of_fame={"size": 3, "interval": 2, "tournaments": 2}, **kw)


def test_a_hall_tournament_plays_each_pair_against_one_hall_member():
    tour = build_hall_tournament(5, 3, np.random.default_rng(0))
    assert tour.focal.tolist() == [0, 0, 1, 1, 2, 2, 3, 3, 4, 4]
    opp = tour.opponent
    assert np.all((opp >= 5) & (opp < 8)) and np.all(opp[0::2] == opp[1::2])
    assert tour.red_net[0::2].tolist() == list(range(5))
    assert tour.green_net[1::2].tolist() == list(range(5))


def test_the_hall_fills_every_interval_with_the_fittest_and_keeps_the_newest():
    cfg = hall_config()
    evo = Evolution(cfg, OPS, Evolution.initial_state(cfg, OPS))
    sizes, fittest = [], []
    for _ in range(9):
        record = evo.step(fake_play)
        fittest.append(record.population.genomes[int(record.order[0])])
        sizes.append(len(evo.state.hall))
    assert sizes == [0, 1, 1, 2, 2, 3, 3, 3, 3]
    # generations 1, 3, 5, 7 entered (every 2nd); the oldest (1's) has left
    assert evo.state.hall == (fittest[3], fittest[5], fittest[7])


def test_once_the_hall_has_members_each_generation_adds_its_tournaments_against_it():
    cfg = hall_config()
    evo = Evolution(cfg, OPS, Evolution.initial_state(cfg, OPS))
    assert len(evo.ask()) == cfg.tournaments_per_generation
    for _ in range(2):
        evo.step(fake_play)
    batches = evo.ask()
    p = cfg.population_size
    assert len(batches) == cfg.tournaments_per_generation + 2
    assert len(evo.networks()) == p + 1
    for b in batches[cfg.tournaments_per_generation:]:
        assert set(np.concatenate([b.red_net, b.green_net]).tolist()) == set(range(p + 1))
        assert b.red_net[1::2].tolist() == [p] * p  # the one member, green's opponent


def test_fitness_counts_the_hall_games_and_the_schedule_counts_the_population_games():
    """Individual i wins its games against the hall iff i is even and loses all others:
    F of the even ones is the mean of a win-win F₂ (3) and two lose-lose F₁ of a team that
    did not move (-1 each): 1/3; the odd ones lose everywhere (-1)."""
    cfg = small_config(hall_of_fame={"size": 2, "interval": 1, "tournaments": 1},
                       tournaments_per_generation=2)
    evo = Evolution(cfg, OPS, Evolution.initial_state(cfg, OPS))
    evo.step(fake_play)
    p = cfg.population_size
    asked = evo.ask()
    results = even_beat_guests(asked, p, cfg.max_steps)
    record = evo.tell(asked, results)
    even = np.arange(p) % 2 == 0
    np.testing.assert_allclose(record.fitness[even], 1 / 3)
    np.testing.assert_allclose(record.fitness[~even], -1.0)
    np.testing.assert_allclose(record.mode2_fraction[even], 1 / 3)
    assert record.wins_total == 0 and record.individual_wins.sum() == 0


def test_a_checkpoint_carries_the_hall_and_one_without_a_hall_has_no_hall_key():
    cfg = hall_config()
    evo = Evolution(cfg, OPS, Evolution.initial_state(cfg, OPS))
    for _ in range(4):
        evo.step(fake_play)
    back = decode_checkpoint(encode_checkpoint(evo.state, OPS), OPS)
    assert len(back.hall) == 2
    assert all(a.equals(b) for a, b in zip(back.hall, evo.state.hall, strict=True))
    assert len(back.population) == cfg.population_size
    plain = Evolution(small_config(), OPS, Evolution.initial_state(small_config(), OPS))
    plain.step(fake_play)
    assert b'"n_hall"' not in encode_checkpoint(plain.state, OPS)
    assert decode_checkpoint(encode_checkpoint(plain.state, OPS), OPS).hall == ()


def rows(run_dir):
    with RunDB(run_dir / "run.sqlite") as db:
        return db.generations(include_timing=False), db.individuals()


def test_a_run_with_a_hall_resumed_midway_equals_an_uninterrupted_one(tmp_path):
    cfg = hall_config()
    evolve(cfg, tmp_path / "full", fake_play, 12, quiet=True, genome_ops=OPS)
    evolve(cfg, tmp_path / "split", fake_play, 5, quiet=True, genome_ops=OPS)
    assert len(read_checkpoint(tmp_path / "split", OPS).hall) == 2
    resume(tmp_path / "split", fake_play, 12, quiet=True, genome_ops=OPS)
    assert rows(tmp_path / "full") == rows(tmp_path / "split")
    assert (tmp_path / "full" / CHECKPOINT_NAME).read_bytes() == \
        (tmp_path / "split" / CHECKPOINT_NAME).read_bytes()


def test_a_hall_changes_the_run_and_size_0_changes_nothing(tmp_path):
    evolve(small_config(), tmp_path / "plain", fake_play, 8, quiet=True, genome_ops=OPS)
    evolve(small_config(hall_of_fame={"size": 0, "interval": 1, "tournaments": 3}),
           tmp_path / "zero", fake_play, 8, quiet=True, genome_ops=OPS)
    evolve(small_config(hall_of_fame={"size": 0}), tmp_path / "neutral", fake_play, 8,
           quiet=True, genome_ops=OPS)
    evolve(hall_config(), tmp_path / "hall", fake_play, 8, quiet=True, genome_ops=OPS)
    assert rows(tmp_path / "plain") == rows(tmp_path / "zero") == rows(tmp_path / "neutral")
    # the same identity too: a run saved before the option existed resumes
    assert (tmp_path / "plain" / CHECKPOINT_NAME).read_bytes() == \
        (tmp_path / "neutral" / CHECKPOINT_NAME).read_bytes()
    assert rows(tmp_path / "plain")[1] != rows(tmp_path / "hall")[1]


@pytest.mark.parametrize("bad", [{"size": -1}, {"interval": 0}, {"tournaments": 0},
                                 {"size": 10**9}, {"members": 3}])
def test_bad_hall_settings_are_refused_naming_the_field(bad):
    from evbots.evolution.config import ConfigError, config_from_dict

    with pytest.raises(ConfigError, match="hall_of_fame"):
        config_from_dict({"preset": "population4", "hall_of_fame": bad}, "cfg.toml")
