"""``optimizer = "es"``: the evolution strategy over generation 0's individual 0's weights
(evbots.evolution.es). The update climbs a known slope, the pairs mirror each other about
θ, the topology never changes, a resumed run equals an uninterrupted one file by file, the
GA's runs are untouched, and bad settings are refused naming the field."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from evo_fakes import even_beat_guests, fake_play, small_config
from typer.testing import CliRunner

from evbots.cli.main import app
from evbots.evolution import evolve, resume
from evbots.evolution.checkpoint import (
    CHECKPOINT_NAME,
    config_identity,
    decode_checkpoint,
    encode_checkpoint,
)
from evbots.evolution.config import ConfigError, config_from_dict
from evbots.evolution.es import (
    ESState,
    centred_ranks,
    es_gradient,
    es_step,
    perturbations,
    population_parameters,
)
from evbots.evolution.run import Evolution, best_genome, genome_ops_for, load_snapshot
from evbots.game.types import GameResults
from evbots.studies.design import design_from_dict

ROOT = Path(__file__).resolve().parents[2]


def es_config(**changes):
    """A tiny es run: 7 individuals (θ and 3 pairs), networks of 3 internal neurons."""
    fields = {"population_size": 7, "optimizer": "es", "network": {"n_internal": 3},
              "es": {"sigma": 0.05, "learning_rate": 0.05}}
    fields.update(changes)
    return small_config(**fields)


def test_centred_ranks_span_minus_half_to_half_and_ties_share_their_mean_rank():
    np.testing.assert_array_equal(centred_ranks(np.array([3.0, -1.0, 7.0])), [0.0, -0.5, 0.5])
    np.testing.assert_array_equal(centred_ranks(np.array([1.0, 2.0, 1.0, 0.0])),
                                  [0.0, 0.5, 0.0, -0.5])
    # F₁ as the tie key (fitness.ties = "mode1") splits the tie, higher first
    np.testing.assert_allclose(
        centred_ranks(np.array([1.0, 2.0, 1.0, 0.0]), tie_key=np.array([5.0, 0.0, 9.0, 0.0])),
        [-1 / 6, 0.5, 1 / 6, -0.5], rtol=0, atol=1e-15)


def _toy_climb(step: str, generations: int = 60) -> np.ndarray:
    """θ after ``generations`` updates (α = 0.05, σ = 0.1, 30 pairs) on a fake fitness
    rewarding weight 2 only."""
    state = ESState.start(np.zeros(5))
    for g in range(generations):
        eps = perturbations(1, g, 30, 5)
        rows = population_parameters(state.theta, eps, 0.1)
        shaped = centred_ranks(rows[1:, 2])
        state = es_step(state, es_gradient(shaped, eps, 0.1), 0.05, 0.0, step)
    return state.theta


@pytest.mark.parametrize("step", ["adam", "sgd"])
def test_a_fitness_rewarding_one_weight_moves_theta_up_along_that_weight_most(step):
    theta = _toy_climb(step)
    # Adam moves a coordinate at most about α a step: weight 2 nearly all of 60 · 0.05;
    # plain SGD follows the estimate itself, ĝ₂ about 0.28 / σ a step
    assert theta[2] > 2.7 if step == "adam" else theta[2] > 8.0
    others = np.delete(theta, 2)
    assert np.abs(others).max() < theta[2] / (4 if step == "adam" else 20)


def test_the_gradient_of_one_pair_is_the_rank_difference_times_epsilon_over_n_sigma():
    eps = np.array([[1.0, -2.0]])
    # θ + σε won, θ - σε lost: ranks +1/2 and -1/2, n = 2, σ = 0.5
    np.testing.assert_allclose(es_gradient(np.array([0.5, -0.5]), eps, 0.5), [1.0, -2.0])


def test_weight_decay_pulls_theta_toward_zero_and_sgd_steps_alpha_times_the_gradient():
    state = ESState.start(np.array([2.0, -1.0]))
    moved = es_step(state, np.array([1.0, 0.0]), 0.1, 0.5, "sgd")
    np.testing.assert_allclose(moved.theta, [2.0 + 0.1 * (1.0 - 1.0), -1.0 + 0.1 * 0.5])
    assert moved.t == 1


def test_the_first_adam_step_moves_every_weight_by_alpha_in_the_gradients_sign():
    moved = es_step(ESState.start(np.zeros(3)), np.array([4.0, -0.01, 0.0]), 0.03, 0.0,
                    "adam")
    np.testing.assert_allclose(moved.theta, [0.03, -0.03, 0.0], rtol=1e-4)
    np.testing.assert_allclose(moved.m, [0.4, -0.001, 0.0])


def test_the_population_is_theta_then_exact_mirror_pairs_from_the_generations_seed():
    cfg = es_config()
    ops = genome_ops_for(cfg)
    evo = Evolution(cfg, ops, Evolution.initial_state(cfg, ops))
    theta = evo.state.es.theta
    pop = evo.state.population.genomes
    params = np.array([ops.parameters(net) for net in pop])
    eps = perturbations(cfg.seed, 0, 3, theta.shape[0])
    np.testing.assert_array_equal(params[0], theta)
    np.testing.assert_array_equal(params[1::2], theta + 0.05 * eps)
    np.testing.assert_array_equal(params[2::2], theta - 0.05 * eps)
    np.testing.assert_allclose(params[1::2] - theta, -(params[2::2] - theta), atol=1e-15)
    # θ starts at the GA's generation-0 individual 0 (Table 5.2's initial network)
    ga = config_from_dict({**cfg.to_json(), "optimizer": "ga"} | {"es": {}}, "ga")
    assert pop[0].equals(Evolution.initial_state(ga, ops).population.genomes[0])
    assert not np.array_equal(perturbations(cfg.seed, 1, 3, 9), perturbations(cfg.seed, 0, 3, 9))


def _one_weight_wins(k: int):
    """A fake engine: the team whose network has the larger weight k wins (ties: draws)."""
    def play(networks, world, placement, red_net, green_net, max_steps, seeds, *, options):
        ops = genome_ops_for(es_config())
        value = np.array([ops.parameters(n)[k] for n in networks])
        red, green = value[red_net], value[green_net]
        g = len(red_net)
        winner = np.where(red > green, 0, np.where(green > red, 1, -1)).astype(np.int8)
        return GameResults(winner=winner, steps=np.full(g, 10), displacement=np.zeros((g, 2)),
                           immobilised=np.zeros((g, 2), bool), out_of_range=np.zeros((g, 2)))
    return play


def test_through_ask_and_tell_theta_climbs_the_weight_that_wins_and_topology_stays():
    cfg = es_config(population_size=21, opponents="random", tournaments_per_generation=2,
                    es={"sigma": 0.05, "learning_rate": 0.05, "step": "sgd"})
    ops = genome_ops_for(cfg)
    evo = Evolution(cfg, ops, Evolution.initial_state(cfg, ops))
    template = evo.state.population.genomes[0]
    start = evo.state.es.theta.copy()
    for _ in range(8):
        evo.step(_one_weight_wins(4))
        for net in evo.state.population.genomes:
            for field in ("types", "delays", "outputs", "birth", "mask"):
                np.testing.assert_array_equal(getattr(net, field), getattr(template, field))
    change = evo.state.es.theta - start
    assert change[4] > 1.0 and change[4] > 1.5 * np.abs(np.delete(change, 4)).max()
    assert evo.state.es.t == 8 and evo.state.elite is None


def test_the_record_ranks_the_centre_among_the_individuals_and_ids_count_up():
    cfg = es_config()
    ops = genome_ops_for(cfg)
    evo = Evolution(cfg, ops, Evolution.initial_state(cfg, ops))
    first = evo.step(fake_play)
    second = evo.step(fake_play)
    assert first.population.ids.tolist() == list(range(7))
    assert second.population.ids.tolist() == list(range(7, 14))
    assert second.population.parent.tolist() == [0] * 7  # all drawn around centre 0
    assert second.population.lineage.tolist() == [0] * 7
    assert first.mutations == {} and sorted(first.order.tolist()) == list(range(7))
    assert first.fitness[first.best_index] == first.fitness.max()


def _compare(a: Path, b: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    return subprocess.run([sys.executable, str(ROOT / "tools" / "compare_runs.py"), str(a),
                           str(b)], capture_output=True, text=True, env=env, check=False)


def test_an_es_run_resumed_midway_equals_an_uninterrupted_one_file_by_file(tmp_path):
    cfg = es_config(snapshot_interval=2)
    evolve(cfg, tmp_path / "full", fake_play, 5, quiet=True)
    evolve(cfg, tmp_path / "split", fake_play, 2, quiet=True)
    resume(tmp_path / "split", fake_play, 5, quiet=True)
    same = _compare(tmp_path / "full", tmp_path / "split")
    assert same.returncode == 0, same.stdout
    assert "checkpoint.bin" in same.stdout and "populations/gen_0004.bin" in same.stdout
    ops = genome_ops_for(cfg)
    state = decode_checkpoint((tmp_path / "full" / CHECKPOINT_NAME).read_bytes(), ops)
    assert state.es is not None and state.es.t == 5
    # a run's files read back as ordinary networks
    gen, best = best_genome(tmp_path / "full")
    assert gen == 4 and best.n_weights == state.es.theta.shape[0]
    assert len(load_snapshot(tmp_path / "full", 4)) == 7
    saved = json.loads((tmp_path / "full" / "config.json").read_text())
    assert saved["optimizer"] == "es" and saved["es"]["sigma"] == 0.05


def test_the_checkpoint_carries_theta_and_the_moments_exactly():
    cfg = es_config()
    ops = genome_ops_for(cfg)
    evo = Evolution(cfg, ops, Evolution.initial_state(cfg, ops))
    evo.step(fake_play)
    back = decode_checkpoint(encode_checkpoint(evo.state, ops), ops)
    assert back.es.equals(evo.state.es) and back.es.t == 1
    assert np.any(back.es.m != 0) and np.any(back.es.v != 0)


def test_the_ga_default_writes_no_optimizer_key_and_keeps_its_identity(tmp_path):
    plain = small_config(network={"n_internal": 3})
    explicit = small_config(network={"n_internal": 3}, optimizer="ga")
    assert "optimizer" not in plain.to_json() and "es" not in plain.to_json()
    assert config_identity(plain) == config_identity(explicit)
    assert config_identity(es_config()) != config_identity(small_config(
        population_size=7, network={"n_internal": 3}))
    evolve(plain, tmp_path / "plain", fake_play, 3, quiet=True)
    evolve(explicit, tmp_path / "explicit", fake_play, 3, quiet=True)
    same = _compare(tmp_path / "plain", tmp_path / "explicit")
    assert same.returncode == 0, same.stdout
    state = decode_checkpoint((tmp_path / "plain" / CHECKPOINT_NAME).read_bytes(),
                              genome_ops_for(plain))
    assert state.es is None


@pytest.mark.parametrize("change, says", [
    ({"es": {"sigma": 0.0}}, "es.sigma"),
    ({"es": {"sigma": -1.0}}, "es.sigma"),
    ({"es": {"learning_rate": 0.0}}, "es.learning_rate"),
    ({"es": {"step": "rmsprop"}}, "es.step"),
    ({"optimizer": "cma"}, "optimizer"),
    ({"population_size": 8}, "population_size: optimizer es needs an odd population"),
    ({"mutation": {"protect_inactive": True}}, "mutation.protect_inactive"),
])
def test_bad_es_settings_are_refused_naming_the_field(change, says):
    fields = {"preset": "population4", "optimizer": "es", "population_size": 9, **change}
    with pytest.raises(ConfigError) as err:
        config_from_dict(fields, "cfg.toml")
    assert says in str(err.value) and str(err.value).startswith("cfg.toml: ")
    assert "\n" not in str(err.value)


def test_an_es_table_without_the_es_optimizer_is_refused():
    with pytest.raises(ConfigError, match='es: set only with optimizer = "es"'):
        config_from_dict({"preset": "population4", "es": {"sigma": 0.2}}, "cfg.toml")


def test_the_command_line_refuses_a_bad_sigma_in_one_line_with_exit_2(tmp_path):
    path = tmp_path / "es.toml"
    path.write_text('preset = "population4"\noptimizer = "es"\npopulation_size = 9\n'
                    "[es]\nsigma = 0.0\n")
    r = CliRunner().invoke(app, ["evolve", "--config", str(path), "--out",
                                 str(tmp_path / "x"), "--quiet"])
    lines = r.output.strip().splitlines()
    assert r.exit_code == 2 and len(lines) == 1 and "es.sigma" in lines[0]
    assert not (tmp_path / "x").exists()


def test_the_hall_of_fame_and_the_trainers_play_with_the_es_population_too():
    cfg = es_config(trainers={"names": ["idle"]}, tournaments_per_generation=2,
                    hall_of_fame={"size": 2, "interval": 1, "tournaments": 1})
    ops = genome_ops_for(cfg)
    evo = Evolution(cfg, ops, Evolution.initial_state(cfg, ops))
    asked = evo.ask()
    assert len(asked) == 3  # two within the population, one against the trainer
    record = evo.tell(asked, even_beat_guests(asked, 7, cfg.max_steps))
    even = np.arange(7) % 2 == 0
    assert record.fitness[even].min() > record.fitness[~even].max()
    assert len(evo.ask()) == 4 and evo.state.hall[0] is record.best_genome


def test_weights_read_and_set_back_give_the_same_network_and_a_wrong_length_is_refused():
    ops = genome_ops_for(es_config())
    net = ops.initial(np.random.default_rng(3))
    values = ops.parameters(net)
    assert values.shape == (net.n_weights,)
    assert ops.with_parameters(net, values).equals(net)
    with pytest.raises(ValueError, match="values for"):
        ops.with_parameters(net, values[:-1])


def test_a_study_condition_takes_the_es_fields_like_any_config_field():
    design = design_from_dict({
        "name": "es-tiny", "seeds": 1, "generations": 2, "evaluate_generations": [2],
        "common": {"population_size": 5},
        "conditions": {"ga": {"preset": "population4"},
                       "es": {"preset": "population4", "optimizer": "es",
                              "es": {"sigma": 0.5}}}}, "design.toml")
    es = design.run_config("es", 1)
    assert (es.optimizer, es.es.sigma) == ("es", 0.5)
    assert design.run_config("ga", 1).optimizer == "ga"
