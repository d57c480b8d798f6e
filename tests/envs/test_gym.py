"""The Gymnasium environments: checker, the game they play, autoreset, determinism, errors."""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from kb_driver import KbFromOutside

import evbots.envs  # noqa: F401 - registers evbots/CaptureTheFlag-v0
from evbots.controllers.registry import CONTROLLERS
from evbots.envs import CaptureTheFlagEnv, CaptureTheFlagVectorEnv
from evbots.game.single import play_one
from evbots.game.types import GameOptions
from evbots.worlds import load_world


def test_gymnasiums_env_checker_passes():
    check_env(gymnasium.make("evbots/CaptureTheFlag-v0", world="train1", opponent="random",
                             max_steps=30).unwrapped)


def test_make_registers_the_single_and_the_vector_environment():
    e = gymnasium.make("evbots/CaptureTheFlag-v0", world="test3", opponent="kb")
    assert isinstance(e.unwrapped, CaptureTheFlagEnv)
    assert e.observation_space.shape == (2, 150) and e.action_space.shape == (2, 2)
    v = gymnasium.make_vec("evbots/CaptureTheFlag-v0", num_envs=3, world="train1")
    assert isinstance(v, CaptureTheFlagVectorEnv)
    assert v.observation_space.shape == (3, 2, 150) and v.action_space.shape == (3, 2, 2)
    e2 = gymnasium.make("evbots.envs:evbots/CaptureTheFlag-v0", opponent="idle")
    assert e2.unwrapped.opponent is CONTROLLERS["idle"]


@pytest.mark.parametrize("team,seed", [("red", 0), ("green", 7), ("green", 0)])
def test_a_kb_learner_against_kb_plays_the_game_of_evbots_play(team, seed):
    e = CaptureTheFlagEnv(world="test3", opponent="kb", team=team, max_steps=400)
    obs, info = e.reset(seed=seed)
    assert info == {"winner": None, "steps": 0, "team": team, "seed": seed}
    slots = (0, 2) if team == "red" else (1, 3)
    kb = KbFromOutside(seed, slots, 400)
    poses = [e._match.stepper.poses[0].copy()]
    total, t, done = 0.0, 0, False
    while not done:
        action = np.stack([kb.act(i, obs[i], t) for i in range(2)])
        obs, r, term, trunc, info = e.step(action)
        total += r
        done = term or trunc
        poses.append(e._match.stepper.poses[0].copy())
        t += 1
    game = play_one(load_world("test3"), CONTROLLERS["kb"], CONTROLLERS["kb"], seed=seed)
    assert np.array_equal(np.stack(poses), game.record.poses[0])
    assert info["steps"] == game.steps and term == (game.winner >= 0)
    mine = ("red", "green").index(team)
    assert total == (0.0 if game.winner < 0 else (1.0 if game.winner == mine else -1.0))
    assert info["winner"] == ("red", "green")[game.winner]
    with pytest.raises(RuntimeError, match="reset"):
        e.step(np.zeros((2, 2)))


def _run(e, seed, n_steps, rng):
    obs, info = e.reset(seed=seed)
    out = [(obs, info)]
    for _ in range(n_steps):
        step = e.step(rng.uniform(-1.1, 1.1, (2, 2)))
        out.append(step)
        if step[2] or step[3]:
            out.append(e.reset())
    return out


def test_same_seed_same_actions_give_identical_episodes_including_seedless_resets():
    opts = GameOptions(sensor_noise=0.1, motor_noise=0.05)
    runs = [_run(CaptureTheFlagEnv(world="train2", opponent="random", max_steps=25,
                                   shaping=1.0, options=opts), 5, 60, np.random.default_rng(3))
            for _ in range(2)]
    assert len(runs[0]) == len(runs[1]) == 63
    for x, y in zip(*runs, strict=True):
        assert len(x) == len(y)
        for a, b in zip(x, y, strict=True):
            assert np.array_equal(a, b) if isinstance(a, np.ndarray) else a == b


