"""The sigmoid of a history block's lanes as vector code, bit for bit libm's.

The sigmoid ``1 / (1 + exp(-u))`` (eq 3.3) calls ``exp`` once per robot and neuron; the
reference (:mod:`evbots.networks.reference`) calls Python's ``math.exp``, the C library's
``exp``, and the scalar kernels call the same function (Numba lowers ``math.exp`` to it).
A call costs about 17 cycles: about a third of a network step. :func:`sigmoid_lanes`
computes 4 or 8 lanes at once with the **same operations as the C library's exp** on the
platform where evbots is developed and tested: glibc 2.28 or later on x86-64 with FMA,
whose ``exp`` (``__exp_fma``) is ARM's optimized-routines ``exp.c`` (a table of N = 128,
a polynomial of order 5; MIT licence, Copyright (c) 2018-2025 Arm Limited) compiled with
fused multiply-adds. Its main path, for ``2**-54 <= |x| < 512``, as read from the
machine code of glibc 2.36's ``libm.so.6`` (Debian 12)::

    kd = fma(x, InvLn2N, Shift); ki = bits(kd); kd = kd - Shift
    r = fma(kd, NegLn2loN, fma(kd, NegLn2hiN, x))
    i = 2 * (ki mod 128); tail = T[i]; sbits = T[i + 1] + (ki << 45)
    r2 = r * r
    tmp = fma(r2 * r2, fma(r, C5, C4), fma(fma(r, C3, C2), r2, r + tail))
    exp(x) = fma(scale, tmp, scale), scale = double(sbits)

Each lane does exactly these IEEE operations (``llvm.fma``, no fast-math flags), so each
lane's ``exp`` is the library's, and the sigmoid's add and division are the scalar ones
on vectors. A block where any lane's ``-u`` is off the main path (tiny, at least 512 in
magnitude, infinite or NaN) is computed lane by lane with ``math.exp`` instead.

Where the platform's ``exp`` is not this one (another C library; a processor without FMA,
where glibc runs the variant without fused operations), :data:`VECTOR_SIGMOID` is False
and the kernels call ``exp`` per lane as before, so the results equal the reference
everywhere. The check (:func:`platform_exp_matches`) is the platform (x86-64 Linux, glibc
2.28 or later, a processor with FMA) and :data:`PROBES`: arguments where the fused and
unfused evaluations differ in the last bit, with the fused result, which the platform's
``math.exp`` must give. ``tests/networks/test_sigmoid_vector.py`` compares the lanes with
``math.exp`` on a million arguments, and the probes with an exact model of both variants.

**The fast precision** (docs/speed.md, "Fast precision") has its own form,
:func:`fast_lanes`: float32 lanes of a float32 history, ``exp`` as Cephes' ``expf``
(range reduction by ``ln 2`` in two parts, a degree-5 polynomial, the scale built in the
exponent bits; relative error below 2e-7 on ``|x| <= 87``), the argument clamped to
``[-87, 87]`` so no lane leaves the main path (a NaN lane sends the block to the scalar
sigmoid). :data:`FAST_SIGMOID_ERROR` bounds the error of the sigmoid it gives, against the
float64 sigmoid of the same float32 argument.
"""

from __future__ import annotations

import math
import platform

import numpy as np
from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

from evbots._numba import fast_value

__all__ = ["EXP_TAB", "FAST_SIGMOID_ERROR", "PROBES", "VECTOR_SIGMOID", "fast_lanes",
           "platform_exp_matches", "sigmoid_lanes"]

#: N / ln 2, -ln 2 / N in two parts, the rounding shift and the polynomial (exp_data.c).
INV_LN2_N = float.fromhex("0x1.71547652b82fep0") * 128
NEG_LN2_HI_N = float.fromhex("-0x1.62e42fefa0000p-8")
NEG_LN2_LO_N = float.fromhex("-0x1.cf79abc9e3b3ap-47")
SHIFT = float.fromhex("0x1.8p52")
C2, C3, C4, C5 = (float.fromhex(h) for h in (
    "0x1.ffffffffffdbdp-2", "0x1.555555555543cp-3", "0x1.55555cf172b91p-5",
    "0x1.1111167a4d017p-7"))

