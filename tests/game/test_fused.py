"""The fused tournament kernel (evbots.game.fused): the same results as the step-by-step
engine and the NumPy reference, whatever the work items, thread count or game order."""

from __future__ import annotations

import numba
import numpy as np
import pytest

from evbots.controllers.registry import CONTROLLERS
from evbots.evolution.tournament import build_tournament
from evbots.game.engine import play_matches
from evbots.game.fused import fused_layout, fused_supported, run_fused
from evbots.game.replay import replay_commands
from evbots.game.stepper import Stepper
from evbots.game.thinking import Thinkers
from evbots.game.types import GameOptions
from evbots.networks import mutate
from evbots.networks.initial import initial_network, random_network
from evbots.worlds import load_world, random_placement

FIELDS = ("winner", "steps", "displacement", "immobilised", "out_of_range",
          "out_of_range_graded", "blocked_share", "max_abs_command", "cells")


def same(a, b) -> None:
    for f in FIELDS:
        assert np.array_equal(getattr(a, f), getattr(b, f)), f


@pytest.fixture(scope="module")
def population():
    rng = np.random.default_rng(50)
    nets = [initial_network(rng) for _ in range(5)]
    nets += [mutate(n, rng) for n in nets[:3]]  # evolved shapes: added neurons, delays
    nets.append(random_network(rng, 150, 12, delay_p=0.5))  # every unit type, delays
    return nets


def tournament_batch(world, n_nets, rng, form="constant"):
    t = build_tournament(n_nets, form, rng)
    p = random_placement(world, rng)
    g = t.n_games
    return (np.broadcast_to(p.robots, (g, 4, 3)), np.broadcast_to(p.goals, (g, 2, 2)),
            t.red_net, t.green_net, np.arange(g, dtype=np.uint64) + 3)


@pytest.mark.parametrize("form", ["constant", "random"])
def test_fused_play_equals_step_by_step_play_in_a_tournament(population, form):
    w = load_world("train7")
    robots, goals, red, green, seeds = tournament_batch(w, len(population),
                                                        np.random.default_rng(1), form)
    step = play_matches(w, robots, goals, population, red, green, 60, seeds, fused=False)
    fused = play_matches(w, robots, goals, population, red, green, 60, seeds, fused=True)
    same(step.results, fused.results)
    assert step.results.displacement.max() > 0.0


def named_batch(population, n=12, seed=2):
    """Networks against every named controller, in a world where games are won early."""
    w = load_world("test1")
    rng = np.random.default_rng(seed)
    pls = [random_placement(w, rng) for _ in range(n)]
    ctrls = [*population[:3], CONTROLLERS["kb"], CONTROLLERS["kb-table"],
             CONTROLLERS["kb-table-literal"], CONTROLLERS["random"], CONTROLLERS["wanderer"],
             CONTROLLERS["idle"]]
    red = rng.integers(0, len(ctrls), n)
    green = rng.integers(3, len(ctrls), n)
    return (w, np.stack([p.robots for p in pls]), np.stack([p.goals for p in pls]), ctrls,
            red, green, np.arange(n, dtype=np.uint64) + 40)


def test_fused_play_with_named_controllers_and_early_wins_equals_step_by_step(population):
    w, robots, goals, ctrls, red, green, seeds = named_batch(population)
    step = play_matches(w, robots, goals, ctrls, red, green, 150, seeds, fused=False)
    fused = play_matches(w, robots, goals, ctrls, red, green, 150, seeds, fused=True)
    same(step.results, fused.results)
    assert (fused.results.winner >= 0).any() and (fused.results.steps < 150).any()


def run_with(w, robots, goals, ctrls, red, green, steps, seeds, item_games, options=None,
             activity=False, fused=True):
    """Play the batch on the step API fused (``item_games`` games an item) or step by
    step: ``(results, activity records, the generators' states)``."""
    st = Stepper(w, steps, options=options)
    rngs = [np.random.default_rng(int(s)) for s in seeds]
    robot_ctrl = np.where(np.arange(4)[None, :] % 2 == 0, red[:, None], green[:, None])
    th = Thinkers(ctrls, robot_ctrl, rngs, steps, st.params, activity=activity)
    inputs = st.reset((robots, goals), rngs)
    if fused:
        run_fused(st, th, item_games=item_games)
    else:
        for t in range(steps):
            inputs, _ = st.step(th.act(inputs, st.active.copy(), t), outcome=False,
                                allow_nonfinite=True)
    return st.results(), th.activity, [r.bit_generator.state for r in rngs]


