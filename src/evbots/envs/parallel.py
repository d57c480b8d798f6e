"""Capture the Flag (or another task) as a PettingZoo ``ParallelEnv``: four robots, all
driven from outside (dissertation 5.1, 7.3.3; docs/rl.md, docs/tasks.md).

Agents ``red_0, green_0, red_1, green_1`` (the engine's move order). Each observes its 150
team-view inputs (4.4: ``[wall, own robots, opponent robots, own goal, opponent goal]`` x
30, in (0, 1], 1 = nothing seen; a green robot sees the colours swapped, so one policy can
play either colour) and acts with its two wheel commands in [-1, 1] (beyond that the motion
model clips and the step counts as out of range, 5.2). With ``task="sound"`` (homing on
sound, 7.3.3) each also hears both goals: 154 inputs, the 150 then own goal left, right,
opponent goal left, right microphone, in [0, 1] (docs/tasks.md). With ``task="forage"``
(group foraging, 7.3.3) there are no goals and the video sees food: 180 inputs, the 150
(goal blocks 1.0) then the nearest food per group (docs/tasks.md); a game is won by the
team that has eaten half the food (the rendering draws no food yet, docs/tasks.md). Rewards,
terminations and seeds: :mod:`evbots.envs.core`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv
from pettingzoo.utils.conversions import parallel_to_aec

from evbots.envs.core import (
    SEED_LIMIT,
    TEAMS,
    Match,
    agents_of,
    check_actions,
    global_state,
    resolve_dtype,
    resolve_options,
    resolve_steps,
    resolve_world,
    state_space,
)
from evbots.envs.render import FrameRenderer, HumanWindow, render_game
from evbots.game.types import GameOptions
from evbots.worlds import World

__all__ = ["CaptureTheFlagParallelEnv", "parallel_env", "env", "RENDER_MODES"]

RENDER_MODES = ("human", "rgb_array")
#: PettingZoo ``metadata["name"]`` of the tasks other than ``ctf`` (docs/tasks.md).
TASK_NAMES = {"sound": "evbots_homing_on_sound_v0",
              "forage": "evbots_competitive_foraging_v0",
              "flock": "evbots_competitive_flocking_v0",
              "ctf-stall": "evbots_capture_the_flag_stall_v0",
              "ctf-trail": "evbots_capture_the_flag_trail_v0"}


def winner_name(code: int) -> str | None:
    """``red``, ``green`` or None (no winner)."""
    return TEAMS[code] if code >= 0 else None


class CaptureTheFlagParallelEnv(ParallelEnv):
    """One game of Capture the Flag for four externally driven robots.

    Args:
        world: a built-in world name (``test3``, ``train1`` ... ``train7``, ``maze`` ...), a
            world file or a :class:`~evbots.worlds.World`.
        max_steps: the time limit (400 as in the evaluation tournaments, 220 in training).
        render_mode: None, ``"rgb_array"`` (``render()`` returns a top-down frame, uint8
            ``(H, W, 3)``) or ``"human"`` (a window, :class:`~evbots.envs.render.HumanWindow`).
        shaping: weight of the shaped reward (the mode-1 terms of eq 5.2-5.3,
            :mod:`evbots.envs.core`); 0 (default) = +1 / -1 at capture only.
        options: motion model and sensor / motor noise
            (:class:`~evbots.game.types.GameOptions`).
        backend: ``"fast"`` (compiled) or ``"reference"`` (plain NumPy).
        render_scale: pixels per inch of the frames.
        max_cycles: PettingZoo's name for the time limit (one cycle = one step of all
            four robots); give it or ``max_steps``.
        dtype: ``float64`` (default) or ``float32`` observations, actions and state.
        task: the task played (docs/tasks.md): None (the options' own, ``ctf`` without
            options), ``ctf`` or ``sound`` (observations of 154 inputs).

    ``state()`` is the global state (:func:`evbots.envs.core.global_state`, the robots'
    and goals' positions and headings in the world frame and the elapsed time) and
    ``state_space`` its ``Box(-1, 1, (21,))``, for centralised critics.
    """

    metadata: dict[str, Any] = {"render_modes": list(RENDER_MODES),
                                "name": "evbots_capture_the_flag_v0",
                                "is_parallelizable": True, "render_fps": 10}

    def __init__(self, world: str | World = "test3", max_steps: int | None = None,
                 render_mode: str | None = None, shaping: float = 0.0,
                 options: GameOptions | None = None, backend: str = "fast",
                 render_scale: float = 3.0, max_cycles: int | None = None,
                 dtype: Any = np.float64, task: str | None = None) -> None:
        if render_mode is not None and render_mode not in RENDER_MODES:
            raise ValueError(f"render_mode: expected None or one of {RENDER_MODES}, got "
                             f"{render_mode!r}")
        max_steps = resolve_steps(max_steps, max_cycles)
        self.dtype = resolve_dtype(dtype)
        self.world = resolve_world(world)
        self.max_steps = max_steps
        self.render_mode = render_mode
        self._match = Match(self.world, 1, max_steps, options=resolve_options(options, task),
                            backend=backend, shaping=shaping)
        self.task = self._match.stepper.task.name
        if self.task in TASK_NAMES:  # the instance's name says its task
            self.metadata = {**self.metadata, "name": TASK_NAMES[self.task]}
        n_robots = self._match.stepper.n_robots  # 4, or the task's (docs/tasks.md)
        self._agents = agents_of(n_robots)
        self.possible_agents = list(self._agents)
        self.agents: list[str] = []
        self._obs_space = spaces.Box(0.0, 1.0, (self._match.stepper.n_inputs,), self.dtype)
        self._act_space = spaces.Box(-1.0, 1.0, (2,), self.dtype)
        self.state_space = state_space(self.dtype, n_robots)
        self._seed_rng: np.random.Generator | None = None
        self._renderer = None
        self._window = None
        self.episode_seed: int | None = None
        if render_mode is not None:
            self._renderer = FrameRenderer(self.world, render_scale,
                                           self._match.stepper.task.name)
            if render_mode == "human":
                self._window = HumanWindow(self.metadata["name"], self.metadata["render_fps"])

    def observation_space(self, agent: str) -> spaces.Box:
        """``Box(0, 1, (150,))`` (154 in ``sound``): the agent's team-view inputs (one object
        for all)."""
        return self._obs_space

    def action_space(self, agent: str) -> spaces.Box:
        """``Box(-1, 1, (2,))``: left and right wheel commands."""
        return self._act_space

    def state(self) -> np.ndarray:
        """The global state of the game, ``(21,)`` (class docstring)."""
        if self._match.stepper.n_games == 0:
            raise RuntimeError("state() before reset()")
        return global_state(self._match.stepper, self.dtype)[0]

    def _next_seed(self, seed: int | None) -> int:
        if seed is not None:
            if not (isinstance(seed, (int, np.integer)) and 0 <= seed < SEED_LIMIT):
                raise ValueError(f"seed: expected a whole number in [0, 2**63), got {seed!r}")
            self._seed_rng = np.random.default_rng(int(seed))
            return int(seed)
        if self._seed_rng is None:
            self._seed_rng = np.random.default_rng()
        return int(self._seed_rng.integers(SEED_LIMIT))

    def _infos(self) -> dict[str, dict[str, Any]]:
        st = self._match.stepper
        info = {"winner": winner_name(int(st.winner[0])), "steps": int(st.steps[0]),
                "seed": self.episode_seed}
        return {a: {**info, "team": TEAMS[k % 2]} for k, a in enumerate(self._agents)
                if a in self.agents}

    def reset(self, seed: int | None = None, options: dict | None = None
              ) -> tuple[dict[str, np.ndarray], dict[str, dict[str, Any]]]:
        """Start a game. The placement is :func:`evbots.worlds.random_placement` with
        ``numpy.random.default_rng(seed)`` and ``seed`` is the game's seed, as in ``evbots
        play --seed``; without a seed, the next one comes from the generator of the last
        seed given (a fresh random one if none was)."""
        self.episode_seed = self._next_seed(seed)
        obs = self._match.reset([self.episode_seed])
        self.agents = list(self._agents)
        return ({a: obs[0, k].astype(self.dtype) for k, a in enumerate(self._agents)},
                self._infos())

    def step(self, actions: dict[str, Any]):
        """One step of the game from every live agent's action (module docstring)."""
        if not self.agents:
            raise RuntimeError("step() after the game ended: call reset()")
        if not isinstance(actions, dict):
            raise ValueError(f"actions: expected a dict agent -> action, got "
                             f"{type(actions).__name__}")
        unknown = set(actions) - set(self.agents)
        if unknown:
            raise ValueError(f"actions: {sorted(unknown)[0]!r} is not a live agent "
                             f"(live: {', '.join(self.agents)})")
        missing = [a for a in self.agents if a not in actions]
        if missing:
            raise ValueError(f"actions: no action for {missing[0]}")
        cmd = np.zeros((1, len(self._agents), 2))
        for k, a in enumerate(self._agents):
            cmd[0, k] = check_actions(actions[a], (2,), f"action of {a}")
        obs, rewards, out = self._match.step(cmd)
        captured = bool(out.ended[0] and out.winner[0] >= 0)
        timed_out = bool(out.ended[0] and not captured)
        agents = self.agents
        index = {a: k for k, a in enumerate(self._agents)}
        observations = {a: obs[0, index[a]].astype(self.dtype) for a in agents}
        rew = {a: float(rewards[0, index[a] % 2]) for a in agents}
        terminations = dict.fromkeys(agents, captured)
        truncations = dict.fromkeys(agents, timed_out)
        infos = self._infos()
        if out.ended[0]:
            self.agents = []
        return observations, rew, terminations, truncations, infos

    def render(self) -> np.ndarray | None:
        """The current frame (``render_mode="rgb_array"``); with ``"human"`` the frame is
        shown in a window and None returned; without a render mode, None."""
        return render_game(self._renderer, self._window, self._match.stepper)

    def close(self) -> None:
        """Close the window of ``render_mode="human"``, if one was opened."""
        if self._window is not None:
            self._window.close()


def parallel_env(world: str | World = "test3", max_steps: int | None = None,
                 render_mode: str | None = None, **kwargs: Any) -> CaptureTheFlagParallelEnv:
    """The PettingZoo parallel environment (:class:`CaptureTheFlagParallelEnv`); the time
    limit is ``max_steps`` or ``max_cycles`` (400 if neither is given)."""
    return CaptureTheFlagParallelEnv(world=world, max_steps=max_steps,
                                     render_mode=render_mode, **kwargs)


def env(world: str | World = "test3", max_steps: int | None = None,
        render_mode: str | None = None, **kwargs: Any):
    """The AEC version, by PettingZoo's own conversion (``parallel_to_aec``): robots act
    one at a time in the move order red_0, green_0, red_1, green_1 and the game steps once
    all four have acted."""
    return parallel_to_aec(parallel_env(world, max_steps, render_mode, **kwargs))
