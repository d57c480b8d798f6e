"""The self-play env (docs/rl.md, "Self-play"): G games x 4 agents in one call, each game
the PettingZoo env's game with the same seed and actions, same-step autoreset with the
final observation kept, rewards per team, reproducible from the reset seed."""

from __future__ import annotations

import numpy as np
import pytest
from kb_driver import KbFromOutside

from evbots.envs import parallel_env
from evbots.envs.core import STATE_SIZE
from evbots.envs.selfplay import SelfPlayEnv

AGENT_ORDER = ["red_0", "green_0", "red_1", "green_1"]


def _actions(t: int, n: int) -> np.ndarray:
    k = np.arange(n)
    return np.stack([np.cos(0.3 * t + k), np.sin(0.2 * t + 0.5 * k)], axis=1)


def test_every_game_is_the_pettingzoo_game_of_its_seed_through_autoresets():
    env = SelfPlayEnv(num_games=3, world="test3", max_steps=25, dtype="float64")
    obs, info = env.reset(seed=42)
    singles = []
    for g in range(3):
        p = parallel_env(world="test3", max_steps=25)
        o, _ = p.reset(seed=int(info["seed"][g]))
        np.testing.assert_array_equal(obs[4 * g:4 * g + 4], np.stack([o[a] for a in AGENT_ORDER]))
        singles.append(p)
    restarts = 0
    for t in range(60):
        act = _actions(t, 12)
        obs, rew, done, info = env.step(act)
        for g, p in enumerate(singles):
            o, r, term, trunc, _ = p.step({a: act[4 * g + i] for i, a in enumerate(AGENT_ORDER)})
            np.testing.assert_array_equal(info["final_observation"][4 * g:4 * g + 4],
                                          np.stack([o[a] for a in AGENT_ORDER]))
            np.testing.assert_array_equal(rew[4 * g:4 * g + 4], [r[a] for a in AGENT_ORDER])
            ended = term["red_0"] or trunc["red_0"]
            assert done[4 * g] == ended and info["truncated"][g] == trunc["red_0"]
            if ended:
                restarts += 1
                o, _ = p.reset(seed=int(info["seed"][g]))
                np.testing.assert_array_equal(obs[4 * g:4 * g + 4],
                                              np.stack([o[a] for a in AGENT_ORDER]))
    assert restarts >= 6                                   # 25-step games, 60 steps


def test_a_capture_pays_the_teams_and_the_same_seed_replays_the_run():
    def run(seed):
        env = SelfPlayEnv(num_games=8, world="test3", max_steps=200, dtype="float64")
        obs, info = env.reset(seed=seed)
        drivers = [KbFromOutside(int(s), (0, 2), 200) for s in info["seed"]]
        t_game = np.zeros(8, dtype=int)
        out, wins = [obs], []
        for _ in range(250):
            # kb drives red from outside, green stands still: red captures
            act = np.zeros((32, 2))
            for g in range(8):
                for i, r in enumerate((0, 2)):
                    act[4 * g + r] = drivers[g].act(i, obs[4 * g + r], t_game[g])
            obs, rew, done, info = env.step(act)
            t_game += 1
            out.append(obs)
            for g in np.flatnonzero(info["terminated"]):
                wins.append(int(info["winner"][g]))
                red_won = info["winner"][g] == 0
                np.testing.assert_array_equal(rew[4 * g:4 * g + 4],
                                              [1, -1, 1, -1] if red_won else [-1, 1, -1, 1])
            for g in np.flatnonzero(done[::4]):
                drivers[g] = KbFromOutside(int(info["seed"][g]), (0, 2), 200)
                t_game[g] = 0
            assert not rew[np.repeat(~info["terminated"], 4)].any()
        return np.stack(out), wins

    a, wins = run(3)
    b, _ = run(3)
    np.testing.assert_array_equal(a, b)
    assert a.shape == (251, 32, 150)
    assert len(wins) >= 8 and wins.count(0) >= 6


def test_state_is_per_game_and_arguments_are_bounded():
    env = SelfPlayEnv(num_games=5)
    env.reset(seed=0)
    s = env.state()
    assert s.shape == (5, STATE_SIZE) and s.dtype == np.float32
    assert env.state_space.contains(s[0])
    with pytest.raises(ValueError, match="num_games"):
        SelfPlayEnv(num_games=10**9)
    with pytest.raises(ValueError, match="actions"):
        env.step(np.zeros((19, 2)))
    with pytest.raises(RuntimeError, match="before reset"):
        SelfPlayEnv(num_games=1).step(np.zeros((4, 2)))
