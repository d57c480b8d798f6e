"""Benchmark of the network update: reference against compiled, in the same run (docs/speed.md).

``bench_network()`` steps R = 320 robots (40 initial Table 5.2 networks, 8 robots each, by
default) with the plain NumPy reference (:mod:`evbots.networks.reference`, one robot at a
time) and with the compiled batched update (:func:`evbots.networks.compiled.step_population`,
prange over history blocks of 8 robots), and reports robot-steps per second for each.
Compile time is measured apart from steady-state speed. Run it with
``python -m evbots.bench.network`` (`evbots bench`'s ``network`` section).
"""

from __future__ import annotations

import json
import time
from typing import Any

import numba
import numpy as np

from evbots.networks import reference as ref
from evbots.networks.compiled import step_population, step_population_serial
from evbots.networks.initial import initial_network
from evbots.networks.packed import new_history, pack_population

__all__ = ["bench_network"]


def _timed(fn, budget: float, min_calls: int = 1) -> tuple[int, float]:
    calls, t0 = 0, time.perf_counter()
    while calls < min_calls or time.perf_counter() - t0 < budget:
        fn()
        calls += 1
    return calls, time.perf_counter() - t0


def bench_network(
    seconds_budget: float = 3.0,
    n_networks: int = 40,
    robots_per_network: int = 8,
    seed: int = 0,
) -> dict[str, Any]:
    """Robot-steps per second of the reference and the compiled batched update.

    ``seconds_budget`` is split: 30 % reference, 50 % compiled parallel, 20 % compiled
    serial (plus compile time on a cold cache). Returns::

        {"reference": {"robot_steps_per_s": ...}, "fast": {"robot_steps_per_s": ...,
         "compile_s": ..., "threads": ...}, "fast_serial": {...}, "speedup": ...,
         "robots": R, "networks": P, "mean_weights": ..., "agree": bool}

    ``agree`` says that the first compiled step equalled the reference exactly.
    """
    rng = np.random.default_rng(seed)
    nets = [initial_network(rng) for _ in range(n_networks)]
    packed = pack_population(nets)
    robot_net = np.repeat(np.arange(n_networks, dtype=np.int64), robots_per_network)
    R = robot_net.size
    inputs = rng.uniform(0.05, 1.0, size=(R, packed.n_inputs))
    active = np.ones(R, dtype=np.bool_)
    outputs = np.zeros((R, 2))
    args = packed.kernel_args()

    history = new_history(packed, robot_net)
    t0 = time.perf_counter()
    step_population(*args, robot_net, inputs, history, outputs, active)
    step_population_serial(
        *args, robot_net, inputs, new_history(packed, robot_net), np.zeros((R, 2)), active
    )
    compile_s = time.perf_counter() - t0

    ref_hist = [ref.new_history(nets[i]) for i in robot_net]
    first = np.array([ref.step(nets[i], inputs[r], ref_hist[r]) for r, i in enumerate(robot_net)])
    agree = bool(np.array_equal(first, outputs))

    state = {"r": 0}

    def ref_one() -> None:
        r = state["r"] % R
        ref.step(nets[robot_net[r]], inputs[r], ref_hist[r])
        state["r"] += 1

    ref_calls, ref_s = _timed(ref_one, 0.3 * seconds_budget, min_calls=R // 4)

    def fast() -> None:
        step_population(*args, robot_net, inputs, history, outputs, active)

    def fast_serial() -> None:
        step_population_serial(*args, robot_net, inputs, history, outputs, active)

    fast_calls, fast_s = _timed(fast, 0.5 * seconds_budget, min_calls=3)
    ser_calls, ser_s = _timed(fast_serial, 0.2 * seconds_budget, min_calls=3)
    ref_rate = ref_calls / ref_s
    fast_rate = fast_calls * R / fast_s
    return {
        "reference": {"robot_steps_per_s": ref_rate, "robot_steps": ref_calls, "seconds": ref_s},
        "fast": {
            "robot_steps_per_s": fast_rate,
            "robot_steps": fast_calls * R,
            "seconds": fast_s,
            "compile_s": compile_s,
            "threads": int(numba.get_num_threads()),
        },
        "fast_serial": {"robot_steps_per_s": ser_calls * R / ser_s, "seconds": ser_s},
        "speedup": fast_rate / ref_rate,
        "robots": R,
        "networks": n_networks,
        "mean_weights": float(np.mean([n.n_weights for n in nets])),
        "agree": agree,
    }


if __name__ == "__main__":  # pragma: no cover
    print(json.dumps(bench_network(), indent=1))