#: ``tab[2 k] = bits(T[k])``, ``tab[2 k + 1] = bits(H[k]) - (k << 52) / N`` (exp_data.c,
#: N = 128): the tails and scales of 2**(k / 128).
EXP_TAB = np.array([
    0x0, 0x3ff0000000000000, 0x3c9b3b4f1a88bf6e, 0x3feff63da9fb3335,
    0xbc7160139cd8dc5d, 0x3fefec9a3e778061, 0xbc905e7a108766d1, 0x3fefe315e86e7f85,
    0x3c8cd2523567f613, 0x3fefd9b0d3158574, 0xbc8bce8023f98efa, 0x3fefd06b29ddf6de,
    0x3c60f74e61e6c861, 0x3fefc74518759bc8, 0x3c90a3e45b33d399, 0x3fefbe3ecac6f383,
    0x3c979aa65d837b6d, 0x3fefb5586cf9890f, 0x3c8eb51a92fdeffc, 0x3fefac922b7247f7,
    0x3c3ebe3d702f9cd1, 0x3fefa3ec32d3d1a2, 0xbc6a033489906e0b, 0x3fef9b66affed31b,
    0xbc9556522a2fbd0e, 0x3fef9301d0125b51, 0xbc5080ef8c4eea55, 0x3fef8abdc06c31cc,
    0xbc91c923b9d5f416, 0x3fef829aaea92de0, 0x3c80d3e3e95c55af, 0x3fef7a98c8a58e51,
    0xbc801b15eaa59348, 0x3fef72b83c7d517b, 0xbc8f1ff055de323d, 0x3fef6af9388c8dea,
    0x3c8b898c3f1353bf, 0x3fef635beb6fcb75, 0xbc96d99c7611eb26, 0x3fef5be084045cd4,
    0x3c9aecf73e3a2f60, 0x3fef54873168b9aa, 0xbc8fe782cb86389d, 0x3fef4d5022fcd91d,
    0x3c8a6f4144a6c38d, 0x3fef463b88628cd6, 0x3c807a05b0e4047d, 0x3fef3f49917ddc96,
    0x3c968efde3a8a894, 0x3fef387a6e756238, 0x3c875e18f274487d, 0x3fef31ce4fb2a63f,
    0x3c80472b981fe7f2, 0x3fef2b4565e27cdd, 0xbc96b87b3f71085e, 0x3fef24dfe1f56381,
    0x3c82f7e16d09ab31, 0x3fef1e9df51fdee1, 0xbc3d219b1a6fbffa, 0x3fef187fd0dad990,
    0x3c8b3782720c0ab4, 0x3fef1285a6e4030b, 0x3c6e149289cecb8f, 0x3fef0cafa93e2f56,
    0x3c834d754db0abb6, 0x3fef06fe0a31b715, 0x3c864201e2ac744c, 0x3fef0170fc4cd831,
    0x3c8fdd395dd3f84a, 0x3feefc08b26416ff, 0xbc86a3803b8e5b04, 0x3feef6c55f929ff1,
    0xbc924aedcc4b5068, 0x3feef1a7373aa9cb, 0xbc9907f81b512d8e, 0x3feeecae6d05d866,
    0xbc71d1e83e9436d2, 0x3feee7db34e59ff7, 0xbc991919b3ce1b15, 0x3feee32dc313a8e5,
    0x3c859f48a72a4c6d, 0x3feedea64c123422, 0xbc9312607a28698a, 0x3feeda4504ac801c,
    0xbc58a78f4817895b, 0x3feed60a21f72e2a, 0xbc7c2c9b67499a1b, 0x3feed1f5d950a897,
    0x3c4363ed60c2ac11, 0x3feece086061892d, 0x3c9666093b0664ef, 0x3feeca41ed1d0057,
    0x3c6ecce1daa10379, 0x3feec6a2b5c13cd0, 0x3c93ff8e3f0f1230, 0x3feec32af0d7d3de,
    0x3c7690cebb7aafb0, 0x3feebfdad5362a27, 0x3c931dbdeb54e077, 0x3feebcb299fddd0d,
    0xbc8f94340071a38e, 0x3feeb9b2769d2ca7, 0xbc87deccdc93a349, 0x3feeb6daa2cf6642,
    0xbc78dec6bd0f385f, 0x3feeb42b569d4f82, 0xbc861246ec7b5cf6, 0x3feeb1a4ca5d920f,
    0x3c93350518fdd78e, 0x3feeaf4736b527da, 0x3c7b98b72f8a9b05, 0x3feead12d497c7fd,
    0x3c9063e1e21c5409, 0x3feeab07dd485429, 0x3c34c7855019c6ea, 0x3feea9268a5946b7,
    0x3c9432e62b64c035, 0x3feea76f15ad2148, 0xbc8ce44a6199769f, 0x3feea5e1b976dc09,
    0xbc8c33c53bef4da8, 0x3feea47eb03a5585, 0xbc845378892be9ae, 0x3feea34634ccc320,
    0xbc93cedd78565858, 0x3feea23882552225, 0x3c5710aa807e1964, 0x3feea155d44ca973,
    0xbc93b3efbf5e2228, 0x3feea09e667f3bcd, 0xbc6a12ad8734b982, 0x3feea012750bdabf,
    0xbc6367efb86da9ee, 0x3fee9fb23c651a2f, 0xbc80dc3d54e08851, 0x3fee9f7df9519484,
    0xbc781f647e5a3ecf, 0x3fee9f75e8ec5f74, 0xbc86ee4ac08b7db0, 0x3fee9f9a48a58174,
    0xbc8619321e55e68a, 0x3fee9feb564267c9, 0x3c909ccb5e09d4d3, 0x3feea0694fde5d3f,
    0xbc7b32dcb94da51d, 0x3feea11473eb0187, 0x3c94ecfd5467c06b, 0x3feea1ed0130c132,
    0x3c65ebe1abd66c55, 0x3feea2f336cf4e62, 0xbc88a1c52fb3cf42, 0x3feea427543e1a12,
    0xbc9369b6f13b3734, 0x3feea589994cce13, 0xbc805e843a19ff1e, 0x3feea71a4623c7ad,
    0xbc94d450d872576e, 0x3feea8d99b4492ed, 0x3c90ad675b0e8a00, 0x3feeaac7d98a6699,
    0x3c8db72fc1f0eab4, 0x3feeace5422aa0db, 0xbc65b6609cc5e7ff, 0x3feeaf3216b5448c,
    0x3c7bf68359f35f44, 0x3feeb1ae99157736, 0xbc93091fa71e3d83, 0x3feeb45b0b91ffc6,
    0xbc5da9b88b6c1e29, 0x3feeb737b0cdc5e5, 0xbc6c23f97c90b959, 0x3feeba44cbc8520f,
    0xbc92434322f4f9aa, 0x3feebd829fde4e50, 0xbc85ca6cd7668e4b, 0x3feec0f170ca07ba,
    0x3c71affc2b91ce27, 0x3feec49182a3f090, 0x3c6dd235e10a73bb, 0x3feec86319e32323,
    0xbc87c50422622263, 0x3feecc667b5de565, 0x3c8b1c86e3e231d5, 0x3feed09bec4a2d33,
    0xbc91bbd1d3bcbb15, 0x3feed503b23e255d, 0x3c90cc319cee31d2, 0x3feed99e1330b358,
    0x3c8469846e735ab3, 0x3feede6b5579fdbf, 0xbc82dfcd978e9db4, 0x3feee36bbfd3f37a,
    0x3c8c1a7792cb3387, 0x3feee89f995ad3ad, 0xbc907b8f4ad1d9fa, 0x3feeee07298db666,
    0xbc55c3d956dcaeba, 0x3feef3a2b84f15fb, 0xbc90a40e3da6f640, 0x3feef9728de5593a,
    0xbc68d6f438ad9334, 0x3feeff76f2fb5e47, 0xbc91eee26b588a35, 0x3fef05b030a1064a,
    0x3c74ffd70a5fddcd, 0x3fef0c1e904bc1d2, 0xbc91bdfbfa9298ac, 0x3fef12c25bd71e09,
    0x3c736eae30af0cb3, 0x3fef199bdd85529c, 0x3c8ee3325c9ffd94, 0x3fef20ab5fffd07a,
    0x3c84e08fd10959ac, 0x3fef27f12e57d14b, 0x3c63cdaf384e1a67, 0x3fef2f6d9406e7b5,
    0x3c676b2c6c921968, 0x3fef3720dcef9069, 0xbc808a1883ccb5d2, 0x3fef3f0b555dc3fa,
    0xbc8fad5d3ffffa6f, 0x3fef472d4a07897c, 0xbc900dae3875a949, 0x3fef4f87080d89f2,
    0x3c74a385a63d07a7, 0x3fef5818dcfba487, 0xbc82919e2040220f, 0x3fef60e316c98398,
    0x3c8e5a50d5c192ac, 0x3fef69e603db3285, 0x3c843a59ac016b4b, 0x3fef7321f301b460,
    0xbc82d52107b43e1f, 0x3fef7c97337b9b5f, 0xbc892ab93b470dc9, 0x3fef864614f5a129,
    0x3c74b604603a88d3, 0x3fef902ee78b3ff6, 0x3c83c5ec519d7271, 0x3fef9a51fbc74c83,
    0xbc8ff7128fd391f0, 0x3fefa4afa2a490da, 0xbc8dae98e223747d, 0x3fefaf482d8e67f1,
    0x3c8ec3bc41aa2008, 0x3fefba1bee615a27, 0x3c842b94c3a9eb32, 0x3fefc52b376bba97,
    0x3c8a64a931d185ee, 0x3fefd0765b6e4540, 0xbc8e37bae43be3ed, 0x3fefdbfdad9cbe14,
    0x3c77893b4d91cd9d, 0x3fefe7c1819e90d8, 0x3c5305c14160cc89, 0x3feff3c22b8f71f1,
], dtype=np.uint64)
EXP_TAB.setflags(write=False)

