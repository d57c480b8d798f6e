"""The environments per task (7.3.3, docs/tasks.md): a Gymnasium id per task, ``task=`` on
every environment, spaces of the task's inputs, the checkers, the engine's games."""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from pettingzoo.test import parallel_api_test

from evbots.controllers.registry import CONTROLLERS
from evbots.envs import (
    TASK_ENV_IDS,
    CaptureTheFlagEnv,
    CaptureTheFlagVectorEnv,
    parallel_env,
)
from evbots.envs.core import episode_placements
from evbots.envs.selfplay import SelfPlayEnv
from evbots.game.single import play_one
from evbots.game.stepper import Stepper
from evbots.game.types import GameOptions
from evbots.tasks import TASKS
from evbots.worlds import load_world

SOUND = GameOptions(task="sound")


def test_every_task_has_a_gymnasium_id_whose_spaces_hold_its_inputs():
    assert set(TASK_ENV_IDS) == set(TASKS)
    for name, (env_id, _) in TASK_ENV_IDS.items():
        e = gymnasium.make(env_id, world="train1", max_steps=10)
        assert isinstance(e.unwrapped, CaptureTheFlagEnv)
        r = TASKS[name].robots_per_team
        assert e.observation_space.shape == (r, TASKS[name].n_inputs())
        assert e.unwrapped._match.stepper.task.name == name
        v = gymnasium.make_vec(env_id, num_envs=3, world="train1", max_steps=10)
        assert isinstance(v, CaptureTheFlagVectorEnv)
        assert v.observation_space.shape == (3, r, TASKS[name].n_inputs())
    assert gymnasium.make("evbots/CaptureTheFlag-v0").unwrapped.opponent is CONTROLLERS["kb"]
    sound = gymnasium.make("evbots/HomingOnSound-v0").unwrapped
    assert sound.opponent is CONTROLLERS["sound-homer"]
    assert gymnasium.make("evbots/HomingOnSound-v0", opponent="kb").unwrapped.opponent \
        is CONTROLLERS["kb"]


def test_the_flocking_parallel_env_has_eight_agents_and_passes_parallel_api_test():
    e = parallel_env(world="train1", max_steps=30, task="flock")
    assert e.possible_agents == [f"{t}_{k}" for k in range(4) for t in ("red", "green")]
    assert e.observation_space("green_3").shape == (150,)
    assert e.state_space.shape == (4 * 8 + 5,)
    assert e.metadata["name"] == "evbots_competitive_flocking_v0"
    obs, _ = e.reset(seed=3)
    assert len(obs) == 8 and e.state().shape == (37,)
    parallel_api_test(e, num_cycles=40)


def test_the_flocking_env_gives_the_learner_its_four_robots_and_passes_check_env():
    e = gymnasium.make("evbots/CompetitiveFlocking-v0", world="train1", max_steps=30)
    assert e.unwrapped.opponent is CONTROLLERS["flocker"]
    assert e.observation_space.shape == (4, 150) and e.action_space.shape == (4, 2)
    check_env(e.unwrapped)
    v = gymnasium.make_vec("evbots/CompetitiveFlocking-v0", num_envs=2, world="train1",
                           max_steps=10)
    obs, _ = v.reset(seed=1)
    assert obs.shape == (2, 4, 150)
    obs, *_ = v.step(np.zeros((2, 4, 2)))
    assert obs.shape == (2, 4, 150)


def test_the_sound_parallel_env_passes_pettingzoos_parallel_api_test():
    e = parallel_env(world="train1", max_steps=30, task="sound")
    assert e.observation_space("red_0").shape == (154,)
    assert e.metadata["name"] == "evbots_homing_on_sound_v0"
    assert parallel_env().metadata["name"] == "evbots_capture_the_flag_v0"
    parallel_api_test(e, num_cycles=40)


def test_the_sound_env_passes_gymnasiums_env_checker():
    check_env(gymnasium.make("evbots/HomingOnSound-v0", world="train1", opponent="random",
                             max_steps=30).unwrapped)
    check_env(gymnasium.make("evbots/HomingOnSound-v0", world="train1", max_steps=30,
                             flat=True).unwrapped)


@pytest.mark.parametrize("team,seed", [("red", 2), ("green", 5)])
def test_a_sound_homer_learner_against_sound_homer_plays_the_engine_s_sound_game(team, seed):
    e = gymnasium.make("evbots/HomingOnSound-v0", world="test1", team=team).unwrapped
    obs, _ = e.reset(seed=seed)
    homer = CONTROLLERS["sound-homer"]
    assert obs[:, 150:].max() > 0.0  # the goals are heard
    poses = [e._match.stepper.poses[0].copy()]
    done = False
    while not done:
        action = np.stack([homer.act_reference(obs[i], np.zeros(0)) for i in range(2)])
        obs, r, term, trunc, info = e.step(action)
        done = term or trunc
        poses.append(e._match.stepper.poses[0].copy())
    game = play_one(load_world("test1"), homer, homer, seed=seed, options=SOUND)
    assert np.array_equal(np.stack(poses), game.record.poses[0])
    assert info["steps"] == game.steps and term == (game.winner >= 0)


