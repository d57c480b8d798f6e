"""Many games at once as one Gymnasium ``VectorEnv`` on the batched engine (docs/rl.md).

``gymnasium.make_vec("evbots/CaptureTheFlag-v0", num_envs=80, opponent="kb")`` (after
``import evbots.envs``) or :class:`CaptureTheFlagVectorEnv` directly. Sub-environment g is
game g of one :class:`~evbots.envs.core.Match`: every step senses, runs the opponent
controller and moves all games in one compiled call each, so stepping 80 games costs about
one engine step, not 80 environment steps.

Spaces: observations ``(num_envs, 2, 150)``, actions ``(num_envs, 2, 2)`` (the learner's
two robots per game). **Autoreset** is Gymnasium's default next-step mode
(``metadata["autoreset_mode"]``): the step after a game terminated or was truncated
restarts it (its action is ignored; reward 0, not terminated) and returns its first
observation. Every game's seed (``infos["seed"]``) comes from ``self.np_random``, seeded by
``reset(seed=...)``; the placement and the game's own randomness follow from it exactly as
in the single environment.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from evbots.envs.core import (
    SEED_LIMIT,
    TEAMS,
    Match,
    check_actions,
    resolve_dtype,
    resolve_opponent,
    resolve_options,
    resolve_team,
    resolve_world,
    task_inputs,
)
from evbots.game.types import GameOptions
from evbots.worlds import World

__all__ = ["CaptureTheFlagVectorEnv", "MAX_ENVS"]

#: Upper bound on ``num_envs`` (bounds memory before allocating).
MAX_ENVS = 100_000


class CaptureTheFlagVectorEnv(VectorEnv):
    """``num_envs`` games; the learner drives one team in each against ``opponent``.

    Args:
        num_envs: games played at once.
        world, opponent, max_steps, shaping, options, backend, task: as
            :class:`~evbots.envs.gym_env.CaptureTheFlagEnv`.
        team: ``red``, ``green`` or ``alternate`` (game g red when g is even).
        dtype, flat: as :class:`~evbots.envs.gym_env.CaptureTheFlagEnv` (``flat``:
            observations ``(num_envs, 300)``, actions ``(num_envs, 4)``).
    """

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    def __init__(self, num_envs: int = 80, world: str | World = "test3", opponent: Any = "kb",
                 team: str = "red", max_steps: int = 400, shaping: float = 0.0,
                 options: GameOptions | None = None, backend: str = "fast",
                 render_mode: str | None = None, dtype: Any = np.float64,
                 flat: bool = False, task: str | None = None) -> None:
        if not (isinstance(num_envs, (int, np.integer)) and 1 <= num_envs <= MAX_ENVS):
            raise ValueError(f"num_envs: expected a whole number in [1, {MAX_ENVS}], got "
                             f"{num_envs!r}")
        if render_mode is not None:
            raise ValueError(f"render_mode: the vector environment does not render, got "
                             f"{render_mode!r} (render one game with CaptureTheFlagEnv)")
        if not isinstance(flat, bool):
            raise ValueError(f"flat: expected True or False, got {flat!r}")
        self.dtype = resolve_dtype(dtype)
        self.flat = flat
        self.num_envs = int(num_envs)
        self.world = resolve_world(world)
        self.team = resolve_team(team, allow_alternate=True)
        options = resolve_options(options, task)
        self.opponent = resolve_opponent(opponent, task_inputs(options))
        self.render_mode = None
        g = self.num_envs
        if self.team == "alternate":
            self.teams = np.arange(g) % 2
        else:
            self.teams = np.full(g, TEAMS.index(self.team))
        self._match = Match(self.world, g, max_steps, learner_team=self.teams,
                            opponent=self.opponent, options=options, backend=backend,
                            shaping=shaping)
        n_in = self._match.stepper.n_inputs
        r = self._match.stepper.n_robots // 2  # the learner's robots: 2, or the task's
        self._robots = r
        self._obs_shape = (g, r * n_in) if flat else (g, r, n_in)
        self._act_shape = (g, 2 * r) if flat else (g, r, 2)
        self.single_observation_space = spaces.Box(0.0, 1.0, self._obs_shape[1:], self.dtype)
        self.single_action_space = spaces.Box(-1.0, 1.0, self._act_shape[1:], self.dtype)
        self.observation_space = batch_space(self.single_observation_space, g)
        self.action_space = batch_space(self.single_action_space, g)
        self._rows = np.arange(g)
        self._autoreset = np.zeros(g, dtype=np.bool_)
        self._seeds = np.zeros(g, dtype=np.uint64)
        self._all = np.ones(g, dtype=np.bool_)
        self._started = False

    def _infos(self) -> dict[str, Any]:
        st = self._match.stepper
        return {"winner": st.winner.astype(np.int8), "_winner": self._all,
                "steps": st.steps.copy(), "_steps": self._all,
                "seed": self._seeds.copy(), "_seed": self._all}

    def reset(self, *, seed: int | None = None, options: dict | None = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start every game; ``infos["seed"]`` holds each game's seed.

        ``options={"seeds": [...]}`` gives every game's seed explicitly (``num_envs`` whole
        numbers; game g is then the single environment's ``reset(seed=seeds[g])``), for
        example to let several policies play the same placements; later restarts still
        draw from ``self.np_random``."""
        if seed is not None and not (isinstance(seed, (int, np.integer))
                                     and 0 <= seed < SEED_LIMIT):
            raise ValueError(f"seed: expected a whole number in [0, 2**63), got {seed!r}")
        super().reset(seed=seed)
        given = (options or {}).get("seeds")
        if given is not None:
            arr = np.asarray(given)
            if (arr.shape != (self.num_envs,) or not np.issubdtype(arr.dtype, np.integer)
                    or arr.min() < 0):
                raise ValueError(f"options['seeds']: expected {self.num_envs} whole numbers "
                                 f">= 0, got {given!r}")
            self._seeds[:] = arr
        else:
            self._seeds[:] = self.np_random.integers(SEED_LIMIT, size=self.num_envs)
        obs = self._match.reset(self._seeds.tolist())
        self._autoreset[:] = False
        self._started = True
        return self._observe(obs), self._infos()

    def _observe(self, obs: np.ndarray) -> np.ndarray:
        return self._match.learner_view(obs).reshape(self._obs_shape).astype(self.dtype,
                                                                              copy=False)

    def step(self, actions: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray,
                                          dict[str, Any]]:
        """One step of every game (autoreset: module docstring).

        Returns:
            observations ``(num_envs, 2, 150)``, the learner team's rewards, terminated
            (captured), truncated (time limit), infos (``winner`` -1 / 0 red / 1 green,
            ``steps``, ``seed``; arrays with Gymnasium's ``_key`` masks).
        """
        if not self._started:
            raise RuntimeError("step() before reset()")
        a = check_actions(actions, self._act_shape, "actions")
        a = a.reshape(self.num_envs, self._robots, 2)
        restart = self._autoreset
        obs, rewards, out = self._match.step(a)
        reward = rewards[self._rows, self.teams]
        terminated = out.ended & (out.winner >= 0)
        truncated = out.ended & (out.winner < 0)
        if restart.any():
            idx = np.flatnonzero(restart)
            seeds = self.np_random.integers(SEED_LIMIT, size=idx.size)
            self._seeds[idx] = seeds
            obs = self._match.reset(seeds.tolist(), games=idx)
            reward[idx] = 0.0
        self._autoreset = terminated | truncated
        return self._observe(obs), reward, terminated, truncated, self._infos()

    def close_extras(self, **kwargs: Any) -> None:
        """Nothing to release."""
