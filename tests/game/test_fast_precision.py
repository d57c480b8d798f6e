"""The fast precision (docs/speed.md, "Fast precision"): fast twins compiled from the same
kernels (evbots._numba.fast), within stated tolerances of the exact kernels per step on
real game states, the same game outcomes statistically, deterministic whatever the thread
count, work items or order of games (and study executor: tests/studies/
test_study_executors.py), and refused where it does not exist."""

from __future__ import annotations

import math

import numba
import numpy as np
import pytest

from evbots._numba import FAST_MATH, fast
from evbots.controllers.registry import CONTROLLERS
from evbots.evaluation.tournament import play_focal
from evbots.evolution.tournament import build_tournament
from evbots.game import fused
from evbots.game.engine import play_matches
from evbots.game.matches import FAST_NEEDS_FUSED
from evbots.game.replay import replay_commands
from evbots.game.stepper import Stepper
from evbots.game.thinking import Thinkers
from evbots.game.types import GameOptions
from evbots.networks import compiled
from evbots.networks import sigmoid as sg
from evbots.networks.genome import NEARNESS
from evbots.networks.initial import initial_network
from evbots.simulation.motion import pose_delta, pose_delta_reference
from evbots.simulation.params import DT, V_MAX, WHEEL_BASE
from evbots.simulation.sensors.video_compiled import sense_inputs_batch
from evbots.worlds import load_world, random_placement

FAST = GameOptions(precision="fast")
FIELDS = ("winner", "steps", "displacement", "immobilised", "out_of_range",
          "out_of_range_graded", "blocked_share", "max_abs_command", "cells")
#: Per-step tolerances of the fast kernels against the exact ones (which equal the NumPy
#: reference bit for bit, tests/simulation, tests/networks): sensor readings (float64
#: with contraction to fma: a few ulps of a reading in [0, 1]), one move's pose change
#: (inches, radians), the network outputs on a recorded input stream after any number of
#: steps (float32 histories and expf: measured 2.6e-5 after 220 steps).
SENSOR_TOLERANCE = 1e-12
POSE_TOLERANCE = 1e-12
NETWORK_TOLERANCE = 1e-4


@pytest.fixture(scope="module")
def tournament():
    """Eight initial networks' random-opponent tournament in train7, exactly played and
    recorded (poses, inputs, commands)."""
    rng = np.random.default_rng(50)
    nets = [initial_network(rng) for _ in range(8)]
    w = load_world("train7")
    t = build_tournament(len(nets), "random", rng)
    p = random_placement(w, rng)
    g = t.n_games
    batch = (w, np.broadcast_to(p.robots, (g, 4, 3)), np.broadcast_to(p.goals, (g, 2, 2)),
             nets, t.red_net, t.green_net, 220, np.arange(g, dtype=np.uint64) + 3)
    exact = play_matches(*batch, record=True, record_inputs=True)
    return batch, exact


def test_a_fast_twin_is_the_same_function_with_fast_math_and_fast_callees():
    twin = fast(fused.play_fused)
    assert twin is not fused.play_fused and fast(fused.play_fused) is twin
    assert twin.py_func.__code__ is fused.play_fused.py_func.__code__  # one source
    assert twin.targetoptions["fastmath"] == set(FAST_MATH)
    assert fused.play_fused.targetoptions["fastmath"] is False  # exact: as before
    assert twin.py_func.__globals__["_play_item"] is fast(fused._play_item)
    net = fast(compiled.step_network).py_func.__globals__
    assert net["_F"] is np.float32 and compiled.step_network.py_func.__globals__["_F"] \
        is np.float64
    assert net["_sig8"] is not compiled._sig8 and net["_VECTOR_SIGMOID"] is True
    # distinct disk-cache files: the exact and fast entries cannot collide
    assert twin._cache._cache_file._index_name != fused.play_fused._cache._cache_file._index_name
    with pytest.raises(TypeError):
        fast(len)


