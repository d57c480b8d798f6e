"""Blind teams (the engine's per-team ``blind`` option) and replays on an input stream
(sensor dependence, docs/diagnostics.md)."""

from __future__ import annotations

import numpy as np
import pytest

from evbots.controllers import CONTROLLERS
from evbots.game.engine import play_games, play_matches
from evbots.game.replay import changed_robot_steps, replay_commands, sensor_dependence_counts
from evbots.networks.initial import initial_network
from evbots.worlds import load_world, random_placement


def _games(world: str, n: int, seed: int):
    w = load_world(world)
    rng = np.random.default_rng(seed)
    pls = [random_placement(w, rng) for _ in range(n)]
    return (w, np.stack([p.robots for p in pls]), np.stack([p.goals for p in pls]),
            np.arange(n, dtype=np.uint64) + 40)


@pytest.mark.parametrize("backend", ["fast", "reference"])
def test_a_blind_team_receives_only_nothing_seen_and_the_other_team_sees(backend) -> None:
    w, robots, goals, seeds = _games("test3", 2, 5)
    ctrls = [CONTROLLERS["kb-table"], CONTROLLERS["kb"]]
    blind = np.array([[True, False], [False, True]])
    out = play_matches(w, robots, goals, ctrls, np.array([0, 1]), np.array([1, 0]), 12,
                       seeds, record=True, record_inputs=True, backend=backend, blind=blind)
    x = out.record.inputs  # (G, T, 4, 150); robots 0, 2 red, 1, 3 green
    steps = out.results.steps
    for g, team in ((0, 0), (1, 1)):
        mine = x[g, :steps[g], team::2]
        theirs = x[g, :steps[g], 1 - team::2]
        assert np.all(mine == 1.0) and np.any(theirs < 1.0)
    # blind kb-table sees free space: behaviour 8, full speed, at every step
    cmd = out.record.commands
    assert np.all(cmd[0, :steps[0], 0::2] == 1.0)


def test_blind_games_agree_between_backends_and_blind_from_delays_blindness() -> None:
    w, robots, goals, seeds = _games("test2", 2, 6)
    nets = [initial_network(np.random.default_rng(i)) for i in range(2)]
    blind = np.array([[True, False], [True, True]])
    kw = dict(record=True, record_inputs=True, blind=blind, blind_from=3)
    fast = play_matches(w, robots, goals, nets, np.array([0, 1]), np.array([1, 0]), 8,
                        seeds, **kw)
    ref = play_matches(w, robots, goals, nets, np.array([0, 1]), np.array([1, 0]), 8,
                       seeds, backend="reference", **kw)
    np.testing.assert_allclose(fast.record.inputs, ref.record.inputs, rtol=0, atol=1e-9)
    np.testing.assert_allclose(fast.record.poses, ref.record.poses, rtol=0, atol=1e-9)
    x = fast.record.inputs
    assert np.any(x[0, :3, 0::2] < 1.0) and np.all(x[0, 3:8, 0::2] == 1.0)
    sighted = play_matches(w, robots, goals, nets, np.array([0, 1]), np.array([1, 0]), 8,
                           seeds, record=True, record_inputs=True)
    np.testing.assert_array_equal(sighted.record.inputs[:, :3], x[:, :3])  # same until 3


def test_blind_must_be_per_game_and_team() -> None:
    w, robots, goals, seeds = _games("test1", 1, 1)
    with pytest.raises(ValueError, match=r"blind must have shape \(1, 2\)"):
        play_matches(w, robots, goals, [CONTROLLERS["idle"]], np.array([0]), np.array([0]),
                     5, seeds, blind=np.array([True]))
    with pytest.raises(ValueError, match="blind_from"):
        play_matches(w, robots, goals, [CONTROLLERS["idle"]], np.array([0]), np.array([0]),
                     5, seeds, blind_from=-1)


def test_play_games_passes_blindness_through() -> None:
    w, robots, goals, seeds = _games("test3", 1, 2)
    p = random_placement(w, np.random.default_rng(2))
    nets = [initial_network(np.random.default_rng(i)) for i in range(2)]
    a = play_games(nets, w, p, np.array([0]), np.array([1]), 30, seeds)
    b = play_games(nets, w, p, np.array([0]), np.array([1]), 30, seeds,
                   blind=np.array([[True, True]]))
    c = play_matches(w, p.robots[None], p.goals[None], nets, np.array([0]), np.array([1]),
                     30, seeds, blind=np.array([[True, True]])).results
    assert np.array_equal(b.displacement, c.displacement)
    assert not np.array_equal(a.displacement, b.displacement)


