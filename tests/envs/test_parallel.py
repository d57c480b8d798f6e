"""The PettingZoo environment: API tests, the game it plays, rewards, seeds, bad actions."""

from __future__ import annotations

import numpy as np
import pytest
from kb_driver import KbFromOutside
from pettingzoo.test import api_test, parallel_api_test

from evbots.controllers.registry import CONTROLLERS
from evbots.envs import AGENTS, env, parallel_env
from evbots.evolution.fitness import mode1_fitness
from evbots.game.single import play_one
from evbots.worlds import load_world


def test_the_parallel_env_passes_pettingzoos_parallel_api_test():
    parallel_api_test(parallel_env(world="train1", max_steps=30), num_cycles=40)


def test_the_aec_version_passes_pettingzoos_api_test():
    e = env(world="train1", max_steps=20)
    api_test(e, num_cycles=100)
    assert e.possible_agents == list(AGENTS)


def test_spaces_are_the_team_view_inputs_and_two_wheel_commands():
    e = parallel_env()
    assert e.possible_agents == ["red_0", "green_0", "red_1", "green_1"]
    for a in e.possible_agents:
        ob, ac = e.observation_space(a), e.action_space(a)
        assert ob.shape == (150,) and ob.dtype == np.float64
        assert ob.low.min() == 0.0 and ob.high.max() == 1.0
        assert ac.shape == (2,) and ac.low.min() == -1.0 and ac.high.max() == 1.0


@pytest.mark.parametrize("seed,winner,steps", [(0, "red", 8), (7, "green", 9)])
def test_four_kb_agents_play_the_game_of_evbots_play_and_the_winners_get_plus_one(
        seed, winner, steps):
    e = parallel_env(world="test3", max_steps=400)
    obs, infos = e.reset(seed=seed)
    assert infos["red_0"] == {"winner": None, "steps": 0, "seed": seed, "team": "red"}
    kb = KbFromOutside(seed, (0, 1, 2, 3), 400)
    total = dict.fromkeys(AGENTS, 0.0)
    poses = [e._match.stepper.poses[0].copy()]
    t = 0
    while e.agents:
        actions = {a: kb.act(k, obs[a], t) for k, a in enumerate(AGENTS)}
        obs, rew, term, trunc, infos = e.step(actions)
        for a in rew:
            total[a] += rew[a]
        poses.append(e._match.stepper.poses[0].copy())
        t += 1
    game = play_one(load_world("test3"), CONTROLLERS["kb"], CONTROLLERS["kb"], seed=seed,
                    max_steps=400)
    assert (game.winner, game.steps) == (("red", "green").index(winner), steps)
    assert np.array_equal(np.stack(poses), game.record.poses[0])
    assert all(term.values()) and not any(trunc.values())
    assert infos["green_1"]["winner"] == winner and infos["green_1"]["steps"] == steps
    for a in AGENTS:
        assert total[a] == (1.0 if a.startswith(winner) else -1.0)
    assert e.agents == []
    with pytest.raises(RuntimeError, match="reset"):
        e.step({})


def test_the_time_limit_truncates_with_zero_reward():
    e = parallel_env(world="test3", max_steps=5)
    e.reset(seed=3)
    for _ in range(5):
        _, rew, term, trunc, infos = e.step({a: np.zeros(2) for a in e.agents})
        assert set(rew.values()) == {0.0}
    assert all(trunc.values()) and not any(term.values())
    assert infos["red_0"]["winner"] is None and infos["red_0"]["steps"] == 5


def _episode(e, seed, actions_rng):
    out = []
    obs, infos = e.reset(seed=seed)
    out.append((obs, infos))
    while e.agents:
        acts = {a: actions_rng.uniform(-1.2, 1.2, 2) for a in e.agents}
        out.append(e.step(acts))
    return out


def test_same_seed_same_actions_give_identical_whole_episodes_and_seedless_resets_follow():
    from evbots.game.types import GameOptions

    opts = GameOptions(sensor_noise=0.1, motor_noise=0.1)
    a = parallel_env(world="train3", max_steps=40, shaping=1.0, options=opts)
    b = parallel_env(world="train3", max_steps=40, shaping=1.0, options=opts)
    ep_a = _episode(a, 11, np.random.default_rng(1)) + _episode(a, None, np.random.default_rng(2))
    ep_b = _episode(b, 11, np.random.default_rng(1)) + _episode(b, None, np.random.default_rng(2))
    assert len(ep_a) == len(ep_b) == 82
    for x, y in zip(ep_a, ep_b, strict=True):
        for dx, dy in zip(x, y, strict=True):
            assert dx.keys() == dy.keys()
            for k in dx:
                assert np.array_equal(dx[k], dy[k]) if isinstance(dx[k], np.ndarray) \
                    else dx[k] == dy[k]
    other = parallel_env(world="train3", max_steps=40, options=opts)
    first = other.reset(seed=12)[0]["red_0"]
    assert not np.array_equal(first, ep_a[0][0]["red_0"]), "another seed, another game"


