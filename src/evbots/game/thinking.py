"""The "think" phase of a game step: every robot's controller turns its 150 inputs into two
wheel commands (docs/controllers.md, dissertation 5.1).

Robots are grouped by controller kind so that each kind runs in one call per step:

* **neural** (:class:`~evbots.networks.genome.Network`): all networks taking part are packed
  into one population (:func:`~evbots.networks.packed.pack_population`) and every neural
  robot of every game is stepped in one compiled call, each robot with its own activation
  history (reset at game start);
* **named** controllers of :mod:`evbots.controllers` (``kb``, ``random``, ``wanderer``,
  ``idle``): one compiled batch call per kind, each robot with its own memory row and its
  game's pre-drawn random numbers;
* **user** controllers (:class:`evbots.controllers.user.Controller` subclasses): one
  instance per robot, called from Python.

Outputs are raw: clipping to [-1, 1] and the out-of-range count happen in the engine and
the motion step.
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from typing import Any, Protocol

import numpy as np

from evbots.controllers.user import USER_FAULTS, user_code_failed
from evbots.networks import reference as network_reference
from evbots.networks.activity import new_records, record_compiled, update_reference
from evbots.networks.compiled import step_population
from evbots.networks.genome import Network
from evbots.networks.packed import new_history, pack_population, reset_history, robot_slots
from evbots.simulation.params import SimParams
from evbots.tasks import check_inputs


class NamedController(Protocol):
    """What the engine needs of a named controller (duck-typed; see evbots.controllers)."""

    kind: int
    memory_size: int

    def predraw(self, rngs: list[np.random.Generator], games: np.ndarray, slots: np.ndarray,
                max_steps: int) -> np.ndarray:
        """Random numbers ``(n, max_steps, ...)`` for robots ``slots`` of ``games``."""

    def act_batch(self, inputs: np.ndarray, memory: np.ndarray, draws: np.ndarray,
                  mask: np.ndarray) -> np.ndarray:
        """Commands ``(n, 2)`` for the robots where ``mask``; updates ``memory``."""


class Thinkers:
    """Per-batch controller state: histories, memories, pre-drawn random numbers."""

    def __init__(self, controllers: Sequence[Any], robot_ctrl: np.ndarray,
                 rngs: list[np.random.Generator], max_steps: int, params: SimParams,
                 reference: bool = False, activity: bool = False,
                 n_inputs: int | None = None) -> None:
        self.reference = reference
        self.g, self.r = robot_ctrl.shape
        self.max_steps = max_steps
        self._controllers = controllers
        flat = robot_ctrl.reshape(-1)
        self._flat = flat
        self.commands = np.zeros((self.g, self.r, 2))
        # Neural controllers.
        net_ids = [i for i, c in enumerate(controllers) if isinstance(c, Network)]
        # the robots' inputs: the 150 video inputs and the task's others (docs/tasks.md)
        n_in = 5 * params.n_groups if n_inputs is None else int(n_inputs)
        for i in net_ids:  # the compiled kernels trust the input count: check it once here
            check_inputs(n_in, controllers[i].n_inputs, f"controller {i}")
        for i in set(robot_ctrl.reshape(-1).tolist()):
            if not isinstance(controllers[i], Network):
                check_inputs(n_in, getattr(controllers[i], "min_inputs", 0),
                             f"controller {i}: {getattr(controllers[i], 'name', '?')}",
                             named=True)
        self.packed = None
        self.ref_nets: list[tuple[int, Network, np.ndarray]] = []
        if reference:
            for robot, c in enumerate(flat.tolist()):
                if isinstance(controllers[c], Network):
                    net = controllers[c]
                    self.ref_nets.append((robot, net, network_reference.new_history(net)))
            net_ids = []
        if net_ids:
            used = sorted(set(flat.tolist()) & set(net_ids))
            if used:
                slot = {c: k for k, c in enumerate(used)}
                self.packed = pack_population([controllers[c] for c in used])
                # Only neural robots enter the packed population (history blocks hold the
                # robots of one network side by side; others would be idle lanes).
                self.neural_idx = np.array([r for r, c in enumerate(flat.tolist()) if c in slot],
                                           dtype=np.int64)
                self.all_neural = self.neural_idx.size == flat.size
                self.robot_net = np.array([slot[flat[r]] for r in self.neural_idx],
                                          dtype=np.int64)
                self._history: np.ndarray | None = None  # made on first use
                self.packed_args = self.packed.kernel_args()
                self.net_out = np.zeros((self.neural_idx.size, 2))
        # Neuron activity records (7.3.4), only when asked for: nothing is done otherwise.
        self.activity: tuple[np.ndarray, np.ndarray] | None = None
        if activity:
            sizes = [controllers[c].n_neurons for c in set(flat.tolist())
                     if isinstance(controllers[c], Network)]
            self.activity = new_records(flat.size, max(sizes, default=0))
            if self.packed is not None:
                block, lane = robot_slots(self.packed, self.robot_net)
                self._record_args = (block, lane, self.packed.n_neurons[self.robot_net],
                                     self.neural_idx)
        # Named controllers: grouped by kind.
        self.named: list[tuple[Any, np.ndarray, np.ndarray, np.ndarray]] = []
        self.user: list[tuple[int, Any]] = []
        kinds: dict[int, Any] = {}
        members: dict[int, list[int]] = {}
        for robot, c in enumerate(flat.tolist()):
            ctrl = controllers[c]
            if isinstance(ctrl, Network):
                continue
            if hasattr(ctrl, "act_batch"):
                kinds.setdefault(ctrl.kind, ctrl)
                members.setdefault(ctrl.kind, []).append(robot)
            elif hasattr(ctrl, "act") and hasattr(ctrl, "reset"):
                self.user.append((robot, _user_reset(ctrl, rngs[robot // self.r],
                                                     robot // self.r)))
            else:
                raise TypeError(f"controller {c} of type {type(ctrl).__name__} is not a "
                                "Network, a named controller or a user Controller")
        for kind, ctrl in kinds.items():
            robots = np.array(members[kind], dtype=np.int64)
            memory = np.zeros((robots.size, ctrl.memory_size))
            draws = ctrl.predraw(rngs, robots // self.r, robots % self.r, max_steps)
            self.named.append((ctrl, robots, memory, draws))

    @property
    def history(self) -> np.ndarray:
        """The neural robots' activation histories (:func:`~evbots.networks.packed.new_history`),
        made on first use (the fused engine, :mod:`evbots.game.fused`, keeps its own)."""
        if self._history is None:
            assert self.packed is not None  # read only where there are neural robots
            self._history = new_history(self.packed, self.robot_net)
        return self._history

    def reset_games(self, games: np.ndarray, rngs: list[np.random.Generator]) -> None:
        """Restart the controllers of ``games`` (int indices) as a new batch would start
        them: zero histories and memories, the random numbers of the games' generators
        ``rngs`` (the whole batch's list, already holding the new ones), user controllers
        copied afresh and reset. The other games' controllers are untouched."""
        games = np.asarray(games, dtype=np.int64)
        if games.size == 0:
            return
        of_game = np.zeros(self.g, dtype=np.bool_)
        of_game[games] = True
        if self.packed is not None:
            sel = np.flatnonzero(of_game[self.neural_idx // self.r])
            if sel.size:
                reset_history(self.packed, self.history, self.robot_net, sel)
        if self.activity is not None:
            robots = np.repeat(of_game, self.r)
            self.activity[0][robots] = np.inf
            self.activity[1][robots] = -np.inf
        for robot, _, hist in self.ref_nets:
            if of_game[robot // self.r]:
                network_reference.reset(hist)
        for ctrl, robots, memory, draws in self.named:
            sel = of_game[robots // self.r]
            if sel.any():
                memory[sel] = 0.0
                mine = robots[sel]
                draws[sel] = ctrl.predraw(rngs, mine // self.r, mine % self.r, self.max_steps)
        for i, (robot, _) in enumerate(self.user):
            if of_game[robot // self.r]:
                self.user[i] = (robot, _user_reset(self._controllers[self._flat[robot]],
                                                   rngs[robot // self.r], robot // self.r))

    def act(self, inputs: np.ndarray, running: np.ndarray, t: int | np.ndarray) -> np.ndarray:
        """Commands ``(G, 4, 2)`` for step ``t`` of the running games (raw, unclipped).

        ``t`` is the step of every game (an int), or int ``(G,)`` per game when games of
        the batch were restarted at different times (:meth:`reset_games`)."""
        out = self.commands
        out[:] = 0.0
        flat_in = inputs.reshape(self.g * self.r, -1)
        flat_out = out.reshape(self.g * self.r, 2)
        robot_running = np.repeat(running, self.r)
        if self.packed is not None:
            if self.all_neural:
                active = robot_running
                step_population(*self.packed_args, self.robot_net, flat_in, self.history,
                                self.net_out, active)
                np.copyto(flat_out, self.net_out, where=active[:, None])
            else:
                idx = self.neural_idx
                active = robot_running[idx]
                step_population(*self.packed_args, self.robot_net,
                                np.ascontiguousarray(flat_in[idx]), self.history,
                                self.net_out, active)
                flat_out[idx[active]] = self.net_out[active]
            if self.activity is not None:
                record_compiled(self.history, *self._record_args, active,
                                self.packed.max_neurons, *self.activity)
        for robot, net, hist in self.ref_nets:
            if robot_running[robot]:
                flat_out[robot] = network_reference.step(net, flat_in[robot], hist)
                if self.activity is not None:
                    update_reference(*self.activity, robot, hist[0])
        for ctrl, robots, memory, draws in self.named:
            mask = robot_running[robots]
            if mask.any():
                act = ctrl.act_batch_reference if self.reference else ctrl.act_batch
                if isinstance(t, (int, np.integer)):
                    now = draws[:, t]
                else:
                    step = np.minimum(np.asarray(t)[robots // self.r], self.max_steps - 1)
                    now = draws[np.arange(robots.size), step]
                res = act(flat_in[robots], memory, now, mask)
                flat_out[robots[mask]] = res[mask]
        for robot, inst in self.user:
            if robot_running[robot]:
                try:
                    left, right = inst.act(flat_in[robot].copy())
                    flat_out[robot] = (float(left), float(right))
                except USER_FAULTS as exc:  # the user's code failed (sys.exit too)
                    step = t if isinstance(t, (int, np.integer)) else t[robot // self.r]
                    raise user_code_failed(
                        inst, f"act at step {int(step)} of game {robot // self.r}", exc) \
                        from exc
        return out


def _user_reset(ctrl: Any, rng: np.random.Generator, game: int) -> Any:
    """A fresh copy of user controller ``ctrl``, reset for a new game with ``rng``; its
    failure (in ``reset`` or in copying it) is one ControllerError line."""
    try:
        inst = copy.deepcopy(ctrl)
        inst.reset(rng)
    except USER_FAULTS as exc:  # the user's code failed (sys.exit too)
        raise user_code_failed(ctrl, f"reset at the start of game {game}", exc) from exc
    return inst