#: (x, exp(x)) as hex floats where the fused and unfused evaluations differ.
PROBES = (
    ("0x1.e828ec63aea10p+4", "0x1.02f7043af2403p+44"),
    ("0x1.026b91b0e070ap+5", "0x1.84bf77c20d5e5p+46"),
    ("-0x1.4f1b344b14cbap+4", "0x1.b8cd9a614bb43p-31"),
    ("0x1.dbf0ede5d9b4cp+4", "0x1.e2a974cb022e9p+42"),
    ("-0x1.00e1badc5c64bp+5", "0x1.98a8182d8ce39p-47"),
    ("0x1.2e1cd0f3238dap+5", "0x1.658f1432def03p+54"),
    ("-0x1.28496a27bc3dcp+3", "0x1.8f86633d3f6bbp-14"),
    ("-0x1.f7a0e97500d80p-1", "0x1.7eeb2540c1581p-2"),
    ("-0x1.bdfe10e40b579p+4", "0x1.b9482e1275d3dp-41"),
    ("0x1.355468d528e4cp+5", "0x1.b8abb8f63d79dp+55"),
    ("-0x1.89baefab1a4d3p+4", "0x1.6986f5348034dp-36"),
    ("-0x1.0e66015c5b004p+4", "0x1.890e757c1b6c7p-25"),
)


