"""Compiled (Numba) update of a whole population of networks for many robots at once.

Same semantics, same arithmetic and same operation order as
:mod:`evbots.networks.reference` (read its docstring for eq 4.8): results agree with the
reference bit for bit, and do not depend on how robots are batched or on thread count
(each robot's numbers are computed by the same sequence of operations whatever the batch).

Speed without fastmath (banned project-wide): a dot product summed left to right is
latency-bound (one add in flight). The kernels therefore vectorise *across robots that
run the same network*: robots of one network share history blocks of ``LANES`` = 8 lanes
(layout in :mod:`evbots.networks.packed`: ``history[block, row, neuron, lane]``), so for
each connection j -> n the 8 (or 4) robots' source activations are one contiguous vector,
``acc[0:8] += w * h[row, j, 0:8]``: one vector load, multiply and add, the same IEEE
operations per lane as the scalar ``a_k += w * h_k[j]``, so every robot's sum keeps the
reference's order. Numba keeps LLVM's SLP vectorizer off, so scalar accumulators stay
scalar code: the vector loop is written as LLVM IR (:mod:`evbots.networks.lane_ir`, which
says why and what it saves; no fastmath flags, no fma contraction). On top of that,
neuron n + 1 is summed alongside neuron n (two chains in flight) up to its connection
from n, the one that needs n's new activation; n + 1 is then finished alongside n + 2,
and so on. A block with at most 4 robots (lanes 4..7 empty) uses 4-wide vectors. History
rows form a ring per block (a step turns the ring instead of copying rows), and the inner
loops index the block by row number, without making array views (whose atomic reference
counts cost half the time).

Kernels (arguments are plain arrays and scalars, layout in :mod:`evbots.networks.packed`):

``step_network(neuron_ptr, types, delays, bias, conn_ptr, conn_split, conn_src, conn_w,
out_idx, n_inputs, net, lanes, block, inputs, history, outputs)``
    SERIAL; advances the robots in the lanes of ``history[block]``, all running network
    ``net``, by one step. ``lanes`` (LANES,) int64: the robot index in each lane, or
    ``EMPTY`` (no robot) or ``INACTIVE`` (a robot whose history stays as it is).
    ``inputs`` (R, L) float64, ``history`` (B, D, max_neurons + 1, LANES) float64
    C-contiguous, ``outputs`` (R, 2) float64 (written for the stepped robots only).
    Callable from other ``@njit`` code. :func:`robot_blocks` gives every block's network
    and lanes for a ``robot_net``.
``step_population(<the same ten packed arguments>, robot_net, inputs, history, outputs,
active)``
    PARALLEL (prange over the history blocks, in an order that spreads each network's
    blocks over the threads); ``robot_net`` (R,) int64, ``active`` (R,) bool, ``history``
    from ``new_history(packed, robot_net)``. Inactive robots are skipped: history and
    outputs untouched.
``step_population_serial(...)``
    Same signature and results, serial (for callers that parallelise over games).

The fast precision (docs/speed.md, "Fast precision") compiles these same functions as
their fast twins (:func:`evbots._numba.fast`): ``history``, ``bias`` and ``conn_w`` are
float32, the element type ``_F`` is ``np.float32`` (the partial sums start at
``_F(0.0)``), the lane loops are :mod:`evbots.networks.lane_ir`'s float forms with a fused
multiply-add per connection, and the sigmoid is :func:`evbots.networks.sigmoid.fast_lanes`.
"""

from __future__ import annotations

import math

import numpy as np

from evbots._numba import fast_names, kernel, parallel_kernel, prange
from evbots.networks.genome import BOUNDED, LINEAR, NEARNESS, RADIAL, SIGMOID
from evbots.networks.lane_ir import LANES, ROW_BYTES
from evbots.networks.lane_ir import inputs4 as _inputs4
from evbots.networks.lane_ir import inputs8 as _inputs8
from evbots.networks.lane_ir import pair4 as _pair4
from evbots.networks.lane_ir import pair8 as _pair8
from evbots.networks.sigmoid import EXP_TAB, VECTOR_SIGMOID, sigmoid_lanes

__all__ = [
    "EMPTY",
    "INACTIVE",
    "robot_blocks",
    "sparse_rows",
    "step_network",
    "step_population",
    "step_population_serial",
]

#: ``lanes`` codes of :func:`step_network` for a lane without a robot / with an inactive one.
EMPTY = -1
INACTIVE = -2

