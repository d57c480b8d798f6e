"""NumPy's PCG64 and its ziggurat normals, compiled inline (the noise's fast path).

``np.random.default_rng`` draws from a :class:`numpy.random.PCG64`: a 128-bit linear
congruential state ``s <- s * M + inc (mod 2**128)`` whose 64-bit outputs are the XSL-RR
permutation of the new state, ``rotr64(hi ^ lo, hi >> 58)`` (O'Neill 2014; NumPy's
``pcg64.h``). :func:`standard_normal` turns them into normals with NumPy's ziggurat
(``random_standard_normal`` of NumPy's ``distributions.c``, as ported by Numba: the same
tables, the tail and wedge branches, ``next_double = (next_uint64 >> 11) / 2**53``).

:mod:`evbots.game.noise` uses this for a game's generator when it is a PCG64: the state is
read from the bit generator's memory once per game step, kept in registers for the step's
draws and written back, where the general path calls the bit generator's C function
through a pointer for every draw (about a third of the time of a normal). The outputs and
the state left behind are NumPy's own, bit for bit: :func:`state_address` checks the
memory layout against ``bit_generator.state`` before it is used, and
tests/game/test_noise.py compares millions of draws, tails included, with NumPy's.
"""

from __future__ import annotations

import ctypes

import numpy as np
from llvmlite import ir
from numba import types
from numba.extending import intrinsic
from numba.np.random._constants import (
    fi_double,
    ki_double,
    wi_double,
    ziggurat_nor_inv_r,
    ziggurat_nor_r,
)

from evbots._numba import inline_kernel

__all__ = ["load_state", "skip_normal", "standard_normal", "state_address", "store_state"]

#: PCG64's 128-bit multiplier (NumPy's ``PCG_DEFAULT_MULTIPLIER_HIGH``, ``_LOW``).
_M_HI = np.uint64(2549297995355413924)
_M_LO = np.uint64(4865540595714422341)
_MASK_52 = np.uint64(0x000FFFFFFFFFFFFF)
_U8, _U1, _U11, _U58, _U63, _U64 = (np.uint64(v) for v in (8, 1, 11, 58, 63, 64))
_U255 = np.uint64(0xFF)
_TWO_M53 = 1.0 / 9007199254740992.0
_SIGN = np.array([1.0, -1.0])


def state_address(bit_generator) -> int:
    """The address of a PCG64's 128-bit state and increment (four uint64: state low,
    state high, inc low, inc high), or 0 when ``bit_generator`` is not a PCG64 or its
    memory does not read as its ``state`` says (then the noise uses the general path)."""
    if type(bit_generator) is not np.random.PCG64:
        return 0
    p = ctypes.c_uint64.from_address(bit_generator.ctypes.state_address).value
    words = [ctypes.c_uint64.from_address(p + 8 * i).value for i in range(4)]
    st = bit_generator.state["state"]
    if (words[0] | words[1] << 64, words[2] | words[3] << 64) != (st["state"], st["inc"]):
        return 0
    return p


@intrinsic
def _mulhi(typingctx, a, b):
    """The high 64 bits of the 128-bit product of two uint64."""
    sig = types.uint64(types.uint64, types.uint64)

    def codegen(context, builder, signature, args):
        wide = ir.IntType(128)
        p = builder.mul(builder.zext(args[0], wide), builder.zext(args[1], wide))
        return builder.trunc(builder.lshr(p, ir.Constant(wide, 64)), ir.IntType(64))

    return sig, codegen


@intrinsic
def _word(typingctx, address, k):
    """A pointer to the ``k``-th uint64 at ``address``."""
    sig = types.CPointer(types.uint64)(types.uintp, types.intp)

    def codegen(context, builder, signature, args):
        ptr = builder.inttoptr(args[0], ir.IntType(64).as_pointer())
        return builder.gep(ptr, [args[1]])

    return sig, codegen


@inline_kernel
def load_state(address):  # pragma: no cover - compiled
    """``(lo, hi, inc_lo, inc_hi)`` of the PCG64 state at ``address``."""
    return (_word(address, 0)[0], _word(address, 1)[0], _word(address, 2)[0], _word(address, 3)[0])


@inline_kernel
def store_state(address, lo, hi):  # pragma: no cover - compiled
    """Write the state ``(lo, hi)`` back (the increment never changes)."""
    _word(address, 0)[0] = lo
    _word(address, 1)[0] = hi


@inline_kernel
def _next_uint64(lo, hi, inc_lo, inc_hi):  # pragma: no cover - compiled
    """One step: ``(output, lo, hi)`` (module docstring)."""
    p_lo = lo * _M_LO
    p_hi = _mulhi(lo, _M_LO) + lo * _M_HI + hi * _M_LO
    n_lo = p_lo + inc_lo
    n_hi = p_hi + inc_hi + (_U1 if n_lo < p_lo else np.uint64(0))
    x = n_hi ^ n_lo
    rot = n_hi >> _U58
    return (x >> rot) | (x << ((_U64 - rot) & _U63)), n_lo, n_hi


@inline_kernel
def standard_normal(lo, hi, inc_lo, inc_hi):  # pragma: no cover - compiled
    """One of NumPy's ziggurat normals from the state: ``(z, lo, hi)``."""
    while True:
        r, lo, hi = _next_uint64(lo, hi, inc_lo, inc_hi)
        idx = r & _U255
        r >>= _U8
        rabs = (r >> _U1) & _MASK_52
        # rabs < 2**52 converts exactly as a signed int; times -1.0 is NumPy's -x, and
        # without a branch that fails half the time
        x = np.int64(rabs) * wi_double[idx] * _SIGN[r & _U1]
        if rabs < ki_double[idx]:
            return x, lo, hi
        if idx == 0:  # the tail
            while True:
                u, lo, hi = _next_uint64(lo, hi, inc_lo, inc_hi)
                xx = -ziggurat_nor_inv_r * np.log1p(-(np.int64(u >> _U11) * _TWO_M53))
                u, lo, hi = _next_uint64(lo, hi, inc_lo, inc_hi)
                yy = -np.log1p(-(np.int64(u >> _U11) * _TWO_M53))
                if yy + yy > xx * xx:
                    if (rabs >> _U8) & _U1:
                        return -(ziggurat_nor_r + xx), lo, hi
                    return ziggurat_nor_r + xx, lo, hi
        else:  # a wedge
            u, lo, hi = _next_uint64(lo, hi, inc_lo, inc_hi)
            if (
                (fi_double[idx - _U1] - fi_double[idx]) * (np.int64(u >> _U11) * _TWO_M53)
                + fi_double[idx]
            ) < np.exp(-0.5 * x * x):
                return x, lo, hi


@inline_kernel
def skip_normal(lo, hi, inc_lo, inc_hi):  # pragma: no cover - compiled
    """The state after one normal of :func:`standard_normal`, whose value is not needed:
    a draw in its rectangle (98.8 % of them) takes one output and needs no arithmetic on
    doubles; the others are drawn in full from the same state."""
    r, n_lo, n_hi = _next_uint64(lo, hi, inc_lo, inc_hi)
    if ((r >> _U8 >> _U1) & _MASK_52) < ki_double[r & _U255]:
        return n_lo, n_hi
    _, lo, hi = standard_normal(lo, hi, inc_lo, inc_hi)
    return lo, hi
