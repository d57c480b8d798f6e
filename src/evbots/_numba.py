"""All Numba flags in one place, and the two precisions every kernel is compiled in.

**Exact** (the default, ``precision = "exact"``): ``fastmath`` off, float64, the
reference's order of operations: a last-bit difference in anything that decides a game
turns into a different evolutionary run. Serial and parallel kernels are *separate
Python functions*: ``njit(cache=True)`` and ``njit(cache=True, parallel=True)`` on the
same function collide in Numba's disk cache (it keys its files by the function's
qualified name and its entries by signature, not by flags).

**Fast** (``precision = "fast"``, docs/speed.md, "Fast precision"): the *same Python
function* compiled a second time with :data:`FAST_MATH` flags, as its **fast twin**
(:func:`fast`). The twin is a new function object on the same code, whose globals map
every kernel it calls to that kernel's fast twin (and the names a module registers with
:func:`fast_names`, such as its element type ``_F``, to their fast values), so a fast
kernel calls only fast kernels; its qualified name ends in ``__fast``, so its disk-cache
files are its own and cannot collide with the exact ones. The exact dispatchers are the
ones the decorators return, unchanged: the exact path is compiled as before.
"""

from __future__ import annotations

import ctypes
import importlib.metadata
import sys
import types
from collections.abc import Callable
from typing import Any

from numba import njit, prange

__all__ = ["FAST_MATH", "PRECISIONS", "fast", "fast_names", "fast_value", "inline_kernel",
           "kernel", "parallel_kernel", "prange"]

#: The two precisions (docs/speed.md, "Fast precision"); ``exact`` is the default.
PRECISIONS = ("exact", "fast")


def _load_pip_tbb() -> str | None:
    """Make the ``tbb`` wheel's library findable by Numba; the path loaded, or None.

    **Decision** (docs/rl.md, "Sharing the machine"): the parallel kernels run on Numba's
    TBB threading layer, not on its GNU OpenMP one. Beside a second OpenMP runtime (the one
    torch ships, imported first by every SB3 or CleanRL script) the two pools of spinning
    threads fought over the cores and the engine ran 6-20 times slower; and GNU OpenMP is
    not fork-safe, so fork-based vector environments crashed once the parent had stepped.
    TBB is thread- and fork-safe and shares cores politely. pip installs its library in
    ``<prefix>/lib``, where the dynamic loader does not look (numba/numba#6108), so it is
    loaded here by its full path before Numba starts a thread pool; Numba's own search
    then finds it already loaded. Numba's order (``tbb``, then ``omp``, then
    ``workqueue``) and ``NUMBA_THREADING_LAYER`` are left as they are.
    """
    if not sys.platform.startswith("linux"):
        return None
    try:
        files = importlib.metadata.files("tbb") or []
    except importlib.metadata.PackageNotFoundError:
        return None
    for f in files:
        if f.name.startswith("libtbb.so.12"):
            path = str(f.locate())
            try:
                ctypes.CDLL(path, mode=ctypes.RTLD_GLOBAL)
            except OSError:
                return None
            return path
    return None


TBB_LIBRARY = _load_pip_tbb()

#: Flags of every serial compiled kernel.
KERNEL_FLAGS: dict[str, Any] = {"cache": True, "fastmath": False, "nogil": True,
                                "error_model": "numpy"}
#: Flags of every parallel (``prange``) compiled kernel.
PARALLEL_FLAGS: dict[str, Any] = {**KERNEL_FLAGS, "parallel": True}

#: LLVM fast-math flags of the fast twins: contraction to fused multiply-adds (``contract``),
#: approximate functions (``afn``), reciprocals (``arcp``) and no signed zeros (``nsz``).
#: Not ``reassoc``: with it a sum's order would depend on how LLVM vectorised its loop
#: (trip counts, remainders), and fast results must not depend on the batch; not ``nnan``
#: or ``ninf``: the sensors use infinities for "nothing hit".
FAST_MATH = frozenset({"contract", "afn", "arcp", "nsz"})
_INLINE_FLAGS = {**KERNEL_FLAGS, "inline": "always"}
#: Every kernel made by the decorators below: id -> (dispatcher, Python function, the
#: flags of its fast twin).
_KERNELS: dict[int, tuple[Any, Callable[..., Any], dict[str, Any]]] = {}
#: Exact object (dispatcher, intrinsic) -> its fast twin, made or registered.
_FAST: dict[int, tuple[Any, Any]] = {}
#: Module name -> names whose fast twins' globals hold other values (:func:`fast_names`).
_FAST_NAMES: dict[str, dict[str, Any]] = {}


def _decorator(flags: dict[str, Any]) -> Callable[[Callable[..., Any]], Any]:
    def make(f: Callable[..., Any]) -> Any:
        d = njit(**flags)(f)
        _KERNELS[id(d)] = (d, f, {**flags, "fastmath": set(FAST_MATH)})
        return d
    return make


kernel = _decorator(KERNEL_FLAGS)
parallel_kernel = _decorator(PARALLEL_FLAGS)
#: A serial kernel inlined into its compiled callers (at Numba IR level): small per-robot
#: functions called in hot loops, where a call's reference counting of every array
#: argument (atomic increments and decrements) would cost more than the work.
inline_kernel = _decorator(_INLINE_FLAGS)


def fast_value(exact: Any, twin: Any) -> None:
    """Register ``twin`` as the fast twin of a global that is not a kernel (an intrinsic
    generated for one element type, a constant table): a fast kernel whose source names
    ``exact`` gets ``twin``."""
    _FAST[id(exact)] = (exact, twin)


def fast_names(module: str, **values: Any) -> None:
    """In the fast twins of module ``module``'s kernels, the globals ``values`` (names ->
    fast values) replace the module's own: the element type ``_F`` (``np.float64`` ->
    ``np.float32``), layout constants, so that literals are read as ``_F(0.5)`` in one
    source and are float32 in the fast twin without promoting its arithmetic."""
    _FAST_NAMES.setdefault(module, {}).update(values)


def fast(exact: Any) -> Any:
    """The fast twin of a kernel (module docstring): the same Python function compiled with
    :data:`FAST_MATH`, its callees their fast twins. Made once, on first use."""
    made = _FAST.get(id(exact))
    if made is not None:
        return made[1]
    entry = _KERNELS.get(id(exact))
    if entry is None:
        raise TypeError(f"{exact!r} is not a kernel of evbots._numba")
    _, f, fast_flags = entry
    g: dict[str, Any] = {}
    twin_f = types.FunctionType(f.__code__, g, f.__name__, f.__defaults__, f.__closure__)
    twin_f.__qualname__ = f.__qualname__ + "__fast"
    twin_f.__doc__ = f.__doc__
    twin_f.__kwdefaults__ = f.__kwdefaults__
    twin = njit(**fast_flags)(twin_f)
    _FAST[id(exact)] = (exact, twin)  # before the globals: kernels that call each other
    overrides = _FAST_NAMES.get(f.__globals__.get("__name__", ""), {})
    for name, value in f.__globals__.items():
        g[name] = overrides[name] if name in overrides else _fast_global(value)
    return twin


def _fast_global(value: Any) -> Any:
    """A fast kernel's view of one of its module's globals."""
    if id(value) in _KERNELS:
        return fast(value)
    made = _FAST.get(id(value))
    return made[1] if made is not None else value