_SIGMOID = SIGMOID
_LINEAR = LINEAR
_RADIAL = RADIAL
_BOUNDED = BOUNDED
_NEARNESS = NEARNESS
_VECTOR_SIGMOID = VECTOR_SIGMOID
_EXP_TAB = EXP_TAB
_sig4 = sigmoid_lanes[4]
_sig8 = sigmoid_lanes[8]
#: ``ROW_BYTES`` (one neuron's LANES activations in a history row) as a shift.
_ROW_SHIFT = ROW_BYTES.bit_length() - 1
#: The element type of a history block and of the partial sums (float32 in the fast twins).
_F = np.float64
fast_names(__name__, _F=np.float32, _VECTOR_SIGMOID=True)


@kernel
def _ring(x, D):  # pragma: no cover - compiled
    """``x % D`` for ``0 <= x < 2 D``: a physical ring row ``p + tau`` or ``p + tau + 1``
    (``p < D``, ``tau <= D - 2``), without an integer division (four a neuron)."""
    return x - D if x >= D else x


@kernel
def _activate(kind, u):  # pragma: no cover - compiled
    """Sigmoid, linear, bounded linear or step of u (eq 3.3, 3.4, 4.4)."""
    if kind == _SIGMOID:
        return 1.0 / (1.0 + math.exp(-u))
    if kind == _LINEAR:
        return u
    if kind == _BOUNDED:
        return min(1.0, max(-1.0, u))
    return 1.0 if u > 0.0 else 0.0


