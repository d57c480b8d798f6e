"""float32 and flat options of the one-team environments (docs/rl.md, "Options"): the same
games as the float64, 2-D default, only the dtype and the shape differ; SB3's checker takes
them without the float64 and 2-D warnings."""

from __future__ import annotations

import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from evbots.envs import ENV_ID, CaptureTheFlagVectorEnv


def _episode(env, steps=40):
    obs, _ = env.reset(seed=9)
    seen, rewards = [obs], []
    for t in range(steps):
        # commands exact in float32, so both envs play the same game
        a = np.full(env.action_space.shape, 0.5 - t / 64, dtype=env.action_space.dtype)
        obs, r, *_ = env.step(a)
        seen.append(obs)
        rewards.append(r)
    return np.stack(seen), np.array(rewards)


@pytest.mark.parametrize("dtype", ["float32", np.float32])
def test_float32_flat_env_plays_the_default_env_game(dtype):
    base = gymnasium.make(ENV_ID, opponent="kb", shaping=1.0).unwrapped
    small = gymnasium.make(ENV_ID, opponent="kb", shaping=1.0, dtype=dtype, flat=True).unwrapped
    assert small.observation_space.shape == (300,) and small.observation_space.dtype == np.float32
    assert small.action_space.shape == (4,) and small.action_space.dtype == np.float32
    obs64, rew64 = _episode(base)
    obs32, rew32 = _episode(small)
    assert obs32.dtype == np.float32
    np.testing.assert_array_equal(obs32, obs64.reshape(len(obs64), 300).astype(np.float32))
    np.testing.assert_array_equal(rew32, rew64)


def test_float32_flat_env_passes_gymnasium_and_sb3_checkers_without_warnings():
    env = gymnasium.make(ENV_ID, opponent="kb", dtype="float32", flat=True)
    check_env(env.unwrapped)
    sb3 = pytest.importorskip("stable_baselines3.common.env_checker")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        sb3.check_env(env.unwrapped, warn=True)
    messages = [str(w.message) for w in caught]
    assert not [m for m in messages if "float64" in m or "2D" in m or "dim" in m.lower()], messages


def test_vector_env_float32_flat_matches_its_default():
    a = CaptureTheFlagVectorEnv(num_envs=6, opponent="kb", max_steps=30)
    b = CaptureTheFlagVectorEnv(num_envs=6, opponent="kb", max_steps=30, dtype="float32",
                                flat=True)
    oa, _ = a.reset(seed=2)
    ob, _ = b.reset(seed=2)
    assert ob.shape == (6, 300) and ob.dtype == np.float32
    np.testing.assert_array_equal(ob, oa.reshape(6, 300).astype(np.float32))
    for t in range(35):
        act = np.full((6, 2, 2), 0.75 - t / 32)
        oa, ra, *_ = a.step(act)
        ob, rb, *_ = b.step(act.reshape(6, 4).astype(np.float32))
        np.testing.assert_array_equal(ob, oa.reshape(6, 300).astype(np.float32))
        np.testing.assert_array_equal(rb, ra)


def test_bad_dtype_and_flat_name_the_argument():
    with pytest.raises(ValueError, match="dtype"):
        gymnasium.make(ENV_ID, dtype="int8")
    with pytest.raises(ValueError, match="flat"):
        CaptureTheFlagVectorEnv(num_envs=2, flat="yes")