def platform_exp_matches() -> bool:
    """Whether this platform's ``exp`` is the fused glibc one that :func:`sigmoid_lanes`
    reproduces (module docstring)."""
    if platform.machine().lower() not in ("x86_64", "amd64") or platform.system() != "Linux":
        return False
    lib, version = platform.libc_ver()
    try:
        if lib != "glibc" or tuple(int(v) for v in version.split(".")[:2]) < (2, 28):
            return False
    except ValueError:
        return False
    from llvmlite import binding

    if "+fma" not in binding.get_host_cpu_features().flatten().split(","):
        return False
    return all(math.exp(float.fromhex(x)) == float.fromhex(y) for x, y in PROBES)


#: Whether the kernels use :func:`sigmoid_lanes` (fixed when they are compiled).
VECTOR_SIGMOID = platform_exp_matches()


def _store_lanes(context, builder, ta, hb_v, p_v, n_v, s, vec, ok, align: int) -> None:
    """Store the lanes ``s`` (an LLVM vector of type ``vec``) at ``hb[p, n, :]`` when ``ok``:
    the history row of neuron ``n`` in ring row ``p`` (``ta``: the intrinsic's argument
    types, the history array fourth)."""
    ahb = context.make_array(ta[3])(context, builder, hb_v)
    st = cgutils.unpack_tuple(builder, ahb.strides, 3)
    at = builder.add(builder.mul(context.cast(builder, p_v, ta[4], types.int64), st[0]),
                     builder.mul(context.cast(builder, n_v, ta[5], types.int64), st[1]))
    dst = builder.gep(builder.bitcast(ahb.data, ir.IntType(8).as_pointer()), [at],
                      inbounds=True)
    with builder.if_then(ok):
        builder.store(s, builder.bitcast(dst, vec.as_pointer()), align=align)