@kernel
def step_network(
    neuron_ptr,
    types,
    delays,
    bias,
    conn_ptr,
    conn_split,
    conn_src,
    conn_w,
    out_idx,
    n_inputs,
    net,
    lanes,
    block,
    inputs,
    history,
    outputs,
):  # pragma: no cover - compiled
    """One step of eq 4.8 for the robots in the lanes of ``history[block]``, all running
    network ``net``. ``lanes[l]`` is the robot in lane l (>= 0, stepped), ``INACTIVE``
    (a robot that keeps its history) or ``EMPTY`` (no robot: contents are scratch).
    """
    W = LANES
    if lanes[4] == EMPTY and lanes[5] == EMPTY and lanes[6] == EMPTY and lanes[7] == EMPTY:
        W = 4  # lanes 4..7 hold no robot: 4-wide arithmetic
    n_on = 0
    n_keep = 0
    for l in range(LANES):
        if lanes[l] >= 0:
            n_on += 1
        elif lanes[l] == INACTIVE:
            n_keep += 1
    if n_on == 0:
        return
    g0 = neuron_ptr[net]
    N = neuron_ptr[net + 1] - g0
    hb = history[block]  # (D, max_neurons + 1, LANES)
    D = hb.shape[0]
    M = hb.shape[1] - 1
    # 1: the ring of rows turns by one: logical row k is physical row (p + k) % D, and
    # the new row 0 is the old row D - 1 (the oldest, dropped)
    p = (np.int64(hb[0, M, 0]) + D - 1) % D
    hb[0, M, 0] = p
    # inactive robots' lanes are saved, and put back turned the other way below
    keep = np.empty((n_keep, D, N))
    k = 0
    for l in range(LANES):
        if lanes[l] == INACTIVE:
            for d in range(D):
                for j in range(N):
                    keep[k, d, j] = hb[d, j, l]
            k += 1
    # 2: the inputs into row 0 (a lane without a robot to step copies another lane's
    # robot: an empty lane's contents are scratch, an inactive one's is put back below)
    rf = 0
    for l in range(LANES - 1, -1, -1):
        if lanes[l] >= 0:
            rf = lanes[l]
    rs = (lanes[0] if lanes[0] >= 0 else rf, lanes[1] if lanes[1] >= 0 else rf,
          lanes[2] if lanes[2] >= 0 else rf, lanes[3] if lanes[3] >= 0 else rf,
          lanes[4] if lanes[4] >= 0 else rf, lanes[5] if lanes[5] >= 0 else rf,
          lanes[6] if lanes[6] >= 0 else rf, lanes[7] if lanes[7] >= 0 else rf)
    if W == LANES:
        _inputs8(hb, p, inputs, rs, n_inputs)
    else:
        _inputs4(hb, p, inputs, rs, n_inputs)
    # nearness inputs hold 1 - x (the reference's operation, lane by lane); out_idx[net, 2]
    # is 1 + the network's last nearness input (0: none, no loop)
    for j in range(out_idx[net, 2]):
        if types[g0 + j] == _NEARNESS:
            for l in range(W):
                hb[p, j, l] = _F(1.0) - hb[p, j, l]
    # 3: neurons in order, two at a time: neuron n is finished while neuron n + 1 runs
    # alongside it up to its first connection that needs n's new activation (from n
    # itself, tau(n + 1) = 0); n + 1 is then finished alongside n + 2, and so on
    z = _F(0.0)
    acc = (z, z, z, z, z, z, z, z)  # partial sums of neuron n, from pos
    pos = conn_ptr[g0 + n_inputs] if N > n_inputs else 0
    for n in range(n_inputs, N):
        g = g0 + n
        tau = np.int64(delays[g])
        kind = types[g]
        c0 = conn_ptr[g]
        cs = conn_split[g]
        c1 = conn_ptr[g + 1]
        ff = _ring(p + tau, D)  # row tau: feedforward sources j < n
        fb = _ring(p + tau + 1, D)  # row tau + 1: feedback sources j >= n
        if kind == _RADIAL:  # eq 4.5, one lane at a time (rare unit type)
            for l in range(W):
                racc = 0.0
                for c in range(c0, cs):
                    d = conn_w[c] - hb[ff, conn_src[c] >> _ROW_SHIFT, l]
                    racc += d * d
                for c in range(cs, c1):
                    d = conn_w[c] - hb[fb, conn_src[c] >> _ROW_SHIFT, l]
                    racc += d * d
                hb[p, n, l] = math.exp(-racc)
            if n + 1 < N:  # the next neuron starts afresh
                acc = (z, z, z, z, z, z, z, z)
                pos = conn_ptr[g + 1]
            continue
        # neuron n + 1 alongside, unless there is none or it is radial (zero length)
        ffb = ff
        fbb = fb
        cb = c1
        csb = c1
        mb = c1
        if n + 1 < N and types[g + 1] != _RADIAL:
            taub = np.int64(delays[g + 1])
            ffb = _ring(p + taub, D)
            fbb = _ring(p + taub + 1, D)
            cb = conn_ptr[g + 1]
            csb = conn_split[g + 1]
            mb = conn_ptr[g + 2]
            # feedforward sources are ascending and < n + 1: n, if there, is the last
            if taub == 0 and csb > cb and conn_src[csb - 1] == n * ROW_BYTES:
                mb = csb - 1
        if W == LANES:
            res = _pair8(hb, ff, fb, pos, cs, c1, acc, ffb, fbb, cb, csb, mb, conn_src, conn_w)
        else:
            res = _pair4(hb, ff, fb, pos, cs, c1, acc, ffb, fbb, cb, csb, mb, conn_src, conn_w)
        b = bias[g]
        done = False
        if _VECTOR_SIGMOID and kind == _SIGMOID:  # all lanes at once, libm's exp (sigmoid.py)
            if W == LANES:
                done = _sig8(res, b, _EXP_TAB, hb, p, n)
            else:
                done = _sig4(res, b, _EXP_TAB, hb, p, n)
        if not done:
            hb[p, n, 0] = _activate(kind, res[0] + b)
            hb[p, n, 1] = _activate(kind, res[1] + b)
            hb[p, n, 2] = _activate(kind, res[2] + b)
            hb[p, n, 3] = _activate(kind, res[3] + b)
            if W == LANES:
                hb[p, n, 4] = _activate(kind, res[4] + b)
                hb[p, n, 5] = _activate(kind, res[5] + b)
                hb[p, n, 6] = _activate(kind, res[6] + b)
                hb[p, n, 7] = _activate(kind, res[7] + b)
        acc = (res[8], res[9], res[10], res[11], res[12], res[13], res[14], res[15])
        pos = cb + max(min(c1 - pos, mb - cb), 0)
    # inactive robots: physical row i takes the saved row i + 1, so that their logical
    # rows are what they were
    k = 0
    for l in range(LANES):
        if lanes[l] == INACTIVE:
            for d in range(D):
                dd = d + 1 if d + 1 < D else 0
                for j in range(N):
                    hb[d, j, l] = keep[k, dd, j]
            k += 1
    # 4: raw outputs (eq 4.7)
    o0 = out_idx[net, 0]
    o1 = out_idx[net, 1]
    for l in range(W):
        r = lanes[l]
        if r >= 0:
            outputs[r, 0] = hb[p, o0, l]
            outputs[r, 1] = hb[p, o1, l]


