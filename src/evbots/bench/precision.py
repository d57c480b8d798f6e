"""The ``precision`` section of ``evbots bench``: a generation's cost in the exact and in
the fast precision, measured alternately (docs/speed.md, "Fast precision").

Two ``population1`` runs at their generation 0, one per precision (the same initial
networks and tournament), take turns in each of ``repeats`` rounds after a warm-up (which
compiles or loads the fast twins). Per precision: ``seconds`` (wall clock, the current
Numba thread count) and ``cpu_seconds_1_thread`` (``time.process_time`` with Numba on one
thread), medians and minima over the rounds (on a shared machine the minimum is the
figure the other load disturbs least); ``speedup_1_thread``: the median of each round's
exact / fast ratio. The target: fast at most :data:`TARGET_SECONDS` one-thread CPU a
generation and at least :data:`TARGET_SPEEDUP` times faster than exact.
"""

from __future__ import annotations

import time
from typing import Any

import numba
import numpy as np

from evbots.bench.options import _evolution, _generation, _rounds
from evbots.bench.parts import load_warning, one_thread

__all__ = ["CASES", "TARGET_SECONDS", "TARGET_SPEEDUP", "precision_figures"]

#: The cases: config overrides of the ``population1`` preset.
CASES: dict[str, dict[str, Any]] = {
    "exact": {},
    "fast": {"simulation": {"precision": "fast"}},
}
#: One-thread CPU seconds a fast generation should take at most.
TARGET_SECONDS = 0.07
#: Times faster than exact a fast generation should be at least.
TARGET_SPEEDUP = 3.0


def _stats(values: list[float]) -> dict[str, Any]:
    return {"median": float(np.median(values)), "min": float(np.min(values)), "each": values}


def precision_figures(repeats: int = 7, base: dict[str, Any] | None = None) -> dict[str, Any]:
    """The ``precision`` section (module docstring); ``base``: config keys changed in both
    runs (tests make them tiny with it)."""
    runs = {name: _evolution(over, base) for name, over in CASES.items()}
    t0 = time.perf_counter()
    for evo in runs.values():  # warm-up: compile or load the kernels
        _generation(evo, time.perf_counter)
    warm_up = time.perf_counter() - t0
    wall = _rounds(runs, repeats, time.perf_counter)
    with one_thread():
        cpu = _rounds(runs, repeats, time.process_time)
    speedup = float(np.median(np.asarray(cpu["exact"]) / np.asarray(cpu["fast"])))
    fast_cpu = float(np.median(cpu["fast"]))
    cfg = runs["exact"].config
    out: dict[str, Any] = {
        "cases": {name: {"seconds": _stats(wall[name]),
                         "cpu_seconds_1_thread": _stats(cpu[name])} for name in runs},
        "speedup_1_thread": speedup,
        "target_seconds": TARGET_SECONDS,
        "target_speedup": TARGET_SPEEDUP,
        "target_met": bool(fast_cpu <= TARGET_SECONDS and speedup >= TARGET_SPEEDUP),
        "repeats": repeats,
        "warm_up_s": warm_up,
        "threads": numba.get_num_threads(),
        "population": cfg.population_size,
        "world": cfg.worlds[0],
        "max_steps": cfg.max_steps,
    }
    warning = load_warning()
    if warning:
        out["warning"] = warning
    return out
