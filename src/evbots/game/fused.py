"""The fused tournament kernel: every step of a batch of games in one compiled call
(dissertation 5.1; docs/speed.md).

:func:`evbots.game.engine.play_matches` is a loop over the step API
(:class:`~evbots.game.stepper.Stepper` and :class:`~evbots.game.thinking.Thinkers`):
per step, one compiled call steps every network, one per named controller kind thinks,
one plays the rest of the step of every game (:mod:`evbots.game.step_rules`). When a
batch needs nothing from Python between steps, :func:`run_fused` plays all its remaining
steps in one compiled call instead, on the same :class:`Stepper` state, so
``stepper.results()`` reads the same numbers:

* the games are cut into **work items** of ``item_games`` consecutive games
  (:func:`~evbots.game.engine.play_matches` first puts games that share networks side by
  side, :func:`evbots.game.order.game_order`); each item runs all its steps on its own
  (sense, think, move, bookkeeping, stop when its games are over), items run in parallel
  (``prange``), so there is no barrier per step and an item whose games end early stops
  early;
* each item's neural robots get history blocks of their own (the robots of one network
  within the item, side by side, as :mod:`evbots.networks.packed` lays out a batch), so an
  item's networks, histories and games stay in the core's caches for all its steps.

Every robot's numbers come from the same kernels in the same order as the step-by-step
path: :func:`~evbots.networks.compiled.step_network`, the named controllers' per-robot
kernels, then the rest of the step, :func:`evbots.game.step_rules.advance_game` (the one
compiled copy of the rules of a step, which :meth:`Stepper.step
<evbots.game.stepper.Stepper.step>` calls too: bookkeeping, noise, motion, sensing). A
lane's arithmetic does not depend on the other lanes of its block, a
game's on the other games, so results do not depend on the item size, the thread count or
the order of games (tests/game/test_fused.py checks them against the step-by-step path and
the NumPy reference).

:func:`fused_supported` says when a batch can be fused: the compiled backend; networks
and the named controllers ``kb``, ``kb-table``, ``kb-table-literal``, ``random``,
``wanderer``, ``idle``, ``sound-homer``, ``forager``, ``flocker`` (user Python controllers think in
Python); no blinding (it acts between steps). Recording, the neuron activity records (7.3.4,
:func:`~evbots.networks.activity.fold_lane` after each block's step) and the sensor and
motor noise are done in the kernel: each game draws its normals from its own generator in
the step loop's order (motor noise before the move, sensor noise after the sensing;
:mod:`evbots.game.noise`), so the generators end in the same states. Noise falls back to
the step loop for a generator the kernel cannot draw from
(:func:`~evbots.game.noise.noise_handles`) and for one generator shared by several games
(the step loop draws all games' motor noise, then all games' sensor noise): the same rule
as the step loop's own choice of its compiled step
(:meth:`~evbots.game.stepper.Stepper.compiled_step`).

**Precision** (``GameOptions.precision``, docs/speed.md, "Fast precision"): ``exact``
calls the kernels below; ``fast`` calls their fast twins (:func:`evbots._numba.fast`: the
same functions compiled with fast-math flags, every callee a fast twin), with the
networks' histories, biases and weights in float32
(:func:`evbots.networks.packed.precision_dtypes`). The fast precision exists only here:
the step loop, the reference backend and the environments play exact.
"""

from __future__ import annotations

import time

import numpy as np

from evbots._numba import fast, inline_kernel, kernel, parallel_kernel, prange
from evbots.controllers.flocker import flocker_act
from evbots.controllers.forager import forager_act
from evbots.controllers.knowledge_based import kb_act
from evbots.controllers.knowledge_table import kb_table_act as kb_table_literal_act
from evbots.controllers.knowledge_table_competent import kb_table_act
from evbots.controllers.registry import (
    KIND_FLOCKER,
    KIND_FORAGER,
    KIND_IDLE,
    KIND_KB,
    KIND_KB_TABLE,
    KIND_KB_TABLE_LITERAL,
    KIND_NEURAL,
    KIND_RANDOM,
    KIND_SOUND_HOMER,
    KIND_WANDERER,
)
from evbots.controllers.simple import random_act, wanderer_act
from evbots.controllers.sound_homer import sound_homer_act
from evbots.game.cycles import cycles
from evbots.game.step_rules import advance_game, step_work
from evbots.networks.activity import fold_lane
from evbots.networks.compiled import EMPTY, step_network
from evbots.networks.lane_ir import LANES
from evbots.networks.packed import aligned_zeros, precision_dtypes

