"""Hand-written LLVM IR: the two loops of the network update that Numba cannot vectorise.

Why this module exists. :mod:`evbots.networks.compiled` updates the robots that run one
network side by side, ``LANES`` = 8 (or 4) of them in a history block
(:mod:`evbots.networks.packed`), so that each connection j -> n adds, for all of the
block's robots at once, ``acc[0:8] += w * h[row, j, 0:8]``: one vector load, multiply and
add, the same IEEE operations per lane as the reference's scalar ``a += w * h[j]``
(:mod:`evbots.networks.reference`), so every robot's sum keeps the reference's order and
the results stay bit for bit the reference's. Fastmath is banned project-wide (a
last-bit difference becomes another evolutionary run within a generation), and Numba
keeps LLVM's SLP vectorizer off, so the same loop written in Numba stays scalar code, one
add in flight per robot. The two loops are therefore written here as LLVM IR (Numba
intrinsics over llvmlite), with no fast-math flags and no contraction to fused
multiply-adds:

* :func:`lane_pair`: two neurons' sums advanced side by side, ``width`` lanes each (two
  independent chains in flight instead of one). Measured alone (docs/speed.md, fourth
  round: an LLVM-IR loop of 7,200 connections on 4 lanes), 0.93 ns a connection with one
  chain, 0.47 ns with two; a third chain would give 0.39 ns and was not written. Joining
  the three row stretches into one loop with a select per connection was slower (9.64 /
  12.91 us against 6.69 / 8.29 us per 4- / 8-lane block-step).
* :func:`inputs_into_row`: a block's inputs into its history row as 4 x 4 transposes in
  registers (one robot's 150 inputs are a row of ``inputs``, one input's lanes a row of
  the block) instead of one double at a time with a 64-byte stride: 6.69 / 8.29 us ->
  6.41-6.54 / 7.84-7.95 us per 4- / 8-lane block-step (``tools/speed_network.py``,
  docs/speed.md).

Both generators take the element type of the history (``"double"``, the exact path, or
``"float"``, the fast precision's float32 history, docs/speed.md, "Fast precision"): one
generator, two specialisations. The float forms read the same packed arrays (``conn_src``
holds ``ROW_BYTES * j``, the float row offset is half of it) and convert the float64
inputs to float32 on the way into the row; their values are what the same loop over
float32 numbers gives (each lane's sum in the reference's order; with ``fma`` per
connection where ``contract`` is asked).

The vector sigmoid of a block's lanes, also LLVM IR, is :mod:`evbots.networks.sigmoid`.
The agreement tests of ``tests/networks`` hold the compiled update to the reference bit
for bit.
"""

from __future__ import annotations

from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

from evbots._numba import fast_value

__all__ = ["LANES", "ROW_BYTES", "lane_pair", "inputs_into_row", "pair8", "pair4",
           "inputs8", "inputs4", "ELEMENTS"]

#: Robots per history block (see :mod:`evbots.networks.packed`).
LANES = 8
#: Bytes of one neuron's LANES activations in a history row; ``conn_src`` holds source
#: neurons as byte offsets ``ROW_BYTES * j`` (packed.py).
ROW_BYTES = LANES * 8
#: Element types of a history block: LLVM type, Numba type, bytes.
ELEMENTS = {"double": (ir.DoubleType(), types.float64, 8),
            "float": (ir.FloatType(), types.float32, 4)}


