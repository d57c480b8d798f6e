"""Imitation learning (docs/chapter3.md; dissertation 3.1, eq 3.5-3.7), scaled down."""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest

from evbots.experiments.imitation import (
    FeedForwardPlan,
    ImitationConfig,
    example_errors,
    record_wanderer,
    run_imitation,
    train_perceptron,
)
from evbots.experiments.single_robot import random_starts
from evbots.networks import reference
from evbots.networks.files import load_network_json, load_population
from evbots.networks.initial import perceptron
from evbots.worlds import load_world

#: A scaled-down configuration: 3 robots × 20 steps recorded, 4 epochs, short tests.
SMALL = ImitationConfig(
    record_robots=3,
    record_steps=20,
    epochs=4,
    n_hidden=4,
    test_robots=3,
    test_simulations=2,
    test_steps={"empty": 20, "maze": 60, "aggregate": 60},
)


@pytest.fixture(scope="module")
def record():
    starts = random_starts(load_world("maze"), np.random.default_rng(0), 3)
    return record_wanderer("maze", starts, 20)


def test_record_pairs_readings_with_the_commands_the_wanderer_gave(record):
    X, Y, traj = record
    assert X.shape == (60, 7) and Y.shape == (60, 2)
    assert np.all((X > 0) & (X <= 1))
    np.testing.assert_array_equal(Y, traj.commands.reshape(-1, 2))
    np.testing.assert_array_equal(X, traj.readings.reshape(-1, 7))
    assert traj.distance().min() > 0  # the wanderer moves


def test_feedforward_plan_agrees_with_the_reference_update():
    rng = np.random.default_rng(2)
    net = perceptron(rng, 7, 5, weight_range=0.8)
    plan = FeedForwardPlan.of(net)
    X = rng.random((30, 7))
    fast = plan.outputs(plan.chromosome(), X)
    for j in range(30):
        ref = reference.step(net, X[j], reference.new_history(net))
        np.testing.assert_allclose(fast[j], ref, rtol=0, atol=1e-12)
    assert plan.network(plan.chromosome()).equals(net)
    assert plan.chromosome().size == 7 * 5 + 5 * 2  # eq 3.5: wh then wo, no biases


def test_example_error_is_eq_3_6():
    y = np.array([[1.0, 2.0], [0.0, 0.0]])
    t = np.array([[0.0, 0.0], [0.0, 1.0]])
    assert example_errors(y, t).tolist() == [2.5, 0.5]


def test_training_error_decreases_and_never_rises_with_set_acceptance(record):
    X, Y, _ = record
    r = train_perceptron(
        X, Y, replace(SMALL, acceptance="set"), np.random.default_rng(1), np.random.default_rng(2)
    )
    e = np.array(r.errors)
    assert e.size == SMALL.epochs + 1
    assert np.all(np.diff(e) <= 0)
    assert e[-1] < 0.5 * e[0]
    assert r.iterations == SMALL.epochs * X.shape[0]
    assert 0 < r.accepted < r.iterations
    np.testing.assert_allclose(
        example_errors(
            FeedForwardPlan.of(r.network).outputs(FeedForwardPlan.of(r.network).chromosome(), X), Y
        ).mean(),
        e[-1],
        rtol=1e-12,
    )


def test_mutation_magnitude_is_a_fixed_fraction_of_the_initial_weights(record):
    X, Y, _ = record
    r = train_perceptron(X, Y, SMALL, np.random.default_rng(1), np.random.default_rng(2))
    w0 = np.abs(FeedForwardPlan.of(r.initial).chromosome()).mean()
    assert r.sigma * np.sqrt(2 / np.pi) == pytest.approx(SMALL.magnitude * w0)


def test_example_acceptance_is_the_default_and_a_different_search(record):
    X, Y, _ = record
    assert ImitationConfig().acceptance == "example"
    a = train_perceptron(
        X, Y, replace(SMALL, acceptance="set"), np.random.default_rng(1), np.random.default_rng(2)
    )
    b = train_perceptron(X, Y, SMALL, np.random.default_rng(1), np.random.default_rng(2))
    assert a.errors[0] == b.errors[0]
    assert a.errors[1:] != b.errors[1:]