__all__ = ["ITEM_GAMES", "PROFILE", "fused_layout", "fused_supported", "play_fused",
           "replay_fused", "replay_items", "replay_supported", "run_fused"]

#: Games per work item: four candidates' game pairs of a tournament (5.3.2) in the
#: caller's order; :func:`evbots.game.order.game_order` fills each item with games that
#: share networks, so their robots share 8-lane blocks (docs/speed.md, "Games ordered to
#: fill the blocks": 8 games an item measured faster than 4 with that order).
ITEM_GAMES = 8
#: Named controller kinds the fused kernel runs.
FUSED_KINDS = (KIND_KB, KIND_KB_TABLE, KIND_KB_TABLE_LITERAL, KIND_RANDOM, KIND_WANDERER,
               KIND_IDLE, KIND_SOUND_HOMER, KIND_FORAGER, KIND_FLOCKER)
#: Robots of a game where none are given (Capture the Flag); the kernels take the count
#: from the arrays (``poses.shape[1]``: two teams of ``Task.robots_per_team``).
_ROBOTS = 4
#: Profile hook for ``evbots bench`` (:mod:`evbots.bench.parts`): while it is a dict,
#: :func:`run_fused` counts the processor's time-stamp cycles of each part of every work
#: item and adds the calling thread's CPU seconds of each fused call to ``sense``,
#: ``network``, ``controllers`` and ``motion`` (motion and bookkeeping) in proportion.
PROFILE: dict[str, float] | None = None
#: The parts of the profile, in the order of the kernel's cycle counters.
PROFILE_PARTS = ("sense", "network", "controllers", "motion")


