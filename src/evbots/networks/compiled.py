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

from evbots._numba import kernel, parallel_kernel, prange
from evbots.networks.genome import LINEAR, RADIAL, SIGMOID

__all__ = ["step_network", "step_population", "step_population_serial"]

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
    robots,
    inputs,
    history,
    outputs,
):  # pragma: no cover - compiled
    """One step of eq 4.8 for every robot in ``robots``, all running network ``net``."""
    K = robots.shape[0]
    if K == 0:
        return
    g0 = neuron_ptr[net]
    N = neuron_ptr[net + 1] - g0
    D = history.shape[1]
    # 1-2: shift the history by one row, write the inputs into row 0
    for kk in range(K):
        r = robots[kk]
        for d in range(D - 1, 0, -1):
            for j in range(N):
                history[r, d, j] = history[r, d - 1, j]
        for j in range(n_inputs):
            history[r, 0, j] = inputs[r, j]
    # 3: neurons in order
    for n in range(n_inputs, N):
        g = g0 + n
        tau = np.int64(delays[g])
        kind = types[g]
        c0 = conn_ptr[g]
        cs = conn_split[g]
        c1 = conn_ptr[g + 1]
        if kind == _RADIAL:  # eq 4.5, one robot at a time (rare unit type)
            for kk in range(K):
                f = history[robots[kk], tau]
                h = history[robots[kk], tau + 1]
                acc = 0.0
                for c in range(c0, cs):
                    d = conn_w[c] - f[conn_src[c]]
                    acc += d * d
                for c in range(cs, c1):
                    d = conn_w[c] - h[conn_src[c]]
                    acc += d * d
                history[robots[kk], 0, n] = math.exp(-acc)
            continue
        b = bias[g]
        last = K - 1
        kk = 0
        while K - kk > 4:  # 8 lanes; past the end, lanes repeat the last robot
            f0 = history[robots[kk], tau]
            f1 = history[robots[min(kk + 1, last)], tau]
            f2 = history[robots[min(kk + 2, last)], tau]
            f3 = history[robots[min(kk + 3, last)], tau]
            f4 = history[robots[min(kk + 4, last)], tau]
            f5 = history[robots[min(kk + 5, last)], tau]
            f6 = history[robots[min(kk + 6, last)], tau]
            f7 = history[robots[min(kk + 7, last)], tau]
            a0 = a1 = a2 = a3 = a4 = a5 = a6 = a7 = 0.0
            for c in range(c0, cs):
                j = conn_src[c]
                w = conn_w[c]
                a0 += w * f0[j]
                a1 += w * f1[j]
                a2 += w * f2[j]
                a3 += w * f3[j]
                a4 += w * f4[j]
                a5 += w * f5[j]
                a6 += w * f6[j]
                a7 += w * f7[j]
            f0 = history[robots[kk], tau + 1]
            f1 = history[robots[min(kk + 1, last)], tau + 1]
            f2 = history[robots[min(kk + 2, last)], tau + 1]
            f3 = history[robots[min(kk + 3, last)], tau + 1]
            f4 = history[robots[min(kk + 4, last)], tau + 1]
            f5 = history[robots[min(kk + 5, last)], tau + 1]
            f6 = history[robots[min(kk + 6, last)], tau + 1]
            f7 = history[robots[min(kk + 7, last)], tau + 1]
            for c in range(cs, c1):
                j = conn_src[c]
                w = conn_w[c]
                a0 += w * f0[j]
                a1 += w * f1[j]
                a2 += w * f2[j]
                a3 += w * f3[j]
                a4 += w * f4[j]
                a5 += w * f5[j]
                a6 += w * f6[j]
                a7 += w * f7[j]
            history[robots[kk], 0, n] = _activate(kind, a0 + b)
            history[robots[min(kk + 1, last)], 0, n] = _activate(kind, a1 + b)
            history[robots[min(kk + 2, last)], 0, n] = _activate(kind, a2 + b)
            history[robots[min(kk + 3, last)], 0, n] = _activate(kind, a3 + b)
            history[robots[min(kk + 4, last)], 0, n] = _activate(kind, a4 + b)
            history[robots[min(kk + 5, last)], 0, n] = _activate(kind, a5 + b)
            history[robots[min(kk + 6, last)], 0, n] = _activate(kind, a6 + b)
            history[robots[min(kk + 7, last)], 0, n] = _activate(kind, a7 + b)
            kk += 8
        while K - kk > 1:  # 4 lanes, padded the same way
            f0 = history[robots[kk], tau]
            f1 = history[robots[min(kk + 1, last)], tau]
            f2 = history[robots[min(kk + 2, last)], tau]
            f3 = history[robots[min(kk + 3, last)], tau]
            a0 = a1 = a2 = a3 = 0.0
            for c in range(c0, cs):
                j = conn_src[c]
                w = conn_w[c]
                a0 += w * f0[j]
                a1 += w * f1[j]
                a2 += w * f2[j]
                a3 += w * f3[j]
            f0 = history[robots[kk], tau + 1]
            f1 = history[robots[min(kk + 1, last)], tau + 1]
            f2 = history[robots[min(kk + 2, last)], tau + 1]
            f3 = history[robots[min(kk + 3, last)], tau + 1]
            for c in range(cs, c1):
                j = conn_src[c]
                w = conn_w[c]
                a0 += w * f0[j]
                a1 += w * f1[j]
                a2 += w * f2[j]
                a3 += w * f3[j]
            history[robots[kk], 0, n] = _activate(kind, a0 + b)
            history[robots[min(kk + 1, last)], 0, n] = _activate(kind, a1 + b)
            history[robots[min(kk + 2, last)], 0, n] = _activate(kind, a2 + b)
            history[robots[min(kk + 3, last)], 0, n] = _activate(kind, a3 + b)
            kk += 4
        while kk < K:
            f0 = history[robots[kk], tau]
            a0 = 0.0
            for c in range(c0, cs):
                a0 += conn_w[c] * f0[conn_src[c]]
            f0 = history[robots[kk], tau + 1]
            for c in range(cs, c1):
                a0 += conn_w[c] * f0[conn_src[c]]
            history[robots[kk], 0, n] = _activate(kind, a0 + b)
            kk += 1
    # 4: raw outputs (eq 4.7)
    o0 = out_idx[net, 0]
    o1 = out_idx[net, 1]
    for kk in range(K):
        r = robots[kk]
        outputs[r, 0] = history[r, 0, o0]
        outputs[r, 1] = history[r, 0, o1]