def test_fused_records_equal_step_by_step_records(population):
    w, robots, goals, ctrls, red, green, seeds = named_batch(population, n=6, seed=7)
    kw = {"record": True, "record_inputs": True}
    step = play_matches(w, robots, goals, ctrls, red, green, 90, seeds, fused=False, **kw)
    fused = play_matches(w, robots, goals, ctrls, red, green, 90, seeds, fused=True, **kw)
    same(step.results, fused.results)
    for f in ("poses", "goals", "inputs", "commands", "blocked"):
        assert np.array_equal(getattr(step.record, f), getattr(fused.record, f)), f
    assert (fused.results.steps < 90).any()  # rows past a game's end are covered


def test_fused_results_do_not_depend_on_work_items_threads_or_game_order(population):
    w, robots, goals, ctrls, red, green, seeds = named_batch(population, n=10, seed=3)
    base = run_with(w, robots, goals, ctrls, red, green, 80, seeds, 4)[0]
    for k in (1, 3, 10):
        same(base, run_with(w, robots, goals, ctrls, red, green, 80, seeds, k)[0])
    before = numba.get_num_threads()
    numba.set_num_threads(min(2, numba.config.NUMBA_NUM_THREADS))
    try:
        same(base, run_with(w, robots, goals, ctrls, red, green, 80, seeds, 2)[0])
    finally:
        numba.set_num_threads(before)
    perm = np.random.default_rng(4).permutation(10)
    shuffled = run_with(w, robots[perm], goals[perm], ctrls, red[perm], green[perm], 80,
                        seeds[perm], 4)[0]
    for f in FIELDS:
        assert np.array_equal(getattr(base, f)[perm], getattr(shuffled, f)), f


NOISE = GameOptions(sensor_noise=0.15, motor_noise=0.15)


def test_fused_noisy_play_equals_step_by_step_play_and_its_records(population):
    w, robots, goals, ctrls, red, green, seeds = named_batch(population, n=8, seed=9)
    kw = {"options": NOISE, "record": True, "record_inputs": True}
    step = play_matches(w, robots, goals, ctrls, red, green, 120, seeds, fused=False, **kw)
    fused = play_matches(w, robots, goals, ctrls, red, green, 120, seeds, fused=True, **kw)
    same(step.results, fused.results)
    for f in ("poses", "goals", "inputs", "commands", "blocked"):
        assert np.array_equal(getattr(step.record, f), getattr(fused.record, f)), f
    quiet = play_matches(w, robots, goals, ctrls, red, green, 120, seeds, record=True)
    assert not np.array_equal(quiet.record.poses, fused.record.poses)  # the noise acts
    seen = fused.record.inputs[fused.record.inputs < 1.0]
    assert seen.size > 0 and not np.isin(seen, quiet.record.inputs).all()


def test_fused_activity_records_equal_step_by_step_records_in_a_tournament(population):
    w = load_world("train7")
    robots, goals, red, green, seeds = tournament_batch(w, len(population),
                                                        np.random.default_rng(11))
    step, fused = (play_matches(w, robots, goals, population, red, green, 60, seeds,
                                activity=True, fused=f).results for f in (False, True))
    same(step, fused)
    assert fused.activity_min.shape == (red.size, 2, max(n.n_neurons for n in population))
    assert np.array_equal(step.activity_min, fused.activity_min)
    assert np.array_equal(step.activity_max, fused.activity_max)
    spread = fused.activity_max - fused.activity_min
    assert (spread[np.isfinite(spread)] > 0.01).any()


