"""Capture the Flag as standard environments for reinforcement learning (docs/rl.md).

* :func:`parallel_env` (PettingZoo ``ParallelEnv``, four agents ``red_0, green_0, red_1,
  green_1``) and :func:`env` (its AEC version by PettingZoo's ``parallel_to_aec``);
* ``gymnasium.make("evbots/CaptureTheFlag-v0", world=..., opponent="kb")``: the learner
  drives one team (:class:`CaptureTheFlagEnv`), and
  ``gymnasium.make_vec("evbots/CaptureTheFlag-v0", num_envs=80, ...)`` many games on the
  batched engine (:class:`CaptureTheFlagVectorEnv`).

Importing this package registers one Gymnasium id per task (:data:`TASK_ENV_IDS`,
docs/tasks.md): ``evbots/CaptureTheFlag-v0``, ``evbots/HomingOnSound-v0`` (7.3.3: the
same environment with ``task="sound"`` and the task's baseline ``sound-homer`` as the
default opponent; observations of 154 inputs) and ``evbots/CompetitiveForaging-v0``
(7.3.3: ``task="forage"``, the default opponent ``forager``; 180 inputs),
``evbots/CompetitiveFlocking-v0`` (``task="flock"``, ``flocker``) and
``evbots/CaptureTheFlagStall-v0`` (``task="ctf-stall"``, ``kb``: Capture the Flag with
the stall input, 151 inputs) and ``evbots/CaptureTheFlagTrail-v0`` (``task="ctf-trail"``,
``kb``: the stall input and a trail memory, 154 inputs); so does
``gymnasium.make("evbots.envs:evbots/CaptureTheFlag-v0")``, which imports it first. Every
environment also takes ``task=`` itself (``parallel_env(task="sound")``). All of them run
on the step API, :class:`evbots.game.stepper.Stepper`.
"""

from __future__ import annotations

import gymnasium

from evbots.envs.core import AGENTS
from evbots.envs.gym_env import CaptureTheFlagEnv
from evbots.envs.parallel import CaptureTheFlagParallelEnv, env, parallel_env
from evbots.envs.vector import CaptureTheFlagVectorEnv

__all__ = ["AGENTS", "ENV_ID", "TASK_ENV_IDS", "CaptureTheFlagEnv", "CaptureTheFlagParallelEnv",
           "CaptureTheFlagVectorEnv", "env", "parallel_env"]

#: The Gymnasium id of the single-team environment (Capture the Flag).
ENV_ID = "evbots/CaptureTheFlag-v0"
#: The Gymnasium id of each task (:data:`evbots.tasks.TASKS`) and its default arguments.
TASK_ENV_IDS: dict[str, tuple[str, dict[str, str]]] = {
    "ctf": (ENV_ID, {}),
    "sound": ("evbots/HomingOnSound-v0", {"task": "sound", "opponent": "sound-homer"}),
    "forage": ("evbots/CompetitiveForaging-v0", {"task": "forage", "opponent": "forager"}),
    "flock": ("evbots/CompetitiveFlocking-v0", {"task": "flock", "opponent": "flocker"}),
    "ctf-stall": ("evbots/CaptureTheFlagStall-v0", {"task": "ctf-stall", "opponent": "kb"}),
    "ctf-trail": ("evbots/CaptureTheFlagTrail-v0", {"task": "ctf-trail", "opponent": "kb"}),
}

for _id, _kwargs in TASK_ENV_IDS.values():
    if _id not in gymnasium.registry:
        gymnasium.register(
            id=_id,
            entry_point="evbots.envs.gym_env:CaptureTheFlagEnv",
            vector_entry_point="evbots.envs.vector:CaptureTheFlagVectorEnv",
            kwargs=_kwargs,
        )