_fs8 = sg.fast_lanes(8)


@numba.njit
def _fast_sigmoid(u, b, out):
    hb = np.zeros((1, 1, 8), dtype=np.float32)
    for i in range(u.shape[0]):
        a = (u[i, 0], u[i, 1], u[i, 2], u[i, 3], u[i, 4], u[i, 5], u[i, 6], u[i, 7])
        _fs8(a, b[i], sg.EXP_TAB, hb, 0, 0)
        for k in range(8):
            out[i, k] = hb[0, 0, k]


def test_the_fast_sigmoid_is_within_its_stated_error_of_the_float64_sigmoid():
    rng = np.random.default_rng(3)
    u = np.concatenate([rng.uniform(-30, 30, (100_000, 8)), rng.normal(0, 3, (25_000, 8)),
                        rng.uniform(-1e4, 1e4, (1_000, 8))]).astype(np.float32)
    b = rng.uniform(-1, 1, u.shape[0]).astype(np.float32)
    out = np.zeros(u.shape, dtype=np.float32)
    _fast_sigmoid(u, b, out)
    x = (u + b[:, None]).astype(np.float64)  # the float32 sum, exactly
    with np.errstate(over="ignore"):  # exp(1e4): inf, the sigmoid 0
        want = 1.0 / (1.0 + np.exp(-x))
    err = np.abs(out - want).max()
    assert err <= sg.FAST_SIGMOID_ERROR
    assert err > 1e-9  # float32: not the exact sigmoid


def test_fast_sensing_is_within_tolerance_of_exact_sensing_on_real_game_states(tournament):
    batch, exact = tournament
    st = Stepper(batch[0], 220)
    poses = exact.record.poses.reshape(-1, 4, 3)[::11].copy()
    goals = np.repeat(exact.record.goals[:, None], 221, axis=1).reshape(-1, 2, 2)[::11].copy()
    mask = np.ones(poses.shape[0], dtype=bool)
    want = np.zeros((poses.shape[0], 4, 150))
    got = want.copy()
    sense_inputs_batch(*st._sense_args, poses, goals, mask, *st._sense_consts, want)
    fast(sense_inputs_batch)(*st._sense_args, poses, goals, mask, *st._sense_consts, got)
    assert np.abs(got - want).max() <= SENSOR_TOLERANCE
    assert (want < 1.0).mean() > 0.1  # the states see things


def test_a_fast_move_is_within_tolerance_of_the_reference_move():
    rng = np.random.default_rng(5)
    twin = fast(pose_delta)
    worst = 0.0
    for model in (0, 1):
        for left, right, heading in rng.uniform(-1, 1, (2_000, 3)) * (1, 1, math.pi):
            got = twin(left, right, heading, model, V_MAX, DT, WHEEL_BASE)
            want = pose_delta_reference(left, right, heading, model, V_MAX, DT, WHEEL_BASE)
            worst = max(worst, max(abs(a - b) for a, b in zip(got, want, strict=True)))
    assert worst <= POSE_TOLERANCE


@pytest.mark.parametrize("inputs", ["distance", "nearness"])
def test_fast_networks_are_within_tolerance_of_exact_ones_on_a_recorded_input_stream(
        tournament, inputs):
    (_, _, _, nets, red, green, steps, seeds), exact = tournament
    if inputs == "nearness":  # the same networks reading 1 - x (docs/networks.md)
        nets = [net.replace(types=np.where(np.arange(net.n_neurons) < net.n_inputs,
                                           NEARNESS, net.types).astype(np.int8))
                for net in nets]
    n = exact.results.steps
    want = replay_commands(nets, red, green, seeds, n, steps, exact.record.inputs)
    got = replay_commands(nets, red, green, seeds, n, steps, exact.record.inputs,
                          precision="fast")
    err = np.abs(got - want)
    assert err.max() <= NETWORK_TOLERANCE
    assert err.max() > 0.0  # float32: not the exact numbers


