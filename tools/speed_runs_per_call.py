"""Several runs per engine call against each run stepped alone (docs/speed.md, "Several
runs per call"): K runs of a preset (seeds 1..K) held twice in memory, one copy stepped
run by run (``Evolution.step``), the other in one ``step_together`` per generation;
alternated generation by generation so that the machine's load falls on both alike, on
Numba's threads as set (one for a study worker's figure), timed with
``time.process_time`` and the wall clock. Prints CPU seconds per run-generation (median
over the generations and the total), the wall-clock medians, the ratios, and whether
every record of the two copies was the same (``PYTHONPATH=src NUMBA_NUM_THREADS=1 python
tools/speed_runs_per_call.py [K] [GENERATIONS] [PRESET]``, default 4 20 population4)."""

import os
import sys
import time

import numpy as np

from evbots.evolution.config import preset
from evbots.evolution.lockstep import step_together
from evbots.evolution.run import Evolution, genome_ops_for
from evbots.game.engine import play_games


def runs(k, name):
    out = []
    for seed in range(1, k + 1):
        cfg = preset(name).model_copy(update={"seed": seed, "initial_population_seed":
                                              2002 + seed})
        ops = genome_ops_for(cfg)
        out.append(Evolution(cfg, ops, Evolution.initial_state(cfg, ops)))
    return out


def same(a, b):
    return all(np.array_equal(x.fitness, y.fitness) and x.world == y.world
               and x.sensor_dependence == y.sensor_dependence for x, y in zip(a, b, strict=True))


def main():
    k = int(sys.argv[1]) if len(sys.argv) > 1 else 4
    gens = int(sys.argv[2]) if len(sys.argv) > 2 else 20
    name = sys.argv[3] if len(sys.argv) > 3 else "population4-sees"
    alone, together = runs(k, name), runs(k, name)
    warm = runs(1, name)[0]
    warm.step(play_games)  # load the compiled kernels
    t_alone, t_together, identical = [], [], True
    w_alone, w_together = [], []
    load0 = os.getloadavg()
    for g in range(gens):
        first = (alone, together) if g % 2 == 0 else (together, alone)
        for group in first:
            t0, w0 = time.process_time(), time.perf_counter()
            if group is alone:
                rec_a = [evo.step(play_games) for evo in alone]
                t_alone.append((time.process_time() - t0) / k)
                w_alone.append((time.perf_counter() - w0) / k)
            else:
                rec_t = step_together(together, play_games)
                t_together.append((time.process_time() - t0) / k)
                w_together.append((time.perf_counter() - w0) / k)
        identical &= same(rec_a, rec_t)
    a, t = float(np.median(t_alone)), float(np.median(t_together))
    print(f"{k} x {name}, {gens} generations, threads {os.environ.get('NUMBA_NUM_THREADS')}"
          f", load {load0[0]:.2f} -> {os.getloadavg()[0]:.2f}")
    print(f"alone:    {a:.4f} s CPU per run-generation (median), a run's sum {sum(t_alone):.2f} s")
    print(f"together: {t:.4f} s CPU per run-generation (median), total "
          f"{sum(t_together):.2f} s (a run's sum)")
    wa, wt = float(np.median(w_alone)), float(np.median(w_together))
    print(f"wall clock per run-generation (median): alone {wa:.4f} s, together {wt:.4f} s, "
          f"together / alone {wt / wa:.3f}")
    print(f"together / alone: {t / a:.3f} (medians), "
          f"{sum(t_together) / sum(t_alone):.3f} (totals); records identical: {identical}")


if __name__ == "__main__":
    main()
