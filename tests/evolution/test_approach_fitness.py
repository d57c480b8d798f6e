"""``fitness.displacement = "approach"``: mode 1's d read as the team's progress toward the
goal it must capture, d = D · min(1, max(0, r_start − r_min) / D) (docs/evolution.md,
"Progress toward the goal as d"), in :func:`approach_displacement`, in
:func:`focal_outcomes` and as the run uses it (ask/tell), with hand-built results and with
the real engine; with the other readings the closest approach changes nothing."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from evo_fakes import FakeOps, small_config

from evbots.evolution.checkpoint import config_identity
from evbots.evolution.config import config_from_dict
from evbots.evolution.fitness import (
    DRAW,
    FitnessConstants,
    approach_displacement,
    bimodal_fitness,
)
from evbots.evolution.run import Evolution, genome_ops_for
from evbots.evolution.run_dir import load_run_config
from evbots.evolution.tournament import build_tournament, focal_outcomes
from evbots.game.engine import play_games
from evbots.game.types import GameResults, goal_distance, play_batches
from evbots.studies.design import load_design

D = 72.0


def test_approach_displacement_is_the_progress_toward_the_goal_capped_at_d():
    start = np.array([[100.0, 100.0], [50.0, 130.0], [80.0, 20.0]])
    closest = np.array([[100.0, 64.0], [7.0, 20.0], [81.0, 20.0]])
    d = approach_displacement(start, closest, D)
    assert d[0].tolist() == [0.0, 36.0]  # stood still; drove 36 in closer
    assert d[1].tolist() == [43.0, 72.0]  # 110 in closer: capped at D
    assert d[2].tolist() == [0.0, 0.0]  # never below 0 (r_min > r_start cannot happen)


def test_approach_displacement_refuses_a_world_without_extent():
    with pytest.raises(ValueError, match="D must be > 0"):
        approach_displacement(np.ones((1, 2)), np.zeros((1, 2)), 0.0)


def test_mode1_with_the_approach_reading_charges_one_minus_the_share_of_d_gained():
    start = np.full((2, 2), 100.0)
    closest = np.array([[100.0, 82.0], [46.0, 10.0]])
    d = approach_displacement(start, closest, D)
    zeros = np.zeros((2, 2))
    f = bimodal_fitness(np.full((2, 2), DRAW), d, zeros, zeros, D)
    gained = np.minimum(1.0, (start - closest) / D)
    np.testing.assert_allclose(f.f1, -(1.0 - gained).mean(axis=1))
    assert f.f1[0] == pytest.approx(-(1.0 + 0.75) / 2)
    assert f.fitness[1] > f.fitness[0]


def results_of(tour, closest):
    """Draws in which every team went D far (farthest saturated), nobody stuck or out of
    range, and the focal team came ``closest`` (2P,) inches near the goal it must capture;
    the opponents came within 1 inch (never read)."""
    g = tour.n_games
    team = tour.focal_team.astype(int)
    near = np.full((g, 2), 1.0)
    near[np.arange(g), team] = closest
    return GameResults(winner=np.full(g, -1), steps=np.full(g, 220),
                       displacement=np.full((g, 2), D),
                       immobilised=np.zeros((g, 2), bool), out_of_range=np.zeros((g, 2)),
                       closest_goal=near)


APPROACH = FitnessConstants(stuck="immobilised", displacement="approach")


def test_focal_outcomes_reads_the_focal_teams_progress_from_its_own_start_distance():
    tour = build_tournament(3, "random", np.random.default_rng(0))
    res = results_of(tour, np.array([90.0, 60.0, 60.0, 80.0, 5.0, 5.0]))
    start = np.array([100.0, 70.0])  # red starts 100 in from its goal, green 70
    d = focal_outcomes(tour, res, APPROACH, half_dimension=D, start_goal=start)[1]
    # column 0 the game as red (from 100), column 1 as green (from 70)
    assert d.tolist() == [[10.0, 10.0], [40.0, 0.0], [72.0, 65.0]]
    per_game = np.broadcast_to(start, (tour.n_games, 2))
    again = focal_outcomes(tour, res, APPROACH, half_dimension=D, start_goal=per_game)[1]
    assert again.tolist() == d.tolist()
    far = focal_outcomes(tour, res, FitnessConstants(stuck="immobilised"))[1]
    assert far.tolist() == [[D, D]] * 3


def test_the_approach_reading_without_its_inputs_is_refused():
    tour = build_tournament(2, "random", np.random.default_rng(0))
    res = results_of(tour, np.ones(4))
    with pytest.raises(ValueError, match="half_dimension and start_goal"):
        focal_outcomes(tour, res, APPROACH, half_dimension=D)
    unmeasured = GameResults(**{**res.__dict__, "closest_goal": None})
    with pytest.raises(ValueError, match="closest_goal"):
        focal_outcomes(tour, unmeasured, APPROACH, half_dimension=D,
                       start_goal=np.ones(2))


def tell(cfg, progress_of, wins=False):
    """One generation in which individual i's team gets ``progress_of[i]`` inches nearer
    the goal it must capture than it started (from each tournament's own placement), all
    else equal (:func:`results_of`); everybody draws (or, with ``wins``, wins) both games."""
    ops = FakeOps()
    evo = Evolution(cfg, ops, Evolution.initial_state(cfg, ops))
    results = []
    asked = evo.ask()
    for batch, tour in zip(asked, asked.tournaments, strict=True):
        start = goal_distance(batch.placement.robots, batch.placement.goals)
        res = results_of(tour, start[tour.focal_team] - progress_of[tour.focal])
        if wins:
            res = GameResults(**{**res.__dict__, "winner": tour.focal_team})
        results.append(res)
    return evo.tell(asked, results), evo.world().greatest_dimension / 2.0


def progress(seed: int, p: int = 12) -> np.ndarray:
    """p distinct gains in (0, 20] inches (every start is farther than that)."""
    return np.random.default_rng(seed).permutation(np.linspace(1.0, 20.0, p))


@pytest.mark.parametrize("tournaments", [1, 3])
def test_under_approach_the_run_scores_non_winners_by_their_progress_toward_the_goal(
        tournaments):
    gain = progress(2)
    cfg = small_config(fitness={"displacement": "approach"},
                       tournaments_per_generation=tournaments)
    record, half = tell(cfg, gain)
    np.testing.assert_allclose(record.fitness, -(1.0 - gain / half), rtol=0, atol=1e-12)
    assert record.order.tolist() == np.argsort(-gain, kind="stable").tolist()


def test_under_farthest_and_coverage_the_closest_approach_changes_nothing_in_the_run():
    for fitness in ({}, {"displacement": "coverage"}):
        a = tell(small_config(fitness=fitness), progress(2))[0]
        b = tell(small_config(fitness=fitness), np.zeros(12))[0]
        assert a.order.tolist() == b.order.tolist()
        assert a.fitness.tolist() == b.fitness.tolist()


def test_mode1_ties_among_winners_read_the_same_approach_d():
    gain = progress(3)
    cfg = small_config(fitness={"displacement": "approach", "ties": "mode1"})
    record = tell(cfg, gain, wins=True)[0]
    assert np.all(record.fitness == 3.0)
    assert record.order.tolist() == np.argsort(-gain, kind="stable").tolist()


def test_a_run_on_the_real_engine_scores_its_losers_from_the_games_closest_approach():
    cfg = small_config(fitness={"displacement": "approach"}, max_steps=40,
                       tournaments_per_generation=2)
    ops = genome_ops_for(cfg)
    evo = Evolution(cfg, ops, Evolution.initial_state(cfg, ops))
    asked = evo.ask()
    results = play_batches(play_games, evo.networks(), list(asked))
    record = evo.tell(asked, results)
    half = evo.world().greatest_dimension / 2.0
    f1 = []
    for batch, tour, res in zip(asked, asked.tournaments, results, strict=True):
        start = goal_distance(batch.placement.robots, batch.placement.goals)
        g = np.arange(tour.n_games)
        team = tour.focal_team.astype(int)
        gain = np.maximum(0.0, start[team] - res.closest_goal[g, team])
        d = half * np.minimum(1.0, gain / half)
        penalty = (1.0 / half) * np.maximum(0.0, half - d) + res.blocked_share[g, team] \
            + res.out_of_range[g, team]
        f1.append(-penalty.reshape(-1, 2).mean(axis=1))
        assert np.any(res.closest_goal[g, team] < start[team])  # somebody moved closer
    losers = record.mode2_fraction == 0
    assert losers.sum() >= 2
    np.testing.assert_allclose(record.fitness[losers], np.mean(f1, axis=0)[losers],
                               rtol=0, atol=1e-12)
    assert np.unique(record.fitness[losers]).size > 1


def test_the_reading_round_trips_through_config_json_and_changes_the_identity(tmp_path):
    (tmp_path / "config.json").write_text(json.dumps(
        small_config(fitness={"displacement": "approach"}).to_json()))
    assert load_run_config(tmp_path).fitness.displacement == "approach"
    default = config_identity(small_config())
    assert config_identity(small_config(fitness={"displacement": "approach"})) != default
    assert small_config().to_json()["fitness"]["displacement"] == "farthest"


def test_a_misspelt_reading_is_refused_naming_the_field_and_the_readings():
    with pytest.raises(ValueError, match="displacement") as err:
        config_from_dict({"fitness": {"displacement": "approaches"}}, "bad config")
    assert "approach" in str(err.value) and "farthest" in str(err.value)


def test_the_round_15_design_runs_approach3_on_the_paired_seeds_and_populations():
    results = Path(__file__).resolve().parents[2] / "docs" / "results"
    design = load_design(results / "sees-approach" / "design.toml")
    round13 = load_design(results / "sees-round13" / "design.toml")
    assert design.runs() == [("approach3", s) for s in (201, 202, 203, 204)]
    assert (design.generations, design.eval_generations, design.opponents, design.worlds,
            design.pairs, design.evaluation_seed) == (450, [450], ["kb"], ["test3"], 120, 7)
    for seed in design.seeds:
        cfg = design.run_config("approach3", seed)
        assert cfg.fitness.displacement == "approach"
        assert cfg.tournaments_per_generation == 3 and cfg.population_size == 40
        paired = round13.run_config("train-kbtable", seed)
        assert cfg.initial_population_seed == paired.initial_population_seed