def test_bad_configuration_is_refused():
    with pytest.raises(ValueError, match="acceptance"):
        ImitationConfig(acceptance="batch")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="record_steps"):
        ImitationConfig(record_steps=0)


@pytest.fixture(scope="module")
def small_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("imitate")
    return out, run_imitation(SMALL, out)


def test_imitation_writes_its_files_and_summary(small_run):
    out, summary = small_run
    for name in (
        "summary.json",
        "trained.evnet",
        "trained.json",
        "initial.json",
        "config.json",
        "training_error.png",
        "distance_bars.png",
        "paths.png",
        "record.png",
    ):
        assert (out / name).is_file(), name
    on_disk = json.loads((out / "summary.json").read_text())
    assert on_disk["distance"] == summary["distance"]
    assert set(summary["distance"]) == {"rule_based", "random", "trained"}
    for per in summary["distance"].values():
        assert set(per) == {"empty", "maze", "aggregate"}
        for v in per.values():
            assert set(v) == {"mean", "std"} and v["mean"] >= 0 and v["std"] >= 0
    assert len(summary["training_error"]) == SMALL.epochs + 1
    net = load_population(out / "trained.evnet")[0]
    assert net.equals(load_network_json(out / "trained.json"))
    assert net.n_inputs == 7


def test_imitation_is_deterministic_for_a_seed_and_differs_across_seeds(small_run):
    _, first = small_run
    again = run_imitation(SMALL, None, figures=False)
    other = run_imitation(ImitationConfig(**{**SMALL.__dict__, "seed": 1}), None, figures=False)
    for key in ("distance", "training_error", "random_controller", "accepted"):
        assert again[key] == first[key], key
    assert other["training_error"] != first["training_error"]
    assert other["distance"] != first["distance"]


def test_rule_based_robots_travel_further_in_empty_than_in_maze_per_step(small_run):
    _, s = small_run
    d = s["distance"]["rule_based"]
    per_step = {w: d[w]["mean"] / SMALL.test_steps[w] for w in d}
    assert per_step["empty"] > per_step["maze"]  # 3.1.5: faster with nothing to detect


def test_example_acceptance_learns_rule_2_and_its_speed_where_set_acceptance_compromises():
    """The measured cause of docs/chapter3.md: on the default 500-pair record (rule 2 on
    92 % of it), the set error's least-squares fit reverses the right wheel at about -0.93
    instead of -1, so the robot's speed |L + R| / 2 falls a quarter short of the teacher's;
    the per-example search of 3.1.3 learns the majority rule almost exactly."""
    starts = random_starts(load_world("maze"), np.random.default_rng([0, 1]), 10)
    X, Y, _ = record_wanderer("maze", starts, 50)
    rule_2 = Y[:, 1] == -1.0
    assert X.shape == (500, 7) and 0.85 < rule_2.mean() < 0.97

    def speed(cmds):
        return np.abs(np.clip(cmds, -1, 1).sum(axis=1) / 2).mean()

    fit = {}
    for acceptance in ("set", "example"):
        cfg = ImitationConfig(epochs=40, acceptance=acceptance)
        r = train_perceptron(
            X, Y, cfg, np.random.default_rng([0, 2]), np.random.default_rng([0, 3])
        )
        plan = FeedForwardPlan.of(r.network)
        out = plan.outputs(plan.chromosome(), X)
        fit[acceptance] = (out[rule_2, 1].mean(), speed(out) / speed(Y), r.errors[-1])
    assert fit["example"][0] == pytest.approx(-1.0, abs=0.02)
    assert fit["set"][0] > -0.96
    assert fit["example"][1] > 0.88 and fit["set"][1] < 0.8
    assert fit["set"][2] < fit["example"][2]  # the lower set error is the worse driver