def test_shaped_rewards_add_up_to_the_mode1_fitness_gain_of_each_team():
    e = parallel_env(world="train2", max_steps=30, shaping=0.5)
    e.reset(seed=4)
    total = dict.fromkeys(AGENTS, 0.0)
    while e.agents:
        # Red drives straight on (and past the command range); green stays put.
        acts = {a: np.array([1.3, 1.3]) if a.startswith("red") else np.zeros(2)
                for a in e.agents}
        _, rew, _, _, _ = e.step(acts)
        for a in rew:
            total[a] += rew[a]
    res = e._match.stepper.results()
    d = e.world.greatest_dimension / 2
    for k, team in enumerate(("red", "green")):
        f1 = mode1_fitness(np.repeat(res.displacement[:, k:k + 1], 2, axis=1),
                           np.repeat(res.immobilised[:, k:k + 1], 2, axis=1),
                           np.repeat(res.out_of_range[:, k:k + 1], 2, axis=1), d)[0]
        outcome = 0.0 if res.winner[0] < 0 else (1.0 if res.winner[0] == k else -1.0)
        assert total[f"{team}_0"] == pytest.approx(outcome + 0.5 * (f1 + 1.0), abs=1e-12)
        assert total[f"{team}_0"] == total[f"{team}_1"]
    assert res.out_of_range[0, 0] == 1.0 and res.displacement[0, 1] == 0.0
    assert total["green_0"] == 0.0, "a team that never moves earns no shaped reward"


def test_a_nan_action_is_refused_naming_the_agent_and_never_changes_the_game():
    e = parallel_env(world="train1", max_steps=10)
    ref = parallel_env(world="train1", max_steps=10)
    obs, _ = e.reset(seed=2)
    ref.reset(seed=2)
    good = {a: np.array([0.5, 0.4]) for a in AGENTS}
    bad = {**good, "green_1": np.array([np.nan, 0.0])}
    with pytest.raises(ValueError, match="action of green_1: NaN or infinite"):
        e.step(bad)
    with pytest.raises(ValueError, match=r"action of red_0: expected shape \(2,\)"):
        e.step({**good, "red_0": np.zeros(3)})
    with pytest.raises(ValueError, match="no action for green_0"):
        e.step({a: v for a, v in good.items() if a != "green_0"})
    with pytest.raises(ValueError, match="'blue_0' is not a live agent"):
        e.step({**good, "blue_0": np.zeros(2)})
    for _ in range(3):
        x = e.step(good)
        y = ref.step(good)
        assert all(np.array_equal(x[0][a], y[0][a]) for a in AGENTS)
    assert np.array_equal(e._match.stepper.poses, ref._match.stepper.poses)


def test_bad_arguments_name_the_argument():
    with pytest.raises(ValueError, match="world: nowhere: no built-in world"):
        parallel_env(world="nowhere")
    with pytest.raises(ValueError, match="render_mode"):
        parallel_env(render_mode="ansi")
    with pytest.raises(ValueError, match="max_steps"):
        parallel_env(max_steps=0)
    with pytest.raises(ValueError, match="shaping"):
        parallel_env(shaping=float("nan"))
    with pytest.raises(ValueError, match="seed"):
        parallel_env().reset(seed=-1)


def test_rgb_frames_show_walls_goals_and_robots_where_they_are():
    e = parallel_env(world="test3", render_mode="rgb_array")
    e.reset(seed=0)
    frame = e.render()
    w = e.world
    assert frame.shape == (3 * 144, 3 * 144, 3) and frame.dtype == np.uint8
    st = e._match.stepper

    def pixel(x, y):
        return tuple(frame[int((w.height - y) * 3), int(x * 3)])

    assert pixel(0.5, 0.5) == (68, 68, 68), "the enclosing wall"
    assert pixel(*st.goals[0, 0]) == (255, 152, 150)
    assert pixel(*st.goals[0, 1]) == (152, 223, 138)
    for k in range(4):
        x, y, h = st.poses[0, k]
        # A point on the robot away from its heading tick.
        px = pixel(x - 2.0 * np.cos(h), y - 2.0 * np.sin(h))
        assert px == ((214, 39, 40), (44, 160, 44))[k % 2]
    e.step({a: np.ones(2) for a in AGENTS})
    assert not np.array_equal(e.render(), frame)
    assert parallel_env().render() is None
