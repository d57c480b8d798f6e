"""Compiled (Numba) update of a whole population of networks for many robots at once.

Same semantics, same arithmetic and same operation order as
:mod:`evbots.networks.reference` (read its docstring for eq 4.8): results agree with the
reference bit for bit, and do not depend on how robots are batched or on thread count
(each robot's numbers are computed by the same sequence of operations whatever the batch).

Speed without fastmath (banned project-wide): a dot product summed left to right is
latency-bound (one add in flight). The kernels therefore vectorise *across robots that
run the same network*: for each connection j -> n they update 8 (or 4) independent
per-robot accumulators, ``a_k += w * h_k[j]``, so many adds are in flight while every
robot's sum keeps the reference's order.
A group that does not fill the lanes (K = 3, or K = 14 = 8 + 6) pads the spare lanes with
its last robot, computed again and written again with the same numbers: cheaper than
latency-bound one-robot passes, which are used only for a single left-over robot.
(A variant that first gathered the robots' rows into a robot-innermost work buffer, for
contiguous loads, measured about 10 % slower: LLVM does not turn the eight scalar chains
into vector code, and the gather costs more.)

Kernels (arguments are plain arrays and scalars, layout in :mod:`evbots.networks.packed`):

``step_network(neuron_ptr, types, delays, bias, conn_ptr, conn_split, conn_src, conn_w,
out_idx, n_inputs, net, robots, inputs, history, outputs)``
    SERIAL; advances the robots ``robots`` (int64 indices into the per-robot arrays), all
    running network ``net``, by one step. ``inputs`` (R, L) float64, ``history``
    (R, D, max_neurons) float64 C-contiguous, ``outputs`` (R, 2) float64 (written for
    these robots only). Callable from other ``@njit`` code (the game engine).
``step_population(<the same ten packed arguments>, robot_net, inputs, history, outputs,
active)``
    PARALLEL (prange over work items: a network and up to ``CHUNK`` = 32 of its robots);
    ``robot_net`` (R,) int64, ``active`` (R,) bool.
    Inactive robots are skipped: history and outputs untouched.
``step_population_serial(...)``
    Same signature and results, serial (for callers that parallelise over games).
"""

from __future__ import annotations

import math

import numpy as np
from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

from evbots._numba import kernel, parallel_kernel, prange
from evbots.networks.genome import LINEAR, RADIAL, SIGMOID

__all__ = [
    "EMPTY",
    "INACTIVE",
    "LANES",
    "robot_blocks",
    "step_network",
    "step_population",
    "step_population_serial",
]

#: Robots per history block (see :mod:`evbots.networks.packed`).
LANES = 8
#: ``lanes`` codes of :func:`step_network` for a lane without a robot / with an inactive one.
EMPTY = -1
INACTIVE = -2

_SIGMOID = SIGMOID
_LINEAR = LINEAR
_RADIAL = RADIAL


@kernel
def _activate(kind, u):  # pragma: no cover - compiled
    """Sigmoid, linear or step of u (eq 3.3, 3.4, 4.4)."""
    if kind == _SIGMOID:
        return 1.0 / (1.0 + math.exp(-u))
    if kind == _LINEAR:
        return u
    return 1.0 if u > 0.0 else 0.0