def _lanes(width: int):
    """``sig(acc, b, tab, hb, p, n)`` -> ``ok``: when every one of the first ``width``
    lanes of the tuple ``acc`` takes exp's main path (``ok`` True), stores ``1 / (1 +
    exp(-(acc[l] + b)))`` of lane l into ``hb[p, n, l]`` (one vector store; ``hb`` a
    C-contiguous 3-d float64 array, a history block); otherwise stores nothing. ``tab`` is
    :data:`EXP_TAB`."""

    @intrinsic
    def sig(typingctx, acc, b, tab, hb, p, n):
        signature_ = types.boolean(acc, b, tab, hb, p, n)

        def codegen(context, builder, signature, args):
            f64 = ir.DoubleType()
            i64 = ir.IntType(64)
            i32 = ir.IntType(32)
            vec = ir.VectorType(f64, width)
            ivec = ir.VectorType(i64, width)

            def splat(x, t=vec):
                return ir.Constant(t, [x] * width)

            fma_fn = cgutils.get_or_insert_function(
                builder.module, ir.FunctionType(vec, [vec, vec, vec]), f"llvm.fma.v{width}f64")

            def fma(a, m, c):
                return builder.call(fma_fn, [a, m, c])

            acc_v, b_v, tab_v, hb_v, p_v, n_v = args
            u = ir.Constant(vec, ir.Undefined)
            for k in range(width):
                u = builder.insert_element(u, builder.extract_value(acc_v, k), ir.Constant(i32, k))
            bs = builder.insert_element(ir.Constant(vec, ir.Undefined), b_v, ir.Constant(i32, 0))
            bs = builder.shuffle_vector(bs, ir.Constant(vec, ir.Undefined),
                                        ir.Constant(ir.VectorType(i32, width), [0] * width))
            x = builder.fneg(builder.fadd(u, bs))  # -(acc + b), the scalar -u
            bits = builder.bitcast(x, ivec)
            abstop = builder.and_(builder.lshr(bits, splat(52, ivec)), splat(0x7FF, ivec))
            main = builder.icmp_unsigned("<", builder.sub(abstop, splat(0x3C9, ivec)),
                                         splat(0x3F, ivec))
            mask = builder.bitcast(main, ir.IntType(width))
            ok = builder.icmp_unsigned("==", mask, ir.Constant(ir.IntType(width), 2**width - 1))
            kd = fma(x, splat(INV_LN2_N), splat(SHIFT))
            ki = builder.bitcast(kd, ivec)
            kd = builder.fsub(kd, splat(SHIFT))
            r = fma(kd, splat(NEG_LN2_HI_N), x)
            r = fma(kd, splat(NEG_LN2_LO_N), r)
            p23 = fma(r, splat(C3), splat(C2))
            idx = builder.shl(builder.and_(ki, splat(127, ivec)), splat(1, ivec))
            tp = context.make_array(signature.args[2])(context, builder, tab_v).data
            tail = ir.Constant(ivec, ir.Undefined)
            hi = ir.Constant(ivec, ir.Undefined)
            for k in range(width):
                kk = ir.Constant(i32, k)
                i = builder.extract_element(idx, kk)
                tail = builder.insert_element(
                    tail, builder.load(builder.gep(tp, [i], inbounds=True)), kk)
                j = builder.add(i, ir.Constant(i64, 1))
                hi = builder.insert_element(
                    hi, builder.load(builder.gep(tp, [j], inbounds=True)), kk)
            sbits = builder.add(hi, builder.shl(ki, splat(45, ivec)))
            t0 = builder.fadd(r, builder.bitcast(tail, vec))
            r2 = builder.fmul(r, r)
            p45 = fma(r, splat(C5), splat(C4))
            t1 = fma(p23, r2, t0)
            tmp = fma(builder.fmul(r2, r2), p45, t1)
            scale = builder.bitcast(sbits, vec)
            e = fma(scale, tmp, scale)
            s = builder.fdiv(splat(1.0), builder.fadd(splat(1.0), e))
            _store_lanes(context, builder, signature.args, hb_v, p_v, n_v, s, vec, ok, 8)
            return ok

        return signature_, codegen

    return sig


#: The 4- and 8-lane forms: ``sigmoid_lanes[8](acc, b, EXP_TAB, hb, p, n)``.
sigmoid_lanes = {4: _lanes(4), 8: _lanes(8)}