@kernel
def robot_blocks(robot_net, n_networks):  # pragma: no cover - compiled
    """Where each robot's history lives (the layout of :mod:`evbots.networks.packed`).

    Robots of network i, in ascending robot order, fill blocks of ``LANES`` lanes: the
    k-th of them is lane ``k % LANES`` of block ``bstart[i] + k // LANES``, with
    ``bstart[i]`` = the blocks of networks 0..i-1. Returns ``(bnet, lanes)``: block b holds
    robots of network ``bnet[b]``, ``lanes[b, l]`` is the robot in lane l (-1 if empty).
    """
    P = n_networks
    R = robot_net.shape[0]
    count = np.zeros(P, dtype=np.int64)
    for r in range(R):
        count[robot_net[r]] += 1
    bstart = np.zeros(P + 1, dtype=np.int64)
    for i in range(P):
        bstart[i + 1] = bstart[i] + (count[i] + LANES - 1) // LANES
    nb = bstart[P]
    bnet = np.empty(nb, dtype=np.int64)
    lanes = np.empty((nb, LANES), dtype=np.int64)
    for i in range(P):
        for b in range(bstart[i], bstart[i + 1]):
            bnet[b] = i
            for l in range(LANES):
                lanes[b, l] = -1
    fill = np.zeros(P, dtype=np.int64)
    for r in range(R):
        i = robot_net[r]
        k = fill[i]
        lanes[bstart[i] + k // LANES, k % LANES] = r
        fill[i] = k + 1
    return bnet, lanes


@kernel
def _active_blocks(robot_net, active, n_networks):  # pragma: no cover - compiled
    """:func:`robot_blocks` with the inactive robots' lanes set to ``INACTIVE``."""
    bnet, lanes = robot_blocks(robot_net, n_networks)
    for b in range(lanes.shape[0]):
        for l in range(LANES):
            r = lanes[b, l]
            if r >= 0 and not active[r]:
                lanes[b, l] = INACTIVE
    return bnet, lanes


@kernel
def _spread(bnet):  # pragma: no cover - compiled
    """Block order in which each network's blocks are spread evenly over the sequence
    (block k of a network's m blocks sorts at (k + 1/2) / m): any contiguous run of the
    order gets its share of every network's blocks, so threads get balanced work."""
    nb = bnet.shape[0]
    key = np.empty(nb)
    b = 0
    while b < nb:
        e = b
        while e < nb and bnet[e] == bnet[b]:
            e += 1
        for k in range(b, e):
            key[k] = (k - b + 0.5) / (e - b)
        b = e
    return np.argsort(key, kind="mergesort")


@parallel_kernel
def step_population(
    neuron_ptr,
    types,
    delays,
    bias,
    conn_ptr,
    conn_split,
    conn_src,
    conn_w,
    out_idx,
    n_inputs,
    robot_net,
    inputs,
    history,
    outputs,
    active,
):  # pragma: no cover - compiled
    """One step for every active robot; blocks in parallel (prange). Blocks hold disjoint
    robots, so there are no races. prange hands each thread a contiguous range of
    iterations, so the blocks are visited in :func:`_spread` order: the blocks of a network
    run by many robots are spread over all threads."""
    P = neuron_ptr.shape[0] - 1
    bnet, lanes = _active_blocks(robot_net, active, P)
    order = _spread(bnet)
    for k in prange(order.shape[0]):
        b = order[k]
        step_network(
            neuron_ptr,
            types,
            delays,
            bias,
            conn_ptr,
            conn_split,
            conn_src,
            conn_w,
            out_idx,
            n_inputs,
            bnet[b],
            lanes[b],
            b,
            inputs,
            history,
            outputs,
        )


@kernel
def step_population_serial(
    neuron_ptr,
    types,
    delays,
    bias,
    conn_ptr,
    conn_split,
    conn_src,
    conn_w,
    out_idx,
    n_inputs,
    robot_net,
    inputs,
    history,
    outputs,
    active,
):  # pragma: no cover - compiled
    """One step for every active robot, blocks one after another."""
    P = neuron_ptr.shape[0] - 1
    bnet, lanes = _active_blocks(robot_net, active, P)
    for b in range(bnet.shape[0]):
        step_network(
            neuron_ptr,
            types,
            delays,
            bias,
            conn_ptr,
            conn_split,
            conn_src,
            conn_w,
            out_idx,
            n_inputs,
            bnet[b],
            lanes[b],
            b,
            inputs,
            history,
            outputs,
        )


@kernel
def sparse_rows(mask: np.ndarray, weights: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(incoming count per neuron, feedforward count per neuron, sources as the byte
    offsets ``64 * j``, weights) of the existing connections j -> n of one network, row
    by row with ascending sources (row-major order over ``mask[:, :N]``): its part of the
    packed arrays (:func:`evbots.networks.packed.pack_population`)."""
    n = mask.shape[0]
    total = 0
    for i in range(n):
        for j in range(n):
            total += mask[i, j]
    count = np.zeros(n, dtype=np.int64)
    split = np.zeros(n, dtype=np.int64)
    src = np.empty(total, dtype=np.uint32)
    w = np.empty(total, dtype=np.float64)
    k = 0
    for i in range(n):
        k0 = k
        for j in range(n):
            if mask[i, j]:
                src[k] = 64 * j
                w[k] = weights[i, j]
                k += 1
        count[i] = k - k0
        ff = 0
        for j in range(min(i, n)):
            ff += mask[i, j]
        split[i] = ff
    return count, split, src, w