@pytest.mark.parametrize("item_games", [1, 3, 4, 10])
def test_fused_noise_and_activity_records_equal_the_step_loop_and_leave_the_same_generators(
        population, item_games):
    w, robots, goals, ctrls, red, green, seeds = named_batch(population, n=10, seed=12)
    kw = {"options": NOISE, "activity": True}
    res, act, states = run_with(w, robots, goals, ctrls, red, green, 90, seeds, 4,
                                fused=False, **kw)
    before = numba.get_num_threads()
    numba.set_num_threads(min(2, numba.config.NUMBA_NUM_THREADS))
    try:
        f_res, f_act, f_states = run_with(w, robots, goals, ctrls, red, green, 90, seeds,
                                          item_games, **kw)
    finally:
        numba.set_num_threads(before)
    same(res, f_res)
    assert np.array_equal(act[0], f_act[0]) and np.array_equal(act[1], f_act[1])
    assert f_states == states
    fresh = np.random.default_rng(int(seeds[0])).bit_generator.state
    assert f_states[0] != fresh  # the games drew their noise from their generators
    assert (res.steps < 90).any() and (res.steps == 90).any()


def test_noise_from_a_generator_that_games_share_is_played_step_by_step(population):
    w = load_world("train1")
    p = random_placement(w, np.random.default_rng(6))
    shared = np.random.default_rng(3)
    th = Thinkers(population[:2], np.array([[0, 1, 0, 1]] * 2), [shared, shared], 5,
                  Stepper(w, 5).params)
    for options, rngs, fusable in ((NOISE, [shared, shared], False),
                                   (NOISE, [shared, np.random.default_rng(4)], True),
                                   (GameOptions(), [shared, shared], True)):
        st = Stepper(w, 5, options=options)
        st.reset(p, rngs)
        assert fused_supported(st, th) is fusable


def test_fused_play_equals_the_reference_engine(population):
    w = load_world("train2")
    rng = np.random.default_rng(5)
    pls = [random_placement(w, rng) for _ in range(2)]
    robots = np.stack([q.robots for q in pls])
    goals = np.stack([q.goals for q in pls])
    ctrls = [population[0], population[-1], CONTROLLERS["kb"]]
    red, green = np.array([0, 2]), np.array([1, 0])
    seeds = np.array([7, 8], dtype=np.uint64)
    fused = play_matches(w, robots, goals, ctrls, red, green, 10, seeds, fused=True)
    ref = play_matches(w, robots, goals, ctrls, red, green, 10, seeds, backend="reference")
    same(ref.results, fused.results)


def test_compiled_replay_equals_the_step_by_step_replay(population):
    w, robots, goals, ctrls, red, green, seeds = named_batch(population, n=6, seed=8)
    out = play_matches(w, robots, goals, ctrls, red, green, 70, seeds, record=True,
                       record_inputs=True)
    steps = out.results.steps
    for stream in (None, out.record.inputs):
        a = replay_commands(ctrls, red, green, seeds, steps, 70, stream, fused=False)
        b = replay_commands(ctrls, red, green, seeds, steps, 70, stream, fused=True)
        assert np.array_equal(a, b)
        assert np.abs(b).sum() > 0.0
    assert np.array_equal(b, out.record.commands)  # the recorded stream replays the game


def test_batches_that_need_python_between_steps_are_not_fused(population):
    w = load_world("train1")
    p = random_placement(w, np.random.default_rng(6))
    args = (w, p.robots[None], p.goals[None], population[:2], np.array([0]), np.array([1]),
            5, np.array([1], dtype=np.uint64))
    with pytest.raises(ValueError, match="fused=True"):
        play_matches(*args, blind=np.array([[True, False]]), fused=True)
    st = Stepper(w, 5, backend="reference")
    th = Thinkers(population[:2], np.array([[0, 1, 0, 1]]), [np.random.default_rng(1)], 5,
                  st.params, reference=True)
    assert not fused_supported(st, th)


def test_work_items_hold_the_robots_of_one_network_side_by_side():
    # 6 games, items of 4: robots of network 0 in games 0-3 fill one block of 8
    robots = np.array([0, 2, 4, 6, 8, 10, 12, 14, 1, 3, 17, 21])
    nets = np.array([0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 0, 0])
    item_ptr, block_ptr, block_net, lanes = fused_layout(6, robots, nets, 4)
    assert item_ptr.tolist() == [0, 4, 6]
    assert block_ptr.tolist() == [0, 2, 3]
    assert block_net.tolist() == [0, 1, 0]
    assert lanes[0].tolist() == [0, 2, 4, 6, 8, 10, 12, 14]
    assert lanes[1].tolist() == [1, 3, -1, -1, -1, -1, -1, -1]
    assert lanes[2].tolist() == [17, 21, -1, -1, -1, -1, -1, -1]
