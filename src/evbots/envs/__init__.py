"""Capture the Flag as standard environments for reinforcement learning (docs/rl.md).

* :func:`parallel_env` (PettingZoo ``ParallelEnv``, four agents ``red_0, green_0, red_1,
  green_1``) and :func:`env` (its AEC version by PettingZoo's ``parallel_to_aec``);
* ``gymnasium.make("evbots/CaptureTheFlag-v0", world=..., opponent="kb")``: the learner
  drives one team (:class:`CaptureTheFlagEnv`), and
  ``gymnasium.make_vec("evbots/CaptureTheFlag-v0", num_envs=80, ...)`` many games on the
  batched engine (:class:`CaptureTheFlagVectorEnv`).

Importing this package registers ``evbots/CaptureTheFlag-v0`` with Gymnasium; so does
``gymnasium.make("evbots.envs:evbots/CaptureTheFlag-v0")``, which imports it first. All
of them run on the step API, :class:`evbots.game.stepper.Stepper`.
"""

from __future__ import annotations

import gymnasium

from evbots.envs.core import AGENTS
from evbots.envs.gym_env import CaptureTheFlagEnv
from evbots.envs.parallel import CaptureTheFlagParallelEnv, env, parallel_env
from evbots.envs.vector import CaptureTheFlagVectorEnv

__all__ = ["AGENTS", "ENV_ID", "CaptureTheFlagEnv", "CaptureTheFlagParallelEnv",
           "CaptureTheFlagVectorEnv", "env", "parallel_env"]

#: The Gymnasium id of the single-team environment.
ENV_ID = "evbots/CaptureTheFlag-v0"

if ENV_ID not in gymnasium.registry:
    gymnasium.register(
        id=ENV_ID,
        entry_point="evbots.envs.gym_env:CaptureTheFlagEnv",
        vector_entry_point="evbots.envs.vector:CaptureTheFlagVectorEnv",
    )
