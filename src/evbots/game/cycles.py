"""The processor's time-stamp counter inside compiled code, for ``evbots bench``'s profile
of the fused kernel only (:data:`evbots.game.fused.PROFILE`).

A module of its own because it is hand-written LLVM IR (an ``llvm.readcyclecounter``
call), which Numba has no function for; nothing that decides a game reads it.
"""

from __future__ import annotations

from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

__all__ = ["cycles"]


@intrinsic
def cycles(typingctx):
    """The time-stamp counter (``llvm.readcyclecounter``), an int64."""
    sig = types.int64()

    def codegen(context, builder, signature, args):
        fn = cgutils.get_or_insert_function(builder.module, ir.FunctionType(ir.IntType(64), []),
                                            "llvm.readcyclecounter")
        return builder.call(fn, [])

    return sig, codegen
