"""The step API (evbots.game.stepper): games advanced from outside are play_matches' games."""

from __future__ import annotations

import numpy as np
import pytest

from evbots.game.engine import play_matches
from evbots.game.stepper import Stepper
from evbots.game.types import GameOptions
from evbots.networks import reference as net_ref
from evbots.networks.initial import initial_network
from evbots.worlds import load_world, random_placement


@pytest.fixture(scope="module")
def nets():
    return [initial_network(np.random.default_rng(200 + i)) for i in range(4)]


def _placements(world, n, seed):
    rng = np.random.default_rng(seed)
    return [random_placement(world, rng) for _ in range(n)]


def _drive(stepper, nets, red, green, placements, seeds):
    """Play to the end with every network stepped from outside, robot by robot."""
    obs = stepper.reset(placements, seeds)
    g = len(seeds)
    ctrl = [[nets[red[k]], nets[green[k]], nets[red[k]], nets[green[k]]] for k in range(g)]
    hist = [[net_ref.new_history(n) for n in row] for row in ctrl]
    poses = [stepper.poses.copy()]
    while not stepper.done.all():
        commands = np.zeros((g, 4, 2))
        for k in np.flatnonzero(~stepper.done):
            for r in range(4):
                commands[k, r] = net_ref.step(ctrl[k][r], obs[k, r], hist[k][r])
        obs, out = stepper.step(commands)
        poses.append(stepper.poses.copy())
    return np.stack(poses, axis=1), out


@pytest.mark.parametrize("backend,max_steps", [("fast", 150), ("reference", 6)])
def test_networks_driven_through_the_step_api_play_exactly_the_games_of_play_matches(
        nets, backend, max_steps):
    w = load_world("train7")
    pls = _placements(w, 3, 1)
    red, green = np.array([0, 1, 2]), np.array([3, 2, 1])
    seeds = np.array([5, 6, 7], dtype=np.uint64)
    opts = GameOptions(sensor_noise=0.1, motor_noise=0.1)
    stepper = Stepper(w, max_steps, options=opts, backend=backend)
    poses, out = _drive(stepper, nets, red, green, pls, seeds)
    robots = np.stack([p.robots for p in pls])
    goals = np.stack([p.goals for p in pls])
    ref = play_matches(w, robots, goals, nets, red, green, max_steps, seeds, options=opts,
                       record=True, backend=backend)
    res = stepper.results()
    assert np.array_equal(out.winner, ref.results.winner)
    assert np.array_equal(out.steps, ref.results.steps)
    assert out.done.all()
    for field in ("winner", "steps", "displacement", "immobilised", "out_of_range"):
        assert np.array_equal(getattr(res, field), getattr(ref.results, field)), field
    t = poses.shape[1]
    assert np.array_equal(poses, ref.record.poses[:, :t])
    tail = ref.record.poses[:, t:]
    assert np.array_equal(tail, np.broadcast_to(poses[:, -1:], tail.shape))


def _facing_game():
    """Red robot 0 faces the green goal 12 in away; everybody else is far apart."""
    robots = np.array([[[30.0, 70.0, 0.0], [110.0, 20.0, np.pi / 2],
                        [30.0, 20.0, np.pi], [110.0, 120.0, 0.0]]])
    goals = np.array([[[20.0, 120.0], [42.0, 70.0]]])
    return robots, goals


@pytest.mark.parametrize("backend", ["fast", "reference"])
def test_a_capture_ends_the_game_in_that_step_and_later_steps_change_nothing(backend):
    w = load_world("test1")
    robots, goals = _facing_game()
    stepper = Stepper(w, 50, backend=backend)
    obs = stepper.reset((robots, goals), [0])
    assert obs.shape == (1, 4, 150) and np.all((obs > 0) & (obs <= 1))
    obs, out = stepper.step(np.ones((1, 4, 2)))
    # 12 in centre distance, win range 3 + 4 + 1 = 8 in, 4 in per step: won on step 1.
    assert out.winner.tolist() == [0] and out.steps.tolist() == [1]
    assert out.done.tolist() == [True] and out.ended.tolist() == [True]
    assert stepper.poses[0, 0, 0] == pytest.approx(34.0)
    assert np.array_equal(stepper.poses[0, 1:], robots[0, 1:]), "later robots must not move"
    final = obs.copy()
    obs, out = stepper.step(np.ones((1, 4, 2)))
    assert out.ended.tolist() == [False] and out.steps.tolist() == [1]
    assert np.array_equal(obs, final)


