"""Sensor and motor noise of a game step, compiled (dissertation 4.4, 5.7; docs/speed.md).

The rules are those of the NumPy functions :func:`apply_sensor_noise`
and :func:`apply_motor_noise` (the reference, which defines them):

* **sensor**: for each running game, ``rngs[g].standard_normal((4, n_inputs))`` (C order:
  robot by robot, input by input); a reading ``x < 1.0`` becomes ``clip(x * (1 + sigma
  z), 1e-6, 1)``, a reading of 1.0 ("nothing seen") stays exact, its normal drawn all
  the same;
* **motor**: for each running game, ``rngs[g].standard_normal((4, 2))``; the command the
  motors get is ``c * (1 + sigma z)`` (the raw command is what the bookkeeping counts).

:func:`sensor_noise_game` and :func:`motor_noise_game` are the one compiled copy of these
rules: the compiled step (:func:`evbots.game.step_rules.advance_game`, which the step loop
and the fused tournament kernel call) and the batch kernels (:func:`sensor_noise_batch`,
:func:`motor_noise_batch`: a reset's sensing, and the NumPy step with compiled noise) all
call them.

**The same numbers as NumPy.** The normals are drawn from each game's own generator, in
place: the kernel calls the generator's bit generator through the C function pointers
NumPy itself calls (``bit_generator.ctypes``: ``next_uint64``, ``next_double`` on
``state_address``), and turns the bits into normals with Numba's port of NumPy's
ziggurat (:func:`numba.np.random.distributions.random_standard_normal`, NumPy's tables
and its tail and wedge branches, ``exp`` and ``log1p`` of the same C library). So a draw
advances the generator exactly as ``standard_normal`` would, and Python code that draws
from it afterwards reads on where the kernel stopped (tests/game/test_noise.py: every
NumPy bit generator, many seeds, millions of draws with thousands in the tails). Every
generator takes this path, ``default_rng``'s included: the kernel does not
re-implement a bit generator or its state layout, it calls NumPy's.
:func:`noise_handles` accepts NumPy's own bit generators only (:data:`BIT_GENERATORS`,
whose functions are C); for any other (a Python-level bit generator, whose ctypes
function would call back into Python from a thread without the GIL) it returns None and
the engine uses the NumPy functions.
"""

from __future__ import annotations

import ctypes
from typing import Any

import numpy as np
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic
from numba.np.random.distributions import random_standard_normal

from evbots._numba import inline_kernel, kernel

__all__ = [
    "BIT_GENERATORS",
    "apply_motor_noise",
    "apply_sensor_noise",
    "motor_noise_batch",
    "motor_noise_game",
    "noise_handles",
    "sensor_noise_batch",
    "sensor_noise_game",
]

#: Bit generators the compiled noise draws from (NumPy's own, implemented in C).
BIT_GENERATORS = (
    np.random.PCG64,
    np.random.PCG64DXSM,
    np.random.MT19937,
    np.random.Philox,
    np.random.SFC64,
)
_ROBOTS = 4
_BITGEN = types.NumPyRandomBitGeneratorType("bit_generator")


def _address(function: Any) -> int:
    """The address of a bit generator's ctypes function pointer."""
    address = ctypes.cast(function, ctypes.c_void_p).value
    assert address is not None  # None is a NULL pointer, which no bit generator has
    return address


def noise_handles(rngs: list[np.random.Generator]) -> np.ndarray | None:
    """uintp ``(G, 4)``: per game, its bit generator's ``state_address`` and the
    addresses of its ``next_uint64``, ``next_uint32`` and ``next_double`` functions; None
    when any generator's bit generator is not one of :data:`BIT_GENERATORS`. The caller
    keeps ``rngs`` alive while the handles are used (they are raw addresses)."""
    out = np.zeros((len(rngs), 4), dtype=np.uintp)
    for g, rng in enumerate(rngs):
        bg = rng.bit_generator
        if not isinstance(bg, BIT_GENERATORS):
            return None
        ct = bg.ctypes
        out[g] = (
            ct.state_address,
            _address(ct.next_uint64),
            _address(ct.next_uint32),
            _address(ct.next_double),
        )
    return out


