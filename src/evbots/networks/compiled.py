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
scalar code: the vector loop is written as LLVM IR (:func:`_lane_pair`, an intrinsic; no
fastmath flags, no fma contraction). On top of that, neuron n + 1 is summed alongside
neuron n (two chains in flight) up to its connection from n, the one that needs n's new
activation; n + 1 is then finished alongside n + 2, and so on. A block with at most 4
robots (lanes 4..7 empty) uses 4-wide vectors. History rows form a ring per block (a
step turns the ring instead of copying rows), and the inner loops index the block by row
number, without making array views (whose atomic reference counts cost half the time).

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
"""

from __future__ import annotations

import math

import numpy as np
from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

from evbots._numba import kernel, parallel_kernel, prange
from evbots.networks.genome import BOUNDED, LINEAR, RADIAL, SIGMOID
from evbots.networks.sigmoid import EXP_TAB, VECTOR_SIGMOID, sigmoid_lanes

__all__ = [
    "EMPTY",
    "INACTIVE",
    "LANES",
    "robot_blocks",
    "sparse_rows",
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
_BOUNDED = BOUNDED
_VECTOR_SIGMOID = VECTOR_SIGMOID
_EXP_TAB = EXP_TAB
_sig4 = sigmoid_lanes[4]
_sig8 = sigmoid_lanes[8]
#: Bytes of one neuron's LANES activations in a history row; ``conn_src`` holds source
#: neurons as byte offsets ``ROW_BYTES * j`` (packed.py).
ROW_BYTES = LANES * 8
_ROW_SHIFT = ROW_BYTES.bit_length() - 1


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


def _lane_pair(width):
    """An intrinsic ``pair(hb, ffa, fba, ca, csa, c1a, acca, ffb, fbb, cb, csb, mb, src, w)``
    -> 2 * LANES floats: two neurons' sums advanced side by side, ``width`` lanes each.

    Neuron a continues from the per-lane partial sums ``acca`` (LANES floats, the first
    ``width`` used) at connection ``ca`` to its end ``c1a``; neuron b starts from 0.0 at
    ``cb`` and goes as far as ``mb`` but no further than a's connections last
    (``m = min(c1a - ca, mb - cb)`` connections). Connection c of a neuron adds, per lane
    l, ``w[c] * hb[row, src[c] / 64, l]`` (``src`` holds byte offsets in a history row,
    :mod:`evbots.networks.packed`) with ``row`` = its ``ff`` for c < its ``cs``, else its
    ``fb`` (``hb``: one history block (D, max_neurons + 1, LANES), C-contiguous; rows are
    given as indices so that no array views, with their reference counting, are made per
    neuron). Returns a's sums
    (lanes 0..LANES-1) and b's partial sums (LANES..2*LANES-1); lanes past ``width`` are 0.

    The two sums are independent chains (twice the adds in flight), and each is still
    summed connection by connection, left to right. Written in LLVM IR with ``<width x
    double>`` values: per connection a vector load of the source's ``width`` lanes of its
    row, a multiply by the broadcast weight and an add, exactly the per-lane IEEE
    operations of the scalar ``acc += w * h`` (no fastmath, no contraction to fma), so
    every lane is bit for bit the scalar sum. (Numba leaves LLVM's SLP vectorizer off, so
    scalar accumulators stay scalar code; this writes the vector code directly.)
    """

    @intrinsic
    def pair(typingctx, hb, ffa, fba, ca, csa, c1a, acca, ffb, fbb, cb, csb, mb, src, w):
        ret = types.UniTuple(types.float64, 2 * LANES)
        sig = ret(hb, ffa, fba, ca, csa, c1a, acca, ffb, fbb, cb, csb, mb, src, w)

        def codegen(context, builder, signature, args):
            i64 = ir.IntType(64)
            i32 = ir.IntType(32)
            i8p = ir.IntType(8).as_pointer()
            vec = ir.VectorType(ir.DoubleType(), width)
            splat = ir.Constant(ir.VectorType(i32, width), [0] * width)
            ta = signature.args[1:]
            hbv = args[0]
            args = args[1:]
            ints = [
                context.cast(builder, args[k], ta[k], types.int64)
                for k in (0, 1, 2, 3, 4, 6, 7, 8, 9, 10)
            ]
            ffa_r, fba_r, ca_, csa_, c1a_, ffb_r, fbb_r, cb_, csb_, mb_ = ints
            asrc = context.make_array(ta[11])(context, builder, args[11])
            aw = context.make_array(ta[12])(context, builder, args[12])
            ahb = context.make_array(signature.args[0])(context, builder, hbv)
            row_stride = cgutils.unpack_tuple(builder, ahb.strides, 3)[0]
            hb_p = builder.bitcast(ahb.data, i8p)

            def rows(r):  # pointer to hb[r, 0, 0]
                return builder.gep(hb_p, [builder.mul(r, row_stride)], inbounds=True)

            ffa_p, fba_p, ffb_p, fbb_p = rows(ffa_r), rows(fba_r), rows(ffb_r), rows(fbb_r)
            acc0 = ir.Constant(vec, None)
            for k in range(width):
                x = builder.extract_value(args[5], k)
                acc0 = builder.insert_element(acc0, x, ir.Constant(i32, k))
            acc_a = cgutils.alloca_once_value(builder, acc0)
            acc_b = cgutils.alloca_once_value(builder, ir.Constant(vec, None))

            def term(c, rows_p):
                j = builder.zext(builder.load(builder.gep(asrc.data, [c], inbounds=True)), i64)
                x = builder.load(builder.gep(aw.data, [c], inbounds=True))
                row = builder.gep(rows_p, [j], inbounds=True)  # j: the byte offset
                h = builder.load(builder.bitcast(row, vec.as_pointer()), align=8)
                xs = builder.insert_element(ir.Constant(vec, ir.Undefined), x,
                                            ir.Constant(i32, 0))
                xs = builder.shuffle_vector(xs, ir.Constant(vec, ir.Undefined), splat)
                return builder.fmul(xs, h)

            def add(acc_p, t):
                builder.store(builder.fadd(builder.load(acc_p), t), acc_p)

            def smin(x, y):
                return builder.select(builder.icmp_signed("<", x, y), x, y)

            def smax(x, y):
                return builder.select(builder.icmp_signed(">", x, y), x, y)

            def clamp(x, hi):
                return smin(smax(x, ir.Constant(i64, 0)), hi)

            one = ir.Constant(i64, 1)
            m = clamp(smin(builder.sub(c1a_, ca_), builder.sub(mb_, cb_)), builder.sub(c1a_, ca_))
            # joint steps i = 0..m-1 (a at ca + i, b at cb + i) in three stretches with
            # fixed rows: before both splits, between them, after both
            ka = clamp(builder.sub(csa_, ca_), m)
            kb = clamp(builder.sub(csb_, cb_), m)
            lo = smin(ka, kb)
            hi = smax(ka, kb)
            a_first = builder.icmp_signed("<=", ka, kb)  # a switches to fb first
            stretches = (
                (ir.Constant(i64, 0), lo, ffa_p, ffb_p),
                (lo, hi, builder.select(a_first, fba_p, ffa_p),
                 builder.select(a_first, ffb_p, fbb_p)),
                (hi, m, fba_p, fbb_p),
            )
            for s0, s1, pa, pb in stretches:
                with cgutils.for_range_slice(builder, s0, s1, one) as (i, _):
                    ta_ = term(builder.add(ca_, i), pa)
                    tb_ = term(builder.add(cb_, i), pb)
                    add(acc_a, ta_)
                    add(acc_b, tb_)
            # the rest of a alone
            rest = builder.add(ca_, m)
            mid = smax(rest, smin(csa_, c1a_))
            with cgutils.for_range_slice(builder, rest, mid, one) as (c, _):
                add(acc_a, term(c, ffa_p))
            with cgutils.for_range_slice(builder, mid, c1a_, one) as (c, _):
                add(acc_a, term(c, fba_p))
            va = builder.load(acc_a)
            vb = builder.load(acc_b)
            zero = ir.Constant(ir.DoubleType(), 0.0)
            vals = []
            for v in (va, vb):
                for k in range(LANES):
                    vals.append(builder.extract_element(v, ir.Constant(i32, k))
                                if k < width else zero)
            return context.make_tuple(builder, signature.return_type, vals)

        return sig, codegen

    return pair


_pair8 = _lane_pair(LANES)
_pair4 = _lane_pair(4)


def _inputs_into_row(width):
    """An intrinsic ``copy(hb, p, inputs, r, n_inputs)``: ``hb[p, j, l] = inputs[r[l], j]``
    for lanes ``l < width`` and inputs ``j < n_inputs`` (``r``: a tuple of LANES robot
    rows). It is a transpose (one robot's inputs are a row of ``inputs``, one input's
    lanes a row of the history block): per 4 inputs and 4 lanes, four vector loads, a
    4 x 4 transpose in registers and four vector stores, instead of 16 scalar copies with
    a 64-byte stride; the last ``n_inputs % 4`` inputs one by one."""

    @intrinsic
    def copy(typingctx, hb, p, inputs, r, n_inputs):
        if getattr(inputs, "layout", None) != "C":  # rows of contiguous inputs only
            return None
        sig = types.void(hb, p, inputs, r, n_inputs)

        def codegen(context, builder, signature, args):
            i64 = ir.IntType(64)
            i32 = ir.IntType(32)
            f64 = ir.DoubleType()
            i8p = ir.IntType(8).as_pointer()
            vec = ir.VectorType(f64, 4)
            hb_v, p_v, in_v, r_v, n_v = args
            ta = signature.args
            ahb = context.make_array(ta[0])(context, builder, hb_v)
            ain = context.make_array(ta[2])(context, builder, in_v)
            row_stride = cgutils.unpack_tuple(builder, ahb.strides, 3)[0]
            in_stride = cgutils.unpack_tuple(builder, ain.strides, 2)[0]
            p64 = context.cast(builder, p_v, ta[1], types.int64)
            n64 = context.cast(builder, n_v, ta[4], types.int64)
            rowp = builder.gep(builder.bitcast(ahb.data, i8p),
                               [builder.mul(p64, row_stride)], inbounds=True)
            inp = builder.bitcast(ain.data, i8p)
            rows = [builder.gep(inp, [builder.mul(builder.extract_value(r_v, k), in_stride)],
                                inbounds=True) for k in range(width)]
            n4 = builder.and_(n64, ir.Constant(i64, -4))

            def shuf(a, b, idx):
                return builder.shuffle_vector(a, b, ir.Constant(ir.VectorType(i32, 4), idx))

            with cgutils.for_range_slice(builder, ir.Constant(i64, 0), n4,
                                         ir.Constant(i64, 4)) as (j, _):
                off = builder.mul(j, ir.Constant(i64, 8))
                for h in range(width // 4):
                    v = [builder.load(builder.bitcast(builder.gep(rows[4 * h + k], [off],
                                                                  inbounds=True),
                                                      vec.as_pointer()), align=8)
                         for k in range(4)]
                    a = shuf(v[0], v[1], [0, 4, 2, 6])
                    b = shuf(v[0], v[1], [1, 5, 3, 7])
                    c = shuf(v[2], v[3], [0, 4, 2, 6])
                    d = shuf(v[2], v[3], [1, 5, 3, 7])
                    out = (shuf(a, c, [0, 1, 4, 5]), shuf(b, d, [0, 1, 4, 5]),
                           shuf(a, c, [2, 3, 6, 7]), shuf(b, d, [2, 3, 6, 7]))
                    for k in range(4):  # input j + k, lanes 4 h .. 4 h + 3
                        at = builder.add(builder.mul(builder.add(j, ir.Constant(i64, k)),
                                                     ir.Constant(i64, ROW_BYTES)),
                                         ir.Constant(i64, 32 * h))
                        dst = builder.gep(rowp, [at], inbounds=True)
                        builder.store(out[k], builder.bitcast(dst, vec.as_pointer()), align=8)
            with cgutils.for_range_slice(builder, n4, n64, ir.Constant(i64, 1)) as (j, _):
                off = builder.mul(j, ir.Constant(i64, 8))
                for k in range(width):
                    x = builder.load(builder.bitcast(builder.gep(rows[k], [off], inbounds=True),
                                                     f64.as_pointer()))
                    at = builder.add(builder.mul(j, ir.Constant(i64, ROW_BYTES)),
                                     ir.Constant(i64, 8 * k))
                    builder.store(x, builder.bitcast(builder.gep(rowp, [at], inbounds=True),
                                                     f64.as_pointer()))
            return context.get_dummy_value()

        return sig, codegen

    return copy


_inputs8 = _inputs_into_row(LANES)
_inputs4 = _inputs_into_row(4)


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
    # 3: neurons in order, two at a time: neuron n is finished while neuron n + 1 runs
    # alongside it up to its first connection that needs n's new activation (from n
    # itself, tau(n + 1) = 0); n + 1 is then finished alongside n + 2, and so on
    acc = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)  # partial sums of neuron n, from pos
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
                acc = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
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