def test_a_game_still_running_at_max_steps_is_a_draw_that_ends_in_that_step():
    w = load_world("train1")
    stepper = Stepper(w, 3)
    stepper.reset(random_placement(w, np.random.default_rng(0)), [1, 2])
    for t in range(3):
        _, out = stepper.step(np.zeros((2, 4, 2)))
        assert out.ended.tolist() == [t == 2] * 2
    assert out.winner.tolist() == [-1, -1] and out.steps.tolist() == [3, 3]


def test_nan_and_misshapen_commands_are_refused_and_leave_the_state_untouched():
    w = load_world("test3")
    stepper = Stepper(w, 20, options=GameOptions(sensor_noise=0.1))
    obs = stepper.reset(_placements(w, 2, 3), [1, 2]).copy()
    stepper.step(np.full((2, 4, 2), 0.5))
    before = (stepper.poses.copy(), stepper.steps.copy(), stepper.inputs.copy(),
              [r.bit_generator.state for r in stepper.rngs])
    bad = np.full((2, 4, 2), 0.5)
    bad[1, 2, 0] = np.nan
    with pytest.raises(ValueError, match="game 1 robot red_1 has a non-finite"):
        stepper.step(bad)
    with pytest.raises(ValueError, match=r"commands must have shape \(2, 4, 2\)"):
        stepper.step(np.zeros((2, 4)))
    assert np.array_equal(stepper.poses, before[0]) and np.array_equal(stepper.steps, before[1])
    assert np.array_equal(stepper.inputs, before[2])
    assert [r.bit_generator.state for r in stepper.rngs] == before[3]
    assert not np.array_equal(obs, before[2]), "the valid step did move the robots"


def test_restarting_some_games_leaves_the_others_and_equals_a_fresh_start():
    w = load_world("train7")
    pls = _placements(w, 3, 4)
    rng = np.random.default_rng(0)
    cmds = rng.uniform(-1.2, 1.2, (12, 3, 4, 2))
    opts = GameOptions(sensor_noise=0.05, motor_noise=0.05)
    a = Stepper(w, 40, options=opts)
    a.reset(pls, [10, 11, 12])
    for t in range(6):
        a.step(cmds[t])
    kept = a.poses[[0, 2]].copy()
    obs = a.reset([pls[0]], [99], games=[1])
    assert np.array_equal(a.poses[[0, 2]], kept)
    assert a.steps.tolist() == [6, 0, 6]
    fresh = Stepper(w, 40, options=opts)
    fobs = fresh.reset([pls[0]], [99])
    assert np.array_equal(obs[1], fobs[0])
    for t in range(6, 12):
        obs, _ = a.step(cmds[t])
        fobs, _ = fresh.step(cmds[t, 1:2])
    assert np.array_equal(a.poses[1], fresh.poses[0]) and np.array_equal(obs[1], fobs[0])
    assert np.array_equal(a.results().displacement[1], fresh.results().displacement[0])
    assert np.array_equal(a.results().cells[1], fresh.results().cells[0])
    assert np.array_equal(a.visited[1], fresh.visited[0])


def test_bad_reset_arguments_name_the_argument():
    w = load_world("test3")
    s = Stepper(w, 10)
    p = random_placement(w, np.random.default_rng(0))
    with pytest.raises(ValueError, match="placements: 1 placements for 2 seeds"):
        s.reset([p], [1, 2])
    with pytest.raises(ValueError, match="seeds must be"):
        s.reset(p, [1.5])
    with pytest.raises(ValueError, match="max_steps"):
        Stepper(w, 0)
    with pytest.raises(ValueError, match="backend"):
        Stepper(w, 10, backend="gpu")