@intrinsic
def _bitgen(typingctx, state, next_uint64, next_uint32, next_double):
    """Numba's bit-generator struct from the addresses of :func:`noise_handles` (what
    Numba builds when a ``Generator`` is passed to a compiled function)."""
    sig = _BITGEN(types.uintp, types.uintp, types.uintp, types.uintp)

    def codegen(context, builder, signature, args):
        s = cgutils.create_struct_proxy(_BITGEN)(context, builder)
        s.state_address = args[0]
        s.state = args[0]
        s.fnptr_next_uint64 = args[1]
        s.fnptr_next_uint32 = args[2]
        s.fnptr_next_double = args[3]
        s.bit_generator = context.get_constant(types.uintp, 0)
        s.parent = cgutils.get_null_value(context.get_value_type(types.pyobject))
        return s._getvalue()

    return sig, codegen


@inline_kernel
def _game_bitgen(handles, g):  # pragma: no cover - compiled
    return _bitgen(handles[g, 0], handles[g, 1], handles[g, 2], handles[g, 3])


@inline_kernel
def _noisy_reading(x, z, sigma):  # pragma: no cover - compiled
    """A reading with its normal ``z``: ``x < 1.0`` becomes ``np.clip(x * (1 + sigma z),
    1e-6, 1.0)`` (x and z are finite: the clip is a min of a max), 1.0 ("nothing seen")
    stays; written without branches (selects), as seen and unseen readings alternate."""
    v = min(max(x * (1.0 + sigma * z), 1e-6), 1.0)
    return v if x < 1.0 else x


@inline_kernel
def sensor_noise_game(inputs, handles, g, sigma):  # pragma: no cover - compiled
    """Sensor noise on one game's inputs ``(4, n_inputs)`` in place, from game ``g``'s
    generator (module docstring): one normal for every reading, an unseen one's drawn
    and unused."""
    bg = _game_bitgen(handles, g)
    for k in range(inputs.shape[0]):
        for j in range(inputs.shape[1]):
            inputs[k, j] = _noisy_reading(inputs[k, j], random_standard_normal(bg), sigma)


@inline_kernel
def motor_noise_game(commands, out, handles, g, sigma):  # pragma: no cover - compiled
    """The commands ``(4, 2)`` the motors get, into ``out``: one game's raw commands with
    motor noise from game ``g``'s generator (module docstring)."""
    bg = _game_bitgen(handles, g)
    for k in range(commands.shape[0]):
        for j in range(commands.shape[1]):
            out[k, j] = commands[k, j] * (1.0 + sigma * random_standard_normal(bg))


@kernel
def sensor_noise_batch(inputs, running, handles, sigma):  # pragma: no cover - compiled
    """:func:`apply_sensor_noise`: ``inputs (G, 4, n)`` in place."""
    for g in range(inputs.shape[0]):
        if running[g]:
            sensor_noise_game(inputs[g], handles, g, sigma)


@kernel
def motor_noise_batch(commands, running, handles, sigma):  # pragma: no cover - compiled
    """:func:`apply_motor_noise`: a noisy copy of ``commands``."""
    out = commands.copy()
    for g in range(commands.shape[0]):
        if running[g]:
            motor_noise_game(commands[g], out[g], handles, g, sigma)
    return out


def apply_sensor_noise(inputs: np.ndarray, running: np.ndarray,
                       rngs: list[np.random.Generator], sigma: float) -> None:
    """Multiplicative Gaussian noise on every detection (4.4), kept in (0, 1].

    **Decision**: readings of "nothing seen" (1.0, the maximum range) stay exact. Noise on
    them would turn half the empty directions into phantom objects just inside the range,
    which no camera produces (4.4: the error is on the ranges of detected objects).
    """
    for g in np.flatnonzero(running):
        noise = rngs[g].standard_normal(inputs[g].shape)
        seen = inputs[g] < 1.0
        noisy = np.clip(inputs[g] * (1.0 + sigma * noise), 1e-6, 1.0)
        inputs[g] = np.where(seen, noisy, inputs[g])


def apply_motor_noise(commands: np.ndarray, running: np.ndarray,
                      rngs: list[np.random.Generator], sigma: float) -> np.ndarray:
    """Multiplicative Gaussian noise on every wheel command (5.7, transfer tests)."""
    out = commands.copy()
    for g in np.flatnonzero(running):
        out[g] *= 1.0 + sigma * rngs[g].standard_normal(out[g].shape)
    return out