def _shares(a, b, games):
    """Two win shares and the z statistic of their difference."""
    pa, pb = a / games, b / games
    pooled = (a + b) / (2 * games)
    se = math.sqrt(max(pooled * (1 - pooled) * 2 / games, 1e-12))
    return pa, pb, abs(pa - pb) / se


@pytest.mark.parametrize("focal, opponent", [("kb", "random"), ("net", "kb")])
def test_fast_game_outcomes_equal_exact_ones_statistically(focal, opponent):
    """A few hundred evaluation games each way; the win shares agree within 3 standard
    errors of their difference (a binomial interval)."""
    ctrl = {"kb": CONTROLLERS["kb"], "random": CONTROLLERS["random"],
            "net": initial_network(np.random.default_rng(8))}
    w = load_world("test1")
    res = {}
    for name, opts in (("exact", None), ("fast", FAST)):
        out = play_focal([ctrl[focal]], ctrl[opponent], w, "test1", pairs=150, seed=2,
                         max_steps=400, options=opts)
        res[name] = int((out == 1).sum())
    pa, pb, z = _shares(res["exact"], res["fast"], 300)
    assert z <= 3.0, (pa, pb)
    if focal == "kb":
        assert pa > 0.5  # kb beats random: the games decide something


def _run(batch, item_games, order=None, options=FAST):
    w, robots, goals, nets, red, green, steps, seeds = batch
    if order is not None:
        robots, goals, red, green, seeds = (robots[order], goals[order], red[order],
                                            green[order], seeds[order])
    st = Stepper(w, steps, options=options)
    rngs = [np.random.default_rng(int(s)) for s in seeds]
    robot_ctrl = np.where(np.arange(4)[None, :] % 2 == 0, red[:, None], green[:, None])
    th = Thinkers(nets, robot_ctrl, rngs, steps, st.params)
    st.reset((robots, goals), rngs)
    fused.run_fused(st, th, item_games=item_games)
    return st.results()


def test_fast_results_do_not_depend_on_work_items_threads_or_game_order(tournament):
    batch, exact = tournament
    base = _run(batch, 8)
    for k in (1, 3, 40):
        other = _run(batch, k)
        for f in FIELDS:
            assert np.array_equal(getattr(base, f), getattr(other, f)), (k, f)
    before = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        one = _run(batch, 8)
    finally:
        numba.set_num_threads(before)
    numba.set_num_threads(min(2, numba.config.NUMBA_NUM_THREADS))
    try:
        two = _run(batch, 8)
    finally:
        numba.set_num_threads(before)
    perm = np.random.default_rng(4).permutation(base.winner.size)
    shuffled = _run(batch, 8, perm)
    for f in FIELDS:
        assert np.array_equal(getattr(base, f), getattr(one, f)), f
        assert np.array_equal(getattr(base, f), getattr(two, f)), f
        assert np.array_equal(getattr(base, f)[perm], getattr(shuffled, f)), f
    assert not np.array_equal(base.displacement, exact.results.displacement)  # float32


def test_fast_precision_is_refused_where_only_exact_play_exists(tournament):
    batch, _ = tournament
    with pytest.raises(ValueError, match="fused engine"):
        play_matches(*batch, options=FAST, fused=False)
    with pytest.raises(ValueError, match="fused engine"):
        play_matches(*batch, options=FAST, backend="reference")
    blind = np.zeros((batch[4].size, 2), dtype=bool)
    blind[0, 0] = True
    with pytest.raises(ValueError) as err:
        play_matches(*batch, options=FAST, blind=blind)
    assert str(err.value) == FAST_NEEDS_FUSED
    st = Stepper(batch[0], 10, options=FAST)
    st.reset((batch[1][:1], batch[2][:1]), [np.random.default_rng(0)])
    with pytest.raises(ValueError, match="fused engine"):
        st.step(np.zeros((1, 4, 2)))
    with pytest.raises(ValueError, match="precision"):
        GameOptions(precision="half")