def test_the_parallel_env_s_sound_observations_are_the_engine_s_sound_inputs():
    e = parallel_env(world="test1", max_steps=20, task="sound")
    obs, _ = e.reset(seed=4)
    first = np.stack([obs[a] for a in ("red_0", "green_0", "red_1", "green_1")])
    world = load_world("test1")
    stepper = Stepper(world, 20, options=SOUND)
    want = stepper.reset(episode_placements(world, [4]), [4])[0]
    assert np.array_equal(first, want)
    ctf, _ = parallel_env(world="test1", max_steps=20).reset(seed=4)
    assert np.array_equal(first[0, :150], ctf["red_0"])  # the video is Capture the Flag's
    assert (first[:, 150:] > 0.0).all() and (first[:, 150:] <= 1.0).all()


def test_task_and_options_agree_or_are_refused_naming_task():
    assert parallel_env(task="ctf").observation_space("red_0").shape == (150,)
    assert parallel_env(options=SOUND).observation_space("red_0").shape == (154,)
    assert parallel_env(options=SOUND, task="sound").task == "sound"
    assert SelfPlayEnv(num_games=2, task="sound").observation_space.shape == (154,)
    with pytest.raises(ValueError,
                       match="^task: unknown task 'flocking'; known: ctf, sound, forage"):
        parallel_env(task="flocking")
    with pytest.raises(ValueError, match="task: 'ctf' differs from options.task 'sound'"):
        CaptureTheFlagEnv(options=SOUND, task="ctf")


def test_an_opponent_that_cannot_play_the_task_is_refused_naming_the_opponent():
    with pytest.raises(ValueError,
                       match="opponent: sound-homer: takes 154 inputs, a robot has 150"):
        gymnasium.make("evbots/CaptureTheFlag-v0", opponent="sound-homer")
    assert CaptureTheFlagEnv(opponent="kb", task="sound").opponent is CONTROLLERS["kb"]


@pytest.mark.parametrize(("task", "gym_id", "n_in", "name", "opponent"), [
    ("forage", "evbots/CompetitiveForaging-v0", 180, "evbots_competitive_foraging_v0",
     "forager"),
    ("ctf-stall", "evbots/CaptureTheFlagStall-v0", 151, "evbots_capture_the_flag_stall_v0",
     "kb"),
    ("ctf-trail", "evbots/CaptureTheFlagTrail-v0", 154, "evbots_capture_the_flag_trail_v0",
     "kb"),
])
def test_the_task_envs_pass_pettingzoos_and_gymnasiums_checkers(task, gym_id, n_in, name,
                                                                 opponent):
    e = parallel_env(world="train1", max_steps=30, task=task)
    assert e.observation_space("red_0").shape == (n_in,)
    assert e.metadata["name"] == name
    parallel_api_test(e, num_cycles=40)
    g = gymnasium.make(gym_id, world="train1", max_steps=30)
    assert g.unwrapped.opponent is CONTROLLERS[opponent]  # the task's baseline
    assert g.observation_space.shape == (2, n_in)
    check_env(g.unwrapped)


def test_the_self_play_env_of_the_flocking_task_has_eight_agents_a_game():
    e = SelfPlayEnv(num_games=2, world="train1", max_steps=5, task="flock")
    obs, _ = e.reset(seed=2)
    assert e.num_agents == 16 and obs.shape == (16, 150)
    obs, rewards, dones, _ = e.step(np.zeros((16, 2)))
    assert obs.shape == (16, 150) and rewards.shape == (16,) and dones.shape == (16,)


def test_the_stall_env_observes_the_engines_stall_input():
    # full throttle for 30 steps: the observed stall input is the stepper's blocked flag
    p = parallel_env(world="test1", max_steps=30, task="ctf-stall")
    obs, _ = p.reset(seed=4)
    assert all(obs[a][150] == 0.0 for a in p.agents)
    stalled = 0.0
    for _ in range(29):
        if not p.agents:
            break
        obs, *_ = p.step({a: np.ones(2, dtype=np.float32) for a in p.agents})
        blocked = p._match.stepper.blocked[0]
        felt = [obs[a][150] for a in ("red_0", "green_0", "red_1", "green_1")]
        assert felt == blocked.astype(float).tolist()
        stalled = max(stalled, *felt)
    assert stalled == 1.0  # some robot drove into something