def _lane_dot(width):
    """An intrinsic ``dot(ff, fb, src, w, c0, cs, c1)`` -> ``width`` floats: for each lane l
    < width the sum ``0.0 + w[c0]*ff[src[c0], l] + ... + w[cs-1]*ff[src[cs-1], l] +
    w[cs]*fb[src[cs], l] + ... + w[c1-1]*fb[src[c1-1], l]``, left to right.

    ``ff``, ``fb``: (max_neurons, LANES) float64 with contiguous rows; ``src`` uint32,
    ``w`` float64. Written as one ``<width x double>`` accumulator in LLVM IR: per
    connection one vector load of ``ff[j, 0:width]``, one multiply by the broadcast
    weight, one add, which are exactly the per-lane IEEE operations of the scalar loop
    (no fastmath, no contraction to fma), so every lane's sum is bit for bit the scalar
    sum. (Numba leaves LLVM's SLP vectorizer off, so eight scalar accumulators stay
    scalar code; this writes the vector code directly.)
    """

    @intrinsic
    def dot(typingctx, ff, fb, src, w, c0, cs, c1):
        sig = types.UniTuple(types.float64, width)(ff, fb, src, w, c0, cs, c1)

        def codegen(context, builder, signature, args):
            ffv, fbv, srcv, wv, c0v, csv, c1v = args
            tff, tfb, tsrc, tw, tc0, tcs, tc1 = signature.args
            i64 = ir.IntType(64)
            i32 = ir.IntType(32)
            vec = ir.VectorType(ir.DoubleType(), width)
            c0v = context.cast(builder, c0v, tc0, types.int64)
            csv = context.cast(builder, csv, tcs, types.int64)
            c1v = context.cast(builder, c1v, tc1, types.int64)
            asrc = context.make_array(tsrc)(context, builder, srcv)
            aw = context.make_array(tw)(context, builder, wv)
            acc_p = cgutils.alloca_once_value(builder, ir.Constant(vec, None))
            splat = ir.Constant(ir.VectorType(i32, width), [0] * width)
            for tarr, arrv, lo, hi in ((tff, ffv, c0v, csv), (tfb, fbv, csv, c1v)):
                arr = context.make_array(tarr)(context, builder, arrv)
                stride = cgutils.unpack_tuple(builder, arr.strides, 2)[0]
                base = builder.bitcast(arr.data, ir.IntType(8).as_pointer())
                with cgutils.for_range_slice(builder, lo, hi, ir.Constant(i64, 1)) as (c, _):
                    j = builder.load(builder.gep(asrc.data, [c], inbounds=True))
                    j = builder.zext(j, i64)
                    x = builder.load(builder.gep(aw.data, [c], inbounds=True))
                    row = builder.gep(base, [builder.mul(j, stride)], inbounds=True)
                    h = builder.load(builder.bitcast(row, vec.as_pointer()), align=8)
                    xs = builder.insert_element(ir.Constant(vec, ir.Undefined), x,
                                                ir.Constant(i32, 0))
                    xs = builder.shuffle_vector(xs, ir.Constant(vec, ir.Undefined), splat)
                    acc = builder.load(acc_p)
                    builder.store(builder.fadd(acc, builder.fmul(xs, h)), acc_p)
            acc = builder.load(acc_p)
            vals = [builder.extract_element(acc, ir.Constant(i32, k)) for k in range(width)]
            return context.make_tuple(builder, signature.return_type, vals)

        return sig, codegen

    return dot


_dot8 = _lane_dot(LANES)
_dot4 = _lane_dot(4)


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
    # 2: the inputs into row 0
    row0 = hb[p]
    for l in range(W):
        r = lanes[l]
        if r >= 0:
            for j in range(n_inputs):
                row0[j, l] = inputs[r, j]
    # 3: neurons in order
    for n in range(n_inputs, N):
        g = g0 + n
        tau = np.int64(delays[g])
        kind = types[g]
        c0 = conn_ptr[g]
        cs = conn_split[g]
        c1 = conn_ptr[g + 1]
        ff = hb[(p + tau) % D]  # row tau, feedforward sources j < n: (max_neurons+1, LANES)
        fb = hb[(p + tau + 1) % D]  # row tau + 1, feedback sources j >= n
        if kind == _RADIAL:  # eq 4.5, one lane at a time (rare unit type)
            for l in range(W):
                acc = 0.0
                for c in range(c0, cs):
                    d = conn_w[c] - ff[conn_src[c], l]
                    acc += d * d
                for c in range(cs, c1):
                    d = conn_w[c] - fb[conn_src[c], l]
                    acc += d * d
                row0[n, l] = math.exp(-acc)
            continue
        b = bias[g]
        if W == LANES:
            a = _dot8(ff, fb, conn_src, conn_w, c0, cs, c1)
            row0[n, 0] = _activate(kind, a[0] + b)
            row0[n, 1] = _activate(kind, a[1] + b)
            row0[n, 2] = _activate(kind, a[2] + b)
            row0[n, 3] = _activate(kind, a[3] + b)
            row0[n, 4] = _activate(kind, a[4] + b)
            row0[n, 5] = _activate(kind, a[5] + b)
            row0[n, 6] = _activate(kind, a[6] + b)
            row0[n, 7] = _activate(kind, a[7] + b)
        else:
            a = _dot4(ff, fb, conn_src, conn_w, c0, cs, c1)
            row0[n, 0] = _activate(kind, a[0] + b)
            row0[n, 1] = _activate(kind, a[1] + b)
            row0[n, 2] = _activate(kind, a[2] + b)
            row0[n, 3] = _activate(kind, a[3] + b)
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
            outputs[r, 0] = row0[o0, l]
            outputs[r, 1] = row0[o1, l]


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
