"""What the training options cost a generation: the ``options`` section of ``evbots bench``.

Sensor and motor noise during training (dissertation 4.4, 5.7: about 15 % on the real
robots) and activity-based protection from mutation (7.3.4, ``mutation.protect_inactive``)
are played by the fused engine like the default (docs/speed.md); this section measures
what they add. Three runs at the dissertation's settings (``population1-sees``: population 40,
``train7``, 220 steps, one tournament of 80 games):

============== ==========================================================
case           configuration
============== ==========================================================
``default``    the preset as it is
``noise``      ``simulation.sensor_noise = motor_noise = 0.15``
``protection`` ``mutation.protect_inactive = true``
============== ==========================================================

Each case plays its generation 0 (the unevolved initial population, the same networks
and tournament in every case, 5.3.3) again and again: after one warm-up generation (the
compiled kernels load), ``repeats`` rounds in each of which the cases take turns, one
generation each, so that the machine's changing load falls on all of them alike. A
generation is :meth:`~evbots.evolution.generation.Evolution.step`: games, fitness, breeding (and
for ``protection`` the activity records and the protected mutation), the sensor probe.

Per case: ``seconds`` (wall clock, the current Numba thread count) and
``cpu_seconds_1_thread`` (``time.process_time`` with Numba on one thread: what a shared
machine's other load disturbs least), medians over the rounds; ``ratio`` and
``ratio_1_thread``: the medians of each round's ratio to that round's default (the
target is at most 1.2).
"""

from __future__ import annotations

import time
from typing import Any

import numba
import numpy as np

from evbots.bench.parts import load_warning, one_thread

__all__ = ["CASES", "TARGET_RATIO", "option_figures"]

#: The cases (module docstring): config overrides of the ``population1-sees`` preset.
CASES: dict[str, dict[str, Any]] = {
    "default": {},
    "noise": {"simulation": {"sensor_noise": 0.15, "motor_noise": 0.15}},
    "protection": {"mutation": {"protect_inactive": True}},
}

#: A case's generation costs at most this many times the default's.
TARGET_RATIO = 1.2


def _evolution(overrides: dict[str, Any], base: dict[str, Any] | None = None) -> Any:
    """A ``population1-sees`` run (with the keys of ``base``) with ``overrides``, at its
    generation 0."""
    # local: it loads evolution.config's models (0.8 s), needed only here
    from evbots.evolution.config import config_from_dict
    from evbots.evolution.generation import Evolution, genome_ops_for

    data = {"preset": "population1-sees", **(base or {}), **overrides}
    cfg = config_from_dict(data, "bench options")
    ops = genome_ops_for(cfg)
    return Evolution(cfg, ops, Evolution.initial_state(cfg, ops))


def _generation(evo: Any, clock: Any) -> float:
    """``clock`` seconds of one generation 0 of ``evo`` (its state put back after)."""
    # local: read when called, so that a test can replace it on its module
    from evbots.game.engine import play_games

    state = evo.state
    t0 = clock()
    evo.step(play_games)
    seconds = clock() - t0
    evo.state = state
    return seconds


def _rounds(runs: dict[str, Any], repeats: int, clock: Any) -> dict[str, list[float]]:
    """``repeats`` rounds, each case one generation per round in turn."""
    out: dict[str, list[float]] = {name: [] for name in runs}
    for _ in range(repeats):
        for name, evo in runs.items():
            out[name].append(_generation(evo, clock))
    return out


def _summary(each: dict[str, list[float]]) -> dict[str, dict[str, Any]]:
    base = np.asarray(each["default"])
    return {
        name: {
            "median": float(np.median(v)),
            "each": v,
            "ratio": float(np.median(np.asarray(v) / base)),
        }
        for name, v in each.items()
    }


def option_figures(repeats: int = 7, base: dict[str, Any] | None = None) -> dict[str, Any]:
    """The ``options`` section (module docstring); ``base``: config keys changed in every
    case (tests make the runs tiny with it)."""
    runs = {name: _evolution(over, base) for name, over in CASES.items()}
    t0 = time.perf_counter()
    for evo in runs.values():  # warm-up: compile or load the kernels
        _generation(evo, time.perf_counter)
    warm_up = time.perf_counter() - t0
    wall = _summary(_rounds(runs, repeats, time.perf_counter))
    with one_thread():
        cpu = _summary(_rounds(runs, repeats, time.process_time))
    cases = {
        name: {
            "seconds": wall[name]["median"],
            "seconds_each": wall[name]["each"],
            "ratio": wall[name]["ratio"],
            "cpu_seconds_1_thread": cpu[name]["median"],
            "cpu_seconds_1_thread_each": cpu[name]["each"],
            "ratio_1_thread": cpu[name]["ratio"],
            "overrides": CASES[name],
        }
        for name in runs
    }
    cfg = runs["default"].config
    out: dict[str, Any] = {
        "cases": cases,
        "repeats": repeats,
        "warm_up_s": warm_up,
        "threads": numba.get_num_threads(),
        "population": cfg.population_size,
        "world": cfg.worlds[0],
        "max_steps": cfg.max_steps,
        "target_ratio": TARGET_RATIO,
    }
    warning = load_warning()
    if warning:
        out["warning"] = warning
    return out
