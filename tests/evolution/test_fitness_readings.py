"""The readings of eq 5.2's s and m terms and of the start positions, as the run uses them
(through :class:`evbots.evolution.run.Evolution` ask/tell, not only in their units)."""

from __future__ import annotations

import numpy as np
import pytest
from evo_fakes import FakeOps, small_config

from evbots.evolution.run import Evolution
from evbots.game.types import GameResults
from evbots.simulation.sensors.video_compiled import sense_inputs


def _tell_draws(cfg, blocked: float, graded: float) -> np.ndarray:
    """Every game a draw with d = D, never immobilised, any-wheel share 0.25: F = F1."""
    ops = FakeOps()
    evo = Evolution(cfg, ops, Evolution.initial_state(cfg, ops))
    results = []
    asked = evo.ask()
    for batch in asked:
        g = batch.n_games
        results.append(GameResults(
            winner=np.full(g, -1), steps=np.full(g, cfg.max_steps),
            displacement=np.full((g, 2), evo.world().greatest_dimension / 2.0),
            immobilised=np.zeros((g, 2), bool), out_of_range=np.full((g, 2), 0.25),
            out_of_range_graded=np.full((g, 2), graded),
            blocked_share=np.full((g, 2), blocked)))
    return evo.tell(asked, results).fitness


@pytest.mark.parametrize("stuck,oor,expected", [
    ("immobilised", "any_wheel", -(0.0 + 0.5 * 0.25)),
    ("blocked_share", "any_wheel", -(2.0 * 0.4 + 0.5 * 0.25)),
    ("immobilised", "graded", -(0.0 + 0.5 * 0.7)),
    ("blocked_share", "graded", -(2.0 * 0.4 + 0.5 * 0.7)),
])
def test_the_run_scores_mode_1_with_the_configured_readings(stuck, oor, expected):
    cfg = small_config(fitness={"s": 2.0, "m": 0.5, "stuck": stuck, "out_of_range": oor})
    fitness = _tell_draws(cfg, blocked=0.4, graded=0.7)
    assert fitness == pytest.approx(np.full(cfg.population_size, expected), abs=1e-12)


def test_goal_unseen_placements_hide_the_opponent_goal_from_every_robot_at_step_0():
    cfg = small_config(placement="goal_unseen", worlds=["train1"], incremental=False)
    uniform = small_config(placement="uniform", worlds=["train1"], incremental=False)
    seen_uniform = 0
    for gen in range(8):
        for c, must_hide in ((cfg, True), (uniform, False)):
            ops = FakeOps()
            state = Evolution.initial_state(c, ops)
            state = type(state)(generation=gen, population=state.population, elite=None,
                                world=state.world, next_id=state.next_id)
            evo = Evolution(c, ops, state)
            (batch,) = evo.ask()
            p = batch.placement
            opp_goal = sense_inputs(batch.world, p.robots[None], p.goals[None])[0, :, 120:]
            if must_hide:
                assert np.all(opp_goal == 1.0)
            else:
                seen_uniform += int(np.any(opp_goal < 1.0))
    assert seen_uniform > 0  # the uniform reading does show goals: the option matters


def test_bounded_output_option_reaches_the_initial_population():
    from evbots.evolution.run import genome_ops_for
    from evbots.networks import BOUNDED, LINEAR

    for unit, code in (("linear", LINEAR), ("bounded", BOUNDED)):
        cfg = small_config(network={"output_unit": unit, "n_internal": 3})
        ops = genome_ops_for(cfg)
        pop = Evolution.initial_state(cfg, ops).population
        assert all(list(n.types[n.outputs]) == [code, code] for n in pop.genomes)


def test_bounded_outputs_are_the_default_and_the_literal_reading_keeps_its_name():
    from evbots.evolution.config import preset

    for k in range(1, 5):
        assert preset(f"population{k}").network.output_unit == "bounded"
        bounded = preset(f"population{k}-bounded")
        literal = preset(f"population{k}-nelson2003")
        assert (bounded.network.output_unit, literal.network.output_unit) == ("bounded",
                                                                              "linear")
        assert literal.name == f"population{k}-nelson2003"
        # the literal reading differs from the earlier bounded choice in the outputs alone
        assert literal.model_dump(exclude={"name", "network"}) == bounded.model_dump(
            exclude={"name", "network"})


def test_a_run_saved_before_output_units_were_configurable_resumes_with_linear_outputs(
        tmp_path):
    import json

    from evbots.evolution.run_dir import load_run_config

    cfg = small_config().to_json()
    del cfg["network"]["output_unit"]
    (tmp_path / "config.json").write_text(json.dumps(cfg))
    assert load_run_config(tmp_path).network.output_unit == "linear"
    cfg["network"]["output_unit"] = "bounded"
    (tmp_path / "config.json").write_text(json.dumps(cfg))
    assert load_run_config(tmp_path).network.output_unit == "bounded"