def test_bad_arguments_and_actions_raise_naming_the_argument():
    with pytest.raises(ValueError, match="opponent: unknown controller 'nobody'"):
        CaptureTheFlagEnv(opponent="nobody")
    with pytest.raises(ValueError, match="opponent: .*no such file"):
        CaptureTheFlagEnv(opponent="missing/run.evb")
    with pytest.raises(ValueError, match="world: nowhere"):
        CaptureTheFlagEnv(world="nowhere")
    with pytest.raises(ValueError, match="team: expected one of red, green"):
        CaptureTheFlagEnv(team="blue")
    e = CaptureTheFlagEnv(world="train1", opponent="kb", max_steps=10)
    e.reset(seed=1)
    before = e._match.stepper.poses.copy()
    with pytest.raises(ValueError, match=r"action: expected shape \(2, 2\)"):
        e.step(np.zeros(2))
    with pytest.raises(ValueError, match="action: NaN or infinite"):
        e.step(np.array([[0.1, np.nan], [0.0, 0.0]]))
    assert np.array_equal(e._match.stepper.poses, before)
    assert e._match.stepper.steps.tolist() == [0]


def test_the_vector_env_plays_each_game_as_the_single_env_with_its_seed_through_autoresets():
    n, steps = 3, 30
    v = CaptureTheFlagVectorEnv(num_envs=n, world="train1", opponent="kb", team="alternate",
                                max_steps=9, shaping=0.5)
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1.0, 1.0, (steps, n, 2, 2))
    obs, info = v.reset(seed=42)
    vec = [[(obs[g], int(info["seed"][g]))] for g in range(n)]
    for t in range(steps):
        obs, rew, term, trunc, info = v.step(actions[t])
        for g in range(n):
            vec[g].append((obs[g], float(rew[g]), bool(term[g]), bool(trunc[g]),
                           int(info["seed"][g])))
    for g in range(n):
        single = CaptureTheFlagEnv(world="train1", opponent="kb", max_steps=9, shaping=0.5,
                                   team=("red", "green")[g % 2])
        o, _ = single.reset(seed=vec[g][0][1])
        assert np.array_equal(o, vec[g][0][0])
        restart = False
        for t in range(steps):
            o_v, r_v, te_v, tr_v, s_v = vec[g][t + 1]
            if restart:
                o, _ = single.reset(seed=s_v)
                assert (r_v, te_v, tr_v) == (0.0, False, False)
                restart = False
            else:
                o, r, te, tr, _ = single.step(actions[t, g])
                assert (r, te, tr) == (r_v, te_v, tr_v)
                restart = te or tr
            assert np.array_equal(o, o_v), (g, t)
    for g in range(n):
        assert sum(x[2] or x[3] for x in vec[g][1:]) >= 3, "games ended and were restarted"


def test_the_vector_env_is_deterministic_and_refuses_bad_actions():
    def run():
        v = CaptureTheFlagVectorEnv(num_envs=4, world="train2", opponent="random", max_steps=7)
        rng = np.random.default_rng(1)
        out = [v.reset(seed=9)[0]]
        for _ in range(15):
            o, r, te, tr, info = v.step(rng.uniform(-1, 1, (4, 2, 2)))
            out += [o, r, te, tr, info["steps"], info["seed"], info["winner"]]
        return v, out

    v, a = run()
    _, b = run()
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    with pytest.raises(ValueError, match=r"actions: expected shape \(4, 2, 2\)"):
        v.step(np.zeros((3, 2, 2)))
    bad = np.zeros((4, 2, 2))
    bad[2, 1, 1] = np.inf
    with pytest.raises(ValueError, match="actions: NaN or infinite"):
        v.step(bad)
    with pytest.raises(ValueError, match="num_envs"):
        CaptureTheFlagVectorEnv(num_envs=0)
    with pytest.raises(ValueError, match="team"):
        CaptureTheFlagVectorEnv(num_envs=2, team="both")