@kernel
def _group_robots(robot_net, active, n_networks):  # pragma: no cover - compiled
    """Active robots grouped by network: robots of net i are order[start[i]:start[i+1]]."""
    start = np.zeros(n_networks + 1, dtype=np.int64)
    for r in range(robot_net.shape[0]):
        if active[r]:
            start[robot_net[r] + 1] += 1
    for i in range(n_networks):
        start[i + 1] += start[i]
    fill = start[:-1].copy()
    order = np.empty(start[n_networks], dtype=np.int64)
    for r in range(robot_net.shape[0]):
        if active[r]:
            i = robot_net[r]
            order[fill[i]] = r
            fill[i] += 1
    return start, order


#: Largest group of robots one parallel work item steps (a multiple of the 8 lanes), so
#: that one network run by many robots (evaluation tournaments) still uses every thread.
CHUNK = 32


@kernel
def _work_items(start, chunk):  # pragma: no cover - compiled
    """Split each network's robot range into items of at most ``chunk`` robots.

    Returns (net, lo, hi): item k steps robots ``order[lo[k]:hi[k]]`` of network net[k].
    """
    P = start.shape[0] - 1
    n_items = 0
    for i in range(P):
        n_items += (start[i + 1] - start[i] + chunk - 1) // chunk
    net = np.empty(n_items, dtype=np.int64)
    lo = np.empty(n_items, dtype=np.int64)
    hi = np.empty(n_items, dtype=np.int64)
    k = 0
    for i in range(P):
        a = start[i]
        while a < start[i + 1]:
            net[k] = i
            lo[k] = a
            hi[k] = min(a + chunk, start[i + 1])
            a = hi[k]
            k += 1
    return net, lo, hi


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
    """One step for every active robot; work items (a network and up to CHUNK of its
    robots) in parallel (prange). Items touch disjoint robots, so there are no races."""
    P = neuron_ptr.shape[0] - 1
    start, order = _group_robots(robot_net, active, P)
    net, lo, hi = _work_items(start, CHUNK)
    for k in prange(net.shape[0]):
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
            net[k],
            order[lo[k] : hi[k]],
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
    """One step for every active robot, networks one after another."""
    P = neuron_ptr.shape[0] - 1
    start, order = _group_robots(robot_net, active, P)
    for i in range(P):
        if start[i + 1] > start[i]:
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
                i,
                order[start[i] : start[i + 1]],
                inputs,
                history,
                outputs,
            )