#: Largest absolute error of :func:`fast_lanes`' sigmoid against the float64 sigmoid of
#: the same float32 argument (tests/networks/test_fast_precision.py checks it on a million
#: arguments; the sigmoid lies in (0, 1), float32's spacing below 1 is 6e-8).
FAST_SIGMOID_ERROR = 3e-7
#: Cephes ``expf``: ln 2 in two parts and the polynomial of exp(r) - 1 - r on |r| <= ln 2 / 2.
_LN2_HI_F, _LN2_LO_F = 0.693359375, -2.12194440e-4
_LOG2E_F = 1.44269504088896341
_EXPF_P = (1.9875691500e-4, 1.3981999507e-3, 8.3334519073e-3, 4.1665795894e-2,
           1.6666665459e-1, 5.0000001201e-1)
_EXPF_CLAMP = 87.0


def fast_lanes(width: int):
    """The fast twin of :func:`_lanes`: ``sig(acc, b, tab, hb, p, n)`` -> ``ok`` on float32
    lanes of a float32 history block (``tab`` unused): ``1 / (1 + expf(-(acc[l] + b)))``
    into ``hb[p, n, l]`` with fused multiply-adds (module docstring); ``ok`` False (nothing
    stored) when a lane is NaN."""

    @intrinsic
    def sig(typingctx, acc, b, tab, hb, p, n):
        signature_ = types.boolean(acc, b, tab, hb, p, n)

        def codegen(context, builder, signature, args):
            f32 = ir.FloatType()
            i32 = ir.IntType(32)
            vec = ir.VectorType(f32, width)
            ivec = ir.VectorType(i32, width)

            def splat(x, t=vec):
                return ir.Constant(t, [x] * width)

            def intr(name, n_args):
                return cgutils.get_or_insert_function(
                    builder.module, ir.FunctionType(vec, [vec] * n_args),
                    f"llvm.{name}.v{width}f32")

            fma_fn, min_fn, max_fn = intr("fma", 3), intr("minnum", 2), intr("maxnum", 2)

            def fma(a, m, c):
                return builder.call(fma_fn, [a, m, c])

            acc_v, b_v, tab_v, hb_v, p_v, n_v = args
            ta = signature.args
            u = ir.Constant(vec, ir.Undefined)
            for k in range(width):
                x = context.cast(builder, builder.extract_value(acc_v, k), ta[0].types[k],
                                 types.float32)
                u = builder.insert_element(u, x, ir.Constant(i32, k))
            b32 = context.cast(builder, b_v, ta[1], types.float32)
            bs = builder.insert_element(ir.Constant(vec, ir.Undefined), b32, ir.Constant(i32, 0))
            bs = builder.shuffle_vector(bs, ir.Constant(vec, ir.Undefined),
                                        ir.Constant(ivec, [0] * width))
            x = builder.fneg(builder.fadd(u, bs))
            ordered = builder.fcmp_ordered("ord", x, x)
            mask = builder.bitcast(ordered, ir.IntType(width))
            ok = builder.icmp_unsigned("==", mask, ir.Constant(ir.IntType(width), 2**width - 1))
            x = builder.call(min_fn, [builder.call(max_fn, [x, splat(-_EXPF_CLAMP)]),
                                      splat(_EXPF_CLAMP)])
            shift = float.fromhex("0x1.8p23")
            kd = builder.fsub(fma(x, splat(_LOG2E_F), splat(shift)), splat(shift))  # round(x/ln2)
            r = fma(kd, splat(-_LN2_HI_F), x)
            r = fma(kd, splat(-_LN2_LO_F), r)
            q = splat(_EXPF_P[0])
            for c in _EXPF_P[1:]:
                q = fma(q, r, splat(c))
            e = fma(q, builder.fmul(r, r), builder.fadd(r, splat(1.0)))
            ki = builder.fptosi(kd, ivec)
            scale = builder.bitcast(builder.shl(builder.add(ki, splat(127, ivec)),
                                                splat(23, ivec)), vec)
            e = builder.fmul(e, scale)
            s = builder.fdiv(splat(1.0), builder.fadd(splat(1.0), e))
            _store_lanes(context, builder, ta, hb_v, p_v, n_v, s, vec, ok, 4)
            return ok

        return signature_, codegen

    return sig


fast_value(sigmoid_lanes[4], fast_lanes(4))
fast_value(sigmoid_lanes[8], fast_lanes(8))
