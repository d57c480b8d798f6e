"""Capture the Flag as a Gymnasium environment: the learner drives one team against a
controller (dissertation 5.1, 5.3.3; docs/rl.md).

``gymnasium.make("evbots/CaptureTheFlag-v0", world="test3", opponent="kb")`` after
``import evbots.envs`` (or ``gymnasium.make("evbots.envs:evbots/CaptureTheFlag-v0", ...)``,
which imports it). One shared policy drives both robots of the learner's team, as a team's
controller is copied onto both its robots in 5.3.3: the observation is the two robots'
team-view inputs ``(2, 150)`` (robot 0 first), the action their wheel commands ``(2, 2)``.
The opponent team is any controller spec (:mod:`evbots.evaluation.controller_spec`: ``kb``,
``random``, ``wanderer``, ``idle``, ``python:FILE.py:Class``, a genome file, a run directory
...) or a controller object, run inside the engine exactly as ``play_matches`` runs it.
Rewards: :mod:`evbots.envs.core`.

Homing on sound (7.3.3, docs/tasks.md): ``gymnasium.make("evbots/HomingOnSound-v0")`` is
this environment with ``task="sound"`` and ``opponent="sound-homer"`` (the task's
baseline); its observations are ``(2, 154)``.
"""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces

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
from evbots.envs.parallel import RENDER_MODES, winner_name
from evbots.envs.render import FrameRenderer, HumanWindow, render_game
from evbots.game.types import GameOptions
from evbots.worlds import World

__all__ = ["CaptureTheFlagEnv"]


class CaptureTheFlagEnv(gymnasium.Env):
    """One game; the learner's team against ``opponent``.

    Args:
        world: a built-in world name, a world file or a World.
        opponent: the other team's controller spec or object (default ``kb``).
        team: the learner's colour, ``red`` (moves first in each step) or ``green``.
        max_steps: the time limit (truncation).
        render_mode: None, ``"rgb_array"`` or ``"human"`` (a window, as the PettingZoo
            environment's).
        shaping: weight of the shaped mode-1 reward (0 = +1 / -1 at capture only).
        options: motion model and noise; backend: ``fast`` or ``reference``.
        dtype: ``float64`` (default) or ``float32`` observations and actions.
        flat: observations ``(300,)`` (robot 0's 150 inputs, then robot 1's) and actions
            ``(4,)`` (robot 0's left, right, then robot 1's) instead of ``(2, 150)`` and
            ``(2, 2)``, for learners that take vectors only.
        task: the task played (docs/tasks.md): None (the options' own, ``ctf`` without
            options), ``ctf`` or ``sound`` (observations ``(2, 154)``).
    """

    metadata = {"render_modes": list(RENDER_MODES), "render_fps": 10}

    def __init__(self, world: str | World = "test3", opponent: Any = "kb", team: str = "red",
                 max_steps: int = 400, render_mode: str | None = None, shaping: float = 0.0,
                 options: GameOptions | None = None, backend: str = "fast",
                 render_scale: float = 3.0, dtype: Any = np.float64, flat: bool = False,
                 task: str | None = None) -> None:
        if render_mode is not None and render_mode not in RENDER_MODES:
            raise ValueError(f"render_mode: expected None or one of {RENDER_MODES}, got "
                             f"{render_mode!r}")
        if not isinstance(flat, bool):
            raise ValueError(f"flat: expected True or False, got {flat!r}")
        self.dtype = resolve_dtype(dtype)
        self.flat = flat
        self.world = resolve_world(world)
        self.team = resolve_team(team)
        options = resolve_options(options, task)
        self.opponent = resolve_opponent(opponent, task_inputs(options))
        self.render_mode = render_mode
        self._team = TEAMS.index(self.team)
        self._match = Match(self.world, 1, max_steps, learner_team=np.array([self._team]),
                            opponent=self.opponent, options=options, backend=backend,
                            shaping=shaping)
        n_in = self._match.stepper.n_inputs
        r = self._match.stepper.n_robots // 2  # the learner's robots: 2, or the task's
        self._robots = r
        self._obs_shape = (r * n_in,) if flat else (r, n_in)
        self._act_shape = (2 * r,) if flat else (r, 2)
        self.observation_space = spaces.Box(0.0, 1.0, self._obs_shape, self.dtype)
        self.action_space = spaces.Box(-1.0, 1.0, self._act_shape, self.dtype)
        self.episode_seed: int | None = None
        self._renderer = None
        self._window = None
        if render_mode is not None:
            self._renderer = FrameRenderer(self.world, render_scale,
                                           self._match.stepper.task.name)
            if render_mode == "human":
                # the window names the task: "evbots capture the flag", "evbots group
                # foraging", ...
                title = self._match.stepper.task.title.lower()
                self._window = HumanWindow(f"evbots {title}", self.metadata["render_fps"])

    def _observe(self, obs: np.ndarray) -> np.ndarray:
        return self._match.learner_view(obs)[0].reshape(self._obs_shape).astype(self.dtype)

    def _info(self) -> dict[str, Any]:
        st = self._match.stepper
        return {"winner": winner_name(int(st.winner[0])), "steps": int(st.steps[0]),
                "team": self.team, "seed": self.episode_seed}

    def reset(self, *, seed: int | None = None, options: dict | None = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start a game. With ``seed`` it is the game ``evbots play --seed SEED`` plays
        (placement from ``numpy.random.default_rng(seed)``, the game's seed); without, the
        next seed is drawn from ``self.np_random``."""
        if seed is not None and not (isinstance(seed, (int, np.integer))
                                     and 0 <= seed < SEED_LIMIT):
            raise ValueError(f"seed: expected a whole number in [0, 2**63), got {seed!r}")
        super().reset(seed=seed)
        self.episode_seed = int(seed) if seed is not None else int(
            self.np_random.integers(SEED_LIMIT))
        obs = self._match.reset([self.episode_seed])
        if self._window is not None:
            self.render()
        return self._observe(obs), self._info()

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """One step: ``action (2, 2)`` (``(4,)`` when ``flat``) for the learner's robots 0
        and 1."""
        st = self._match.stepper
        if st.n_games == 0:
            raise RuntimeError("step() before reset()")
        if not st.active[0]:
            raise RuntimeError("step() after the game ended: call reset()")
        a = check_actions(action, self._act_shape, "action").reshape(self._robots, 2)
        obs, rewards, out = self._match.step(a[None])
        captured = bool(out.ended[0] and out.winner[0] >= 0)
        truncated = bool(out.ended[0] and not captured)
        if self._window is not None:
            self.render()
        return (self._observe(obs), float(rewards[0, self._team]), captured, truncated,
                self._info())

    def render(self) -> np.ndarray | None:
        """The current top-down frame (``render_mode="rgb_array"``); with ``"human"`` the
        frame is shown in a window (Gymnasium's convention: also after every reset and
        step) and None returned; without a render mode, None."""
        return render_game(self._renderer, self._window, self._match.stepper)

    def close(self) -> None:
        """Close the window of ``render_mode="human"``, if one was opened."""
        if self._window is not None:
            self._window.close()
