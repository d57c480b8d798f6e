"""Subprocess vectorisation works with every start method, after the parent has stepped an
env (its thread pool started): Gymnasium's ``AsyncVectorEnv``, SuperSuit's
``concat_vec_envs`` and SB3's ``SubprocVecEnv`` give the games of the same envs stepped in
the parent (docs/rl.md, "Sharing the machine").

Each check runs in a fresh interpreter, as a training script would: the parent is then a
process that did nothing but import evbots and step an env, whatever the test runner's
own process holds (its threads, its signal handlers, other tests' pools)."""

from __future__ import annotations

import functools
import subprocess
import sys

import gymnasium
import numpy as np
import pytest

from evbots.envs import ENV_ID, CaptureTheFlagVectorEnv, parallel_env

# "evbots.envs:" imports the package (and so registers the id) in a spawned child too.
MAKE = functools.partial(gymnasium.make, f"evbots.envs:{ENV_ID}", world="test3", opponent="kb",
                         max_steps=60)


def _step_in_parent() -> None:
    """Start the engine's thread pool in this process, as a script that trained first would."""
    env = CaptureTheFlagVectorEnv(num_envs=8, world="test3", opponent="kb", max_steps=60)
    env.reset(seed=0)
    for _ in range(5):
        env.step(np.full((8, 2, 2), 0.5))
    env.close()


def _play(vec, steps: int = 25) -> np.ndarray:
    obs, _ = vec.reset(seed=[11, 12])
    seen = [obs]
    for t in range(steps):
        obs, *_ = vec.step(np.full((2, 2, 2), 0.3 + 0.02 * t))
        seen.append(obs)
    vec.close()
    return np.stack(seen)


def check_async(context):
    _step_in_parent()
    sync = _play(gymnasium.vector.SyncVectorEnv([MAKE, MAKE]))
    ours = _play(gymnasium.vector.AsyncVectorEnv([MAKE, MAKE], context=context))
    np.testing.assert_array_equal(ours, sync)


def check_sb3(start_method):
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

    _step_in_parent()

    def play(vec):
        vec.seed(5)
        seen = [vec.reset()]
        for t in range(20):
            obs, *_ = vec.step(np.full((2, 2, 2), 0.4 - 0.03 * t))
            seen.append(obs)
        vec.close()
        return np.stack(seen)

    dummy = play(DummyVecEnv([MAKE, MAKE]))
    sub = play(SubprocVecEnv([MAKE, MAKE], start_method=start_method))
    np.testing.assert_array_equal(sub, dummy)


def check_supersuit():
    import supersuit as ss

    _step_in_parent()
    base = ss.pettingzoo_env_to_vec_env_v1(parallel_env(world="test3", max_steps=60))
    vec = ss.concat_vec_envs_v1(base, 2, num_cpus=2, base_class="gymnasium")
    obs, _ = vec.reset(seed=3)
    assert obs.shape[0] == 2 * 4                      # 2 games x 4 robots
    rewards = []
    for _ in range(70):                               # past the 60-step limit: autoreset
        obs, rew, term, trunc, _ = vec.step(np.full((8, 2), 0.8))
        rewards.append(rew)
    vec.close()
    assert np.isfinite(np.stack(rewards)).all()
    assert obs.shape[0] == 8


def _in_fresh_process(check: str, *args) -> None:
    code = (f"import importlib.util as u; s = u.spec_from_file_location('p', {__file__!r}); "
            f"m = u.module_from_spec(s); s.loader.exec_module(m); m.{check}(*{args!r})")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=600)
    assert run.returncode == 0, run.stderr[-3000:]


@pytest.mark.parametrize("context", [None, "fork", "spawn", "forkserver"])
def test_async_vector_env_equals_sync_with_every_start_method(context):
    _in_fresh_process("check_async", context)


@pytest.mark.parametrize("start_method", ["fork", "forkserver", "spawn"])
def test_sb3_subproc_vec_env_equals_dummy_vec_env(start_method):
    pytest.importorskip("stable_baselines3")
    _in_fresh_process("check_sb3", start_method)


def test_supersuit_concat_vec_envs_on_two_cpus_steps_the_pettingzoo_env():
    pytest.importorskip("supersuit")
    _in_fresh_process("check_supersuit")
