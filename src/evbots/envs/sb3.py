"""Stable-Baselines3's ``VecEnv`` over the self-play env: every robot of every game is one
of SB3's envs, so PPO trains one shared policy on both teams (docs/rl.md, "Self-play").

Needs the ``rl`` extra (``pip install 'evbots[rl]'``: torch, stable-baselines3).

SB3 refuses Gymnasium's ``VectorEnv`` and wants its own same-step autoreset: the step in
which a game ends returns the replacement game's first observation, with
``infos[i]["terminal_observation"]`` and ``infos[i]["TimeLimit.truncated"]`` for the ended
game's agents; :class:`~evbots.envs.selfplay.SelfPlayEnv` steps that way, so this adapter
only changes the containers.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from stable_baselines3.common.vec_env.base_vec_env import VecEnv

from evbots.envs.selfplay import SelfPlayEnv

__all__ = ["SelfPlayVecEnv"]


class SelfPlayVecEnv(VecEnv):
    """``4 * num_games`` SB3 envs, one per robot; ``kwargs`` go to
    :class:`~evbots.envs.selfplay.SelfPlayEnv` (or pass ``env``)."""

    def __init__(self, num_games: int = 64, env: SelfPlayEnv | None = None,
                 **kwargs: Any) -> None:
        self.env = env if env is not None else SelfPlayEnv(num_games=num_games, **kwargs)
        super().__init__(self.env.num_agents, self.env.observation_space,
                         self.env.action_space)
        self._actions: np.ndarray | None = None
        self._seed: int | None = None

    def reset(self) -> np.ndarray:
        obs, _ = self.env.reset(seed=self._seed)
        self._seed = None
        return obs

    def seed(self, seed: int | None = None) -> list[int | None]:
        """The next ``reset`` starts from ``seed`` (SB3's convention)."""
        self._seed = seed
        return [seed] * self.num_envs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.asarray(actions)

    def step_wait(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[dict[str, Any]]]:
        obs, rewards, dones, info = self.env.step(self._actions)
        infos: list[dict[str, Any]] = [{} for _ in range(self.num_envs)]
        for a in np.flatnonzero(dones):
            g = a // (self.env.num_agents // self.env.num_games)  # robots a game
            infos[a] = {"terminal_observation": info["final_observation"][a],
                        "TimeLimit.truncated": bool(info["truncated"][g]),
                        "winner": int(info["winner"][g]), "steps": int(info["steps"][g])}
        return obs, rewards, dones, infos

    def close(self) -> None:
        self.env.close()

    def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
        return [getattr(self.env, attr_name)] * len(list(self._get_indices(indices)))

    def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
        setattr(self.env, attr_name, value)

    def env_method(self, method_name: str, *method_args: Any, indices: Any = None,
                   **method_kwargs: Any) -> list[Any]:
        result = getattr(self.env, method_name)(*method_args, **method_kwargs)
        return [result] * len(list(self._get_indices(indices)))

    def env_is_wrapped(self, wrapper_class: type, indices: Any = None) -> list[bool]:
        return [False] * len(list(self._get_indices(indices)))
