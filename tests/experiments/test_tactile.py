"""Tactile maze wandering (docs/chapter3.md; dissertation 3.2, eq 3.11-3.16), scaled down."""

from __future__ import annotations

import json
import math
from dataclasses import replace

import numpy as np
import pytest

from evbots.experiments.single_robot import Trajectory, random_starts
from evbots.experiments.tactile import (
    Chromosomes,
    TactileConfig,
    evaluate_population,
    fitness_of,
    mutate_chromosomes,
    next_generation,
    run_tactile,
    scale_function,
)
from evbots.networks.files import load_network_json, load_population
from evbots.worlds import load_world

SMALL = TactileConfig(generations=6, population=8, final_simulations=3, final_steps=40,
                      long_steps=120, stats_robots=4)


@pytest.fixture(scope="module")
def layout() -> Chromosomes:
    return Chromosomes.of(TactileConfig(), np.random.default_rng(0))


def test_eq_3_11_scales_decrease_with_layer_delay_and_recurrence():
    f = scale_function(2, 2.0, 1.0)
    assert f(1, 0, 0) == 1.0  # maxima of 1
    assert f(2, 0, 0) == 0.5  # μ linearly decreasing: (M + 1 - m) / M
    assert f(1, 1, 0) == pytest.approx(math.exp(-0.5))
    assert f(1, 0, 1) == pytest.approx(math.exp(-1.0))
    assert f(1, 4, 0) < f(1, 3, 0) < f(1, 2, 0) < f(1, 1, 0)


def test_default_architecture_has_218_weights_in_12_sub_matrices(layout):
    assert layout.size == 218  # 5·6·5 + 6·2·5 + 6 + 2 biases (3.2.1: "220 evolvable weights")
    assert np.unique(layout.group).size == 12  # 2 layers × 5 delay levels + 2 bias groups
    for g in np.unique(layout.group):
        members = layout.group == g
        # eq 3.13: Rate = Base_rate / (N · I) -> Base_rate mutations per sub-matrix
        assert layout.rate[members].sum() == pytest.approx(1.0)


def test_initial_weights_follow_eq_3_11(layout):
    c = layout.initial(np.random.default_rng(1), 200)
    assert np.all(np.abs(c) <= layout.scale)
    ratio = np.abs(c) / layout.scale
    assert ratio.mean() == pytest.approx(0.5, abs=0.01)  # R ~ U(-1, 1)
    net = layout.network(c[0])
    assert net.n_inputs == 5 and net.tau_max >= 4


def test_mutation_follows_eq_3_13_and_3_14(layout):
    rng = np.random.default_rng(2)
    parents = layout.initial(rng, 2000)
    kids = mutate_chromosomes(layout, parents, 0.5, np.random.default_rng(3))
    delta = kids - parents
    changed = delta != 0
    assert np.all(np.abs(delta) <= 0.5 * layout.scale + 1e-15)
    # about Base_rate (1) mutation per sub-matrix, 12 sub-matrices
    assert changed.sum(axis=1).mean() == pytest.approx(12.0, rel=0.05)
    np.testing.assert_allclose(changed.mean(axis=0), layout.rate, atol=0.04)


def test_next_generation_is_eq_3_15():
    ranked = np.arange(8.0)[:, None]  # row value = rank
    mutants = np.array([[100.0], [101.0]])
    elder = np.array([-1.0])
    out = next_generation(ranked, mutants, elder)[:, 0].tolist()
    assert out == [0, 1, 100, 101, 2, 3, 4, -1]  # m fittest, mutants, fittest rest, elder
    first = next_generation(ranked, mutants, None)[:, 0].tolist()
    assert first == [0, 1, 100, 101, 2, 3, 4, 5]


def test_fitness_is_eq_3_16_with_the_stuck_penalty():
    world = load_world("maze")
    T = 10
    poses = np.zeros((T + 1, 2, 3))
    poses[:, 0, 0] = np.linspace(20, 80, T + 1)  # robot 0: 60 in straight
    poses[:, 1, 0] = 20.0  # robot 1: never moves, blocked throughout
    blocked = np.zeros((T, 2), bool)
    blocked[:, 1] = True
    traj = Trajectory(poses=poses, commands=np.zeros((T, 2, 2)), blocked=blocked)
    f = fitness_of(traj, world, TactileConfig())
    assert f[0] == pytest.approx(20 * 0.5 + 20 * 0.5)  # offsets in units of D = 120 in
    assert f[1] == pytest.approx(-50.0)


def test_batched_evaluation_equals_one_chromosome_at_a_time(layout):
    world = load_world("maze")
    cfg = replace(TactileConfig(), steps=25)
    pop = layout.initial(np.random.default_rng(4), 5)
    starts = random_starts(world, np.random.default_rng(5), 3)
    together = evaluate_population(layout, pop, world, starts, cfg)
    alone = [evaluate_population(layout, pop[i:i + 1], world, starts, cfg)[0]
             for i in range(5)]
    assert together.tolist() == alone


def test_bad_configuration_is_refused():
    with pytest.raises(ValueError, match="eq 3.15"):
        TactileConfig(population=2)
    with pytest.raises(ValueError, match="generations"):
        TactileConfig(generations=0)


@pytest.fixture(scope="module")
def small_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("wander")
    return out, run_tactile(SMALL, out)


def test_wander_writes_its_files_and_summary(small_run):
    out, s = small_run
    for name in ("best.evnet", "best.json", "initial.json", "population.evnet",
                 "summary.json", "config.json", "fitness.png", "network.png",
                 "long_runs.png"):
        assert (out / name).is_file(), name
    assert len(s["fitness_best"]) == SMALL.generations
    assert all(b >= m >= w for b, m, w in zip(s["fitness_best"], s["fitness_mean"],
                                              s["fitness_worst"], strict=True))
    assert s["best"] == str(out / "best.json")
    assert json.loads((out / "summary.json").read_text())["fitness_best"] == s["fitness_best"]
    best = load_network_json(out / "best.json")
    assert best.equals(load_population(out / "best.evnet")[0])
    assert len(load_population(out / "population.evnet")) == SMALL.population


def test_wander_is_deterministic_for_a_seed_and_differs_across_seeds(small_run):
    _, first = small_run
    again = run_tactile(SMALL, None, figures=False)
    other = run_tactile(replace(SMALL, seed=5), None, figures=False)
    for key in ("fitness_best", "fitness_mean", "fitness_worst", "best_validation_fitness",
                "wandering", "long_runs"):
        assert again[key] == first[key], key
    assert other["fitness_best"] != first["fitness_best"]


def test_evolution_improves_on_the_initial_population():
    s = run_tactile(replace(SMALL, generations=40, population=12), None, figures=False)
    best, mean = np.array(s["fitness_best"]), np.array(s["fitness_mean"])
    assert best[-10:].mean() > best[:3].mean() + 1.0
    assert mean[-10:].mean() > mean[0] + 5.0  # the stuck (F < 0) individuals die out
    assert s["wandering"]["distance_mean"] > 0