def lane_pair(width, elem="double", fma=False):
    """An intrinsic ``pair(hb, ffa, fba, ca, csa, c1a, acca, ffb, fbb, cb, csb, mb, src, w)``
    -> 2 * LANES floats: two neurons' sums advanced side by side, ``width`` lanes each.

    Neuron a continues from the per-lane partial sums ``acca`` (LANES floats, the first
    ``width`` used) at connection ``ca`` to its end ``c1a``; neuron b starts from 0.0 at
    ``cb`` and goes as far as ``mb`` but no further than a's connections last
    (``m = min(c1a - ca, mb - cb)`` connections). ``elem``: the history's element type
    (:data:`ELEMENTS`); ``fma``: each connection is one fused multiply-add (the fast
    precision) instead of a multiply and an add. Connection c of a neuron adds, per lane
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
        ret = types.UniTuple(nb_t, 2 * LANES)
        sig = ret(hb, ffa, fba, ca, csa, c1a, acca, ffb, fbb, cb, csb, mb, src, w)

        def codegen(context, builder, signature, args):
            i64 = ir.IntType(64)
            i32 = ir.IntType(32)
            i8p = ir.IntType(8).as_pointer()
            vec = ir.VectorType(ll_t, width)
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
                x = context.cast(builder, builder.extract_value(args[5], k),
                                 ta[5].types[k], nb_t)
                acc0 = builder.insert_element(acc0, x, ir.Constant(i32, k))
            acc_a = cgutils.alloca_once_value(builder, acc0)
            acc_b = cgutils.alloca_once_value(builder, ir.Constant(vec, None))

            def term(c, rows_p):
                j = builder.zext(builder.load(builder.gep(asrc.data, [c], inbounds=True)), i64)
                if shift:  # float rows: half the double row's byte offset
                    j = builder.lshr(j, ir.Constant(i64, shift))
                x = context.cast(builder, builder.load(builder.gep(aw.data, [c], inbounds=True)),
                                 ta[12].dtype, nb_t)
                row = builder.gep(rows_p, [j], inbounds=True)  # j: the byte offset
                h = builder.load(builder.bitcast(row, vec.as_pointer()), align=size)
                xs = builder.insert_element(ir.Constant(vec, ir.Undefined), x,
                                            ir.Constant(i32, 0))
                xs = builder.shuffle_vector(xs, ir.Constant(vec, ir.Undefined), splat)
                if fma:
                    return xs, h
                return builder.fmul(xs, h)

            fma_fn = (cgutils.get_or_insert_function(
                builder.module, ir.FunctionType(vec, [vec, vec, vec]),
                f"llvm.fma.v{width}{'f64' if size == 8 else 'f32'}") if fma else None)

            def add(acc_p, t):
                if fma:
                    builder.store(builder.call(fma_fn, [t[0], t[1], builder.load(acc_p)]),
                                  acc_p)
                else:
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
            zero = ir.Constant(ll_t, 0.0)
            vals = []
            for v in (va, vb):
                for k in range(LANES):
                    vals.append(builder.extract_element(v, ir.Constant(i32, k))
                                if k < width else zero)
            return context.make_tuple(builder, signature.return_type, vals)

        return sig, codegen

    ll_t, nb_t, size = ELEMENTS[elem]
    shift = (8 // size).bit_length() - 1  # conn_src holds double-row byte offsets
    return pair


#: Two neurons' sums of an 8-lane and of a 4-lane block (:func:`lane_pair`).
pair8 = lane_pair(LANES)
pair4 = lane_pair(4)


def inputs_into_row(width, elem="double"):
    """An intrinsic ``copy(hb, p, inputs, r, n_inputs)``: ``hb[p, j, l] = inputs[r[l], j]``
    for lanes ``l < width`` and inputs ``j < n_inputs`` (``r``: a tuple of LANES robot
    rows). It is a transpose (one robot's inputs are a row of ``inputs``, one input's
    lanes a row of the history block): per 4 inputs and 4 lanes, four vector loads, a
    4 x 4 transpose in registers and four vector stores, instead of 16 scalar copies with
    a 64-byte stride; the last ``n_inputs % 4`` inputs one by one. ``elem``: the history's
    element type (:data:`ELEMENTS`); the float64 inputs are rounded to it on the way."""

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
            out_vec = ir.VectorType(ll_t, 4)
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
                                                     ir.Constant(i64, row_bytes)),
                                         ir.Constant(i64, 4 * size * h))
                        dst = builder.gep(rowp, [at], inbounds=True)
                        o = out[k] if size == 8 else builder.fptrunc(out[k], out_vec)
                        builder.store(o, builder.bitcast(dst, out_vec.as_pointer()),
                                      align=size)
            with cgutils.for_range_slice(builder, n4, n64, ir.Constant(i64, 1)) as (j, _):
                off = builder.mul(j, ir.Constant(i64, 8))
                for k in range(width):
                    x = builder.load(builder.bitcast(builder.gep(rows[k], [off], inbounds=True),
                                                     f64.as_pointer()))
                    at = builder.add(builder.mul(j, ir.Constant(i64, row_bytes)),
                                     ir.Constant(i64, size * k))
                    if size != 8:
                        x = builder.fptrunc(x, ll_t)
                    builder.store(x, builder.bitcast(builder.gep(rowp, [at], inbounds=True),
                                                     ll_t.as_pointer()))
            return context.get_dummy_value()

        return sig, codegen

    ll_t, _, size = ELEMENTS[elem]
    row_bytes = LANES * size
    return copy


#: A block's inputs into its history row, 8 and 4 lanes (:func:`inputs_into_row`).
inputs8 = inputs_into_row(LANES)
inputs4 = inputs_into_row(4)
#: Their fast twins (float32 history, a fused multiply-add per connection).
fast_value(pair8, lane_pair(LANES, "float", fma=True))
fast_value(pair4, lane_pair(4, "float", fma=True))
fast_value(inputs8, inputs_into_row(LANES, "float"))
fast_value(inputs4, inputs_into_row(4, "float"))
