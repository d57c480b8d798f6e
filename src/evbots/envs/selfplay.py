"""Self-play at scale: G games x 4 robots stepped in one call, same-step autoreset.

Every robot of every game is an agent driven from outside (one shared policy plays both
teams, as in the dissertation's one population, 5.3.3): agent ``4 g + r`` is robot ``r``
of game ``g`` in the move order red0, green0, red1, green1 (docs/rl.md, "Self-play").
Each agent observes its own 150 team-view inputs (a green robot sees the colours swapped,
so one policy plays either side) and acts with its two wheel commands.

**Same-step autoreset** (the convention of SB3's ``VecEnv`` and of VMAS): the step in which
a game ends returns, for its four agents, ``done`` and the first observation of the game
that replaces it; the last observation of the ended game is in
``infos["final_observation"]``. The replacement's seed is drawn from the env's own
generator, so a run is reproducible from ``reset(seed=...)``.

Rewards are per agent: the team's outcome (+1 capture, -1 captured, 0 draw) plus, with
``shaping=w``, ``w`` times the change of the team's mode-1 fitness (eq 5.2-5.3), as in the
other environments. :meth:`SelfPlayEnv.state` is the global state of every game for
centralised critics.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces

from evbots.envs.core import (
    SEED_LIMIT,
    Match,
    check_actions,
    global_state,
    resolve_dtype,
    resolve_options,
    resolve_world,
    state_space,
)
from evbots.game.types import GameOptions
from evbots.worlds import World

__all__ = ["MAX_GAMES", "SelfPlayEnv"]

#: Bound on the number of games (4 agents each), checked before anything is allocated.
MAX_GAMES = 65536
#: Team (0 red, 1 green) of each robot in the move order.
ROBOT_TEAM = np.array([0, 1, 0, 1])


class SelfPlayEnv:
    """``num_games`` games of self-play, ``4 * num_games`` agents (module docstring).

    Args:
        num_games: G.
        world, max_steps, shaping, options, backend, dtype, task: as
            :func:`evbots.envs.parallel_env` (``dtype`` default float32 here: what
            learners use).
    """

    def __init__(self, num_games: int = 64, world: str | World = "test3", max_steps: int = 400,
                 shaping: float = 0.0, options: GameOptions | None = None,
                 backend: str = "fast", dtype: Any = np.float32,
                 task: str | None = None) -> None:
        if not (isinstance(num_games, (int, np.integer)) and 1 <= num_games <= MAX_GAMES):
            raise ValueError(f"num_games: expected a whole number in [1, {MAX_GAMES}], got "
                             f"{num_games!r}")
        self.dtype = resolve_dtype(dtype)
        self.world = resolve_world(world)
        self.num_games = int(num_games)
        self._match = Match(self.world, self.num_games, max_steps,
                            options=resolve_options(options, task), backend=backend,
                            shaping=shaping)
        n = self._n = self._match.stepper.n_robots  # 4, or the task's (docs/tasks.md)
        self.num_agents = n * self.num_games
        self.max_steps = self._match.max_steps
        n_in = self._match.stepper.n_inputs
        self.observation_space = spaces.Box(0.0, 1.0, (n_in,), self.dtype)
        self.action_space = spaces.Box(-1.0, 1.0, (2,), self.dtype)
        self.state_space = state_space(self.dtype, n)
        self.seeds = np.zeros(self.num_games, dtype=np.uint64)
        self._team = np.tile(np.arange(n) % 2, self.num_games)
        self._game = np.repeat(np.arange(self.num_games), n)
        self._rng: np.random.Generator | None = None
        self.render_mode = None

    def _observe(self, obs: np.ndarray) -> np.ndarray:
        return obs.reshape(self.num_agents, -1).astype(self.dtype)

    def reset(self, seed: int | None = None) -> tuple[np.ndarray, dict[str, Any]]:
        """Start every game; observations ``(4 G, 150)``, infos (``seed`` per game)."""
        if seed is not None and not (isinstance(seed, (int, np.integer))
                                     and 0 <= seed < SEED_LIMIT):
            raise ValueError(f"seed: expected a whole number in [0, 2**63), got {seed!r}")
        self._rng = np.random.default_rng(seed)
        self.seeds[:] = self._rng.integers(SEED_LIMIT, size=self.num_games)
        obs = self._match.reset(self.seeds.tolist())
        return self._observe(obs), {"seed": self.seeds.copy()}

    def step(self, actions: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        """One step of every game; ``actions (4 G, 2)``.

        Returns:
            observations ``(4 G, 150)`` (of the replacement game where a game ended),
            rewards ``(4 G,)``, dones ``(4 G,)``, infos per game: ``terminated``
            (captured), ``truncated`` (time limit), ``winner`` (-1, 0 red, 1 green),
            ``steps`` (of the ended game where done), ``seed`` (of the game now playing),
            and ``final_observation`` ``(4 G, 150)`` (the ended games' last observation;
            equal to the observation elsewhere).
        """
        if self._rng is None:
            raise RuntimeError("step() before reset()")
        a = check_actions(actions, (self.num_agents, 2), "actions")
        obs, rewards, out = self._match.step(a.reshape(self.num_games, self._n, 2))
        final = self._observe(obs)
        reward = rewards[self._game, self._team]
        terminated = out.ended & (out.winner >= 0)
        truncated = out.ended & (out.winner < 0)
        winner, steps = out.winner.copy(), out.steps.copy()
        next_obs = final
        if out.ended.any():
            idx = np.flatnonzero(out.ended)
            seeds = self._rng.integers(SEED_LIMIT, size=idx.size)
            self.seeds[idx] = seeds
            next_obs = self._observe(self._match.reset(seeds.tolist(), games=idx))
        done = np.repeat(out.ended, self._n)
        infos = {"terminated": terminated, "truncated": truncated, "winner": winner,
                 "steps": steps, "seed": self.seeds.copy(), "final_observation": final}
        return next_obs, reward.astype(self.dtype), done, infos

    def state(self) -> np.ndarray:
        """The global state of every game, ``(G, 21)`` (docs/rl.md, "PettingZoo
        conventions"); agent ``a`` plays in game ``a // 4``."""
        return global_state(self._match.stepper, self.dtype)

    def close(self) -> None:
        """Nothing to release."""