def fused_layout(n_games: int, neural_robots: np.ndarray, robot_net: np.ndarray,
                 item_games: int, n_robots: int = _ROBOTS
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Work items and their history blocks.

    Args:
        n_games: games of the batch (``n_robots`` robots each, 4 in Capture the Flag;
            robot ``r`` of game ``g`` is flat robot ``n_robots g + r``).
        neural_robots: int ``(R,)`` ascending flat indices of the neural robots;
            robot_net: int ``(R,)`` their network (index into the packed population).
        item_games: games per work item (consecutive games).

    Returns:
        ``(item_ptr, block_ptr, block_net, block_lanes)``: item i is games
        ``item_ptr[i] .. item_ptr[i+1]-1`` and history blocks ``block_ptr[i] ..
        block_ptr[i+1]-1``; block b runs network ``block_net[b]`` for the flat robots
        ``block_lanes[b]`` (``EMPTY`` where no robot), robots of one network within an
        item in ascending order, ``LANES`` per block.
    """
    k = max(1, int(item_games))
    n_items = -(-n_games // k)
    item_ptr = np.minimum(np.arange(n_items + 1, dtype=np.int64) * k, n_games)
    rob = np.asarray(neural_robots, dtype=np.int64)
    net = np.asarray(robot_net, dtype=np.int64)
    item = rob // n_robots // k
    order = np.lexsort((rob, net, item))
    rob, net, item = rob[order], net[order], item[order]
    # runs of (item, network); position within the run
    new = np.ones(rob.size, dtype=bool)
    new[1:] = (item[1:] != item[:-1]) | (net[1:] != net[:-1])
    starts = np.flatnonzero(new)
    run = np.cumsum(new) - 1
    pos = np.arange(rob.size) - starts[run]
    sizes = np.diff(np.append(starts, rob.size))
    nblocks = (sizes + LANES - 1) // LANES
    first = np.zeros(starts.size + 1, dtype=np.int64)
    np.cumsum(nblocks, out=first[1:])
    block = first[run] + pos // LANES
    block_lanes = np.full((int(first[-1]), LANES), EMPTY, dtype=np.int64)
    block_lanes[block, pos % LANES] = rob
    block_net = np.zeros(int(first[-1]), dtype=np.int64)
    block_net[block] = net
    per_item = np.bincount(item[starts], weights=nblocks, minlength=n_items).astype(np.int64)
    block_ptr = np.zeros(n_items + 1, dtype=np.int64)
    np.cumsum(per_item, out=block_ptr[1:])
    return item_ptr, block_ptr, block_net, block_lanes


@inline_kernel
def _think_networks(g0, b0, b1, running, lanes, packed, block_net, block_lanes, history,
                    flat_in, flat_cmd, act_min, act_max,
                    n_robots):  # pragma: no cover - compiled
    """Step history blocks ``b0 .. b1 - 1`` of an item whose first game is ``g0``: the
    robots of games that are ``running`` (item-relative), the others as empty lanes; with
    activity records (``act_min`` with rows), fold each stepped robot's activations into
    its row (:func:`~evbots.networks.activity.fold_lane`, as ``record_compiled`` does
    after the step loop's population step)."""
    neuron_ptr = packed[0]
    for b in range(b0, b1):
        for ln in range(LANES):
            r = block_lanes[b, ln]
            lanes[ln] = r if r >= 0 and running[r // n_robots - g0] else EMPTY
        net = block_net[b]
        step_network(*packed, net, lanes, b, flat_in, history, flat_cmd)
        if act_min.shape[0] > 0:
            n = neuron_ptr[net + 1] - neuron_ptr[net]
            for ln in range(LANES):
                if lanes[ln] >= 0:
                    fold_lane(history, b, ln, n, lanes[ln], act_min, act_max)


@inline_kernel
def _think_named(t, g0, g1, running, robot_kind, robot_row, kb_mem, kb_draw, kbt_mem,
                 kbt_draw, kbl_mem, kbl_draw, rnd_draw, flat_in, flat_cmd,
                 n_robots):  # pragma: no cover - compiled
    """Step ``t`` of the named controllers of the running games ``g0 .. g1 - 1``
    (``n_robots`` robots a game)."""
    for g in range(g0, g1):
        if not running[g - g0]:
            continue
        for k in range(n_robots):
            r = g * n_robots + k
            c = robot_kind[r]
            i = robot_row[r]
            if c == KIND_KB:
                kb_act(flat_in[r], kb_mem[i], kb_draw[i, t], flat_cmd[r])
            elif c == KIND_KB_TABLE:
                kb_table_act(flat_in[r], kbt_mem[i], kbt_draw[i, t], flat_cmd[r])
            elif c == KIND_KB_TABLE_LITERAL:
                kb_table_literal_act(flat_in[r], kbl_mem[i], kbl_draw[i, t], flat_cmd[r])
            elif c == KIND_RANDOM:
                random_act(rnd_draw[i, t], flat_cmd[r])
            elif c == KIND_WANDERER:
                wanderer_act(flat_in[r], flat_cmd[r])
            elif c == KIND_SOUND_HOMER:
                sound_homer_act(flat_in[r], flat_cmd[r])
            elif c == KIND_FORAGER:
                forager_act(flat_in[r], flat_cmd[r])
            elif c == KIND_FLOCKER:
                flocker_act(flat_in[r], flat_cmd[r])
            elif c == KIND_IDLE:
                flat_cmd[r, 0] = 0.0
                flat_cmd[r, 1] = 0.0


@kernel
def _play_item(it, index, video, sound, food, motion, packed, item_ptr, block_ptr, block_net,
               block_lanes, history, robot_kind, robot_row, kb_mem, kb_draw, kbt_mem,
               kbt_draw, kbl_mem, kbl_draw, rnd_draw, poses, goals, start, active, blocked,
               blocked_run, immobilised, winner, steps, reach, closest, visited, cells,
               cover_ny, oor, oor_graded, blocked_steps, max_command, robot_steps, inputs,
               flat_in, commands,
               flat_cmd, t0, max_steps, rec_poses, rec_cmd, rec_blocked, rec_inputs, noise,
               act_min, act_max, timing):  # pragma: no cover - compiled
    """Every remaining step of work item ``it`` (module docstring); ``noise``: ``(sensor
    sigma, motor sigma, handles)`` (:mod:`evbots.game.noise`); ``act_min``, ``act_max``:
    the activity records, or arrays with no rows for none; ``timing`` (items, 5) int64
    cycle counts (sense, network, controllers, motion, all), or (0, 5): none."""
    prof = timing.shape[0] > 0
    rec = rec_poses.shape[0] > 0  # poses and blocked
    rec_c = rec_cmd.shape[0] > 0  # commands (alone: GameBatch.record_commands)
    rec_in = rec_inputs.shape[0] > 0
    c_all = cycles() if prof else 0
    g0 = item_ptr[it]
    g1 = item_ptr[it + 1]
    b0 = block_ptr[it]
    b1 = block_ptr[it + 1]
    n_rob = poses.shape[1]
    work = step_work(video[2].shape[0], goals.shape[1] + food[2].shape[1], n_rob)
    lanes = np.empty(LANES, dtype=np.int64)
    running = np.zeros(g1 - g0, dtype=np.bool_)
    named = False  # any named controller in this item
    for r in range(g0 * n_rob, g1 * n_rob):
        named |= robot_kind[r] != KIND_NEURAL
    for t in range(t0, max_steps):
        n_run = 0
        for g in range(g0, g1):
            running[g - g0] = active[g]
            n_run += active[g]
        if n_run == 0:
            if rec:  # rows past a game's end repeat its final poses
                for g in range(g0, g1):
                    for tt in range(t + 1, max_steps + 1):
                        rec_poses[g, tt] = poses[g]
            break
        if rec_in:
            for g in range(g0, g1):
                if running[g - g0]:
                    rec_inputs[g, t] = inputs[g]
        c0 = cycles() if prof else 0
        # think: the item's networks (robots of games that are over are empty lanes:
        # their histories are not needed again), then the named controllers
        _think_networks(g0, b0, b1, running, lanes, packed, block_net, block_lanes,
                        history, flat_in, flat_cmd, act_min, act_max, n_rob)
        c1 = cycles() if prof else 0
        if named:
            _think_named(t, g0, g1, running, robot_kind, robot_row, kb_mem, kb_draw,
                         kbt_mem, kbt_draw, kbl_mem, kbl_draw, rnd_draw, flat_in, flat_cmd,
                         n_rob)
        c2 = cycles() if prof and named else c1
        c_sense = 0
        # the rest of the step: evbots.game.step_rules, the one copy of its rules
        for g in range(g0, g1):
            if not running[g - g0]:
                continue
            c_sense += advance_game(g, commands, index, video, (sound, food), motion,
                                    noise, work,
                                    poses, goals, start, active, blocked, blocked_run,
                                    immobilised, winner, steps, reach, closest, visited,
                                    cells,
                                    cover_ny, oor, oor_graded, blocked_steps, max_command,
                                    robot_steps, inputs, max_steps, prof)
            if rec_c:
                rec_cmd[g, t] = commands[g]
            if rec:
                rec_blocked[g, t] = blocked[g]
        if rec:
            for g in range(g0, g1):
                rec_poses[g, t + 1] = poses[g]
        if prof:
            c3 = cycles()
            timing[it, 0] += c_sense
            timing[it, 1] += c1 - c0
            timing[it, 2] += c2 - c1
            timing[it, 3] += c3 - c2 - c_sense
    if prof:
        timing[it, 4] += cycles() - c_all


@parallel_kernel
def play_fused(index, video, sound, food, motion, packed, item_ptr, block_ptr, block_net,
               block_lanes, history, robot_kind, robot_row, kb_mem, kb_draw, kbt_mem,
               kbt_draw, kbl_mem, kbl_draw, rnd_draw, poses, goals, start, active, blocked,
               blocked_run, immobilised, winner, steps, reach, closest, visited, cells,
               cover_ny, oor, oor_graded, blocked_steps, max_command, robot_steps, inputs,
               t0, max_steps, rec_poses, rec_cmd, rec_blocked, rec_inputs, noise, act_min,
               act_max, timing):  # pragma: no cover - compiled
    """Steps ``t0 .. max_steps - 1`` of every work item, items in parallel (``prange``).

    ``index``, ``video``, ``sound``, ``food``, ``motion`` and ``packed`` are the argument
    tuples of the wall index (:meth:`WallIndex.kernel_args`), the video sensor
    (:func:`~evbots.simulation.sensors.video_compiled.video_consts`), the task's sound
    sensor (:func:`~evbots.simulation.sensors.sound.sound_consts`), the task's food
    (:func:`~evbots.game.step_rules.food_args`), the motion
    (:meth:`Stepper.motion_args <evbots.game.stepper.Stepper.motion_args>`: ``walls, cell,
    model, wheel_base, v_max, dt, immobilised_steps, gather_radius, stall, trail_i,
    trail_reach, trail_cos, trail_sin``) and the packed population
    (:meth:`PackedPopulation.kernel_args`); the layout from
    :func:`fused_layout`; ``robot_kind`` int8 ``(4 G,)`` and ``robot_row`` int64 ``(4 G,)``:
    each robot's controller kind and its row in that kind's memory and draws; the rest is
    the :class:`~evbots.game.stepper.Stepper` state, updated in place (``closest``: each
    robot's smallest distance to the goal it must capture; ``visited``, ``cells``: the
    ground covered, ``cover_ny`` cells to a grid column); ``rec_*``: the
    record of :class:`~evbots.game.engine.GameRecord` (poses from row ``t0 + 1``,
    commands, blocked, inputs), or arrays with no rows for none; ``noise``: ``(sensor
    sigma, motor sigma, handles (G, 4))`` (:func:`~evbots.game.noise.noise_handles`;
    sigmas 0: none); ``act_min``, ``act_max``: the activity records ``(4 G, K)`` of
    :mod:`evbots.networks.activity`, updated in place, or arrays with no rows for none;
    ``timing``: the profile's cycle counters (:data:`PROFILE`), ``(0, 5)`` for none."""
    n_rob = poses.shape[1]
    flat_in = inputs.reshape(inputs.shape[0] * n_rob, inputs.shape[2])
    commands = np.zeros((poses.shape[0], n_rob, 2))
    flat_cmd = commands.reshape(poses.shape[0] * n_rob, 2)
    for it in prange(item_ptr.shape[0] - 1):
        _play_item(it, index, video, sound, food, motion, packed, item_ptr, block_ptr, block_net,
                   block_lanes, history, robot_kind, robot_row, kb_mem, kb_draw, kbt_mem,
                   kbt_draw, kbl_mem, kbl_draw, rnd_draw, poses, goals, start, active,
                   blocked, blocked_run, immobilised, winner, steps, reach, closest, visited,
                   cells, cover_ny, oor, oor_graded, blocked_steps, max_command, robot_steps,
                   inputs, flat_in, commands, flat_cmd, t0, max_steps, rec_poses, rec_cmd,
                   rec_blocked, rec_inputs, noise, act_min, act_max, timing)


@kernel
def _replay_item(it, packed, item_ptr, block_ptr, block_net, block_lanes, history,
                 robot_kind, robot_row, kb_mem, kb_draw, kbt_mem, kbt_draw, kbl_mem, kbl_draw,
                 rnd_draw, steps, stream, flat_in, flat_cmd, out,
                 max_steps):  # pragma: no cover - compiled
    """:func:`replay_fused` for work item ``it``."""
    no_records = np.zeros((0, 1))
    n_rob = out.shape[2]
    g0 = item_ptr[it]
    g1 = item_ptr[it + 1]
    lanes = np.empty(LANES, dtype=np.int64)
    running = np.zeros(g1 - g0, dtype=np.bool_)
    named = False
    for r in range(g0 * n_rob, g1 * n_rob):
        named |= robot_kind[r] != KIND_NEURAL
    for t in range(max_steps):
        n_run = 0
        for g in range(g0, g1):
            running[g - g0] = steps[g] > t
            n_run += running[g - g0]
        if n_run == 0:
            break
        if stream.shape[0] > 0:
            for g in range(g0, g1):
                for r in range(g * n_rob, (g + 1) * n_rob):
                    for j in range(flat_in.shape[1]):
                        flat_in[r, j] = stream[g, t, r - g * n_rob, j]
        _think_networks(g0, block_ptr[it], block_ptr[it + 1], running, lanes, packed,
                        block_net, block_lanes, history, flat_in, flat_cmd, no_records,
                        no_records, n_rob)
        if named:
            _think_named(t, g0, g1, running, robot_kind, robot_row, kb_mem, kb_draw,
                         kbt_mem, kbt_draw, kbl_mem, kbl_draw, rnd_draw, flat_in, flat_cmd,
                         n_rob)
        for g in range(g0, g1):
            if running[g - g0]:
                for r in range(g * n_rob, (g + 1) * n_rob):
                    out[g, t, r - g * n_rob, 0] = flat_cmd[r, 0]
                    out[g, t, r - g * n_rob, 1] = flat_cmd[r, 1]


@parallel_kernel
def replay_items(packed, item_ptr, block_ptr, block_net, block_lanes, history, robot_kind,
                 robot_row, kb_mem, kb_draw, kbt_mem, kbt_draw, kbl_mem, kbl_draw, rnd_draw,
                 steps, stream, flat_in, out, max_steps):  # pragma: no cover - compiled
    """The think phase alone, on an input stream (:func:`replay_fused`), items in
    parallel."""
    flat_cmd = np.zeros((flat_in.shape[0], 2))
    for it in prange(item_ptr.shape[0] - 1):
        _replay_item(it, packed, item_ptr, block_ptr, block_net, block_lanes, history,
                     robot_kind, robot_row, kb_mem, kb_draw, kbt_mem, kbt_draw, kbl_mem,
                     kbl_draw, rnd_draw, steps, stream, flat_in, flat_cmd, out, max_steps)


def fused_supported(stepper, thinkers, blinding: bool = False) -> bool:
    """Whether :func:`run_fused` can play this batch (module docstring)."""
    if blinding or thinkers.user or thinkers.ref_nets:
        return False
    # The compiled step plays game by game (the reference backend, a generator the
    # kernel cannot draw from or one shared by games keep the NumPy step: Stepper).
    if not stepper.compiled_step():
        return False
    return all(ctrl.kind in FUSED_KINDS for ctrl, *_ in thinkers.named)


def _kernel(exact_kernel, precision: str):
    """The exact kernel, or its fast twin (``precision`` checked by the caller's
    :func:`_controller_tables`)."""
    return exact_kernel if precision == "exact" else fast(exact_kernel)


def _controller_tables(thinkers, g: int, item_games: int, precision: str = "exact") -> tuple:
    """The controller arguments of the fused kernels, from ``packed`` to ``rnd_draw``."""
    hist_t, _ = precision_dtypes(precision)
    n_rob = thinkers.r
    n = g * n_rob
    robot_kind = np.full(n, KIND_NEURAL, dtype=np.int8)
    robot_row = np.zeros(n, dtype=np.int64)
    sensing = (KIND_KB, KIND_KB_TABLE, KIND_KB_TABLE_LITERAL)
    mem = {k: np.zeros((0, 1)) for k in sensing}
    draw = {**{k: np.zeros((0, 1)) for k in sensing}, KIND_RANDOM: np.zeros((0, 1, 2))}
    for ctrl, robots, memory, draws in thinkers.named:
        robot_kind[robots] = ctrl.kind
        robot_row[robots] = np.arange(robots.size)
        mem[ctrl.kind] = memory
        if ctrl.kind in draw:
            draw[ctrl.kind] = np.ascontiguousarray(draws, dtype=np.float64)
    if thinkers.packed is not None:
        packed = thinkers.packed
        layout = fused_layout(g, thinkers.neural_idx, thinkers.robot_net, item_games, n_rob)
        history = aligned_zeros((layout[2].size, packed.rows, packed.max_neurons + 1, LANES),
                                hist_t)
        packed_args = packed.kernel_args(precision)
    else:  # no network plays: an empty layout, and any population for the types
        layout = fused_layout(g, np.zeros(0, np.int64), np.zeros(0, np.int64), item_games,
                              n_rob)
        history = np.zeros((0, 2, 1, LANES), dtype=hist_t)
        packed_args = _no_networks().kernel_args(precision)
    return (packed_args, *layout, history, robot_kind, robot_row, mem[KIND_KB],
            draw[KIND_KB], mem[KIND_KB_TABLE], draw[KIND_KB_TABLE], mem[KIND_KB_TABLE_LITERAL],
            draw[KIND_KB_TABLE_LITERAL], draw[KIND_RANDOM])


def _no_networks():
    from evbots.networks.initial import perceptron
    from evbots.networks.packed import pack_population

    return pack_population([perceptron(np.random.default_rng(0), 150, 1)])


def replay_supported(thinkers) -> bool:
    """Whether :func:`replay_fused` can replay these controllers."""
    if getattr(thinkers, "activity", None) is not None:
        return False
    return not (thinkers.reference or thinkers.user or thinkers.ref_nets) and all(
        ctrl.kind in FUSED_KINDS for ctrl, *_ in thinkers.named)


def replay_fused(thinkers, steps: np.ndarray, max_steps: int, n_inputs: int,
                 inputs: np.ndarray | None = None,
                 item_games: int = ITEM_GAMES, precision: str = "exact",
                 blind_row: np.ndarray | None = None) -> np.ndarray:
    """Raw commands ``(G, max_steps, 4, 2)`` of ``thinkers``' controllers fed an input
    stream, in one compiled call: :func:`evbots.game.replay.replay_commands` (game g runs
    ``steps[g]`` steps, later rows are zeros; ``inputs`` ``(G, max_steps, 4, n_inputs)``,
    or None for the blind stream: ``blind_row`` at every step, or every input 1.0 without
    it; ``precision``: the networks', module docstring)."""
    g = thinkers.g
    n_rob = thinkers.r
    tables = _controller_tables(thinkers, g, item_games, precision)
    flat_in = np.ones((g * n_rob, n_inputs))
    if blind_row is not None:
        flat_in[:] = blind_row
    stream = (np.zeros((0, 1, n_rob, n_inputs)) if inputs is None
              else np.ascontiguousarray(inputs, dtype=np.float64))
    out = np.zeros((g, max_steps, n_rob, 2))
    _kernel(replay_items, precision)(*tables, np.ascontiguousarray(steps, dtype=np.int64),
                                     stream, flat_in, out, int(max_steps))
    return out


def run_fused(stepper, thinkers, t0: int = 0, item_games: int = ITEM_GAMES,
              record: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray | None] | None = None
              ) -> None:
    """Play steps ``t0 ..`` of every running game of ``stepper`` to the end, with the
    controllers of ``thinkers``, in one compiled call (module docstring). The stepper's
    state ends as step-by-step play would leave it; ``thinkers`` keeps its own memories
    and histories of the step-by-step path untouched except the named controllers'
    memories, which advance as they would. ``record``: ``(poses (G, T + 1, 4, 3),
    commands (G, T, 4, 2), blocked (G, T, 4), inputs (G, T, 4, 150) or None)`` filled as
    :func:`~evbots.game.engine.play_matches` records (row ``t0`` of the poses is the
    caller's)."""
    if not fused_supported(stepper, thinkers):
        raise ValueError("this batch cannot be fused (fused_supported)")
    precision = stepper.options.precision
    tables = _controller_tables(thinkers, stepper.n_games, item_games, precision)
    s = stepper
    rec: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray | None]
    if record is None:
        n = s.n_robots
        rec = (np.zeros((0, 1, n, 3)), np.zeros((0, 1, n, 2)),
               np.zeros((0, 1, n), dtype=np.bool_), None)
    else:
        rec = record
    rec_inputs = rec[3] if rec[3] is not None else np.zeros((0, 1, s.n_robots, s.n_inputs))
    records = thinkers.activity
    if records is None:
        records = (np.zeros((0, 1)), np.zeros((0, 1)))
    profile = PROFILE
    n_items = tables[1].size - 1
    timing = np.zeros((n_items if profile is not None else 0, 5), dtype=np.int64)
    c0 = time.thread_time()
    play = _kernel(play_fused, precision)
    play(s._sense_args, s._sense_consts, s.sound_args(), s.food_args(), s.motion_args(),
         *tables, s.poses,
         s.goals, s.start, s.active, s.blocked, s.blocked_run, s.immobilised, s.winner,
         s.steps, s.reach, s.closest, s.visited, s.cells, s.cover_ny, s.oor, s.oor_graded,
         s.blocked_steps, s.max_command, s.robot_steps, s.inputs, int(t0), s.max_steps,
         rec[0], rec[1], rec[2], rec_inputs, s.noise_args(), *records, timing)
    if profile is not None:
        seconds = time.thread_time() - c0
        cycles = timing.sum(axis=0).astype(np.float64)
        if cycles[4] > 0:  # the calling thread's CPU time, split as the cycles were
            for k, part in enumerate(PROFILE_PARTS):
                profile[part] = profile.get(part, 0.0) + seconds * cycles[k] / cycles[4]