@pytest.mark.parametrize("backend,max_steps", [("fast", 400), ("reference", 5)])
def test_a_network_against_kb_driven_from_outside_is_the_game_of_play_matches(
        nets, backend, max_steps):
    from evbots.controllers.registry import CONTROLLERS

    kb = CONTROLLERS["kb"]
    w = load_world("test3")
    pls = _placements(w, 4, 8)
    seeds = np.array([1, 2, 3, 4], dtype=np.uint64)
    stepper = Stepper(w, max_steps, backend=backend)
    obs = stepper.reset(pls, seeds)
    games = np.repeat(np.arange(4), 2)
    slots = np.tile([1, 3], 4)
    draws = kb.predraw(stepper.rngs, games, slots, max_steps)
    memory = np.zeros((8, kb.memory_size))
    hist = [[net_ref.new_history(nets[k]) for _ in range(2)] for k in range(4)]
    poses = [stepper.poses.copy()]
    t = 0
    while not stepper.done.all():
        commands = np.zeros((4, 4, 2))
        live = ~stepper.done
        for k in np.flatnonzero(live):
            for i, r in enumerate((0, 2)):
                commands[k, r] = net_ref.step(nets[k], obs[k, r], hist[k][i])
        green = obs[games, slots]
        commands[games, slots] = kb.act_batch_reference(green, memory, draws[:, t],
                                                        live[games])
        obs, out = stepper.step(commands)
        poses.append(stepper.poses.copy())
        t += 1
    ref = play_matches(w, np.stack([p.robots for p in pls]), np.stack([p.goals for p in pls]),
                       [*nets, kb], np.arange(4), np.full(4, 4), max_steps, seeds, record=True,
                       backend=backend)
    assert np.array_equal(out.winner, ref.results.winner)
    assert np.array_equal(out.steps, ref.results.steps)
    poses = np.stack(poses, axis=1)
    assert np.array_equal(poses, ref.record.poses[:, :poses.shape[1]])
    if backend == "fast":
        assert (out.winner == 1).any() and (out.steps < max_steps).any(), "kb captures"


def test_a_blind_team_receives_only_nothing_seen_from_blind_from_on(nets):
    w = load_world("test3")
    pls = _placements(w, 1, 2)
    out = play_matches(w, pls[0].robots[None], pls[0].goals[None], nets, np.array([0]),
                       np.array([1]), 6, np.array([4], dtype=np.uint64), record=True,
                       record_inputs=True, blind=np.array([[False, True]]), blind_from=2)
    x = out.record.inputs[0]
    assert np.all(x[2:, 1::2] == 1.0), "green sees nothing from step 2 on"
    assert np.any(x[:2, 1::2] < 1.0) and np.any(x[:, 0::2] < 1.0)


_STATE = ("poses", "active", "blocked", "blocked_run", "immobilised", "winner", "steps",
          "reach", "visited", "cells", "oor", "oor_graded", "blocked_steps", "max_command",
          "robot_steps", "inputs")


@pytest.mark.parametrize("noise", [0.0, 0.15])
def test_the_compiled_step_leaves_the_state_and_generators_of_the_numpy_step_bit_for_bit(
        noise):
    w = load_world("train7")
    pls = _placements(w, 6, 3)
    opts = GameOptions(sensor_noise=noise, motor_noise=noise)
    fast, numpy_step = Stepper(w, 60, options=opts), Stepper(w, 60, options=opts)
    numpy_step.compiled_step = lambda: False  # today's NumPy step, compiled motion and sensing
    seeds = np.arange(6) + 40
    fast.reset(pls, seeds)
    numpy_step.reset(pls, seeds)
    assert fast.compiled_step()
    rng = np.random.default_rng(9)
    while not fast.done.all():
        commands = rng.uniform(-1.6, 1.6, (6, 4, 2))
        commands[0, 1, 0] = np.nan  # the worst out-of-range command, moves nothing
        commands[1, 2, 1] = np.inf
        fast.step(commands, allow_nonfinite=True)
        numpy_step.step(commands, allow_nonfinite=True)
        for name in _STATE:
            assert np.array_equal(getattr(fast, name), getattr(numpy_step, name)), name
    assert fast.oor[0, 1] == fast.robot_steps[0, 1] > 0
    for a, b in zip(fast.rngs, numpy_step.rngs, strict=True):
        assert a.bit_generator.state == b.bit_generator.state


def test_a_generator_shared_by_two_games_keeps_the_numpy_step():
    w = load_world("train7")
    st = Stepper(w, 10, options=GameOptions(sensor_noise=0.1))
    shared = np.random.default_rng(1)
    st.reset(_placements(w, 2, 1), [shared, shared])
    assert not st.compiled_step()
    st.reset(_placements(w, 2, 1), [np.random.default_rng(1), np.random.default_rng(2)])
    assert st.compiled_step()
    assert not Stepper(w, 10, backend="reference").compiled_step()