def test_replaying_the_recorded_inputs_gives_the_recorded_commands() -> None:
    w, robots, goals, seeds = _games("test3", 3, 3)
    ctrls = [initial_network(np.random.default_rng(9)), CONTROLLERS["kb-table"],
             CONTROLLERS["kb"]]
    red, green = np.array([0, 1, 2]), np.array([1, 2, 0])
    out = play_matches(w, robots, goals, ctrls, red, green, 40, seeds, record=True,
                       record_inputs=True)
    again = replay_commands(ctrls, red, green, seeds, out.results.steps, 40,
                            out.record.inputs)
    np.testing.assert_array_equal(again, out.record.commands)


def test_controllers_that_ignore_their_sensors_have_zero_dependence() -> None:
    w, robots, goals, seeds = _games("test3", 4, 4)
    ctrls = [CONTROLLERS["random"], CONTROLLERS["kb-table"]]
    red, green = np.array([0, 1, 0, 1]), np.array([1, 0, 1, 0])
    focal = np.array([0, 1, 0, 1])  # random's team
    changed, total = sensor_dependence_counts(w, robots, goals, ctrls, red, green, 60, seeds,
                                              focal)
    assert changed == 0 and total > 0
    changed, total = sensor_dependence_counts(w, robots, goals, ctrls, red, green, 60, seeds,
                                              1 - focal)  # kb-table's team sees walls
    assert 0 < changed <= total


def test_changed_robot_steps_counts_clipped_differences_of_running_steps_only() -> None:
    a = np.zeros((1, 3, 4, 2))
    b = a.copy()
    a[0, 0, 0] = [2.0, 0.0]
    b[0, 0, 0] = [1.5, 0.0]  # both clip to 1: unchanged
    b[0, 1, 0] = [0.0, 0.3]  # changed
    b[0, 2, 0] = [0.0, 0.7]  # changed, but the game ran 2 steps only
    robots = np.array([[True, False, True, False]])
    assert changed_robot_steps(a, b, np.array([2]), robots) == (1, 4)


def test_the_probe_reading_the_tournaments_commands_equals_the_probe_that_plays_again():
    """probe_batch with the batch's results (the commands as played, record_commands)
    gives the same counts as playing the games again with recording, for every pair of
    an individual's games; the results carry the record's commands exactly."""
    import dataclasses

    from evbots.evolution.tournament import build_tournament
    from evbots.game.replay import probe_batch
    from evbots.game.types import GameBatch, play_batch

    w = load_world("train7")
    rng = np.random.default_rng(21)
    nets = [initial_network(rng) for _ in range(6)]
    tour = build_tournament(6, "random", np.random.default_rng(2))
    batch = GameBatch(world=w, placement=random_placement(w, np.random.default_rng(5)),
                      red_net=tour.red_net, green_net=tour.green_net,
                      seeds=np.arange(tour.n_games, dtype=np.uint64) + 7, max_steps=80)
    asked = dataclasses.replace(batch, record_commands=True)
    res = play_batch(play_games, nets, asked)
    plain = play_batch(play_games, nets, batch)
    assert plain.commands is None and res.commands.shape == (tour.n_games, 80, 4, 2)
    np.testing.assert_array_equal(res.steps, plain.steps)
    n = tour.n_games
    rec = play_matches(w, np.broadcast_to(batch.placement.robots, (n, 4, 3)),
                       np.broadcast_to(batch.placement.goals, (n, 2, 2)), nets,
                       batch.red_net, batch.green_net, 80, batch.seeds, record=True)
    np.testing.assert_array_equal(res.commands, rec.record.commands)
    seen = set()
    for b in range(6):
        games = np.array([2 * b, 2 * b + 1])
        focal = np.array([0, 1])
        again = probe_batch(nets, batch, games, focal)
        read = probe_batch(nets, batch, games, focal, results=res)
        assert read == again and again[1] > 0
        seen.add(again[0])
    assert len(seen) > 1  # the counts differ between individuals: the test can fail


def test_an_engine_that_drops_the_asked_commands_is_refused():
    import dataclasses

    from evbots.game.types import GameBatch, GameResultsError, play_batch

    w, robots, goals, seeds = _games("test3", 1, 1)
    batch = GameBatch(world=w, placement=random_placement(w, np.random.default_rng(1)),
                      red_net=np.array([0, 1]), green_net=np.array([1, 0]),
                      seeds=np.array([3, 4], dtype=np.uint64), max_steps=10,
                      record_commands=True)
    nets = [initial_network(np.random.default_rng(k)) for k in range(2)]

    def forgetful(*args, commands=False, **kw):
        return play_games(*args, **kw)

    with pytest.raises(GameResultsError, match="no commands"):
        play_batch(forgetful, nets, batch)
    res = play_batch(play_games, nets, batch)
    with pytest.raises(GameResultsError, match=r"commands must be \(2, T, 4, 2\)"):
        dataclasses.replace(res, commands=np.zeros((2, 10, 4)))
